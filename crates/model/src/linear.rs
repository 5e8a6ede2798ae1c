//! Linearisation about the centred equilibrium x = 0 (an equilibrium by the symmetry S = -I)
//! and the linear critical speed v_L: the speed where an eigenvalue pair of the Jacobian crosses
//! the imaginary axis (Hopf of the centred equilibrium).

use crate::bogie::Bogie;
use crate::error::ModelError;
use crate::params::Params;
use crate::state::DIM;
use faer::c64;
use faer::Mat;
use huntmap_system::{mode_of, Linearize};

/// The Jacobian of the field at x (row-major DIM×DIM).
pub fn jacobian_at(bogie: &Bogie, x: &[f64]) -> [f64; DIM * DIM] {
    let mut j = [0.0; DIM * DIM];
    bogie.jacobian(0.0, x, mode_of(bogie, x), &mut j);
    j
}

/// Eigenvalues of a real DIM×DIM row-major matrix, sorted by real part, largest first.
pub fn eigenvalues(j: &[f64]) -> Result<Vec<c64>, ModelError> {
    let n = (j.len() as f64).sqrt() as usize;
    let m = Mat::<f64>::from_fn(n, n, |r, c| j[r * n + c]);
    let mut ev = m.eigenvalues().map_err(|e| ModelError::Linear {
        what: format!("eigenvalue solver failed: {e:?}"),
    })?;
    ev.sort_by(|a, b| {
        b.re.total_cmp(&a.re)
            .then(b.im.abs().total_cmp(&a.im.abs()))
    });
    Ok(ev)
}

/// Eigenvalues of the linearisation about the centred equilibrium.
pub fn centred_eigenvalues(params: &Params) -> Result<Vec<c64>, ModelError> {
    eigenvalues(&jacobian_at(&Bogie::new(params.clone()), &[0.0; DIM]))
}

/// The spectral abscissa (largest real part) at the centred equilibrium, with the imaginary
/// part of that eigenvalue.
pub fn spectral_abscissa(params: &Params) -> Result<(f64, f64), ModelError> {
    let ev = centred_eigenvalues(params)?;
    Ok((ev[0].re, ev[0].im.abs()))
}

/// The least stable mode of the centred equilibrium: its eigenvalue (growth rate = real part
/// [1/s], angular frequency = |imaginary part| [rad/s]) and a real direction in the state space
/// (the eigenvector rotated so that its largest component is real, real part kept), scaled so
/// that the largest lateral wheelset displacement |y_wi| of it is 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    pub growth: f64,
    pub omega: f64,
    pub direction: [f64; DIM],
}

/// [`Mode`] of the centred equilibrium's eigenvalue with the largest real part.
pub fn least_stable_mode(params: &Params) -> Result<Mode, ModelError> {
    let j = jacobian_at(&Bogie::new(params.clone()), &[0.0; DIM]);
    let m = Mat::<f64>::from_fn(DIM, DIM, |r, c| j[r * DIM + c]);
    let e = m.eigen().map_err(|e| ModelError::Linear {
        what: format!("eigen solver failed: {e:?}"),
    })?;
    let (u, s) = (e.U(), e.S().column_vector());
    let k = (0..DIM)
        .max_by(|&a, &b| s[a].re.total_cmp(&s[b].re))
        .unwrap_or(0);
    let v: Vec<c64> = (0..DIM).map(|r| u[(r, k)]).collect();
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(c64::new(1.0, 0.0));
    let rot = big.conj() / big.norm().max(f64::MIN_POSITIVE);
    let mut direction = [0.0; DIM];
    for (d, z) in direction.iter_mut().zip(&v) {
        *d = (z * rot).re;
    }
    let scale = (0..3)
        .map(|i| direction[crate::state::y_w(i)].abs())
        .fold(0.0_f64, f64::max);
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(ModelError::Linear {
            what: "the least stable mode moves no wheelset laterally".into(),
        });
    }
    direction.iter_mut().for_each(|d| *d /= scale);
    Ok(Mode {
        growth: s[k].re,
        omega: s[k].im.abs(),
        direction,
    })
}

