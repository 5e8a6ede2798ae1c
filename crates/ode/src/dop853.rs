//! The DOP853 stepper: one accepted step of the Dormand–Prince 8(5,3) pair per call, with
//! Hairer's error estimate (the 5th- and 3rd-order estimators combined) and step-size control,
//! his initial-step heuristic `hinit`, first-same-as-last reuse of f, and the 7th-order dense
//! output.
//!
//! Around the step it does what a piecewise-smooth field needs: a step that carries a switching
//! function g_k across zero is redone from its start, still on the old piece, with the step
//! size shortened to the crossing, refined by Newton on g_k until the crossing is pinned to
//! `event_tol` in t, or until the Newton correction is small enough for an Euler step along f
//! to close it exactly (to 1 % of the tolerance); there the mode bit flips and f is
//! re-evaluated on the new piece. A crossing is seen as a sign change at the step's end or at
//! one of three interior dense-output points, or, for an excursion across the surface and back
//! between them (grazing), by minimising g_k on the dense output where its samples come close
//! to zero (see `find_switch_cut`). Only the first [`Settings::switch_dim`] components are
//! interpolated for these tests. Terminal sections cut the step the same way. Crossings of the
//! other sections are located on the dense output of the accepted step and queued, so that
//! `step()` returns them one by one, in time order. The dense output (3 evaluations) is
//! computed only on steps that a cubic Hermite screen of the switching and section functions
//! passes (`needs_dense`), unless [`Settings::dense_output`] asks for it on every step.
//!
//! All buffers are allocated in [`Dop853::new`] (and [`Dop853::set_sections`]); `step()` does
//! not allocate.

use crate::events::{
    brent_min, crossing, illinois, Pending, PendingKind, Queue, Section, GRAZE_REL, GRID,
};
use crate::tableau as tb;
use crate::{OdeError, Settings};
use huntmap_system::{mode_of, Mode, VectorField, MAX_SWITCH};

/// What a call to [`Dop853::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopReason {
    /// One step was accepted; nothing to report within it.
    Step,
    /// The step ended on switching surface `index` at time `t` (the state is on it, the mode
    /// bit flipped); `rising` when g went from negative to positive.
    Switch {
        /// Crossing time (= [`Dop853::t`]).
        t: f64,
        /// Switching function index.
        index: usize,
        /// g from negative to positive.
        rising: bool,
    },
    /// Section `section` was crossed at time `t`; [`Dop853::event_state`] holds the state
    /// there. For a terminal section the stepper's state is that state.
    Event {
        /// Crossing time.
        t: f64,
        /// Index in the list given to [`Dop853::set_sections`].
        section: usize,
        /// `x[index]` − value went from negative to positive.
        rising: bool,
    },
    /// t reached t_end exactly.
    Done,
}

/// Work counters, cumulative over the stepper's life (see [`Dop853::reset_stats`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (including those cut at a switch or a terminal section).
    pub accepted: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
    /// Steps redone to land on a switching surface or a terminal section.
    pub redos: u64,
    /// Steps whose 7th-order dense output was computed (3 evaluations each).
    pub dense: u64,
    /// Steps put onto a switching surface by an Euler step instead of a further redo.
    pub euler: u64,
}

/// A stepper's [`Stats`] and the part of them already added to the process-wide counters
/// ([`crate::work`]). They are added when the stepper is dropped (or its stats reset), not on
/// every step: one shared atomic per step would be contended between scan threads.
#[derive(Debug)]
struct Tally {
    /// The field's tangent columns.
    columns: usize,
    stats: Stats,
    flushed: Stats,
}

impl Stats {
    /// The counts since `earlier`.
    fn since(self, earlier: Stats) -> Stats {
        Stats {
            accepted: self.accepted - earlier.accepted,
            rejected: self.rejected - earlier.rejected,
            rhs_evals: self.rhs_evals - earlier.rhs_evals,
            redos: self.redos - earlier.redos,
            dense: self.dense - earlier.dense,
            euler: self.euler - earlier.euler,
        }
    }
}

impl Tally {
    fn flush(&mut self) {
        crate::work::add(&self.stats.since(self.flushed), self.columns);
        self.flushed = self.stats;
    }
}

/// A clone of a stepper adds only the work it does itself.
impl Clone for Tally {
    fn clone(&self) -> Self {
        Tally {
            columns: self.columns,
            stats: self.stats,
            flushed: self.stats,
        }
    }
}

impl Drop for Tally {
    fn drop(&mut self) {
        self.flush();
    }
}

/// Hairer's safety factor.
const SAFE: f64 = 0.9;
/// Hairer's `fac1`: the step shrinks at most to this fraction...
const FAC_MIN: f64 = 0.333;
/// ... and grows at most by this factor (`fac2`).
const FAC_MAX: f64 = 6.0;
/// Error exponent 1/8 (Hairer's `expo1` with `beta = 0`).
const EXPO: f64 = 0.125;
/// Slots of the per-piece memory of first-step sizes (pieces beyond share slots).
const ENTRY_SLOTS: usize = 64;
/// An empty slot (no piece has all bits set).
const NO_ENTRY: (Mode, f64) = (Mode::MAX, 0.0);

/// The slot of piece `mode` in the first-step memory.
#[inline]
fn entry_slot(mode: Mode) -> usize {
    (mode % ENTRY_SLOTS as Mode) as usize
}

/// Redos allowed to pin a crossing.
const MAX_REDO: usize = 8;

/// The surface on which a trial step is cut.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cut {
    Switch(usize),
    Section(usize),
}

/// A crossing found on the dense output of a trial step: `theta` is its fraction of the step,
/// `lo..hi` the sample interval that brackets it.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    cut: Cut,
    theta: f64,
    lo: f64,
    hi: f64,
    rising: bool,
}

/// out = x0 + h · Σ_j a_j k_j over the non-zero entries of one tableau row.
#[inline(always)]
fn combine<const L: usize>(
    x0: &[f64],
    k: &[f64],
    h: f64,
    row: &[(usize, f64); L],
    out: &mut [f64],
) {
    let n = x0.len();
    for (i, (o, &x)) in out[..n].iter_mut().zip(x0).enumerate() {
        let mut acc = 0.0;
        for &(j, a) in row.iter() {
            acc += a * k[j * n + i];
        }
        *o = x + h * acc;
    }
}

/// k_s = f(t + c_s h, x0 + h Σ_j a_sj k_j).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn stage<F: VectorField, const L: usize>(
    field: &F,
    mode: Mode,
    t: f64,
    h: f64,
    s: usize,
    row: &[(usize, f64); L],
    x0: &[f64],
    k: &mut [f64],
    y: &mut [f64],
) {
    let n = x0.len();
    let (done, rest) = k.split_at_mut(s * n);
    combine(x0, done, h, row, y);
    field.rhs(t + tb::C[s] * h, y, mode, &mut rest[..n]);
}

/// One DOP853 step of size h from (t, x0) with k_0 = f(t, x0) already in `k[..n]`: writes the
/// stages 1..=11, the solution `x_new` and k_12 = f(t + h, x_new). 12 evaluations.
#[allow(clippy::too_many_arguments)]
fn rk_step<F: VectorField>(
    field: &F,
    mode: Mode,
    t: f64,
    h: f64,
    x0: &[f64],
    k: &mut [f64],
    y: &mut [f64],
    x_new: &mut [f64],
) {
    let n = x0.len();
    stage(field, mode, t, h, 1, &tb::A1, x0, k, y);
    stage(field, mode, t, h, 2, &tb::A2, x0, k, y);
    stage(field, mode, t, h, 3, &tb::A3, x0, k, y);
    stage(field, mode, t, h, 4, &tb::A4, x0, k, y);
    stage(field, mode, t, h, 5, &tb::A5, x0, k, y);
    stage(field, mode, t, h, 6, &tb::A6, x0, k, y);
    stage(field, mode, t, h, 7, &tb::A7, x0, k, y);
    stage(field, mode, t, h, 8, &tb::A8, x0, k, y);
    stage(field, mode, t, h, 9, &tb::A9, x0, k, y);
    stage(field, mode, t, h, 10, &tb::A10, x0, k, y);
    stage(field, mode, t, h, 11, &tb::A11, x0, k, y);
    combine(x0, &k[..12 * n], h, &tb::B, x_new);
    field.rhs(t + h, x_new, mode, &mut k[12 * n..13 * n]);
}

