//! Pseudo-arclength continuation of solutions of F(u, p) = 0 in any parameter: the stepper
//! (`palc`), the problems it follows (`problem`, with the one default F_p, the central
//! difference [`central_difference`]; equilibria of a vector field in `equilibrium`, periodic
//! orbits on a Poincaré section in `periodic`; a problem bordered by one scalar test
//! function, the extended system of a two-parameter curve, in `bordered`), why a branch or
//! curve ended (`end`).

pub mod bordered;
pub mod end;
pub mod equilibrium;
pub mod error;
pub mod linalg;
pub mod palc;
pub mod periodic;
pub mod problem;
pub mod settings;

pub use bordered::{Bordered, TestFunction};
pub use end::End;
pub use equilibrium::Equilibrium;
pub use error::ContError;
/// The parameter lenses of the problems (defined in huntmap-system, below the model).
pub use huntmap_system::{Lens, Plane};
pub use palc::{EndReason, Palc, Point, Start, Step};
pub use periodic::{HalfPeriodProblem, PeriodicProblem};
pub use problem::{central_difference, Linearization, Problem};
pub use settings::ContSettings;
