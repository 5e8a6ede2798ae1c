//! Equilibria of a vector field as a continuation problem: F(x, p) = f(x; p) = 0, with
//! F_x = the exact Jacobian of the field (`Linearize`) and F_p by central differences.

use crate::error::ContError;
use crate::problem::{central_difference, Linearization, Problem};
use huntmap_system::{mode_of, Lens, Linearize};

/// The equilibrium problem of the field `field`, whose parameter is set by the lens `set`.
pub struct Equilibrium<F, S> {
    pub field: F,
    set: S,
    /// Relative step of the parameter difference.
    pub dp_rel: f64,
}

impl<F: Linearize, S: Lens<F>> Equilibrium<F, S> {
    pub fn new(field: F, set: S) -> Self {
        Equilibrium {
            field,
            set,
            dp_rel: 1e-6,
        }
    }

    fn at(&mut self, p: f64) -> Result<(), ContError> {
        self.set
            .set(&mut self.field, p)
            .map_err(|reason| ContError::Evaluation { p, reason })
    }

    /// The Jacobian of the field at (x, p), n×n row-major.
    pub fn field_jacobian(&mut self, x: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        self.at(p)?;
        let n = self.field.dim();
        let mut j = vec![0.0; n * n];
        self.field.jacobian(0.0, x, mode_of(&self.field, x), &mut j);
        Ok(j)
    }
}

impl<F: Linearize, S: Lens<F>> Problem for Equilibrium<F, S> {
    fn dim(&self) -> usize {
        self.field.dim()
    }

    fn residual(&mut self, x: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
        self.at(p)?;
        self.field.rhs(0.0, x, mode_of(&self.field, x), f);
        Ok(())
    }

    fn jacobian(&mut self, x: &[f64], p: f64, out: &mut Linearization) -> Result<(), ContError> {
        let n = self.field.dim();
        let rel = self.dp_rel;
        central_difference(p, rel, &mut out.jp[..n], |q, f| self.residual(x, q, f))?;
        self.at(p)?;
        let mode = mode_of(&self.field, x);
        let mut eye = vec![0.0; n * n];
        for i in 0..n {
            eye[i * n + i] = 1.0;
        }
        self.field
            .rhs_and_jv(0.0, x, mode, &eye, n, &mut out.f, &mut out.ju);
        Ok(())
    }
}