/// Hairer's scaled error of a step: |h| · err5² / sqrt(n · (err5² + 0.01 err3²)) with the
/// component scale atol + rtol · max(|x0_i|, |x1_i|).
/// Components from `m` on (of `n`) have their tolerances multiplied by `tail` (infinite: they
/// do not count).
#[allow(clippy::too_many_arguments)]
fn error_norm(
    k: &[f64],
    n: usize,
    m: usize,
    tail: f64,
    h: f64,
    x0: &[f64],
    x1: &[f64],
    rtol: f64,
    atol: f64,
) -> f64 {
    let (mut e5, mut e3) = (0.0, 0.0);
    let counted = if tail.is_finite() { n } else { m };
    for (i, (&a, &b)) in x0[..counted].iter().zip(&x1[..counted]).enumerate() {
        let f = if i < m { 1.0 } else { tail };
        let sk = f * (atol + rtol * a.abs().max(b.abs()));
        let (mut s5, mut s3) = (0.0, 0.0);
        for (&(j, c5), &(_, c3)) in tb::E5.iter().zip(tb::E3.iter()) {
            let kj = k[j * n + i];
            s5 += c5 * kj;
            s3 += c3 * kj;
        }
        let inv = 1.0 / sk;
        let (a5, a3) = (s5 * inv, s3 * inv);
        e5 += a5 * a5;
        e3 += a3 * a3;
    }
    let mut deno = e5 + 0.01 * e3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * e5 * (1.0 / (counted as f64 * deno)).sqrt()
}

/// The dense-output coefficients of the step (t, x0) → (t + h, x1), stored 8 per component.
/// With `full`, the three extra stages are evaluated (7th order); otherwise the last four
/// coefficients are zero and the polynomial is the cubic Hermite interpolant.
#[allow(clippy::too_many_arguments)]
fn dense_coeffs<F: VectorField>(
    field: &F,
    mode: Mode,
    t: f64,
    h: f64,
    x0: &[f64],
    x1: &[f64],
    k: &mut [f64],
    y: &mut [f64],
    cont: &mut [f64],
    full: bool,
) {
    let n = x0.len();
    if full {
        stage(field, mode, t, h, 13, &tb::A13, x0, k, y);
        stage(field, mode, t, h, 14, &tb::A14, x0, k, y);
        stage(field, mode, t, h, 15, &tb::A15, x0, k, y);
    }
    for i in 0..n {
        let c = &mut cont[i * tb::N_CONT..(i + 1) * tb::N_CONT];
        let dx = x1[i] - x0[i];
        let bspl = h * k[i] - dx;
        c[0] = x0[i];
        c[1] = dx;
        c[2] = bspl;
        c[3] = dx - h * k[12 * n + i] - bspl;
        for (r, row) in tb::D.iter().enumerate() {
            c[4 + r] = if full {
                h * row.iter().map(|&(j, d)| d * k[j * n + i]).sum::<f64>()
            } else {
                0.0
            };
        }
    }
}

/// One component of the dense output at fraction θ of the step.
#[inline(always)]
fn dense_value(c: &[f64], theta: f64) -> f64 {
    let th1 = 1.0 - theta;
    let conpar = c[4] + theta * (c[5] + th1 * (c[6] + theta * c[7]));
    c[0] + theta * (c[1] + th1 * (c[2] + theta * (c[3] + th1 * conpar)))
}

/// The dense output at fraction θ of the step, into `out`.
fn dense_state(cont: &[f64], theta: f64, out: &mut [f64]) {
    for (o, c) in out.iter_mut().zip(cont.chunks_exact(tb::N_CONT)) {
        *o = dense_value(c, theta);
    }
}

/// BlowUp for the first non-finite component, or the first of `0..dim_check` above `limit`.
fn check_blowup(x: &[f64], limit: f64, dim_check: usize, t: f64) -> Result<(), OdeError> {
    for (index, &value) in x.iter().enumerate() {
        if !value.is_finite() || (index < dim_check && value.abs() > limit) {
            return Err(OdeError::BlowUp { t, index, value });
        }
    }
    Ok(())
}

/// The derivative of g_k along f at x: the field's [`VectorField::switch_rate`] where it
/// knows it, else a forward difference along the flow direction (exact up to rounding for the
/// linear switching functions of coordinate planes). `y` is scratch.
fn directional_derivative<F: VectorField>(
    field: &F,
    k: usize,
    x: &[f64],
    f: &[f64],
    y: &mut [f64],
) -> f64 {
    if let Some(rate) = field.switch_rate(k, x, f) {
        return rate;
    }
    let xn = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let fnorm = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if fnorm == 0.0 || !fnorm.is_finite() {
        return 0.0;
    }
    let eps = 1e-7 * (1.0 + xn) / fnorm;
    for ((yi, &xi), &fi) in y.iter_mut().zip(x).zip(f) {
        *yi = xi + eps * fi;
    }
    (field.switch_fn(k, y) - field.switch_fn(k, x)) / eps
}

/// The side mode bit k says: +1 when g_k is taken positive, −1 otherwise.
#[inline]
fn sigma(mode: Mode, k: usize) -> f64 {
    if mode & (1 << k) != 0 {
        1.0
    } else {
        -1.0
    }
}

/// s·g_k on the dense output of a trial step, interpolating only the components `x` holds
/// (the first `switch_dim`).
struct Probe<'a, F> {
    field: &'a F,
    cont: &'a [f64],
    x: &'a mut [f64],
    mode: Mode,
}

impl<F: VectorField> Probe<'_, F> {
    #[inline]
    fn at(&mut self, k: usize, theta: f64) -> f64 {
        dense_state(self.cont, theta, self.x);
        sigma(self.mode, k) * self.field.switch_fn(k, self.x)
    }
}

/// Margin of the screen [`hermite_near_zero`], as a fraction of the interpolant's range over
/// the step: 2.5 times [`GRAZE_REL`], so that the screen passes every step whose dense-output
/// samples the switch search would look at, as long as the cubic interpolant is within 15 %
/// of the range of the 7th-order one (its error is O(h^4), the step's O(h^9)).
const SCREEN_REL: f64 = 2.5 * GRAZE_REL;

