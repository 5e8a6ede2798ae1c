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
    /// Writes F(u, p), dF/du and dF/dp into `out` (of dimension n).
    fn jacobian(&mut self, u: &[f64], p: f64, out: &mut Linearization) -> Result<(), ContError>;
}

/// F, dF/du and dF/dp at one point of a [`Problem`] of dimension n: the buffers that
/// [`Problem::jacobian`] fills, allocated once by the caller and reused.
#[derive(Clone, Debug, PartialEq)]
pub struct Linearization {
    /// F(u, p), length n.
    pub f: Vec<f64>,
    /// dF/du, n×n row-major.
    pub ju: Vec<f64>,
    /// dF/dp, length n.
    pub jp: Vec<f64>,
}

impl Linearization {
    /// Zeros for a problem of dimension n.
    pub fn new(n: usize) -> Self {
        Linearization {
            f: vec![0.0; n],
            ju: vec![0.0; n * n],
            jp: vec![0.0; n],
        }
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.f.len()
    }
}

/// The default F_p (or the derivative in any one scalar): the central difference
/// `out = (F(s + h) − F(s − h)) / 2h`, h = `rel` · (1 + |s|), where `eval(s, buf)` writes F at
/// s into `buf` (of `out`'s length). F is evaluated at s + h first, then at s − h.
pub fn central_difference(
    s: f64,
    rel: f64,
    out: &mut [f64],
    mut eval: impl FnMut(f64, &mut [f64]) -> Result<(), ContError>,
) -> Result<(), ContError> {
    let h = rel * (1.0 + s.abs());
    let n = out.len();
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    eval(s + h, &mut plus)?;
    eval(s - h, &mut minus)?;
    for i in 0..n {
        out[i] = (plus[i] - minus[i]) / (2.0 * h);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact for quadratics (up to rounding), with the step relative to 1 + |s|.
    #[test]
    fn central_difference_of_a_quadratic() {
        let mut d = [0.0; 2];
        let mut calls = vec![];
        central_difference(3.0, 1e-3, &mut d, |s, f| {
            calls.push(s);
            f[0] = s * s;
            f[1] = 2.0 * s - 1.0;
            Ok(())
        })
        .unwrap();
        assert!(
            (d[0] - 6.0).abs() < 1e-9 && (d[1] - 2.0).abs() < 1e-9,
            "{d:?}"
        );
        assert_eq!(calls, vec![3.0 + 4e-3, 3.0 - 4e-3]);
        let err = central_difference(0.0, 1e-6, &mut d, |_, _| {
            Err(ContError::Singular { p: 0.0 })
        });
        assert_eq!(err, Err(ContError::Singular { p: 0.0 }));
    }
}
