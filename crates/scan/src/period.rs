//! Period detection on a Poincaré section: whether the sigma_t points of a record repeat, with
//! which period n, and whether a record without a period is still settling towards one. Used by
//! the classification and by the simulation's early stop, so it sits below both.

use crate::recording::SectionPoint;
use huntmap_model::state::*;

/// Scales for comparing section points: per component the largest magnitude seen, but no less
/// than 1e-3 of the largest of its group (velocities, displacements), so that a component that
/// is zero on the section (y_t on sigma_t) does not turn round-off into a distance.
pub(crate) fn scales(points: &[SectionPoint]) -> [f64; DIM] {
    let mut s = [0.0_f64; DIM];
    for p in points {
        for i in 0..DIM {
            s[i] = s[i].max(p.x[i].abs());
        }
    }
    for group in [0..DOF, DOF..DIM] {
        let floor = s[group.clone()].iter().fold(1e-12_f64, |m, v| m.max(*v)) * 1e-3;
        for v in &mut s[group] {
            *v = v.max(floor);
        }
    }
    s
}

pub(crate) fn distance(a: &[f64; DIM], b: &[f64; DIM], s: &[f64; DIM], sign: f64) -> f64 {
    (0..DIM).fold(0.0, |m: f64, i| m.max((a[i] - sign * b[i]).abs() / s[i]))
}

/// The smallest n <= n_max with x_{k+n} = x_k (to `tol`) over the last max(n, 3) pairs; a
/// divisor m of that n is taken instead when the record is still converging to period m (near
/// a period doubling the transient alternates, so x_{k+2} = x_k long before x_{k+1} = x_k).
pub fn detect_period(points: &[SectionPoint], n_max: usize, tol: f64) -> Option<usize> {
    let s = scales(points);
    let k = points.len();
    let n = (1..=n_max).find(|&n| {
        let pairs = n.max(3);
        if k < n + pairs {
            return false;
        }
        (k - n - pairs..k - n).all(|j| distance(&points[j + n].x, &points[j].x, &s, 1.0) < tol)
    })?;
    Some(
        (1..n)
            .find(|&m| n % m == 0 && converging(points, m, &s))
            .unwrap_or(n),
    )
}

/// True when the period-m mismatch d_j = |x_{j+m} - x_j| shrinks steadily over the record:
/// its mean over the last quarter is below 0.8 of that over the first quarter, and each quarter
/// is below the one before.
fn converging(points: &[SectionPoint], m: usize, s: &[f64; DIM]) -> bool {
    if points.len() < m + 8 {
        return false;
    }
    let d: Vec<f64> = (0..points.len() - m)
        .map(|j| distance(&points[j + m].x, &points[j].x, s, 1.0))
        .collect();
    let q = d.len() / 4;
    let mean = |r: &[f64]| r.iter().sum::<f64>() / r.len() as f64;
    let quarters: Vec<f64> = (0..4).map(|i| mean(&d[i * q..(i + 1) * q])).collect();
    quarters.windows(2).all(|w| w[1] < w[0]) && quarters[3] < 0.8 * quarters[0]
}

/// True when the sigma_t points of a record without a detected period are still settling: for
/// some m <= n_max the period-m mismatch shrinks steadily over the record (see `converging`),
/// as on a transient towards a periodic orbit and not on chaos or a torus.
pub fn settling(points: &[SectionPoint], n_max: usize) -> bool {
    let s = scales(points);
    (1..=n_max).any(|m| converging(points, m, &s))
}
