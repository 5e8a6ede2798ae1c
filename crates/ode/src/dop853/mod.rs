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
//!
//! One part of the method per file:
//! * `rk` — the Runge–Kutta core: the stages, the step, Hairer's error norm, the step-size
//!   controller (`attempt`), the initial step (`hinit`) and the per-piece first-step memory;
//! * `dense` — the dense-output coefficients and their evaluation (`interpolate`);
//! * `screen` — the cubic Hermite screen that decides which steps need the dense output;
//! * `surfaces` — switching surfaces: the initial mode, the crossing and grazing search on
//!   the dense output, the redo that lands a step on a surface (or a terminal section) and
//!   the flip of the mode bit;
//! * `sections` — Poincaré sections: setting them, the crossing of a terminal section that
//!   cuts a step, the crossings of the others queued in time order;
//! * `stats` — the work counters ([`Stats`]) and their hand-over to [`crate::work`];
//! * this file — the stepper's state, construction, `reset` and the step loop ([`Dop853::step`]).

mod dense;
mod rk;
mod screen;
mod sections;
mod stats;
mod surfaces;
#[cfg(test)]
mod tests;

pub use stats::Stats;

use crate::events::{Pending, PendingKind, Queue, Section, GRID};
use crate::tableau as tb;
use crate::{DimensionMismatch, InvalidSetting, OdeError, Settings};
use dense::dense_state;
use huntmap_system::{Mode, VectorField, MAX_SWITCH};
use rk::{check_blowup, ENTRY_SLOTS, NO_ENTRY};
use stats::Tally;
use surfaces::Cut;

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
            return Err(InvalidSetting::new(
                "n_switch",
                n_switch as f64,
                "at most 64 switching functions",
            )
            .into());
        }
        if t_end.is_nan() {
            return Err(InvalidSetting::new("t_end", t_end, "must not be NaN").into());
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

    /// Restarts from (t, x): recomputes the mode, f, the first step (as `new` does, so the
    /// integration is a function of (t, x) alone, not of history) and the section signs;
    /// drops queued reports. Statistics are kept.
    pub fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), OdeError> {
        DimensionMismatch::check(self.n, x.len())?;
        if !t.is_finite() {
            return Err(InvalidSetting::new("t0", t, "must be finite").into());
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

    /// The state at the last reported `Event` or `Switch`.
    pub fn event_state(&self) -> &[f64] {
        &self.event_x
    }

    /// Moves the end of the integration (either side of t; infinite allowed) and renews the
    /// `max_steps` budget. A `Done` still queued is dropped.
    pub fn set_t_end(&mut self, t_end: f64) -> Result<(), OdeError> {
        if t_end.is_nan() {
            return Err(InvalidSetting::new("t_end", t_end, "must not be NaN").into());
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
}
