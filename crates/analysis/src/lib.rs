//! Bogie-level analyses built on shooting, continuation and detection: following the period-1
//! hunting family of the bogie in any parameter (`branches`) from the start a request names
//! (`branch_start`), and the paper's instability speed
//! of period-1 hunting with the symmetry-breaking and nonlinear critical speeds (`instability`),
//! and branch switching at Hopf points, period doublings and pitchforks (`switching`); seeds
//! for two-parameter curves from a scan's boundaries (`from_scan`) and the curves traced from
//! them (`scan_curves`). Errors are [`AnalysisError`]: the lower crates' errors with their type,
//! and the studies' own refusals and findings.

pub mod branch_start;
pub mod branches;
pub mod critical_curves;
pub mod curves;
pub mod disturbance;
pub mod error;
pub mod from_scan;
pub mod instability;
pub mod match_report;
pub mod matching;
pub mod nonlinear_critical;
pub mod scan_curves;
pub mod speeds;
pub mod sweep;
pub mod switching;

pub use branches::{bogie_surfaces, follow, follow_from, start_orbit, Begin, Formulation, Start};
pub use error::AnalysisError;
pub use instability::{instability, ramp_check, Instability, InstabilitySettings, RampCheck};
