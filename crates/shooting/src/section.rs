//! Poincaré sections and return maps.
//!
//! A section Σ is the coordinate hyperplane x_k = c crossed in a given direction. Its n-th
//! return map is P^n(x) = φ_{τ_n(x)}(x), τ_n(x) the time of the n-th crossing. Differentiating
//! x_k(P^n(x)) = c gives dτ_n/dx = −e_kᵀΦ / f_k, hence the Jacobian
//!
//! DP^n = (I − f e_kᵀ / f_k) Φ,
//!
//! with Φ the fundamental matrix over τ_n and f the field at the return point (e_k the
//! section's normal). Row k of DP^n is zero; restricted to the n − 1 free coordinates of Σ it
//! is the Jacobian Newton needs. Φ is integrated across the switching surfaces of a
//! piecewise-smooth field without jumps (continuous field: saltation = identity, see
//! [`crate::flow`]).

use crate::flow::{Flow, FlowPoint};
pub use crate::plane::PoincareSection;
use crate::{ShootingError, ShootingSettings};
use huntmap_system::Linearize;

/// One evaluation of the n-th return map with its Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct Return {
    /// The flow at the n-th return: `x` = P^n(x0), on the section; `t` = τ_n(x0), the return
    /// time; `fundamental` = Φ(τ_n), the monodromy matrix when x0 is on a periodic orbit;
    /// `field` = f(P^n(x0)).
    pub point: FlowPoint,
    /// DP^n = (I − f e_kᵀ / f_k) Φ, n×n row-major.
    pub jacobian: Vec<f64>,
}

impl Return {
    fn new(p: FlowPoint, section: &PoincareSection) -> Self {
        let jacobian = section.return_jacobian(&p.fundamental, &p.field);
        Return { point: p, jacobian }
    }
}

/// The n-th return map of a section, evaluated with its Jacobian.
#[derive(Debug, Clone)]
pub struct ReturnMap<F: Linearize> {
    flow: Flow<F>,
    section: PoincareSection,
}

impl<F: Linearize> ReturnMap<F> {
    /// The return map of `section` for `field`.
    pub fn new(
        field: F,
        section: PoincareSection,
        settings: &ShootingSettings,
    ) -> Result<Self, ShootingError> {
        let flow = Flow::new(field, settings)?;
        section.check(flow.dim())?;
        Ok(ReturnMap { flow, section })
    }

    /// The section.
    pub fn section(&self) -> &PoincareSection {
        &self.section
    }

    /// State dimension n.
    pub fn dim(&self) -> usize {
        self.flow.dim()
    }

    /// The flow integrator underneath.
    pub fn flow(&self) -> &Flow<F> {
        &self.flow
    }

    /// The flow integrator, mutable (for fixed-time flows, field parameters).
    pub fn flow_mut(&mut self) -> &mut Flow<F> {
        &mut self.flow
    }

    /// Gives the flow integrator back.
    pub fn into_flow(self) -> Flow<F> {
        self.flow
    }

    /// P^n(x0) and DP^n. x0 need not lie on the section (if it does, the start does not count
    /// as a crossing).
    pub fn eval(&mut self, x0: &[f64], n_returns: usize) -> Result<Return, ShootingError> {
        let p = self.flow.to_section(x0, &self.section, n_returns)?;
        Ok(Return::new(p, &self.section))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use huntmap_ode::InvalidSetting;

    #[test]
    fn reduce_and_embed_are_inverse() {
        let s = PoincareSection::rising(1, 2.5);
        let x = [1.0, 7.0, 3.0, 4.0];
        let u = s.reduce(&x);
        assert_eq!(u, vec![1.0, 3.0, 4.0]);
        assert_eq!(s.embed(&u), vec![1.0, 2.5, 3.0, 4.0]);
        let m: Vec<f64> = (0..16).map(f64::from).collect();
        assert_eq!(
            s.reduce_matrix(&m, 4),
            vec![0.0, 2.0, 3.0, 8.0, 10.0, 11.0, 12.0, 14.0, 15.0]
        );
    }

    #[test]
    fn return_jacobian_kills_the_flow_direction() {
        // DP f(x0) = 0 when Φ f(x0) = f(P(x0)) (flow invariance), and row k vanishes.
        let s = PoincareSection::falling(0, 0.0);
        let f = [-2.0, 1.0, 0.5];
        let phi = [2.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 3.0];
        let dp = s.return_jacobian(&phi, &f);
        // Φ applied to v = Φ⁻¹ f gives f; DP v must vanish: check DP = Φ − f e_0ᵀ Φ / f_0.
        for i in 0..3 {
            for j in 0..3 {
                let want = phi[i * 3 + j] - f[i] * phi[j] / f[0];
                assert!((dp[i * 3 + j] - want).abs() < 1e-15);
            }
        }
        assert!(dp[..3].iter().all(|&v| v == 0.0));
        assert!(s.check(3).is_ok());
        assert!(matches!(
            s.check(0),
            Err(ShootingError::InvalidSetting(InvalidSetting {
                field: "section.index",
                ..
            }))
        ));
    }
}
