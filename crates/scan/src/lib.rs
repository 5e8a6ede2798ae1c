//! Simulation and classification of the bogie's attractors, one-parameter ramps (brute-force
//! bifurcation diagrams) and, later, parameter-plane scans.
//!
//! - `simulate`: event-exact integration with the Poincaré sections of Eqs.(14)-(15);
//! - `classify`: the paper's n-p-q symbol per wheelset, SHM, S/AS, quasi-periodic vs chaotic;
//! - `diagram`: the paper's ramp, the attractor at one parameter value starting the next.

pub mod classify;
pub mod diagram;
pub mod error;
pub mod simulate;

pub use classify::{classify, Attractor, ClassifySettings, Kind, WheelsetClass};
pub use error::ScanError;
pub use simulate::{simulate, Impact, Outcome, Recording, SectionPoint, Side, SimSettings};
