//! A periodic orbit as shooting returns it: a point x0 on the section with
//! P^n(x0) = x0, the period T = τ_n(x0), the monodromy matrix M = Φ(T) = ∂φ_T/∂x0 and its
//! Floquet multipliers (eigenvalues of M, sorted by modulus), with the half-period map of a
//! symmetric orbit when it has been computed ([`crate::floquet::attach_half_period`]).

use crate::spectrum;
pub use crate::spectrum::Complex;
use crate::ShootingError;
use serde::{Deserialize, Serialize};

/// The half-period map of a symmetric orbit, x(t + T/2) = S x(t):
/// H = S Φ(T/2), so that M = H² and the Floquet multipliers are the squares of H's.
/// A real multiplier of H through −1 is a symmetry-breaking pitchfork of the orbit (M: +1),
/// through +1 a fold (Swift & Wiesenfeld 1984).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HalfPeriod {
    /// H = S Φ(T/2), n×n row-major.
    pub map: Vec<f64>,
    /// Eigenvalues of H, sorted by modulus, largest first (one of them is the trivial +1).
    pub multipliers: Vec<Complex>,
    /// max_i |x(T/2) − S x0|_i / (1 + |x0_i|): how symmetric the orbit is.
    pub symmetry_error: f64,
}

/// A periodic orbit found by shooting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicOrbit {
    /// The point on the section (`x0[index]` = value).
    pub x0: Vec<f64>,
    /// The period T (time of the `n_returns`-th return).
    pub period: f64,
    /// Returns to the section per period (the orbit is a fixed point of P^n).
    pub n_returns: usize,
    /// Monodromy matrix M = Φ(T), n×n row-major.
    pub monodromy: Vec<f64>,
    /// Floquet multipliers (eigenvalues of M), sorted by modulus, largest first.
    pub multipliers: Vec<Complex>,
    /// |μ − 1| for the multiplier μ closest to 1 (the trivial one, along the flow): a quality
    /// figure of the orbit and of M.
    pub trivial_multiplier_error: f64,
    /// The half-period map, for a symmetric orbit of a symmetric system, once computed.
    pub half_period: Option<HalfPeriod>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Scaled residual max_i |r_i| / (1 + |u_i|) at the solution.
    pub residual: f64,
}

impl PeriodicOrbit {
    /// An orbit from its point, period and monodromy: computes the multipliers.
    pub fn from_monodromy(
        x0: Vec<f64>,
        period: f64,
        n_returns: usize,
        monodromy: Vec<f64>,
        iterations: usize,
        residual: f64,
    ) -> Result<Self, ShootingError> {
        let n = x0.len();
        let multipliers = spectrum::multipliers(&monodromy, n)?;
        let trivial_multiplier_error = spectrum::trivial_error(&multipliers);
        Ok(PeriodicOrbit {
            x0,
            period,
            n_returns,
            monodromy,
            multipliers,
            trivial_multiplier_error,
            half_period: None,
            iterations,
            residual,
        })
    }

    /// The orbit itself when it has a multiplier within `tol` of 1, otherwise
    /// [`ShootingError::Degenerate`].
    pub fn check_trivial(self, tol: f64) -> Result<Self, ShootingError> {
        if self.trivial_multiplier_error <= tol {
            Ok(self)
        } else {
            Err(ShootingError::Degenerate {
                trivial_multiplier_error: self.trivial_multiplier_error,
                period: self.period,
            })
        }
    }

    /// State dimension n.
    pub fn dim(&self) -> usize {
        self.x0.len()
    }

    /// Index in `multipliers` of the trivial multiplier (the one closest to 1).
    pub fn trivial_index(&self) -> usize {
        spectrum::trivial_index(&self.multipliers).unwrap_or(0)
    }

    /// The n − 1 multipliers other than the trivial one, sorted by modulus, largest first.
    pub fn nontrivial_multipliers(&self) -> Vec<Complex> {
        let k = self.trivial_index();
        self.multipliers
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != k)
            .map(|(_, &z)| z)
            .collect()
    }

    /// The largest modulus of the non-trivial multipliers (0 for n = 1).
    pub fn max_nontrivial_modulus(&self) -> f64 {
        self.nontrivial_multipliers()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    /// Orbitally asymptotically stable: every non-trivial multiplier inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.max_nontrivial_modulus() < 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complex_serializes_as_pair() {
        let z = Complex::new(1.5, -2.0);
        let s = serde_json::to_string(&z).unwrap();
        assert_eq!(s, "[1.5,-2.0]");
        let back: Complex = serde_json::from_str(&s).unwrap();
        assert_eq!(back, z);
        assert!((z.square().re - (1.5 * 1.5 - 4.0)).abs() < 1e-15);
        assert!((z.square().im + 6.0).abs() < 1e-15);
    }

    #[test]
    fn orbit_round_trips_through_json() {
        // 1 ⊕ (a quarter turn scaled by 0.5): multipliers 1, ±0.5i.
        let m = vec![1.0, 0.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.5, 0.0];
        let o = PeriodicOrbit::from_monodromy(vec![0.0, 1.0, 2.0], 3.0, 1, m, 2, 1e-12).unwrap();
        assert_eq!(o.trivial_index(), 0);
        assert!((o.multipliers[1].im - 0.5).abs() < 1e-14);
        assert!(o.trivial_multiplier_error < 1e-14);
        assert!((o.max_nontrivial_modulus() - 0.5).abs() < 1e-14);
        assert!(o.is_stable());
        let s = serde_json::to_string(&o).unwrap();
        let back: PeriodicOrbit = serde_json::from_str(&s).unwrap();
        assert_eq!(back, o);
    }
}
