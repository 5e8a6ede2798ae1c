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

/// Finds v_L by scanning v from `v_min` to `v_max` in `dv` steps for the first sign change of the
/// spectral abscissa, then bisecting to `tol` m/s.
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
    let mut lo = v_min;
    let mut hi = None;
    let mut v = v_min;
    while v < v_max {
        let next = (v + dv).min(v_max);
        if at(next)?.0 >= 0.0 {
            hi = Some(next);
            break;
        }
        lo = next;
        v = next;
    }
    let mut hi = hi.ok_or_else(|| ModelError::Linear {
        what: format!("the centred equilibrium stays stable up to v = {v_max} m/s"),
    })?;
    let bracket = (lo, hi);
    // A tolerance below the float spacing of v is never met: at most 64 halvings, and none
    // once the midpoint rounds onto an end.
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if hi - lo <= tol || mid <= lo || mid >= hi {
            break;
        }
        if at(mid)?.0 < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v_linear = 0.5 * (lo + hi);
    let (_, im) = at(v_linear)?;
    Ok(CriticalSpeed {
        v_linear,
        frequency_hz: im / (2.0 * std::f64::consts::PI),
        bracket,
    })
}

#[cfg(test)]
mod bisection_tests {
    use super::*;

    /// A tolerance below the float spacing of v (1e-300) ends, at the float spacing, on the
    /// same speed as the default 1e-4 m/s.
    #[test]
    fn critical_speed_ends_below_the_float_spacing() {
        let p = Params::criterion();
        let coarse = critical_speed(&p, 1.0, 500.0, 1.0, 1e-4).unwrap();
        let fine = critical_speed(&p, 1.0, 500.0, 1.0, 1e-300).unwrap();
        assert!((fine.v_linear - coarse.v_linear).abs() < 1e-4);
        // A scan of v_max = 1e308 in 1 m/s steps is refused, not run.
        assert!(critical_speed(&p, 1.0, 1e308, 1.0, 1e-4).is_err());
    }
}
