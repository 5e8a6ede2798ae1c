//! Errors of the model crate: every variant names the field and carries the value.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error("parameter {name} = {}: {reason}", short(*value))]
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

/// A value as it is best read in one line: exactly (shortest round-trip digits), in exponent
/// form where plain digits would run long (1e300, not 301 digits).
fn short(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-6..1e16).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_read_in_one_short_line() {
        let e = |value| {
            ModelError::InvalidParameter {
                name: "K_px".into(),
                value,
                reason: "must be >= 0",
            }
            .to_string()
        };
        assert_eq!(e(-1.0), "parameter K_px = -1: must be >= 0");
        assert_eq!(e(-4.113e7), "parameter K_px = -41130000: must be >= 0");
        assert_eq!(e(-1e300), "parameter K_px = -1e300: must be >= 0");
        assert_eq!(e(-2e-308), "parameter K_px = -2e-308: must be >= 0");
        assert_eq!(e(f64::NAN), "parameter K_px = NaN: must be >= 0");
        assert_eq!(e(f64::NEG_INFINITY), "parameter K_px = -inf: must be >= 0");
    }
}
