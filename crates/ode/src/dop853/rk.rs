//! The Runge–Kutta core of the stepper: the stages and the step of the Dormand–Prince 8(5,3)
//! pair, Hairer's scaled error of a step (the 5th- and 3rd-order estimators combined), his
//! step-size controller (`attempt`: step attempts until one is accepted), his initial-step
//! heuristic `hinit`, and the per-piece memory of first-step sizes: the controller's own state
//! is [`Control`]; the step itself lives in the shared [`State`].

use super::state::State;
use super::stats::Stats;
use crate::tableau as tb;
use crate::{OdeError, Settings};
use huntmap_system::{Mode, VectorField};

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
pub(super) fn stage<F: VectorField, const L: usize>(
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
pub(super) fn rk_step<F: VectorField>(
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

/// BlowUp for the first non-finite component, or the first of `0..dim_check` above `limit`.
pub(super) fn check_blowup(
    x: &[f64],
    limit: f64,
    dim_check: usize,
    t: f64,
) -> Result<(), OdeError> {
    for (index, &value) in x.iter().enumerate() {
        if !value.is_finite() || (index < dim_check && value.abs() > limit) {
            return Err(OdeError::BlowUp { t, index, value });
        }
    }
    Ok(())
}

/// The state of the step-size controller.
#[derive(Debug, Clone)]
pub(super) struct Control {
    /// Signed size of the next step attempt.
    pub(super) h: f64,
    /// Attempts since the last new/reset/set_t_end.
    pub(super) steps_run: u64,
    /// Per piece (by [`entry_slot`]): the mode and the step size the controller proposed
    /// after the first step on it, the last time the integration entered it at a switch.
    entry_step: [(Mode, f64); ENTRY_SLOTS],
}

impl Control {
    /// No step proposed yet, nothing remembered.
    #[inline]
    pub(super) fn new() -> Self {
        Control {
            h: 0.0,
            steps_run: 0,
            entry_step: [NO_ENTRY; ENTRY_SLOTS],
        }
    }

    /// Forgets the attempts and the first-step memory (a restart).
    #[inline]
    pub(super) fn restart(&mut self) {
        self.steps_run = 0;
        self.entry_step = [NO_ENTRY; ENTRY_SLOTS];
    }

    /// The (unsigned) step size proposed after the first step on piece `mode` the last time
    /// the integration entered it, if remembered.
    #[inline]
    pub(super) fn entry_step(&self, mode: Mode) -> Option<f64> {
        let (m, he) = self.entry_step[entry_slot(mode)];
        (m == mode && he > 0.0).then_some(he)
    }

    /// Step attempts until one is accepted (always, with fixed steps): leaves the step in
    /// `x_new` and `k`, returns its signed size and whether it ends at t_end.
    #[inline]
    pub(super) fn attempt<F: VectorField>(
        &mut self,
        field: &F,
        s: &Settings,
        st: &mut State,
        stats: &mut Stats,
    ) -> Result<(f64, bool), OdeError> {
        let n = st.n;
        let mut rejected = false;
        loop {
            if self.steps_run >= s.max_steps {
                return Err(OdeError::MaxSteps {
                    t: st.t,
                    steps: self.steps_run,
                });
            }
            self.steps_run += 1;
            let mut h = self.h;
            if !s.fixed_step {
                let floor = s.h_min.max(10.0 * f64::EPSILON * st.t.abs());
                if h.is_nan() || h == 0.0 || h.abs() < floor {
                    return Err(OdeError::StepSizeUnderflow { t: st.t, h });
                }
            }
            let last = st.dir * (st.t + 1.01 * h - st.t_end) > 0.0;
            if last {
                h = st.t_end - st.t;
            }
            st.k[..n].copy_from_slice(&st.f);
            rk_step(
                field,
                st.mode,
                st.t,
                h,
                &st.x_old,
                &mut st.k,
                &mut st.y,
                &mut st.x_new,
            );
            stats.rhs_evals += 12;
            if s.fixed_step {
                return Ok((h, last));
            }
            let err = error_norm(
                &st.k,
                n,
                error_dim(s, n),
                s.tail_tol_factor,
                h,
                &st.x_old,
                &st.x_new,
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
                if st.on_surface != 0 {
                    self.entry_step[entry_slot(st.mode)] = (st.mode, h_new);
                }
                self.h = st.dir * h_new;
                return Ok((h, last));
            }
            self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFE);
            stats.rejected += 1;
            rejected = true;
        }
    }
}

/// `h_init` if given, else Hairer's `hinit` for an 8th-order method. Needs f at x.
pub(super) fn initial_step<F: VectorField>(
    field: &F,
    s: &Settings,
    st: &mut State,
    stats: &mut Stats,
) -> f64 {
    if s.h_init > 0.0 {
        let h = if s.fixed_step {
            s.h_init
        } else {
            s.h_init.min(s.h_max)
        };
        return st.dir * h;
    }
    hinit(field, s, st, stats)
}

/// Hairer's `hinit` at the current state (1 evaluation).
pub(super) fn hinit<F: VectorField>(
    field: &F,
    s: &Settings,
    st: &mut State,
    stats: &mut Stats,
) -> f64 {
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (&x, &f) in st.x.iter().zip(&st.f) {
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
    let hs = st.dir * h;
    for ((y, &x), &f) in st.y.iter_mut().zip(&st.x).zip(&st.f) {
        *y = x + hs * f;
    }
    let n = st.n;
    let f1 = &mut st.k[n..2 * n];
    field.rhs(st.t + hs, &st.y, st.mode, f1);
    stats.rhs_evals += 1;
    let mut der2 = 0.0;
    for ((&f1, &f0), &x) in f1.iter().zip(&st.f).zip(&st.x) {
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
    st.dir * h
}

/// The components the error norm counts in full (`Settings::error_dim`; 0: all n).
#[inline]
fn error_dim(s: &Settings, n: usize) -> usize {
    if s.error_dim == 0 {
        n
    } else {
        s.error_dim.min(n)
    }
}

/// The components checked against `Settings::blowup` (`Settings::blowup_dim`; 0: all n).
#[inline]
pub(super) fn blowup_dim(s: &Settings, n: usize) -> usize {
    if s.blowup_dim == 0 {
        n
    } else {
        s.blowup_dim.min(n)
    }
}