/// Whether the cubic Hermite interpolant on θ ∈ [0, 1] with values g0, g1 > 0 and slopes d0,
/// d1 (d/dθ) at the ends comes within [`SCREEN_REL`] of its range over the step of zero, or
/// within 10·`atol`. With `leaving`, g0 = 0 is a surface the step leaves (d0 > 0): the start
/// is not a point that comes near zero, only the rest of the step is.
fn hermite_near_zero(g0: f64, g1: f64, d0: f64, d1: f64, atol: f64, leaving: bool) -> bool {
    // Quick answer for a function far from zero: H = g0 h00 + g1 h01 + d0 h10 + d1 h11 with
    // h00 + h01 = 1 (both in [0, 1]) and |h10|, |h11| <= 4/27, so H lies within
    // [min(g0, g1) - w, max(g0, g1) + w], w = 4/27 (|d0| + |d1|). Where that bound already
    // passes the test, the exact extrema below would too.
    if !leaving {
        let w = (4.0 / 27.0) * (d0.abs() + d1.abs());
        let (lo, hi) = (g0.min(g1) - w, g0.max(g1) + w);
        if lo > SCREEN_REL * (hi - lo) && lo > 10.0 * atol {
            return false;
        }
    }
    // H(θ) = g0 + d0 θ + b θ² + c θ³.
    let dg = g1 - g0;
    let b = 3.0 * dg - 2.0 * d0 - d1;
    let c = d0 + d1 - 2.0 * dg;
    let at = |t: f64| g0 + t * (d0 + t * (b + t * c));
    let (mut lo, mut hi) = if leaving {
        (g1, g0.max(g1))
    } else {
        (g0.min(g1), g0.max(g1))
    };
    let mut consider = |t: f64| {
        if t > 0.0 && t < 1.0 {
            let v = at(t);
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    // H'(θ) = d0 + 2b θ + 3c θ².
    if c.abs() <= 1e-12 * (b.abs() + d0.abs()) {
        if b != 0.0 {
            consider(-d0 / (2.0 * b));
        }
    } else {
        let disc = b * b - 3.0 * c * d0;
        if disc >= 0.0 {
            let r = disc.sqrt();
            // The root of larger magnitude first, the other from the product (no cancellation).
            let q = -(b + b.signum() * r);
            // (q = 0 only with b = d0 = 0: the one critical point is the start.)
            if q != 0.0 {
                consider(q / (3.0 * c));
                consider(d0 / q);
            }
        }
    }
    let range = hi - if leaving { g0.min(lo) } else { lo };
    !(lo.is_finite() && hi.is_finite()) || lo <= SCREEN_REL * range || lo <= 10.0 * atol
}

/// The vertex of the parabola with value `v0` and slope `s0` at 0 and value `v1` at `w`, if it
/// lies strictly inside (0, w).
fn vertex(v0: f64, s0: f64, v1: f64, w: f64) -> Option<f64> {
    let c = (v1 - v0 - s0 * w) / (w * w);
    let t = -s0 / (2.0 * c);
    (t > 0.0 && t < w).then_some(t)
}

/// Adaptive (or fixed-step) DOP853 integrator of a [`VectorField`], stepping on demand.
///
/// ```
/// use huntmap_ode::{Dop853, Settings, StopReason};
/// use huntmap_system::{Mode, VectorField};
///
/// struct Osc;
/// impl VectorField for Osc {
///     fn dim(&self) -> usize { 2 }
///     fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
///         out[0] = x[1];
///         out[1] = -x[0];
///     }
/// }
///
/// let mut ode = Dop853::new(Osc, 0.0, &[1.0, 0.0], std::f64::consts::PI, Settings::default())?;
/// while ode.step()? != StopReason::Done {}
/// assert!((ode.state()[0] + 1.0).abs() < 1e-8);
/// # Ok::<(), huntmap_ode::OdeError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Dop853<F: VectorField> {
    field: F,
    settings: Settings,
    n: usize,
    n_switch: usize,
    t: f64,
    t_old: f64,
    t_end: f64,
    /// +1 forward, −1 backward.
    dir: f64,
    /// Signed size of the next step attempt.
    h: f64,
    /// Signed size of the step the dense output covers (0: none yet).
    h_dense: f64,
    mode: Mode,
    /// Switching surfaces the state lies on by construction (landed on, or g_k(x0) = 0 at
    /// the start), on the side the mode says.
    on_surface: Mode,
    /// Components the switching functions read.
    switch_dim: usize,
    x: Vec<f64>,
    x_old: Vec<f64>,
    x_new: Vec<f64>,
    /// f(t, x) on the current mode (first same as last).
    f: Vec<f64>,
    /// Stages, 16 × n.
    k: Vec<f64>,
    /// Stage argument / scratch.
    y: Vec<f64>,
    /// Scratch for interior dense-output states.
    scratch: Vec<f64>,
    /// s·g_k at the sample points of a trial step, per switching function.
    samples: Vec<[f64; GRID.len()]>,
    /// Dense-output coefficients, 8 per component.
    cont: Vec<f64>,
    event_x: Vec<f64>,
    sections: Vec<Section>,
    has_terminal: bool,
    /// Section functions at the start of the next step (0 = just landed on it).
    g_prev: Vec<f64>,
    queue: Queue,
    tally: Tally,
    /// Attempts since the last new/reset/set_t_end.
    steps_run: u64,
    fsal_stale: bool,
    /// Per piece (by [`entry_slot`]): the mode and the step size the controller proposed
    /// after the first step on it, the last time the integration entered it at a switch.
    entry_step: [(Mode, f64); ENTRY_SLOTS],
}

impl<F: VectorField> Dop853<F> {
    /// A stepper at (t0, x0) integrating toward `t_end` (which may lie before t0, or be
    /// infinite: stop on a terminal section then). Evaluates f at x0, picks the initial mode
    /// (bit k set iff g_k(x0) > 0; where g_k(x0) = 0 exactly, the side the flow moves to) and
    /// the first step.
    pub fn new(
        field: F,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        settings: Settings,
    ) -> Result<Self, OdeError> {
        settings.validate()?;
        let n = field.dim();
        let n_switch = field.n_switch();
        if n_switch > MAX_SWITCH {
            return Err(OdeError::InvalidSetting {
                field: "n_switch",
                value: n_switch as f64,
                reason: "at most 64 switching functions",
            });
        }
        if t_end.is_nan() {
            return Err(OdeError::InvalidSetting {
                field: "t_end",
                value: t_end,
                reason: "must not be NaN",
            });
        }
        let columns = field.tangent_columns();
        let mut s = Dop853 {
            field,
            settings,
            n,
            n_switch,
            t: t0,
            t_old: t0,
            t_end,
            dir: 1.0,
            h: 0.0,
            h_dense: 0.0,
            mode: 0,
            on_surface: 0,
            switch_dim: if settings.switch_dim == 0 {
                n
            } else {
                settings.switch_dim.min(n)
            },
            x: vec![0.0; n],
            x_old: vec![0.0; n],
            x_new: vec![0.0; n],
            f: vec![0.0; n],
            k: vec![0.0; tb::N_STAGES_EXTENDED * n],
            y: vec![0.0; n],
            scratch: vec![0.0; n],
            samples: vec![[0.0; GRID.len()]; n_switch],
            cont: vec![0.0; tb::N_CONT * n],
            event_x: vec![0.0; n],
            sections: Vec::new(),
            has_terminal: false,
            g_prev: Vec::new(),
            queue: Queue::with_capacity(2),
            tally: Tally {
                columns,
                stats: Stats::default(),
                flushed: Stats::default(),
            },
            steps_run: 0,
            fsal_stale: false,
            entry_step: [NO_ENTRY; ENTRY_SLOTS],
        };
        s.reset(t0, x0)?;
        Ok(s)
    }

    /// Builder form of [`Dop853::set_sections`].
    pub fn with_sections(mut self, sections: Vec<Section>) -> Result<Self, OdeError> {
        self.set_sections(sections)?;
        Ok(self)
    }

    /// Watches these sections from now on (replacing any before). A section on which the
    /// current state lies (within `event_tol` in t) does not fire at the start.
    pub fn set_sections(&mut self, sections: Vec<Section>) -> Result<(), OdeError> {
        for s in &sections {
            if s.index >= self.n {
                return Err(OdeError::InvalidSetting {
                    field: "section.index",
                    value: s.index as f64,
                    reason: "must be below the field's dimension",
                });
            }
            if !s.value.is_finite() {
                return Err(OdeError::InvalidSetting {
                    field: "section.value",
                    value: s.value,
                    reason: "must be finite",
                });
            }
        }
        self.has_terminal = sections.iter().any(|s| s.terminal);
        self.g_prev = vec![0.0; sections.len()];
        // A section can cross at most once per sample interval; plus a switch and Done.
        self.queue.reserve_total(4 * sections.len() + 2);
        self.sections = sections;
        self.init_section_signs();
        Ok(())
    }

    /// The sections watched.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    fn init_section_signs(&mut self) {
        let tol = 2.0 * self.settings.event_tol;
        for (gp, s) in self.g_prev.iter_mut().zip(&self.sections) {
            let g = s.g(&self.x);
            *gp = if g.abs() <= tol * self.f[s.index].abs() {
                0.0
            } else {
                g
            };
        }
    }

    /// Restarts from (t, x): recomputes the mode, f, the first step (as `new` does, so the
    /// integration is a function of (t, x) alone, not of history) and the section signs;
    /// drops queued reports. Statistics are kept.
    pub fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), OdeError> {
        if x.len() != self.n {
            return Err(OdeError::DimensionMismatch {
                expected: self.n,
                found: x.len(),
            });
        }
        if !t.is_finite() {
            return Err(OdeError::InvalidSetting {
                field: "t0",
                value: t,
                reason: "must be finite",
            });
        }
        check_blowup(x, f64::INFINITY, 0, t)?;
        self.x.copy_from_slice(x);
        self.x_old.copy_from_slice(x);
        self.event_x.copy_from_slice(x);
        self.t = t;
        self.t_old = t;
        self.h_dense = 0.0;
        self.dir = if self.t_end >= t { 1.0 } else { -1.0 };
        self.queue.clear();
        self.steps_run = 0;
        self.fsal_stale = false;
        self.entry_step = [NO_ENTRY; ENTRY_SLOTS];
        (self.mode, self.on_surface) = self.initial_mode();
        self.field.rhs(t, &self.x, self.mode, &mut self.f);
        self.tally.stats.rhs_evals += 1;
        for (i, c) in self.cont.chunks_exact_mut(tb::N_CONT).enumerate() {
            c.fill(0.0);
            c[0] = self.x[i];
        }
        self.init_section_signs();
        self.h = self.initial_step();
        Ok(())
    }

    /// mode_of(x), with the bits of the g_k that vanish exactly at x set to the side the flow
    /// moves to; and the mask of those g_k (the surfaces the state lies on).
    fn initial_mode(&mut self) -> (Mode, Mode) {
        let d = self.switch_dim;
        let mut mode = mode_of(&self.field, &self.x[..d]);
        let mut zero: Mode = 0;
        for k in 0..self.n_switch {
            if self.field.switch_fn(k, &self.x[..d]) == 0.0 {
                zero |= 1 << k;
            }
        }
        if zero != 0 {
            self.field.rhs(self.t, &self.x, mode, &mut self.f);
            self.tally.stats.rhs_evals += 1;
            for k in (0..self.n_switch).filter(|k| zero & (1 << k) != 0) {
                let dg = directional_derivative(
                    &self.field,
                    k,
                    &self.x[..d],
                    &self.f[..d],
                    &mut self.y[..d],
                );
                if dg * self.dir > 0.0 {
                    mode |= 1 << k;
                }
            }
        }
        (mode, zero)
    }

    /// `h_init` if given, else Hairer's `hinit` for an 8th-order method. Needs f at x.
    fn initial_step(&mut self) -> f64 {
        let s = self.settings;
        if s.h_init > 0.0 {
            let h = if s.fixed_step {
                s.h_init
            } else {
                s.h_init.min(s.h_max)
            };
            return self.dir * h;
        }
        self.hinit()
    }

    /// Hairer's `hinit` at the current state (1 evaluation).
    fn hinit(&mut self) -> f64 {
        let s = self.settings;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for (&x, &f) in self.x.iter().zip(&self.f) {
            let sk = s.atol + s.rtol * x.abs();
            dnf += (f / sk) * (f / sk);
            dny += (x / sk) * (x / sk);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(s.h_max);
        let hs = self.dir * h;
        for ((y, &x), &f) in self.y.iter_mut().zip(&self.x).zip(&self.f) {
            *y = x + hs * f;
        }
        let n = self.n;
        let f1 = &mut self.k[n..2 * n];
        self.field.rhs(self.t + hs, &self.y, self.mode, f1);
        self.tally.stats.rhs_evals += 1;
        let mut der2 = 0.0;
        for ((&f1, &f0), &x) in f1.iter().zip(&self.f).zip(&self.x) {
            let sk = s.atol + s.rtol * x.abs();
            der2 += ((f1 - f0) / sk) * ((f1 - f0) / sk);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(EXPO)
        };
        let h = (100.0 * h).min(h1).min(s.h_max);
        self.dir * h
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Start of the last accepted step (the dense output covers `t_prev()..t()`).
    pub fn t_prev(&self) -> f64 {
        self.t_old
    }

    /// The end of the integration.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// Current state.
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// f(t, x) on the current mode.
    pub fn derivative(&self) -> &[f64] {
        &self.f
    }

    /// Current mode (bit k set: g_k taken positive).
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Signed size of the next step attempt.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The field.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The field, for changing parameters. f is re-evaluated before the next step; a changed
    /// switching function is noticed by the next step (the mode heals at its start).
    pub fn field_mut(&mut self) -> &mut F {
        self.fsal_stale = true;
        // The surfaces may move.
        self.on_surface = 0;
        &mut self.field
    }

    /// Gives the field back.
    pub fn into_field(self) -> F {
        self.field
    }

    /// The settings in force.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.tally.stats
    }

    /// Zeroes the work counters.
    pub fn reset_stats(&mut self) {
        self.tally.flush();
        self.tally.stats = Stats::default();
        self.tally.flushed = Stats::default();
    }

    /// The state at the last reported `Event` or `Switch`.
    pub fn event_state(&self) -> &[f64] {
        &self.event_x
    }

    /// Moves the end of the integration (either side of t; infinite allowed) and renews the
    /// `max_steps` budget. A `Done` still queued is dropped.
    pub fn set_t_end(&mut self, t_end: f64) -> Result<(), OdeError> {
        if t_end.is_nan() {
            return Err(OdeError::InvalidSetting {
                field: "t_end",
                value: t_end,
                reason: "must not be NaN",
            });
        }
        self.t_end = t_end;
        let dir = if t_end >= self.t { 1.0 } else { -1.0 };
        if dir != self.dir {
            self.dir = dir;
            self.h = -self.h;
        }
        self.queue.remove_done();
        self.steps_run = 0;
        Ok(())
    }

    /// The dense output of the last accepted step at time t (7th order; cubic Hermite when
    /// `dense_output` is off and nothing else needed it). Extrapolates outside
    /// `t_prev()..t()`. Before any step it is the current state.
    ///
    /// # Panics
    /// If `out` is shorter than the dimension.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let out = &mut out[..self.n];
        if self.h_dense == 0.0 {
            out.copy_from_slice(&self.x);
        } else {
            dense_state(&self.cont, (t - self.t_old) / self.h_dense, out);
        }
    }

    /// One component of [`Dop853::interpolate`].
    pub fn interpolate_component(&self, t: f64, index: usize) -> f64 {
        if self.h_dense == 0.0 {
            self.x[index]
        } else {
            let c = &self.cont[index * tb::N_CONT..(index + 1) * tb::N_CONT];
            dense_value(c, (t - self.t_old) / self.h_dense)
        }
    }

    /// Steps until section `section` is crossed: `Some(t)` (for a terminal section the state
    /// is then on it; otherwise see [`Dop853::event_state`]), or `None` at t_end. Switches and
    /// other sections' events pass by.
    pub fn step_to_event(&mut self, section: usize) -> Result<Option<f64>, OdeError> {
        loop {
            match self.step()? {
                StopReason::Event { t, section: s, .. } if s == section => return Ok(Some(t)),
                StopReason::Done => return Ok(None),
                _ => {}
            }
        }
    }

    /// Steps until t_end, passing by all reports.
    pub fn run_to_end(&mut self) -> Result<(), OdeError> {
        while self.step()? != StopReason::Done {}
        Ok(())
    }

    /// Turns a queued report into a StopReason, setting the event state.
    fn report(&mut self, p: Pending) -> StopReason {
        match p.kind {
            PendingKind::Done => StopReason::Done,
            PendingKind::Switch { index, rising } => {
                self.event_x.copy_from_slice(&self.x);
                StopReason::Switch {
                    t: p.t,
                    index,
                    rising,
                }
            }
            PendingKind::Event {
                section,
                rising,
                at_state,
            } => {
                if at_state || self.h_dense == 0.0 {
                    self.event_x.copy_from_slice(&self.x);
                } else {
                    let theta = (p.t - self.t_old) / self.h_dense;
                    dense_state(&self.cont, theta, &mut self.event_x);
                }
                StopReason::Event {
                    t: p.t,
                    section,
                    rising,
                }
            }
        }
    }

    /// Takes one accepted step, or returns the next queued report. See the module docs.
    pub fn step(&mut self) -> Result<StopReason, OdeError> {
        if let Some(p) = self.queue.pop() {
            return Ok(self.report(p));
        }
        if self.t == self.t_end {
            return Ok(StopReason::Done);
        }
        let n = self.n;
        if self.fsal_stale {
            self.field.rhs(self.t, &self.x, self.mode, &mut self.f);
            self.tally.stats.rhs_evals += 1;
            self.fsal_stale = false;
        }
        self.x_old.copy_from_slice(&self.x);
        let (h, last) = self.attempt()?;
        check_blowup(
            &self.x_new,
            self.settings.blowup,
            self.blowup_dim(),
            self.t + h,
        )?;
        let full = self.settings.dense_output || self.needs_dense(h);
        self.dense(h, full);

        // Cut the step at the earliest switch or terminal-section crossing.
        let mut cut = None;
        let mut h_step = h;
        let mut theta_end = 1.0;
        if full && (self.n_switch > 0 || self.has_terminal) {
            if let Some(c) = self.find_cut(h) {
                match self.refine_cut(&c, h, last) {
                    None => {
                        // The crossing is at the start: no step, only the flip / report.
                        self.t_old = self.t;
                        self.h_dense = 0.0;
                        self.x_new.copy_from_slice(&self.x);
                        self.apply_cut(&c);
                        if let Cut::Section(s) = c.cut {
                            self.g_prev[s] = 0.0;
                        }
                        return Ok(self
                            .queue
                            .pop()
                            .map_or(StopReason::Step, |p| self.report(p)));
                    }
                    Some(theta) => {
                        h_step = theta * h;
                        theta_end = theta;
                        check_blowup(
                            &self.x_new,
                            self.settings.blowup,
                            self.blowup_dim(),
                            self.t + h_step,
                        )?;
                        // An earlier switch crossing would have been the cut: only the
                        // sections may need the dense output of the shortened step.
                        let full_cut =
                            self.settings.dense_output || self.sections_need_dense(h_step);
                        self.dense(h_step, full_cut);
                        cut = Some(c);
                    }
                }
            }
        }

        // Accept.
        let reached_end = last && theta_end >= 1.0;
        self.t_old = self.t;
        self.t = if reached_end {
            self.t_end
        } else {
            self.t + h_step
        };
        self.h_dense = h_step;
        std::mem::swap(&mut self.x, &mut self.x_new);
        self.f.copy_from_slice(&self.k[12 * n..13 * n]);
        self.tally.stats.accepted += 1;
        // Off every surface but the one the step may be cut on (apply_cut marks it).
        self.on_surface = 0;

        let cut_section = match cut {
            Some(c) => {
                self.apply_cut(&c);
                match c.cut {
                    Cut::Section(s) => Some(s),
                    Cut::Switch(_) => None,
                }
            }
            None => None,
        };
        self.locate_section_events(cut_section);
        if reached_end {
            self.queue.push(
                Pending {
                    t: self.t,
                    kind: PendingKind::Done,
                },
                self.dir,
            );
        }
        Ok(self
            .queue
            .pop()
            .map_or(StopReason::Step, |p| self.report(p)))
    }

    /// `event_tol` as a fraction of a step of size h (at least a few ulps of θ).
    fn theta_tol(&self, h: f64) -> f64 {
        (self.settings.event_tol / h.abs()).max(4.0 * f64::EPSILON)
    }

    fn error_dim(&self) -> usize {
        if self.settings.error_dim == 0 {
            self.n
        } else {
            self.settings.error_dim.min(self.n)
        }
    }

    fn blowup_dim(&self) -> usize {
        if self.settings.blowup_dim == 0 {
            self.n
        } else {
            self.settings.blowup_dim.min(self.n)
        }
    }

    /// Step attempts until one is accepted (always, with fixed steps): leaves the step in
    /// `x_new` and `k`, returns its signed size and whether it ends at t_end.
    fn attempt(&mut self) -> Result<(f64, bool), OdeError> {
        let n = self.n;
        let s = self.settings;
        let mut rejected = false;
        loop {
            if self.steps_run >= s.max_steps {
                return Err(OdeError::MaxSteps {
                    t: self.t,
                    steps: self.steps_run,
                });
            }
            self.steps_run += 1;
            let mut h = self.h;
            if !s.fixed_step {
                let floor = s.h_min.max(10.0 * f64::EPSILON * self.t.abs());
                if h.is_nan() || h == 0.0 || h.abs() < floor {
                    return Err(OdeError::StepSizeUnderflow { t: self.t, h });
                }
            }
            let last = self.dir * (self.t + 1.01 * h - self.t_end) > 0.0;
            if last {
                h = self.t_end - self.t;
            }
            self.k[..n].copy_from_slice(&self.f);
            rk_step(
                &self.field,
                self.mode,
                self.t,
                h,
                &self.x_old,
                &mut self.k,
                &mut self.y,
                &mut self.x_new,
            );
            self.tally.stats.rhs_evals += 12;
            if s.fixed_step {
                return Ok((h, last));
            }
            let err = error_norm(
                &self.k,
                self.n,
                self.error_dim(),
                s.tail_tol_factor,
                h,
                &self.x_old,
                &self.x_new,
                s.rtol,
                s.atol,
            );
            let fac11 = err.powf(EXPO);
            if err <= 1.0 {
                let fac = (fac11 / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = (h / fac).abs().min(s.h_max);
                if rejected {
                    h_new = h_new.min(h.abs());
                }
                if self.on_surface != 0 {
                    self.entry_step[entry_slot(self.mode)] = (self.mode, h_new);
                }
                self.h = self.dir * h_new;
                return Ok((h, last));
            }
            self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFE);
            self.tally.stats.rejected += 1;
            rejected = true;
        }
    }

    /// Whether the trial step of size h (in `x_old`, `x_new`, `k`) may cross a section or
    /// cross or graze a switching surface, and so needs the 7th-order dense output to be
    /// searched: the cubic Hermite interpolant of each section function and each s·g_k
    /// (values and slopes at both ends, no evaluation of f) comes near zero (see
    /// [`hermite_near_zero`]), or the step starts on a switching surface. The other steps
    /// cannot hold a crossing that the search on the dense output would find, and skip its 3
    /// evaluations. `x_old`'s slopes are `f`, `x_new`'s the last stage.
    fn needs_dense(&mut self, h: f64) -> bool {
        let n = self.n;
        let atol = self.settings.atol;
        let f_old = &self.f;
        let f_new = &self.k[12 * n..13 * n];
        let dim = self.switch_dim;
        for k in 0..self.n_switch {
            let s = sigma(self.mode, k);
            let landed = self.on_surface & (1 << k) != 0;
            let g0 = s * self.field.switch_fn(k, &self.x_old[..dim]);
            let g1 = s * self.field.switch_fn(k, &self.x_new[..dim]);
            if !((g0 > 0.0 || landed) && g1 > 0.0) {
                return true;
            }
            let y = &mut self.y[..dim];
            let d0 = s
                * h
                * directional_derivative(&self.field, k, &self.x_old[..dim], &f_old[..dim], y);
            let d1 = s
                * h
                * directional_derivative(&self.field, k, &self.x_new[..dim], &f_new[..dim], y);
            let near = if landed {
                // Leaving the surface the step starts on: only a return to it counts.
                d0.is_nan() || d0 <= 0.0 || hermite_near_zero(0.0, g1, d0, d1, atol, true)
            } else {
                hermite_near_zero(g0, g1, d0, d1, atol, false)
            };
            if near {
                return true;
            }
        }
        self.sections_need_dense(h)
    }

    /// The part of [`Dop853::needs_dense`] for the sections.
    fn sections_need_dense(&self, h: f64) -> bool {
        let n = self.n;
        let atol = self.settings.atol;
        let f_old = &self.f;
        let f_new = &self.k[12 * n..13 * n];
        for sec in &self.sections {
            let (g0, g1) = (sec.g(&self.x_old), sec.g(&self.x_new));
            // A sign change, a zero or a NaN.
            let prod = g0 * g1;
            if prod.is_nan() || prod <= 0.0 {
                return true;
            }
            let s = g0.signum();
            let (d0, d1) = (h * f_old[sec.index], h * f_new[sec.index]);
            if hermite_near_zero(s * g0, s * g1, s * d0, s * d1, atol, false) {
                return true;
            }
        }
        false
    }

    /// Dense-output coefficients of the step of size h held in `x_old`, `x_new`, `k`.
    fn dense(&mut self, h: f64, full: bool) {
        dense_coeffs(
            &self.field,
            self.mode,
            self.t,
            h,
            &self.x_old,
            &self.x_new,
            &mut self.k,
            &mut self.y,
            &mut self.cont,
            full,
        );
        if full {
            self.tally.stats.rhs_evals += 3;
            self.tally.stats.dense += 1;
        }
    }

    /// The earliest crossing, within the trial step of size h, of a switching surface (g_k
    /// taking the sign opposite to mode bit k) or of a terminal section (in its direction),
    /// tested at the step's end and its interior sample points, located on the dense output.
    fn find_cut(&mut self, h: f64) -> Option<Crossing> {
        let tol = self.theta_tol(h);
        let mut best: Option<Crossing> = None;
        let mut consider = |c: Crossing| {
            if best.is_none_or(|b| c.theta < b.theta) {
                best = Some(c);
            }
        };

        if self.n_switch > 0 {
            if let Some(c) = self.find_switch_cut(h, tol) {
                consider(c);
            }
        }

        if self.has_terminal {
            for (s, sec) in self.sections.iter().enumerate() {
                if !sec.terminal {
                    continue;
                }
                let c = &self.cont[sec.index * tb::N_CONT..(sec.index + 1) * tb::N_CONT];
                let mut gl = self.g_prev[s];
                for j in 1..GRID.len() {
                    let gr = if j == GRID.len() - 1 {
                        sec.g(&self.x_new)
                    } else {
                        dense_value(c, GRID[j]) - sec.value
                    };
                    if let Some(rising) = crossing(gl, gr) {
                        if sec.direction.accepts(rising) {
                            let (lo, hi) = (GRID[j - 1], GRID[j]);
                            let theta =
                                illinois(|th| dense_value(c, th) - sec.value, lo, gl, hi, gr, tol);
                            consider(Crossing {
                                cut: Cut::Section(s),
                                theta,
                                lo,
                                hi,
                                rising,
                            });
                            break;
                        }
                    }
                    gl = gr;
                }
            }
        }
        best
    }

    /// The earliest crossing of a switching surface within the trial step of size h.
    ///
    /// s·g_k (s = ±1 the side mode bit k says, so s·g_k > 0 on the current side) is sampled
    /// at the step's start, its end and three interior points of the dense output, up to the
    /// first sample at which some s·g_k is negative. A sign change is located by Illinois.
    /// Between the samples, an excursion across the surface and back (grazing) is looked for
    /// where the samples of s·g_k have a local minimum (an interior one, or one at an end of
    /// the step with the slope there saying that the minimum lies inside) that is small: within
    /// [`GRAZE_REL`] of the range of the samples, or below `atol`. There s·g_k is minimised on
    /// the dense output (Brent); a minimum below zero brackets the crossing, the earliest root
    /// between the sample before and the minimiser.
    ///
    /// A surface the step starts on (landed on by the last step, flipping the mode) is left on
    /// the side the mode says: if its s·g_k is negative at the first interior sample, the flow
    /// has come back within it; the crossing back is bracketed after the maximum of s·g_k
    /// there (Brent), or is at the start when the maximum is not positive.
    fn find_switch_cut(&mut self, h: f64, tol: f64) -> Option<Crossing> {
        let dim = self.switch_dim;
        let mode = self.mode;
        let end = GRID.len() - 1;
        // v[k][j] = s·g_k at GRID[j], for j up to `last`.
        let v = &mut self.samples;
        for (k, vk) in v.iter_mut().enumerate() {
            vk[0] = sigma(mode, k) * self.field.switch_fn(k, &self.x_old[..dim]);
        }
        let mut last = end;
        for j in 1..GRID.len() {
            let xj: &[f64] = if j == end {
                &self.x_new[..dim]
            } else {
                dense_state(&self.cont, GRID[j], &mut self.scratch[..dim]);
                &self.scratch[..dim]
            };
            let mut any = false;
            for (k, vk) in v.iter_mut().enumerate() {
                vk[j] = sigma(mode, k) * self.field.switch_fn(k, xj);
                any |= vk[j] < 0.0;
            }
            if any {
                last = j;
                break;
            }
        }

        let n = self.n;
        let atol = self.settings.atol;
        let on_surface = self.on_surface;
        let field = &self.field;
        let x_old = &self.x_old[..dim];
        let x_new = &self.x_new[..dim];
        let f_old = &self.f[..dim];
        let f_new = &self.k[12 * n..12 * n + dim];
        let y = &mut self.y[..dim];
        let mut probe = Probe {
            field,
            cont: &self.cont,
            x: &mut self.scratch[..dim],
            mode,
        };
        // d(s·g_k)/dθ at the step's start or end.
        let mut slope = |k: usize, at_end: bool| {
            let (x, f) = if at_end {
                (x_new, f_new)
            } else {
                (x_old, f_old)
            };
            sigma(mode, k) * h * directional_derivative(field, k, x, f, y)
        };

        let mut best: Option<Crossing> = None;
        for (k, &vk) in self.samples.iter().enumerate() {
            let landed = on_surface & (1 << k) != 0;
            let rising = mode & (1 << k) == 0;
            let make = |theta: f64, lo: f64, hi: f64| Crossing {
                cut: Cut::Switch(k),
                theta,
                lo,
                hi,
                rising,
            };
            let mut found: Option<Crossing> = None;

            // A sign change at the samples.
            if vk[last] < 0.0 {
                let (lo, hi) = (GRID[last - 1], GRID[last]);
                found = Some(if last == 1 && landed {
                    // Left the surface at the start and came back before the first sample:
                    // the crossing back lies after the maximum in between.
                    let s0 = slope(k, false);
                    let guess = vertex(vk[0], s0, vk[1], hi).filter(|_| s0 > 0.0);
                    let tm = guess.unwrap_or(0.381_966 * hi).clamp(tol, hi - tol);
                    let vm = probe.at(k, tm);
                    let (tm, vmax) = brent_min(
                        |th| -probe.at(k, th),
                        (0.0, -vk[0]),
                        (tm, -vm),
                        (hi, -vk[1]),
                        tol,
                        f64::NEG_INFINITY,
                    );
                    let vmax = -vmax;
                    if vmax > 0.0 {
                        let theta = illinois(|th| probe.at(k, th), tm, vmax, hi, vk[1], tol);
                        make(theta, tm, hi)
                    } else {
                        // Never on the mode's side: flip back at the start.
                        make(0.0, 0.0, hi)
                    }
                } else if vk[last - 1] <= 0.0 {
                    // Already on the wrong side at the step's start (or exactly on the
                    // surface at a sample): cross there.
                    make(lo, lo, hi)
                } else {
                    let theta = illinois(|th| probe.at(k, th), lo, vk[last - 1], hi, vk[last], tol);
                    make(theta, lo, hi)
                });
            }

            // Grazing: a small local minimum of the samples before the sign change (if any).
            let (vmin, vmax) = vk[..=last]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            let small = |x: f64| x <= GRAZE_REL * (vmax - vmin) || x <= atol;
            let nonneg = |j: usize| j <= last && vk[j] >= 0.0;
            // Each candidate is at least the smallest sample (most steps stop here).
            let candidates = if small(vmin) { end + 1 } else { 0 };
            for i in 0..candidates {
                if found.is_some_and(|c| c.theta <= GRID[i.saturating_sub(1)]) {
                    break;
                }
                // The bracket (lo, hi) of the minimum, the starting point and its value.
                let bracket = if i == 0 {
                    if landed || !(vk[0] > 0.0 && nonneg(1) && vk[0] <= vk[1] && small(vk[0])) {
                        continue;
                    }
                    let s0 = slope(k, false);
                    if s0.is_nan() || s0 >= 0.0 {
                        continue;
                    }
                    let hi = GRID[1];
                    let t = vertex(vk[0], s0, vk[1], hi).unwrap_or(0.5 * hi);
                    ((0.0, vk[0]), t.clamp(tol, hi - tol), (hi, vk[1]))
                } else if i == end {
                    if !(last == end
                        && vk[end] >= 0.0
                        && vk[end - 1] > 0.0
                        && vk[end] <= vk[end - 1]
                        && small(vk[end]))
                    {
                        continue;
                    }
                    let s1 = slope(k, true);
                    if s1.is_nan() || s1 <= 0.0 {
                        continue;
                    }
                    let w = 1.0 - GRID[end - 1];
                    let u = vertex(vk[end], -s1, vk[end - 1], w).unwrap_or(0.5 * w);
                    (
                        (GRID[end - 1], vk[end - 1]),
                        (1.0 - u).clamp(GRID[end - 1] + tol, 1.0 - tol),
                        (1.0, vk[end]),
                    )
                } else {
                    if !(nonneg(i + 1)
                        && vk[i - 1] > 0.0
                        && !(landed && i == 1)
                        && vk[i] >= 0.0
                        && vk[i] <= vk[i - 1]
                        && vk[i] <= vk[i + 1]
                        && small(vk[i]))
                    {
                        continue;
                    }
                    ((GRID[i - 1], vk[i - 1]), GRID[i], (GRID[i + 1], vk[i + 1]))
                };
                let (lo, (t0, hi)) = (bracket.0, (bracket.1, bracket.2));
                let g0 = if t0 == GRID[i] && i > 0 && i < end {
                    vk[i]
                } else {
                    probe.at(k, t0)
                };
                let (tm, gm) = brent_min(|th| probe.at(k, th), lo, (t0, g0), hi, tol, 0.0);
                if gm < 0.0 {
                    let theta = illinois(|th| probe.at(k, th), lo.0, lo.1, tm, gm, tol);
                    let c = make(theta, lo.0, tm);
                    if found.is_none_or(|f| c.theta < f.theta) {
                        found = Some(c);
                    }
                    break;
                }
            }

            if let Some(c) = found {
                if best.is_none_or(|b| c.theta < b.theta) {
                    best = Some(c);
                }
            }
        }
        best
    }

    /// The function whose zero is the crossing, positive before it.
    fn cut_fn(&self, c: &Crossing, x: &[f64]) -> f64 {
        match c.cut {
            Cut::Switch(k) => sigma(self.mode, k) * self.field.switch_fn(k, &x[..self.switch_dim]),
            Cut::Section(s) => {
                let g = self.sections[s].g(x);
                if c.rising {
                    -g
                } else {
                    g
                }
            }
        }
    }

    /// Redoes the trial step of size h with sizes θh, Newton on the crossing function of the
    /// step's end (its slope along f), until θ is pinned to `event_tol` in t; bisection of the
    /// sample bracket where Newton has no usable slope (grazing). Leaves the step at the
    /// returned θ in `x_new`, `k`; `None` when the crossing is at the step's start (no step to
    /// take).
    fn refine_cut(&mut self, c: &Crossing, h: f64, last: bool) -> Option<f64> {
        let tol = self.theta_tol(h);
        // Past the trial step only slightly, and never past t_end.
        let theta_max = if last { 1.0 } else { 1.0 + 1e-3 };
        let n = self.n;
        let (mut lo, mut hi) = (c.lo, c.hi);
        let mut theta = c.theta;
        let mut theta_state = f64::NAN;
        for _ in 0..MAX_REDO {
            if theta * h.abs() <= self.settings.event_tol {
                return None;
            }
            rk_step(
                &self.field,
                self.mode,
                self.t,
                theta * h,
                &self.x_old,
                &mut self.k,
                &mut self.y,
                &mut self.x_new,
            );
            self.tally.stats.rhs_evals += 12;
            self.tally.stats.redos += 1;
            theta_state = theta;
            let p = self.cut_fn(c, &self.x_new);
            let f_new = &self.k[12 * n..13 * n];
            // d(cut_fn)/dθ at the step's end.
            let d = h * match c.cut {
                Cut::Switch(k) => {
                    let d = self.switch_dim;
                    sigma(self.mode, k)
                        * directional_derivative(
                            &self.field,
                            k,
                            &self.x_new[..d],
                            &f_new[..d],
                            &mut self.y[..d],
                        )
                }
                Cut::Section(s) => {
                    let i = self.sections[s].index;
                    if c.rising {
                        -f_new[i]
                    } else {
                        f_new[i]
                    }
                }
            };
            if p > 0.0 {
                lo = lo.max(theta);
            } else {
                hi = hi.min(theta);
            }
            let newton = if d < 0.0 && d.is_finite() {
                -p / d
            } else {
                f64::NAN
            };
            if newton.abs() <= tol {
                break;
            }
            if matches!(c.cut, Cut::Switch(_))
                && theta + newton > 0.0
                && theta + newton <= theta_max
                && self.euler_is_exact(newton * h, theta * h)
            {
                // Close enough for one Euler step along f to land on the surface as
                // accurately as the step itself (f is re-evaluated there at the flip).
                let dt = newton * h;
                let (x_new, k) = (&mut self.x_new, &self.k[12 * n..13 * n]);
                for (x, &f) in x_new.iter_mut().zip(k) {
                    *x += dt * f;
                }
                self.tally.stats.euler += 1;
                return Some(theta + newton);
            }
            let mut next = theta + newton;
            if next <= 0.0 {
                // The crossing lies at (or, within rounding, before) the step's start.
                return None;
            }
            // Newton may step slightly past the trial step when the crossing is at its end;
            // beyond that (or without a usable slope: grazing) bisect the bracket.
            if next.is_nan() || next > theta_max {
                next = 0.5 * (lo + hi);
            }
            if (next - theta).abs() <= tol {
                break;
            }
            theta = next;
        }
        if theta_state.is_nan() {
            return None;
        }
        Some(theta_state)
    }

    /// Whether moving the end of the step just taken (of size `h_step`, in `x_new` with its
    /// slope the last stage) by `dt` along f is exact to well within the step's tolerance: the
    /// Euler error ½dt²|f'|, with f' estimated from the slopes at both ends of the step, is
    /// below 1 % of atol + rtol·|x| in every component.
    fn euler_is_exact(&self, dt: f64, h_step: f64) -> bool {
        let n = self.n;
        let s = self.settings;
        let (f0, f1) = (&self.k[..n], &self.k[12 * n..13 * n]);
        let c = 0.5 * dt * dt / h_step.abs();
        self.x_new
            .iter()
            .zip(f0)
            .zip(f1)
            .all(|((&x, &a), &b)| c * (b - a).abs() <= 0.01 * (s.atol + s.rtol * x.abs()))
    }

    /// Acts on a crossing the step has landed on: flips the mode bit and re-evaluates f, or
    /// queues the terminal event.
    fn apply_cut(&mut self, c: &Crossing) {
        match c.cut {
            Cut::Switch(k) => {
                let rising = self.mode & (1 << k) == 0;
                self.mode ^= 1 << k;
                self.on_surface |= 1 << k;
                self.field.rhs(self.t, &self.x, self.mode, &mut self.f);
                self.tally.stats.rhs_evals += 1;
                if !self.settings.fixed_step {
                    // The controller knows only the old piece. In a periodic motion the same
                    // piece is entered again and again under much the same conditions: cap
                    // its proposal by what it proposed after the first step the last time
                    // the integration entered this piece; the first time, by the
                    // initial-step estimate on it (1 evaluation, saves rejections).
                    let (m, he) = self.entry_step[entry_slot(self.mode)];
                    let cap = if m == self.mode && he > 0.0 {
                        self.dir * he
                    } else {
                        self.hinit()
                    };
                    if cap.abs() < self.h.abs() {
                        self.h = cap;
                    }
                }
                self.queue.push(
                    Pending {
                        t: self.t,
                        kind: PendingKind::Switch { index: k, rising },
                    },
                    self.dir,
                );
            }
            Cut::Section(s) => {
                self.queue.push(
                    Pending {
                        t: self.t,
                        kind: PendingKind::Event {
                            section: s,
                            rising: c.rising,
                            at_state: true,
                        },
                    },
                    self.dir,
                );
            }
        }
    }

    /// Queues the crossings of the sections (but the one the step was cut on) within the
    /// accepted step, located on its dense output; updates the section signs.
    fn locate_section_events(&mut self, cut_section: Option<usize>) {
        if self.sections.is_empty() {
            return;
        }
        let tol = self.theta_tol(self.h_dense);
        for (s, sec) in self.sections.iter().enumerate() {
            let g_end = sec.g(&self.x);
            if Some(s) == cut_section {
                self.g_prev[s] = 0.0;
                continue;
            }
            let c = &self.cont[sec.index * tb::N_CONT..(sec.index + 1) * tb::N_CONT];
            let mut gl = self.g_prev[s];
            for j in 1..GRID.len() {
                let gr = if j == GRID.len() - 1 {
                    g_end
                } else {
                    dense_value(c, GRID[j]) - sec.value
                };
                if let Some(rising) = crossing(gl, gr) {
                    if sec.direction.accepts(rising) {
                        let theta = illinois(
                            |th| dense_value(c, th) - sec.value,
                            GRID[j - 1],
                            gl,
                            GRID[j],
                            gr,
                            tol,
                        );
                        let t = if theta >= 1.0 {
                            self.t
                        } else {
                            self.t_old + theta * self.h_dense
                        };
                        self.queue.push(
                            Pending {
                                t,
                                kind: PendingKind::Event {
                                    section: s,
                                    rising,
                                    at_state: false,
                                },
                            },
                            self.dir,
                        );
                    }
                }
                gl = gr;
            }
            self.g_prev[s] = g_end;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = (p+1) t^p: y = t^(p+1).
    struct Monomial(i32);
    impl VectorField for Monomial {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, _x: &[f64], _m: Mode, out: &mut [f64]) {
            out[0] = (self.0 + 1) as f64 * t.powi(self.0);
        }
    }

    #[test]
    fn one_step_is_exact_for_degree_eight() {
        let mut ode = Dop853::new(Monomial(7), 0.0, &[0.0], 1.0, Settings::fixed(1.0)).unwrap();
        assert_eq!(ode.step().unwrap(), StopReason::Done);
        assert!((ode.state()[0] - 1.0).abs() < 1e-14, "{}", ode.state()[0]);
    }

    #[test]
    fn dense_output_is_exact_for_degree_seven() {
        let s = Settings {
            dense_output: true,
            ..Settings::fixed(1.0)
        };
        let mut ode = Dop853::new(Monomial(6), 0.0, &[0.0], 1.0, s).unwrap();
        ode.step().unwrap();
        for j in 0..=10 {
            let t = j as f64 / 10.0;
            let y = ode.interpolate_component(t, 0);
            assert!((y - t.powi(7)).abs() < 1e-14, "t = {t}: {y}");
        }
    }

    #[test]
    fn cubic_hermite_without_dense_output() {
        let s = Settings {
            dense_output: false,
            ..Settings::fixed(1.0)
        };
        // Cubic Hermite reproduces cubics.
        let mut ode = Dop853::new(Monomial(2), 0.0, &[0.0], 1.0, s).unwrap();
        ode.step().unwrap();
        assert_eq!(ode.stats().rhs_evals, 1 + 12);
        let y = ode.interpolate_component(0.3, 0);
        assert!((y - 0.027).abs() < 1e-15, "{y}");
    }

    #[test]
    fn hermite_screen_sees_dips_and_returns() {
        let atol = 1e-10;
        // Far from zero, moving towards it by less than the margin allows: no.
        assert!(!hermite_near_zero(1.0, 0.9, -0.1, -0.1, atol, false));
        // Ending within a quarter of the step's travel from zero: yes.
        assert!(hermite_near_zero(1.0, 0.2, -0.8, -0.8, atol, false));
        // A dip between positive ends: H(θ) = 1 − 4θ(1 − θ)·0.99 has its minimum 0.01 at
        // θ = 1/2 (slopes ∓3.96 at the ends); the same shape lifted by 2 is not near.
        assert!(hermite_near_zero(1.0, 1.0, -3.96, 3.96, atol, false));
        assert!(!hermite_near_zero(3.0, 3.0, -3.96, 3.96, atol, false));
        // Near only in absolute terms: within 10 atol.
        assert!(hermite_near_zero(5e-10, 5e-10, 0.0, 0.0, atol, false));
        // Leaving a surface: a clean departure is not near, a return is.
        assert!(!hermite_near_zero(0.0, 1.0, 1.5, 0.5, atol, true));
        assert!(hermite_near_zero(0.0, 0.05, 1.0, -1.0, atol, true));
    }

    #[test]
    fn error_norm_vanishes_on_exact_steps() {
        let mut ode = Dop853::new(Monomial(3), 0.0, &[0.0], 10.0, Settings::default()).unwrap();
        ode.run_to_end().unwrap();
        assert_eq!(ode.stats().rejected, 0);
        assert!((ode.state()[0] - 1e4).abs() < 1e-9);
    }
}
