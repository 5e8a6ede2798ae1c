//! The failures of an integration, as values: every way a step can go wrong is an [`OdeError`]
//! variant carrying the numbers that locate it (time, step, component, setting). The refusals
//! of a user's input, [`InvalidSetting`] and [`DimensionMismatch`], are shooting's too.

use thiserror::Error;

/// Why an integration could not go on. The stepper keeps the last good state when it returns
/// one of these, so the caller may inspect it, change settings and retry.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    /// The controller asked for a step below `h_min` (or below what the floating-point
    /// resolution of t allows): the solution is probably singular near `t`.
    #[error("step size underflow at t = {t}: h = {h}")]
    StepSizeUnderflow {
        /// Time of the last good state.
        t: f64,
        /// The step size that was refused.
        h: f64,
    },
    /// A state component became non-finite or larger in magnitude than `Settings::blowup`.
    #[error("blow-up at t = {t}: x[{index}] = {value}")]
    BlowUp {
        /// Time at which the offending state was computed.
        t: f64,
        /// Component index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// `Settings::max_steps` step attempts (accepted and rejected) since the last
    /// `new`/`reset`/`set_t_end`.
    #[error("maximum number of steps ({steps}) reached at t = {t}")]
    MaxSteps {
        /// Time of the last good state.
        t: f64,
        /// Attempts made.
        steps: u64,
    },
    /// A setting (or a section definition, or an initial condition) is out of range.
    #[error(transparent)]
    InvalidSetting(#[from] InvalidSetting),
    /// A state vector has the wrong length.
    #[error(transparent)]
    DimensionMismatch(#[from] DimensionMismatch),
}

/// A setting, or another argument given by the user, out of range: the integrator's
/// [`OdeError::InvalidSetting`] and shooting's alike.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("invalid setting {field} = {value}: {reason}")]
pub struct InvalidSetting {
    /// Name of the offending field.
    pub field: &'static str,
    /// Its value (counts and indices given as f64).
    pub value: f64,
    /// What it must be.
    pub reason: &'static str,
}

impl InvalidSetting {
    /// `field` = `value` refused: it `reason`.
    pub fn new(field: &'static str, value: f64, reason: &'static str) -> Self {
        InvalidSetting {
            field,
            value,
            reason,
        }
    }
}

/// A vector or matrix of the wrong length: the integrator's [`OdeError::DimensionMismatch`]
/// and shooting's alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[error("dimension mismatch: expected {expected}, found {found}")]
pub struct DimensionMismatch {
    /// The length required.
    pub expected: usize,
    /// The length given.
    pub found: usize,
}

impl DimensionMismatch {
    /// Refuses a length `found` other than `expected`.
    #[inline]
    pub fn check(expected: usize, found: usize) -> Result<(), DimensionMismatch> {
        if found == expected {
            Ok(())
        } else {
            Err(DimensionMismatch { expected, found })
        }
    }
}
