//! Errors of the continuation crate; numerical failures are values, not panics, and the
//! integrator's and shooting's errors are kept as their source.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ContError {
    #[error("continuation setting {field} = {value}: {reason}")]
    InvalidSetting {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error("Newton diverged at p = {p} after {iterations} iterations (residual {residual:e})")]
    NewtonDiverged {
        p: f64,
        iterations: usize,
        residual: f64,
    },
    #[error("step size fell below ds_min = {ds_min} at p = {p}")]
    StepTooSmall { p: f64, ds_min: f64 },
    #[error("singular Jacobian at p = {p}")]
    Singular { p: f64 },
    #[error("the problem could not be evaluated at p = {p}: {reason}")]
    Evaluation { p: f64, reason: String },
    /// The integrator failed while the problem was evaluated at p (its error kept as the
    /// source: a blow-up, a step-size underflow, the step limit).
    #[error("the problem could not be evaluated at p = {p}: {source}")]
    Integration {
        p: f64,
        #[source]
        source: huntmap_ode::OdeError,
    },
    /// Shooting failed while the problem was evaluated at p (its error kept as the source).
    #[error("the problem could not be evaluated at p = {p}: {source}")]
    Shooting {
        p: f64,
        #[source]
        source: huntmap_shooting::ShootingError,
    },
}
