//! A crossing found on the dense output of a trial step, of a switching surface or of a
//! terminal section, and the tolerance in θ it is located to. A leaf shared by `surfaces`
//! (which finds the switch crossings, cuts the step and lands on them) and `sections` (which
//! finds the terminal-section crossings).

use crate::Settings;

/// The surface on which a trial step is cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Cut {
    Switch(usize),
    Section(usize),
}

/// A crossing found on the dense output of a trial step: `theta` is its fraction of the step,
/// `bracket` the sample interval (lo, hi) that brackets it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Crossing {
    pub(super) cut: Cut,
    pub(super) theta: f64,
    pub(super) bracket: (f64, f64),
    pub(super) rising: bool,
}

/// `event_tol` as a fraction of a step of size h (at least a few ulps of θ).
#[inline]
pub(super) fn theta_tol(settings: &Settings, h: f64) -> f64 {
    (settings.event_tol / h.abs()).max(4.0 * f64::EPSILON)
}
