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
//! One part of the method per file: each part owns a small state of its own and works on the
//! shared `state::State` (a leaf) through free functions or methods of its own type; this file
//! composes them into [`Dop853`]. No part imports this file, and the parts import one another
//! one way only (`state`, `crossing`, `stats` ← `rk` ← `dense` ← `sections` ← `surfaces` ←
//! `screen`):
//! * `state` — what every part reads: time, direction, mode, the state and f, the trial step
//!   and its stages;
//! * `rk` — the Runge–Kutta core: the stages, the step, Hairer's error norm, the step-size
//!   controller (`Control`: the next step size, `attempt`, the per-piece first-step memory)
//!   and the initial step (`hinit`);
//! * `dense` — the dense-output coefficients and their evaluation (`Dense`: the coefficients
//!   and the step they cover);
//! * `crossing` — a crossing found on a trial step's dense output, and its tolerance in θ;
//! * `sections` — Poincaré sections (`Sections`): setting them, the crossing of a terminal
//!   section that cuts a step, the crossings of the others queued in time order;
//! * `surfaces` — switching surfaces (`Surfaces`): the initial mode, the crossing and grazing
//!   search on the dense output, the redo that lands a step on a surface (or a terminal
//!   section) and the flip of the mode bit;
//! * `screen` — the cubic Hermite screen that decides which steps need the dense output;
//! * `stats` — the work counters ([`Stats`]) and their hand-over to [`crate::work`];
//! * this file — the stepper ([`Dop853`]: the parts' states side by side), construction,
//!   `reset`, the accessors and the step loop ([`Dop853::step`]).

mod crossing;
mod dense;
mod rk;
mod screen;
mod sections;
mod state;
mod stats;
mod surfaces;
#[cfg(test)]
mod tests;

pub use stats::Stats;

