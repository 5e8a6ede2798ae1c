//! The Hermite screen: which trial steps may cross a section or cross or graze a switching
//! surface, decided from the values and slopes of the section and switching functions at the
//! step's ends (no evaluation of f). Only those steps get the 7th-order dense output.

use super::state::State;
use super::surfaces::{directional_derivative, sigma, Surfaces};
use crate::events::{Section, GRAZE_REL};
use crate::Settings;
use huntmap_system::VectorField;

/// Margin of the screen [`hermite_near_zero`], as a fraction of the interpolant's range over
/// the step: 2.5 times [`GRAZE_REL`], so that the screen passes every step whose dense-output
/// samples the switch search would look at, as long as the cubic interpolant is within 15 %
/// of the range of the 7th-order one (its error is O(h^4), the step's O(h^9)).
const SCREEN_REL: f64 = 2.5 * GRAZE_REL;

/// Whether the cubic Hermite interpolant on θ ∈ [0, 1] with values g0, g1 > 0 and slopes d0,
/// d1 (d/dθ) at the ends comes within [`SCREEN_REL`] of its range over the step of zero, or
/// within 10·`atol`. With `leaving`, g0 = 0 is a surface the step leaves (d0 > 0): the start
/// is not a point that comes near zero, only the rest of the step is.
pub(super) fn hermite_near_zero(
    g0: f64,
    g1: f64,
    d0: f64,
    d1: f64,
    atol: f64,
    leaving: bool,
) -> bool {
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

/// Whether the trial step of size h (in `st`: `x_old`, `x_new`, `k`) may cross a section or
/// cross or graze a switching surface, and so needs the 7th-order dense output to be
/// searched: the cubic Hermite interpolant of each section function and each s·g_k (values
/// and slopes at both ends, no evaluation of f) comes near zero (see [`hermite_near_zero`]),
/// or the step starts on a switching surface. The other steps cannot hold a crossing that the
/// search on the dense output would find, and skip its 3 evaluations. `x_old`'s slopes are
/// `f`, `x_new`'s the last stage.
pub(super) fn needs_dense<F: VectorField>(
    field: &F,
    settings: &Settings,
    st: &mut State,
    surfaces: &Surfaces,
    sections: &[Section],
    h: f64,
) -> bool {
    let n = st.n;
    let atol = settings.atol;
    let f_old = &st.f;
    let f_new = &st.k[12 * n..13 * n];
    let dim = surfaces.switch_dim;
    for k in 0..surfaces.n_switch {
        let s = sigma(st.mode, k);
        let landed = st.on_surface & (1 << k) != 0;
        let g0 = s * field.switch_fn(k, &st.x_old[..dim]);
        let g1 = s * field.switch_fn(k, &st.x_new[..dim]);
        if !((g0 > 0.0 || landed) && g1 > 0.0) {
            return true;
        }
        let y = &mut st.y[..dim];
        let d0 = s * h * directional_derivative(field, k, &st.x_old[..dim], &f_old[..dim], y);
        let d1 = s * h * directional_derivative(field, k, &st.x_new[..dim], &f_new[..dim], y);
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
    sections_need_dense(sections, st, h, atol)
}

/// The part of [`needs_dense`] for the sections.
#[inline]
pub(super) fn sections_need_dense(sections: &[Section], st: &State, h: f64, atol: f64) -> bool {
    let n = st.n;
    let f_old = &st.f;
    let f_new = &st.k[12 * n..13 * n];
    for sec in sections {
        let (g0, g1) = (sec.g(&st.x_old), sec.g(&st.x_new));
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
