//! Floquet multipliers: the eigenvalues μ of the monodromy matrix M = Φ(T). One of them is
//! the trivial μ = 1 (M f(x0) = f(x0), the flow direction); it is identified as the one closest
//! to 1 and its distance from 1 is a quality figure of the computation. The orbit is stable
//! when all others lie inside the unit circle.
//!
//! **Warning: multipliers are always sorted by modulus, largest first** (ties: larger
//! imaginary part first). The eigenvalue solver returns them in no useful order, and
//! bifurcation tests that compare the k-th multiplier of neighbouring orbits are wrong when
//! they are not sorted.
//!
//! For a system with a symmetry S (f(Sx) = S f(x), S an involution) and an orbit with
//! x(t + T/2) = S x(t), the half-period map H = S Φ(T/2) satisfies H² = M (because
//! Φ(T/2) at S x0 is S Φ(T/2) S), so the multipliers of M are the squares of those of H:
//! a multiplier of H through −1 is a symmetry-breaking pitchfork, through +1 a fold.

use crate::flow::Flow;
pub use crate::spectrum::{
    match_error, multipliers, sort_by_modulus, trivial_error, trivial_index,
};
use crate::{HalfPeriod, PeriodicOrbit, ShootingError};
use huntmap_system::{Linearize, Symmetric};

fn symmetric_image<F: Symmetric + ?Sized>(field: &F, x: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; x.len()];
    field.apply_symmetry(x, &mut out);
    out
}

fn defect(x_half: &[f64], sx0: &[f64], x0: &[f64]) -> f64 {
    x_half
        .iter()
        .zip(sx0)
        .zip(x0)
        .map(|((a, b), c)| (a - b).abs() / (1.0 + c.abs()))
        .fold(0.0, f64::max)
}

/// max_i |x(T/2) − S x0|_i / (1 + |x0_i|) along the orbit (one integration over T/2).
pub fn symmetry_error<F: Linearize + Symmetric>(
    flow: &mut Flow<F>,
    orbit: &PeriodicOrbit,
) -> Result<f64, ShootingError> {
    let p = flow.flow(&orbit.x0, 0.5 * orbit.period)?;
    let sx0 = symmetric_image(flow.field(), &orbit.x0);
    Ok(defect(&p.x, &sx0, &orbit.x0))
}

/// Whether x(T/2) = S x(0) to `tol` (in the scaled max-norm of [`symmetry_error`]).
pub fn is_symmetric<F: Linearize + Symmetric>(
    flow: &mut Flow<F>,
    orbit: &PeriodicOrbit,
    tol: f64,
) -> Result<bool, ShootingError> {
    Ok(symmetry_error(flow, orbit)? < tol)
}

/// The half-period map H = S Φ(T/2) of the orbit and its multipliers, whether or not the
/// orbit is symmetric (see `symmetry_error` in the result: H means something only when it is
/// small).
pub fn half_period<F: Linearize + Symmetric>(
    flow: &mut Flow<F>,
    orbit: &PeriodicOrbit,
) -> Result<HalfPeriod, ShootingError> {
    let n = orbit.dim();
    let p = flow.flow(&orbit.x0, 0.5 * orbit.period)?;
    let field = flow.field();
    let sx0 = symmetric_image(field, &orbit.x0);
    let symmetry_error = defect(&p.x, &sx0, &orbit.x0);
    // H = S Φ, column by column (S is linear).
    let mut map = vec![0.0; n * n];
    let mut col = vec![0.0; n];
    let mut scol = vec![0.0; n];
    for j in 0..n {
        for (i, c) in col.iter_mut().enumerate() {
            *c = p.fundamental[i * n + j];
        }
        field.apply_symmetry(&col, &mut scol);
        for (i, s) in scol.iter().enumerate() {
            map[i * n + j] = *s;
        }
    }
    let multipliers = multipliers(&map, n)?;
    Ok(HalfPeriod {
        map,
        multipliers,
        symmetry_error,
    })
}

/// Computes the half-period map and stores it in `orbit.half_period` when the orbit is
/// symmetric to `tol` (returns true); otherwise sets it to `None` (returns false).
pub fn attach_half_period<F: Linearize + Symmetric>(
    flow: &mut Flow<F>,
    orbit: &mut PeriodicOrbit,
    tol: f64,
) -> Result<bool, ShootingError> {
    let h = half_period(flow, orbit)?;
    let symmetric = h.symmetry_error < tol;
    orbit.half_period = symmetric.then_some(h);
    Ok(symmetric)
}

/// Defines `solve_with_half_period` on a shooting solver (`$solver<F>`, with `solve`,
/// `flow_mut` and `settings`): its `solve`, then [`attach_half_period`] with the settings'
/// `symmetry_tol`. One body for [`crate::SingleShooting`] and [`crate::MultipleShooting`].
macro_rules! solve_with_half_period {
    ($solver:ident, $(#[$doc:meta])*) => {
        impl<F: Linearize + Symmetric> $solver<F> {
            $(#[$doc])*
            pub fn solve_with_half_period(
                &mut self,
                guess: &[f64],
                n_returns: usize,
            ) -> Result<PeriodicOrbit, ShootingError> {
                let mut orbit = self.solve(guess, n_returns)?;
                let tol = self.settings.symmetry_tol;
                crate::floquet::attach_half_period(self.flow_mut(), &mut orbit, tol)?;
                Ok(orbit)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Complex;
    use huntmap_ode::DimensionMismatch;

    #[test]
    fn sorted_by_modulus_largest_first() {
        // Upper triangular: eigenvalues on the diagonal, deliberately out of order.
        let m = [0.1, 1.0, 0.0, 0.0, -3.0, 2.0, 0.0, 0.0, 1.0];
        let z = multipliers(&m, 3).unwrap();
        let re: Vec<f64> = z.iter().map(|z| z.re).collect();
        assert!((re[0] + 3.0).abs() < 1e-12);
        assert!((re[1] - 1.0).abs() < 1e-12);
        assert!((re[2] - 0.1).abs() < 1e-12);
        assert_eq!(trivial_index(&z), Some(1));
        assert!(trivial_error(&z) < 1e-12);
    }

    #[test]
    fn complex_pair_and_bad_input() {
        let m = [0.0, -2.0, 2.0, 0.0];
        let z = multipliers(&m, 2).unwrap();
        assert!((z[0].im - 2.0).abs() < 1e-12 && (z[1].im + 2.0).abs() < 1e-12);
        assert_eq!(
            multipliers(&[f64::NAN; 4], 2),
            Err(ShootingError::Eigenvalues { n: 2 })
        );
        assert_eq!(
            multipliers(&[1.0; 3], 2),
            Err(ShootingError::DimensionMismatch(DimensionMismatch {
                expected: 4,
                found: 3
            }))
        );
        let a = [Complex::new(1.0, 0.0), Complex::new(0.0, 2.0)];
        let b = [Complex::new(0.0, 2.0), Complex::new(1.0, 1e-3)];
        assert!((match_error(&a, &b) - 1e-3).abs() < 1e-15);
    }
}
