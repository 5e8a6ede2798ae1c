//! Errors of the model crate: every variant names the field and carries the value.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error("parameter {name} = {value}: {reason}")]
    InvalidParameter {
        name: String,
        value: f64,
        reason: &'static str,
    },
    #[error("unknown parameter {name:?} (expected a symbol of the paper such as K_py, K_px, mu, lambda, v)")]
    UnknownParameter { name: String },
    #[error("unknown preset {name:?} (expected \"new\" or \"worn\")")]
    UnknownPreset { name: String },
    #[error("{what}")]
    Syntax { what: String },
    #[error("linear analysis: {what}")]
    Linear { what: String },
}
