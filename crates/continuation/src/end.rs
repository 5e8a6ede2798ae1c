//! Why a branch or a curve ended, typed: a caller tells a range reached from a failure without
//! reading text, and the text a user reads is the [`std::fmt::Display`] of the value.

use crate::error::ContError;
use crate::palc::EndReason;
use serde::{Deserialize, Serialize};

/// Why a branch or a curve ended.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum End {
    /// Not ended: the value of a branch or curve still being built.
    #[default]
    Open,
    /// The continued parameter reached the end of its range.
    ParameterBound,
    /// The settings' step limit.
    MaxSteps,
    /// The caller asked to stop.
    Stopped,
    /// The curve left the box of its other parameter (`p1` or `p2`) at `value`.
    LeftBox { parameter: String, value: f64 },
    /// What was followed is gone: the orbit shrank onto the equilibrium, the critical pair
    /// turned real, ... (`why` says which).
    Degenerate { why: String },
    /// The continuation failed (Newton, the step size, an evaluation): the error.
    Failed { error: String },
}

impl End {
    /// True when the end is a numerical failure rather than a bound, a stop or a degeneracy.
    pub fn is_failure(&self) -> bool {
        matches!(self, End::Failed { .. })
    }

    /// The curve left the box: `parameter` = `value`.
    pub fn left_box(parameter: &str, value: f64) -> Self {
        End::LeftBox {
            parameter: parameter.to_string(),
            value,
        }
    }
}

impl From<EndReason> for End {
    fn from(r: EndReason) -> Self {
        match r {
            EndReason::ParameterBound => End::ParameterBound,
            EndReason::MaxSteps => End::MaxSteps,
        }
    }
}

impl From<ContError> for End {
    fn from(e: ContError) -> Self {
        End::Failed {
            error: e.to_string(),
        }
    }
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            End::Open => write!(f, "not ended"),
            End::ParameterBound => write!(f, "the parameter reached the end of its range"),
            End::MaxSteps => write!(f, "the step limit"),
            End::Stopped => write!(f, "stopped"),
            End::LeftBox { parameter, value } => {
                write!(f, "the curve leaves the box: {parameter} = {value}")
            }
            End::Degenerate { why } => write!(f, "{why}"),
            End::Failed { error } => write!(f, "{error}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_read_as_text_and_round_trip_as_tagged_json() {
        let ends = [
            End::ParameterBound,
            End::left_box("p2", 3.5),
            End::Degenerate {
                why: "the orbit shrank onto the equilibrium".into(),
            },
            End::from(ContError::Singular { p: 1.0 }),
        ];
        for e in &ends {
            let json = serde_json::to_string(e).unwrap();
            assert_eq!(&serde_json::from_str::<End>(&json).unwrap(), e, "{json}");
        }
        assert_eq!(ends[1].to_string(), "the curve leaves the box: p2 = 3.5");
        assert!(serde_json::to_string(&ends[0])
            .unwrap()
            .contains("parameter-bound"));
        assert!(ends[3].is_failure() && !ends[0].is_failure() && !ends[2].is_failure());
    }
}
