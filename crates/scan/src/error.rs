//! Errors of the scan crate: settings out of range, named by field and value.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ScanError {
    #[error("setting {field} = {}: {reason}", huntmap_model::error::short(*value))]
    InvalidSetting {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error(transparent)]
    Model(#[from] huntmap_model::ModelError),
    #[error("integrator: {0}")]
    Ode(#[from] huntmap_ode::OdeError),
    #[error("{0}")]
    Other(String),
}