/// Result of the critical-speed search.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CriticalSpeed {
    /// v_L [m/s].
    pub v_linear: f64,
    /// Frequency of the critical pair at v_L [Hz].
    pub frequency_hz: f64,
    /// The bracket that was bisected [m/s].
    pub bracket: (f64, f64),
}

/// The tolerance to which v_L is located [m/s]: `huntmap critical`, `instability`,
/// `disturbance`, the scans and the match all report the speed located to it.
pub const V_LINEAR_TOL: f64 = 1e-9;

/// Finds v_L by scanning v from `v_min` to `v_max` in `dv` steps for the first sign change of the
/// spectral abscissa, then by Newton on the Hopf condition Re lambda(v) = 0 ([`hopf_root`]) to
/// `tol` m/s ([`V_LINEAR_TOL`] for the value every command reports).
pub fn critical_speed(
    params: &Params,
    v_min: f64,
    v_max: f64,
    dv: f64,
    tol: f64,
) -> Result<CriticalSpeed, ModelError> {
    let at = |v: f64| -> Result<(f64, f64), ModelError> {
        let mut p = params.clone();
        p.set(crate::Param::v, v)?;
        spectral_abscissa(&p)
    };
    let (a0, _) = at(v_min)?;
    if a0 >= 0.0 {
        return Err(ModelError::Linear {
            what: format!("the centred equilibrium is already unstable at v = {v_min} m/s (max Re = {a0:.4e} 1/s)"),
        });
    }
    // The scan in steps of dv is bounded too (v_max = 1e308 with dv = 1 would never end).
    if !((v_max - v_min) / dv <= 1e6) {
        return Err(ModelError::Linear {
            what: format!(
                "{} steps of {dv} m/s from {v_min} to {v_max} m/s: at most 1e6",
                crate::error::short((v_max - v_min) / dv)
            ),
        });
    }
    let mut lo = (v_min, a0);
    let mut hi = None;
    let mut v = v_min;
    while v < v_max {
        let next = (v + dv).min(v_max);
        let a = at(next)?.0;
        if a >= 0.0 {
            hi = Some((next, a));
            break;
        }
        lo = (next, a);
        v = next;
    }
    let hi = hi.ok_or_else(|| ModelError::Linear {
        what: format!("the centred equilibrium stays stable up to v = {v_max} m/s"),
    })?;
    let bracket = (lo.0, hi.0);
    let v_linear = hopf_root(&mut |v| Ok(at(v)?.0), lo, hi, tol)?;
    let (_, im) = at(v_linear)?;
    Ok(CriticalSpeed {
        v_linear,
        frequency_hz: im / (2.0 * std::f64::consts::PI),
        bracket,
    })
}

/// v_L as every command reports it: the first sign change of the spectral abscissa from 1 m/s
/// in 1 m/s steps (the same bracket whatever `v_max` above it), then Newton to
/// [`V_LINEAR_TOL`]; so `critical`, `instability`, `disturbance`, the scans and the match give
/// the same number to the last bit.
pub fn linear_critical_speed(params: &Params, v_max: f64) -> Result<CriticalSpeed, ModelError> {
    critical_speed(params, 1.0, v_max, 1.0, V_LINEAR_TOL)
}

