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
    #[error("parameter {name} = {}: outside the physical range [{}, {}] {unit} (--unchecked, or allow_unphysical = true in a scan file, to explore outside it)", short(*value), short(*lo), short(*hi))]
    Unphysical {
        name: String,
        value: f64,
        lo: f64,
        hi: f64,
        unit: &'static str,
    },
    #[error(
        "unknown parameter {:?} (expected a symbol of the paper such as K_py, K_px, mu, lambda, v)",
        cut(name)
    )]
    UnknownParameter { name: String },
    #[error("unknown preset {:?} (expected \"new\" or \"worn\")", cut(name))]
    UnknownPreset { name: String },
    #[error("{what}")]
    Syntax { what: String },
    #[error("linear analysis: {what}")]
    Linear { what: String },
}

/// At most this many characters of a value a user gave are echoed in a message.
pub const ECHO_MAX: usize = 80;

/// Text a user gave, as echoed in a one-line message: cut to `ECHO_MAX` characters (a 50 MB
/// value is not repeated back), line breaks shown as `\n`.
pub fn cut(text: &str) -> String {
    let one_line = text.replace('\n', "\\n").replace('\r', "\\r");
    if one_line.chars().count() <= ECHO_MAX {
        one_line
    } else {
        let head: String = one_line.chars().take(ECHO_MAX).collect();
        format!("{head}... ({} characters)", text.chars().count())
    }
}

/// A TOML value as echoed in a message: a date is called one (not shown as serde's private
/// datetime table), anything else written as TOML and cut.
pub fn toml_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Datetime(d) => format!("{d} (a date)"),
        other => cut(&other.to_string()),
    }
}

/// A value as it is best read in one line: exactly (shortest round-trip digits), in exponent
/// form where plain digits would run long (1e300, not 301 digits).
pub fn short(v: f64) -> String {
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

    #[test]
    fn echoed_text_is_cut_to_one_short_line() {
        assert_eq!(cut("K_py"), "K_py");
        let long = "x".repeat(50_000);
        let c = cut(&long);
        assert!(c.len() < 120 && c.contains("50000 characters"), "{c}");
        assert!(!cut("a\nb").contains('\n'));
        let e = ModelError::UnknownParameter { name: long }.to_string();
        assert!(e.len() < 250, "{}", e.len());
        let d: toml::Table = "d = 1979-05-27".parse().unwrap();
        let t = toml_value(&d["d"]);
        assert!(t.contains("a date") && !t.contains("toml_private"), "{t}");
    }
}
