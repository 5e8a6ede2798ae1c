//! What a scan file gets wrong, named by its key, and the finest ranges and spacings its axes
//! may have: a leaf the other steps of the parse read.

use thiserror::Error;

/// A scan file that cannot be used; the message names the key.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SpecError {
    #[error("{key}: {reason}")]
    Key { key: String, reason: String },
    #[error("{0}")]
    Syntax(String),
}

pub(super) fn key_err(key: &str, reason: impl Into<String>) -> SpecError {
    SpecError::Key {
        key: key.to_string(),
        reason: reason.into(),
    }
}

/// The narrowest axis range, relative to its largest value.
pub const MIN_RELATIVE_RANGE: f64 = 1e-9;
/// The finest spacing of axis values and the finest refinement tolerance, relative to the
/// axis' largest value (about 4500 float spacings).
pub const MIN_RELATIVE_SPACING: f64 = 1e-12;
