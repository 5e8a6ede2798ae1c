//! Eigenvalues and the test functions built on them.
//!
//! Trap: Floquet multipliers must be compared sorted by modulus, and the trivial multiplier
//! (exactly 1 for an autonomous flow) must be left out before testing for folds; the return map
//! on a Poincaré section has no trivial multiplier, which is why the periodic problems here
//! test the eigenvalues of DP.

use faer::Mat;

/// Eigenvalues of a real n×n row-major matrix as (re, im), sorted by modulus, largest first.
pub fn eigenvalues(a: &[f64], n: usize) -> Option<Vec<(f64, f64)>> {
    let m = Mat::<f64>::from_fn(n, n, |r, c| a[r * n + c]);
    let ev = m.eigenvalues().ok()?;
    let mut v: Vec<(f64, f64)> = ev.iter().map(|z| (z.re, z.im)).collect();
    v.sort_by(|a, b| (b.0.hypot(b.1)).total_cmp(&a.0.hypot(a.1)));
    Some(v)
}

/// The eigenpair of a real n×n row-major matrix whose eigenvalue is nearest `target`:
/// (eigenvalue, eigenvector as (re, im) components, scaled to unit length).
pub fn eigenpair_near(
    a: &[f64],
    n: usize,
    target: (f64, f64),
) -> Option<((f64, f64), Vec<(f64, f64)>)> {
    let m = Mat::<f64>::from_fn(n, n, |r, c| a[r * n + c]);
    let e = m.eigen().ok()?;
    let (u, s) = (e.U(), e.S().column_vector());
    let k = (0..n).min_by(|&i, &j| {
        let d = |k: usize| (s[k].re - target.0).hypot(s[k].im - target.1);
        d(i).total_cmp(&d(j))
    })?;
    let v: Vec<(f64, f64)> = (0..n).map(|r| (u[(r, k)].re, u[(r, k)].im)).collect();
    let len = v.iter().map(|z| z.0 * z.0 + z.1 * z.1).sum::<f64>().sqrt();
    (len > 0.0).then(|| {
        (
            (s[k].re, s[k].im),
            v.iter().map(|z| (z.0 / len, z.1 / len)).collect(),
        )
    })
}

/// A real eigenvector for the real eigenvalue nearest `target` (the eigenvector's phase
/// removed: rotated so that its largest component is real), unit length.
pub fn real_eigenvector_near(a: &[f64], n: usize, target: f64) -> Option<(f64, Vec<f64>)> {
    let (lambda, v) = eigenpair_near(a, n, (target, 0.0))?;
    let big = v
        .iter()
        .copied()
        .max_by(|x, y| x.0.hypot(x.1).total_cmp(&y.0.hypot(y.1)))?;
    let r = big.0.hypot(big.1);
    // Multiply by conj(big)/|big|: the largest component becomes real and positive.
    let (c, s) = (big.0 / r, -big.1 / r);
    let w: Vec<f64> = v.iter().map(|z| z.0 * c - z.1 * s).collect();
    let len = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    Some((lambda.0, w.iter().map(|x| x / len).collect()))
}

/// Imaginary parts below this (relative to the modulus) count as real.
const REAL_TOL: f64 = 1e-7;

fn is_real(z: (f64, f64)) -> bool {
    z.1.abs() <= REAL_TOL * (1.0 + z.0.hypot(z.1))
}

/// Test functions of a map's multipliers; each changes sign at its bifurcation and is
/// continuous in the multipliers (so two real multipliers colliding into a complex pair do not
/// change any sign):
/// fold psi_F = prod (mu_i - 1), period doubling psi_PD = prod (mu_i + 1),
/// Neimark-Sacker psi_NS = prod_{i<j} (mu_i mu_j - 1) (zero also at a neutral saddle, two real
/// multipliers with product 1: the caller checks that the crossing pair is complex).
pub fn map_tests(mults: &[(f64, f64)]) -> [f64; 3] {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let (mut fold, mut pd, mut ns) = ((1.0, 0.0), (1.0, 0.0), (1.0, 0.0));
    for (i, &z) in mults.iter().enumerate() {
        fold = mul(fold, (z.0 - 1.0, z.1));
        pd = mul(pd, (z.0 + 1.0, z.1));
        for &w in &mults[i + 1..] {
            let zw = mul(z, w);
            ns = mul(ns, (zw.0 - 1.0, zw.1));
        }
    }
    // The products are real (the multipliers come in conjugate pairs); keep the real part.
    [fold.0, pd.0, ns.0]
}

