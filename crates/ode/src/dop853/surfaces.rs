//! Switching surfaces: the mode at a start on a surface, the search of a trial step's dense
//! output for the earliest crossing or grazing excursion of a switching surface (and, through
//! [`Sections::find_terminal_cut`], of a terminal section), the redo that lands the step on the
//! crossing (Newton on the crossing function, or a closing Euler step), and the flip of the
//! mode bit there. Their own state is [`Surfaces`].

use super::crossing::{theta_tol, Crossing, Cut};
use super::dense::dense_state;
use super::rk::{hinit, rk_step, Control};
use super::sections::Sections;
use super::state::State;
use super::stats::Stats;
use crate::events::{brent_min, illinois, Pending, PendingKind, Queue, Section, GRAZE_REL, GRID};
use crate::Settings;
use huntmap_system::{mode_of, Mode, VectorField};

/// Redos allowed to pin a crossing.
const MAX_REDO: usize = 8;

/// The switching functions: how many, the components they read, and the buffers of the
/// search for a crossing.
#[derive(Debug, Clone)]
pub(super) struct Surfaces {
    pub(super) n_switch: usize,
    /// Components the switching functions read.
    pub(super) switch_dim: usize,
    /// s·g_k at the sample points of a trial step, per switching function.
    samples: Vec<[f64; GRID.len()]>,
    /// Scratch for interior dense-output states.
    scratch: Vec<f64>,
}