use crate::events::{Pending, PendingKind, Queue, Section};
use crate::{DimensionMismatch, InvalidSetting, OdeError, Settings};
use crossing::{Crossing, Cut};
use dense::Dense;
use huntmap_system::{Mode, VectorField, MAX_SWITCH};
use rk::{blowup_dim, check_blowup, initial_step, Control};
use screen::{needs_dense, sections_need_dense};
use sections::Sections;
use state::State;
use stats::Tally;
use surfaces::{apply_cut, Surfaces};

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
    state: State,
    control: Control,
    dense: Dense,
    surfaces: Surfaces,
    sections: Sections,
    queue: Queue,
    /// The state at the last reported `Event` or `Switch`.
    event_x: Vec<f64>,
    /// f is to be re-evaluated before the next step (the field changed).
    fsal_stale: bool,
    tally: Tally,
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
        let switch_dim = if settings.switch_dim == 0 {
            n
        } else {
            settings.switch_dim.min(n)
        };
        let mut s = Dop853 {
            field,
            settings,
            state: State::new(n, t0, t_end),
            control: Control::new(),
            dense: Dense::new(n, t0),
            surfaces: Surfaces::new(n_switch, switch_dim, n),
            sections: Sections::new(),
            queue: Queue::with_capacity(2),
            event_x: vec![0.0; n],
            fsal_stale: false,
            tally: Tally::new(columns),
        };
        s.reset(t0, x0)?;
        Ok(s)
    }

    /// Restarts from (t, x): recomputes the mode, f, the first step (as `new` does, so the
    /// integration is a function of (t, x) alone, not of history) and the section signs;
    /// drops queued reports. Statistics are kept.
    pub fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), OdeError> {
        let st = &mut self.state;
        DimensionMismatch::check(st.n, x.len())?;
        if !t.is_finite() {
            return Err(InvalidSetting::new("t0", t, "must be finite").into());
        }
        check_blowup(x, f64::INFINITY, 0, t)?;
        st.x.copy_from_slice(x);
        st.x_old.copy_from_slice(x);
        self.event_x.copy_from_slice(x);
        st.t = t;
        st.dir = if st.t_end >= t { 1.0 } else { -1.0 };
        self.queue.clear();
        self.control.restart();
        self.fsal_stale = false;
        let stats = &mut self.tally.stats;
        (st.mode, st.on_surface) = self.surfaces.initial_mode(&self.field, st, stats);
        self.field.rhs(t, &st.x, st.mode, &mut st.f);
        stats.rhs_evals += 1;
        self.dense.restart(t, &st.x);
        self.sections.init_signs(&st.x, &st.f, &self.settings);
        self.control.h = initial_step(&self.field, &self.settings, st, stats);
        Ok(())
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.state.t
    }

    /// Start of the last accepted step (the dense output covers `t_prev()..t()`).
    pub fn t_prev(&self) -> f64 {
        self.dense.t_old
    }

    /// The end of the integration.
    pub fn t_end(&self) -> f64 {
        self.state.t_end
    }

    /// Current state.
    pub fn state(&self) -> &[f64] {
        &self.state.x
    }

    /// f(t, x) on the current mode.
    pub fn derivative(&self) -> &[f64] {
        &self.state.f
    }

    /// Current mode (bit k set: g_k taken positive).
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// Signed size of the next step attempt.
    pub fn h(&self) -> f64 {
        self.control.h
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
        self.state.on_surface = 0;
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

    /// The dense output of the last accepted step at time t (7th order; cubic Hermite when
    /// `dense_output` is off and nothing else needed it). Extrapolates outside
    /// `t_prev()..t()`. Before any step it is the current state.
    ///
    /// # Panics
    /// If `out` is shorter than the dimension.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        self.dense.interpolate(&self.state.x, t, out);
    }

    /// One component of [`Dop853::interpolate`].
    pub fn interpolate_component(&self, t: f64, index: usize) -> f64 {
        self.dense.interpolate_component(&self.state.x, t, index)
    }

    /// Builder form of [`Dop853::set_sections`].
    pub fn with_sections(mut self, sections: Vec<Section>) -> Result<Self, OdeError> {
        self.set_sections(sections)?;
        Ok(self)
    }

    /// Watches these sections from now on (replacing any before). A section on which the
    /// current state lies (within `event_tol` in t) does not fire at the start.
    pub fn set_sections(&mut self, sections: Vec<Section>) -> Result<(), OdeError> {
        let st = &self.state;
        self.sections
            .set(sections, &st.x, &st.f, &self.settings, &mut self.queue)
    }

    /// The sections watched.
    pub fn sections(&self) -> &[Section] {
        &self.sections.list
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.tally.stats
    }

    /// Zeroes the work counters.
    pub fn reset_stats(&mut self) {
        self.tally.reset();
    }

    /// Moves the end of the integration (either side of t; infinite allowed) and renews the
    /// `max_steps` budget. A `Done` still queued is dropped.
    pub fn set_t_end(&mut self, t_end: f64) -> Result<(), OdeError> {
        if t_end.is_nan() {
            return Err(InvalidSetting::new("t_end", t_end, "must not be NaN").into());
        }
        let st = &mut self.state;
        st.t_end = t_end;
        let dir = if t_end >= st.t { 1.0 } else { -1.0 };
        if dir != st.dir {
            st.dir = dir;
            self.control.h = -self.control.h;
        }
        self.queue.remove_done();
        self.control.steps_run = 0;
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
                self.event_x.copy_from_slice(&self.state.x);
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
                if at_state {
                    self.event_x.copy_from_slice(&self.state.x);
                } else {
                    self.dense
                        .interpolate(&self.state.x, p.t, &mut self.event_x);
                }
                StopReason::Event {
                    t: p.t,
                    section,
                    rising,
                }
            }
        }
    }

    /// Acts on a crossing the step has landed on (see [`surfaces::apply_cut`]).
    fn apply_cut(&mut self, c: &Crossing) {
        let control = &mut self.control;
        let (st, queue, stats) = (&mut self.state, &mut self.queue, &mut self.tally.stats);
        apply_cut(&self.field, &self.settings, st, control, queue, stats, c);
    }

    /// The next queued report, or `Step`.
    fn next_report(&mut self) -> StopReason {
        self.queue
            .pop()
            .map_or(StopReason::Step, |p| self.report(p))
    }

    /// Takes one accepted step, or returns the next queued report. See the module docs.
    pub fn step(&mut self) -> Result<StopReason, OdeError> {
        if let Some(p) = self.queue.pop() {
            return Ok(self.report(p));
        }
        let field = &self.field;
        let settings = &self.settings;
        let st = &mut self.state;
        let stats = &mut self.tally.stats;
        if st.t == st.t_end {
            return Ok(StopReason::Done);
        }
        if self.fsal_stale {
            field.rhs(st.t, &st.x, st.mode, &mut st.f);
            stats.rhs_evals += 1;
            self.fsal_stale = false;
        }
        st.x_old.copy_from_slice(&st.x);
        let (h, last) = self.control.attempt(field, settings, st, stats)?;
        let blowup_dim = blowup_dim(settings, st.n);
        check_blowup(&st.x_new, settings.blowup, blowup_dim, st.t + h)?;
        let sections = &self.sections.list;
        let full =
            settings.dense_output || needs_dense(field, settings, st, &self.surfaces, sections, h);
        self.dense.compute(field, st, h, full, stats);

        // Cut the step at the earliest switch or terminal-section crossing.
        let mut cut = None;
        let mut h_step = h;
        let mut theta_end = 1.0;
        if full && (self.surfaces.n_switch > 0 || self.sections.has_terminal) {
            let found =
                self.surfaces
                    .find_cut(field, settings, st, &self.dense.cont, &self.sections, h);
            if let Some(c) = found {
                let refined = self
                    .surfaces
                    .refine_cut(field, settings, st, sections, stats, &c, h, last);
                match refined {
                    None => {
                        // The crossing is at the start: no step, only the flip / report.
                        self.dense.t_old = st.t;
                        self.dense.h = 0.0;
                        st.x_new.copy_from_slice(&st.x);
                        self.apply_cut(&c);
                        if let Cut::Section(s) = c.cut {
                            self.sections.g_prev[s] = 0.0;
                        }
                        return Ok(self.next_report());
                    }
                    Some(theta) => {
                        h_step = theta * h;
                        theta_end = theta;
                        check_blowup(&st.x_new, settings.blowup, blowup_dim, st.t + h_step)?;
                        // An earlier switch crossing would have been the cut: only the
                        // sections may need the dense output of the shortened step.
                        let full_cut = settings.dense_output
                            || sections_need_dense(sections, st, h_step, settings.atol);
                        self.dense.compute(field, st, h_step, full_cut, stats);
                        cut = Some(c);
                    }
                }
            }
        }

        // Accept.
        let reached_end = last && theta_end >= 1.0;
        self.dense.t_old = st.t;
        st.t = if reached_end { st.t_end } else { st.t + h_step };
        self.dense.h = h_step;
        std::mem::swap(&mut st.x, &mut st.x_new);
        let n = st.n;
        st.f.copy_from_slice(&st.k[12 * n..13 * n]);
        stats.accepted += 1;
        // Off every surface but the one the step may be cut on (apply_cut marks it).
        st.on_surface = 0;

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
        let st = &self.state;
        // Most integrations watch no section: no call for them.
        if !self.sections.list.is_empty() {
            let (dense, settings) = (&self.dense, &self.settings);
            self.sections
                .locate_events(dense, st, settings, cut_section, &mut self.queue);
        }
        if reached_end {
            self.queue.push(
                Pending {
                    t: st.t,
                    kind: PendingKind::Done,
                },
                st.dir,
            );
        }
        Ok(self.next_report())
    }
}