/// The multiplier nearest the unit circle among the complex ones: (modulus - 1, imaginary part).
pub fn nearest_complex_to_circle(mults: &[(f64, f64)]) -> Option<(f64, f64)> {
    mults
        .iter()
        .filter(|z| !is_real(**z))
        .map(|z| (z.0.hypot(z.1) - 1.0, z.1))
        .min_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
}

/// Hopf test of an equilibrium: the largest real part among complex eigenvalues (a pair
/// through the imaginary axis changes its sign).
pub fn hopf_test(eigs: &[(f64, f64)]) -> f64 {
    eigs.iter()
        .filter(|z| !is_real(**z))
        .map(|z| z.0)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Number of multipliers outside the unit circle.
pub fn unstable_count(mults: &[(f64, f64)]) -> usize {
    mults.iter().filter(|z| z.0.hypot(z.1) > 1.0).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_functions_change_sign_at_their_crossings() {
        let base = [(0.5, 0.0), (0.2, 0.3), (0.2, -0.3)];
        let t0 = map_tests(&base);
        assert!(t0.iter().all(|v| *v != 0.0));
        let through = |z: [(f64, f64); 3]| map_tests(&z);
        let t_fold = through([(1.2, 0.0), (0.2, 0.3), (0.2, -0.3)]);
        assert!(t_fold[0].signum() != t0[0].signum() && t_fold[1].signum() == t0[1].signum());
        let t_pd = through([(-1.2, 0.0), (0.2, 0.3), (0.2, -0.3)]);
        assert!(t_pd[1].signum() != t0[1].signum() && t_pd[0].signum() == t0[0].signum());
        let t_ns = through([(0.5, 0.0), (0.8, 0.9), (0.8, -0.9)]);
        assert!(t_ns[2].signum() != t0[2].signum());
        assert_eq!(unstable_count(&[(0.8, 0.9), (0.8, -0.9), (0.1, 0.0)]), 2);
    }

    #[test]
    fn eigenvectors_satisfy_their_equation() {
        // A rotation-scaling block (eigenvalues 0.3 ± 2i) and a real eigenvalue -1.
        let a = [0.3, -2.0, 0.0, 2.0, 0.3, 1.0, 0.0, 0.0, -1.0];
        let ((re, im), v) = eigenpair_near(&a, 3, (0.0, 2.0)).unwrap();
        assert!((re - 0.3).abs() < 1e-12 && (im - 2.0).abs() < 1e-12);
        for r in 0..3 {
            let av = (0..3).fold((0.0, 0.0), |s, c| {
                (s.0 + a[r * 3 + c] * v[c].0, s.1 + a[r * 3 + c] * v[c].1)
            });
            let lv = (re * v[r].0 - im * v[r].1, re * v[r].1 + im * v[r].0);
            assert!((av.0 - lv.0).abs() < 1e-12 && (av.1 - lv.1).abs() < 1e-12);
        }
        let (l, w) = real_eigenvector_near(&a, 3, -0.9).unwrap();
        assert!((l + 1.0).abs() < 1e-12);
        for r in 0..3 {
            let aw: f64 = (0..3).map(|c| a[r * 3 + c] * w[c]).sum();
            assert!((aw + w[r]).abs() < 1e-12, "row {r}");
        }
    }

    #[test]
    fn eigenvalues_sorted_by_modulus() {
        let ev = eigenvalues(
            &[
                0.0, -4.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 3.0,
            ],
            4,
        )
        .unwrap();
        let m: Vec<f64> = ev.iter().map(|z| z.0.hypot(z.1)).collect();
        assert!(
            (m[0] - 3.0).abs() < 1e-12 && (m[1] - 2.0).abs() < 1e-12 && (m[3] - 0.5).abs() < 1e-12
        );
    }
}
