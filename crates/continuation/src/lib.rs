//! Pseudo-arclength continuation of solutions of F(u, p) = 0 in any parameter: the stepper
//! (`palc`), the problems it follows (`problem`, with the one default F_p, the central
//! difference [`central_difference`]; equilibria of a vector field in `equilibrium`, periodic
//! orbits on a Poincaré section in `periodic`), branch storage (`branch`).

pub mod equilibrium;
pub mod error;
pub mod linalg;
pub mod palc;
pub mod periodic;
pub mod problem;
pub mod settings;

pub use equilibrium::Equilibrium;
pub use error::ContError;
pub use palc::{EndReason, Palc, Point, Step};
pub use periodic::{HalfPeriodProblem, PeriodicProblem};
pub use problem::{central_difference, Problem};
pub use settings::ContSettings;
