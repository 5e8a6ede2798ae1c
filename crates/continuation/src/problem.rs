//! The zero problem F(u, p) = 0 that pseudo-arclength continuation follows: n equations in n
//! unknowns u and one parameter p.

use crate::error::ContError;

/// F(u, p) = 0 with its Jacobians. `&mut self` lets a problem cache the work of the last
/// evaluation (a shooting problem computes residual and Jacobian in one integration).
pub trait Problem {
    /// Number of unknowns (and equations) n.
    fn dim(&self) -> usize;
    /// Writes F(u, p) into `f`.
    fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError>;
    /// Writes F(u, p), dF/du (n×n row-major) and dF/dp.
    fn jacobian(
        &mut self,
        u: &[f64],
        p: f64,
        f: &mut [f64],
        ju: &mut [f64],
        jp: &mut [f64],
    ) -> Result<(), ContError>;
}
