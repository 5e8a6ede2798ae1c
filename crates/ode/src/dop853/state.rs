//! The state every part of the stepper reads: time, direction, mode, the current state and
//! its derivative, the trial step (its start, its end and its stages) and a scratch vector. A
//! leaf: the parts take it as an argument beside their own state.

use crate::tableau as tb;
use huntmap_system::Mode;

/// The shared state of the stepper; the parts own the rest (step control in
/// `rk::Control`, the dense output in `dense::Dense`, the switching surfaces in
/// `surfaces::Surfaces`, the sections in `sections::Sections`, the counters in
/// `stats::Tally`).
#[derive(Debug, Clone)]
pub(super) struct State {
    /// Dimension.
    pub(super) n: usize,
    pub(super) t: f64,
    pub(super) t_end: f64,
    /// +1 forward, −1 backward.
    pub(super) dir: f64,
    pub(super) mode: Mode,
    /// Switching surfaces the state lies on by construction (landed on, or g_k(x0) = 0 at
    /// the start), on the side the mode says.
    pub(super) on_surface: Mode,
    pub(super) x: Vec<f64>,
    /// Start of the trial step.
    pub(super) x_old: Vec<f64>,
    /// End of the trial step.
    pub(super) x_new: Vec<f64>,
    /// f(t, x) on the current mode (first same as last).
    pub(super) f: Vec<f64>,
    /// Stages, 16 × n.
    pub(super) k: Vec<f64>,
    /// Stage argument / scratch.
    pub(super) y: Vec<f64>,
}

impl State {
    /// All buffers of dimension n, zero; at t0, forward, mode 0.
    #[inline]
    pub(super) fn new(n: usize, t0: f64, t_end: f64) -> Self {
        State {
            n,
            t: t0,
            t_end,
            dir: 1.0,
            mode: 0,
            on_surface: 0,
            x: vec![0.0; n],
            x_old: vec![0.0; n],
            x_new: vec![0.0; n],
            f: vec![0.0; n],
            k: vec![0.0; tb::N_STAGES_EXTENDED * n],
            y: vec![0.0; n],
        }
    }
}