/// The zero of a spectral abscissa `g` (the Hopf condition Re lambda = 0) between the ends
/// `lo` = (p, g(p)) and `hi` of a sign change, by Newton's method with the derivative by central
/// differences, safeguarded by the bracket: a Newton step that leaves the bracket (or a
/// derivative that is not finite or zero) is replaced by bisection, and each evaluation
/// narrows the bracket. Stops when a step is below `tol` (in p's units) or the bracket is; at
/// most 100 iterations whatever the tolerance (a tolerance below the float spacing ends on
/// it).
pub fn hopf_root<E>(
    g: &mut dyn FnMut(f64) -> Result<f64, E>,
    lo: (f64, f64),
    hi: (f64, f64),
    tol: f64,
) -> Result<f64, E> {
    let (mut a, mut b) = (lo, hi);
    if a.1 == 0.0 {
        return Ok(a.0);
    }
    if b.1 == 0.0 {
        return Ok(b.0);
    }
    // The secant through the ends starts Newton (the abscissa is nearly linear there).
    let mut x = a.0 - a.1 * (b.0 - a.0) / (b.1 - a.1);
    if !(x > a.0.min(b.0) && x < a.0.max(b.0)) {
        x = 0.5 * (a.0 + b.0);
    }
    for _ in 0..100 {
        let gx = g(x)?;
        if gx == 0.0 {
            return Ok(x);
        }
        if gx.signum() == a.1.signum() {
            a = (x, gx);
        } else {
            b = (x, gx);
        }
        let width = (b.0 - a.0).abs();
        if width <= tol {
            return Ok(x);
        }
        // The difference step: far above rounding, far below the bracket's curvature scale.
        let h = (1e-6 * x.abs().max(1.0)).min(0.25 * width);
        let d = (g(x + h)? - g(x - h)?) / (2.0 * h);
        let newton = x - gx / d;
        let (l, r) = (a.0.min(b.0), a.0.max(b.0));
        let next = if d.is_finite() && d != 0.0 && newton > l && newton < r {
            newton
        } else {
            0.5 * (l + r)
        };
        if (next - x).abs() <= tol || next == x {
            return Ok(next);
        }
        x = next;
    }
    Ok(x)
}

#[cfg(test)]
mod root_tests {
    use super::*;

    /// A tolerance below the float spacing of v (1e-300) ends, at the float spacing, on the
    /// same speed as the default tolerance; a coarse 1e-4 m/s lands within its tolerance.
    #[test]
    fn critical_speed_ends_below_the_float_spacing() {
        let p = Params::criterion();
        let coarse = critical_speed(&p, 1.0, 500.0, 1.0, 1e-4).unwrap();
        let fine = critical_speed(&p, 1.0, 500.0, 1.0, 1e-300).unwrap();
        let default = critical_speed(&p, 1.0, 500.0, 1.0, V_LINEAR_TOL).unwrap();
        assert!((fine.v_linear - coarse.v_linear).abs() < 1e-4);
        assert!((fine.v_linear - default.v_linear).abs() < V_LINEAR_TOL);
        // A scan of v_max = 1e308 in 1 m/s steps is refused, not run.
        assert!(critical_speed(&p, 1.0, 1e308, 1.0, 1e-4).is_err());
    }

    /// Newton on a known zero: g(p) = p^3 - 2 on [0, 3] gives 2^(1/3) to 1e-12 within a few
    /// iterations (counted), far fewer than bisection's 42.
    #[test]
    fn hopf_root_finds_a_known_zero_in_few_evaluations() {
        let mut n = 0;
        let mut g = |p: f64| -> Result<f64, ()> {
            n += 1;
            Ok(p * p * p - 2.0)
        };
        let r = hopf_root(&mut g, (0.0, -2.0), (3.0, 25.0), 1e-12).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-12, "{r}");
        assert!(n <= 24, "{n} evaluations");
        // A flat stretch (zero derivative) falls back on bisection and still converges.
        let mut h = |p: f64| -> Result<f64, ()> { Ok(if p < 1.0 { -1.0 } else { p - 1.5 }) };
        let r = hopf_root(&mut h, (0.0, -1.0), (4.0, 2.5), 1e-10).unwrap();
        assert!((r - 1.5).abs() < 1e-10, "{r}");
    }

    /// At v_L the critical pair sits on the imaginary axis: the spectral abscissa there is
    /// smaller than its slope times the tolerance, and 1e-7 m/s either side it has the signs of
    /// a crossing.
    #[test]
    fn the_spectral_abscissa_vanishes_at_v_linear() {
        let p = Params::criterion();
        let c = critical_speed(&p, 1.0, 500.0, 1.0, V_LINEAR_TOL).unwrap();
        let at = |v: f64| {
            let mut q = p.clone();
            q.set(crate::Param::v, v).unwrap();
            spectral_abscissa(&q).unwrap().0
        };
        let slope = (at(c.v_linear + 1e-3) - at(c.v_linear - 1e-3)) / 2e-3;
        assert!(slope > 0.0);
        assert!(
            at(c.v_linear).abs() <= slope * V_LINEAR_TOL,
            "{}",
            at(c.v_linear)
        );
        assert!(at(c.v_linear - 1e-7) < 0.0 && at(c.v_linear + 1e-7) > 0.0);
    }
}