/// The derivative of g_k along f at x: the field's [`VectorField::switch_rate`] where it
/// knows it, else a forward difference along the flow direction (exact up to rounding for the
/// linear switching functions of coordinate planes). `y` is scratch.
pub(super) fn directional_derivative<F: VectorField>(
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
pub(super) fn sigma(mode: Mode, k: usize) -> f64 {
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

/// The vertex of the parabola with value `v0` and slope `s0` at 0 and value `v1` at `w`, if it
/// lies strictly inside (0, w).
fn vertex(v0: f64, s0: f64, v1: f64, w: f64) -> Option<f64> {
    let c = (v1 - v0 - s0 * w) / (w * w);
    let t = -s0 / (2.0 * c);
    (t > 0.0 && t < w).then_some(t)
}

impl Surfaces {
    /// `n_switch` switching functions reading the first `switch_dim` of n components.
    #[inline]
    pub(super) fn new(n_switch: usize, switch_dim: usize, n: usize) -> Self {
        Surfaces {
            n_switch,
            switch_dim,
            samples: vec![[0.0; GRID.len()]; n_switch],
            scratch: vec![0.0; n],
        }
    }

    /// mode_of(x), with the bits of the g_k that vanish exactly at x set to the side the flow
    /// moves to; and the mask of those g_k (the surfaces the state lies on). Evaluates f at x
    /// (on the mode_of piece) only where some g_k vanishes.
    pub(super) fn initial_mode<F: VectorField>(
        &self,
        field: &F,
        st: &mut State,
        stats: &mut Stats,
    ) -> (Mode, Mode) {
        let d = self.switch_dim;
        let mut mode = mode_of(field, &st.x[..d]);
        let mut zero: Mode = 0;
        for k in 0..self.n_switch {
            if field.switch_fn(k, &st.x[..d]) == 0.0 {
                zero |= 1 << k;
            }
        }
        if zero != 0 {
            field.rhs(st.t, &st.x, mode, &mut st.f);
            stats.rhs_evals += 1;
            for k in (0..self.n_switch).filter(|k| zero & (1 << k) != 0) {
                let dg = directional_derivative(field, k, &st.x[..d], &st.f[..d], &mut st.y[..d]);
                if dg * st.dir > 0.0 {
                    mode |= 1 << k;
                }
            }
        }
        (mode, zero)
    }

    /// The earliest crossing, within the trial step of size h (in `st`, its dense output in
    /// `cont`), of a switching surface (g_k taking the sign opposite to mode bit k) or of a
    /// terminal section (in its direction), tested at the step's end and its interior sample
    /// points, located on the dense output.
    pub(super) fn find_cut<F: VectorField>(
        &mut self,
        field: &F,
        settings: &Settings,
        st: &mut State,
        cont: &[f64],
        sections: &Sections,
        h: f64,
    ) -> Option<Crossing> {
        let tol = theta_tol(settings, h);
        let mut best: Option<Crossing> = None;
        if self.n_switch > 0 {
            best = self.find_switch_cut(field, settings, st, cont, h, tol);
        }
        if sections.has_terminal {
            sections.find_terminal_cut(cont, &st.x_new, tol, &mut best);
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
    fn find_switch_cut<F: VectorField>(
        &mut self,
        field: &F,
        settings: &Settings,
        st: &mut State,
        cont: &[f64],
        h: f64,
        tol: f64,
    ) -> Option<Crossing> {
        let dim = self.switch_dim;
        let mode = st.mode;
        let end = GRID.len() - 1;
        // v[k][j] = s·g_k at GRID[j], for j up to `last`.
        let v = &mut self.samples;
        for (k, vk) in v.iter_mut().enumerate() {
            vk[0] = sigma(mode, k) * field.switch_fn(k, &st.x_old[..dim]);
        }
        let mut last = end;
        for j in 1..GRID.len() {
            let xj: &[f64] = if j == end {
                &st.x_new[..dim]
            } else {
                dense_state(cont, GRID[j], &mut self.scratch[..dim]);
                &self.scratch[..dim]
            };
            let mut any = false;
            for (k, vk) in v.iter_mut().enumerate() {
                vk[j] = sigma(mode, k) * field.switch_fn(k, xj);
                any |= vk[j] < 0.0;
            }
            if any {
                last = j;
                break;
            }
        }

        let n = st.n;
        let atol = settings.atol;
        let on_surface = st.on_surface;
        let x_old = &st.x_old[..dim];
        let x_new = &st.x_new[..dim];
        let f_old = &st.f[..dim];
        let f_new = &st.k[12 * n..12 * n + dim];
        let y = &mut st.y[..dim];
        let mut probe = Probe {
            field,
            cont,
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
                bracket: (lo, hi),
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
    fn cut_fn<F: VectorField>(
        &self,
        field: &F,
        mode: Mode,
        sections: &[Section],
        c: &Crossing,
        x: &[f64],
    ) -> f64 {
        match c.cut {
            Cut::Switch(k) => sigma(mode, k) * field.switch_fn(k, &x[..self.switch_dim]),
            Cut::Section(s) => {
                let g = sections[s].g(x);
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
    #[allow(clippy::too_many_arguments)]
    pub(super) fn refine_cut<F: VectorField>(
        &self,
        field: &F,
        settings: &Settings,
        st: &mut State,
        sections: &[Section],
        stats: &mut Stats,
        c: &Crossing,
        h: f64,
        last: bool,
    ) -> Option<f64> {
        let tol = theta_tol(settings, h);
        // Past the trial step only slightly, and never past t_end.
        let theta_max = if last { 1.0 } else { 1.0 + 1e-3 };
        let n = st.n;
        let (mut lo, mut hi) = c.bracket;
        let mut theta = c.theta;
        let mut theta_state = f64::NAN;
        for _ in 0..MAX_REDO {
            if theta * h.abs() <= settings.event_tol {
                return None;
            }
            rk_step(
                field,
                st.mode,
                st.t,
                theta * h,
                &st.x_old,
                &mut st.k,
                &mut st.y,
                &mut st.x_new,
            );
            stats.rhs_evals += 12;
            stats.redos += 1;
            theta_state = theta;
            let p = self.cut_fn(field, st.mode, sections, c, &st.x_new);
            let f_new = &st.k[12 * n..13 * n];
            // d(cut_fn)/dθ at the step's end.
            let d = h * match c.cut {
                Cut::Switch(k) => {
                    let d = self.switch_dim;
                    sigma(st.mode, k)
                        * directional_derivative(
                            field,
                            k,
                            &st.x_new[..d],
                            &f_new[..d],
                            &mut st.y[..d],
                        )
                }
                Cut::Section(s) => {
                    let i = sections[s].index;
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
                && euler_is_exact(settings, st, newton * h, theta * h)
            {
                // Close enough for one Euler step along f to land on the surface as
                // accurately as the step itself (f is re-evaluated there at the flip).
                let dt = newton * h;
                let (x_new, k) = (&mut st.x_new, &st.k[12 * n..13 * n]);
                for (x, &f) in x_new.iter_mut().zip(k) {
                    *x += dt * f;
                }
                stats.euler += 1;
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
}

/// Whether moving the end of the step just taken (of size `h_step`, in `x_new` with its
/// slope the last stage) by `dt` along f is exact to well within the step's tolerance: the
/// Euler error ½dt²|f'|, with f' estimated from the slopes at both ends of the step, is
/// below 1 % of atol + rtol·|x| in every component.
#[inline]
fn euler_is_exact(s: &Settings, st: &State, dt: f64, h_step: f64) -> bool {
    let n = st.n;
    let (f0, f1) = (&st.k[..n], &st.k[12 * n..13 * n]);
    let c = 0.5 * dt * dt / h_step.abs();
    st.x_new
        .iter()
        .zip(f0)
        .zip(f1)
        .all(|((&x, &a), &b)| c * (b - a).abs() <= 0.01 * (s.atol + s.rtol * x.abs()))
}

/// Acts on a crossing the step has landed on: flips the mode bit and re-evaluates f, or
/// queues the terminal event.
pub(super) fn apply_cut<F: VectorField>(
    field: &F,
    settings: &Settings,
    st: &mut State,
    control: &mut Control,
    queue: &mut Queue,
    stats: &mut Stats,
    c: &Crossing,
) {
    match c.cut {
        Cut::Switch(k) => {
            let rising = st.mode & (1 << k) == 0;
            st.mode ^= 1 << k;
            st.on_surface |= 1 << k;
            field.rhs(st.t, &st.x, st.mode, &mut st.f);
            stats.rhs_evals += 1;
            if !settings.fixed_step {
                // The controller knows only the old piece. In a periodic motion the same
                // piece is entered again and again under much the same conditions: cap
                // its proposal by what it proposed after the first step the last time
                // the integration entered this piece; the first time, by the
                // initial-step estimate on it (1 evaluation, saves rejections).
                let cap = match control.entry_step(st.mode) {
                    Some(he) => st.dir * he,
                    None => hinit(field, settings, st, stats),
                };
                if cap.abs() < control.h.abs() {
                    control.h = cap;
                }
            }
            queue.push(
                Pending {
                    t: st.t,
                    kind: PendingKind::Switch { index: k, rising },
                },
                st.dir,
            );
        }
        Cut::Section(s) => {
            queue.push(
                Pending {
                    t: st.t,
                    kind: PendingKind::Event {
                        section: s,
                        rising: c.rising,
                        at_state: true,
                    },
                },
                st.dir,
            );
        }
    }
}
