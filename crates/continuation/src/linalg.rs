//! Dense linear solves for the bordered Newton systems (faer LU with partial pivoting).

use faer::prelude::*;
use faer::Mat;

/// Solves A x = b for one right-hand side; A is n×n row-major. Returns None when A is singular
/// to working precision (a non-finite solution).
pub fn solve(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    debug_assert_eq!(a.len(), n * n);
    let m = Mat::<f64>::from_fn(n, n, |r, c| a[r * n + c]);
    let lu = m.partial_piv_lu();
    let mut rhs = Mat::<f64>::from_fn(n, 1, |r, _| b[r]);
    lu.solve_in_place(rhs.as_mut());
    let x: Vec<f64> = (0..n).map(|r| rhs[(r, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Euclidean norm.
pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Dot product.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_system_and_flags_singular() {
        let x = solve(&[2.0, 1.0, 1.0, 3.0], &[3.0, 5.0]).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-14 && (x[1] - 1.4).abs() < 1e-14);
        assert!(solve(&[1.0, 2.0, 2.0, 4.0], &[1.0, 1.0]).is_none());
    }
}
