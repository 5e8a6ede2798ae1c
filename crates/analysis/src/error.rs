//! The study layer's error: the lower crates' errors kept with their type (so a caller can
//! tell a refused parameter from an integrator's step-size underflow or a continuation that
//! did not converge), and the study's own refusals and findings as one line of text.

use huntmap_continuation::ContError;
use huntmap_detect::switching::HopfSeedError;
use huntmap_model::ModelError;
use huntmap_ode::OdeError;
use huntmap_scan::ScanError;
use huntmap_shooting::ShootingError;
use thiserror::Error;

/// Why a study gave no result. Its text is one line (the CLI prints it as the error).
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// A parameter or the model refused a value.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The integrator failed (blow-up, step-size underflow, the step limit).
    #[error(transparent)]
    Ode(#[from] OdeError),
    /// Shooting failed (Newton divergence, no return to the section).
    #[error(transparent)]
    Shooting(#[from] ShootingError),
    /// Continuation failed (a corrector, a singular system, an evaluation).
    #[error(transparent)]
    Continuation(#[from] ContError),
    /// The linear orbit of a Hopf point (a branch's start) could not be set up.
    #[error(transparent)]
    HopfSeed(#[from] HopfSeedError),
    /// A simulation or classification of the scan layer failed.
    #[error(transparent)]
    Scan(#[from] ScanError),
    /// A study's setting refused, named by its field (the CLI words it as its flag, a scan file
    /// as its key).
    #[error(transparent)]
    Setting(#[from] InvalidSetting),
    /// The study's own answer: a refused request, or what it did not find (e.g. "no stable
    /// period-1 hunting found by simulation").
    #[error("{0}")]
    Study(String),
}

/// A study's setting out of its range: the field's name (`max_amplitude`), its value and what
/// it must be.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidSetting {
    pub field: &'static str,
    /// Its value (counts given as f64).
    pub value: f64,
    pub reason: &'static str,
}

impl InvalidSetting {
    /// "`key(field)` = value: reason", the field named by the caller (a flag, a scan key).
    pub fn text(&self, key: impl Fn(&'static str) -> String) -> String {
        format!("{} = {}: {}", key(self.field), self.value, self.reason)
    }
}

impl std::fmt::Display for InvalidSetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text(|field| field.to_string()))
    }
}

impl std::error::Error for InvalidSetting {}

impl From<String> for AnalysisError {
    fn from(text: String) -> Self {
        AnalysisError::Study(text)
    }
}

impl From<&str> for AnalysisError {
    fn from(text: &str) -> Self {
        AnalysisError::Study(text.to_string())
    }
}

/// The CLI and the tests read the error as its line of text.
impl From<AnalysisError> for String {
    fn from(e: AnalysisError) -> Self {
        e.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use huntmap_model::{Param, Params, Preset};

    fn refuse() -> Result<(), AnalysisError> {
        let mut p = Params::preset(Preset::New);
        p.set(Param::v, -5.0)?;
        Ok(())
    }

    #[test]
    fn a_refused_parameter_keeps_its_type_and_its_one_line_text() {
        let e = refuse().unwrap_err();
        assert!(matches!(e, AnalysisError::Model(_)), "{e:?}");
        let text = String::from(e);
        assert!(text.contains("-5") && !text.contains('\n'), "{text}");
        let s: AnalysisError = format!("no hunting at v = {}", 80.0).into();
        assert_eq!(s.to_string(), "no hunting at v = 80");
    }
}
