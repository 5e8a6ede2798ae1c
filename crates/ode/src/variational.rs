//! Variational equations as a vector field: [`Tangent`] wraps a [`Linearize`] field f on R^n
//! into the field on R^(n + n·m) of the state and an n×m block of tangent vectors,
//! (x, V)' = (f(x), J(x)·V), so that integrating it from (x0, I) gives the flow and its
//! Jacobian (the monodromy matrix after a period). The switching surfaces are the base
//! field's, read from the first n components (set [`crate::Settings::switch_dim`] to n so
//! that the switch tests interpolate only those): the field being continuous across them, the
//! saltation matrix is the identity and V needs no jump when the mode flips.

use crate::{DimensionMismatch, OdeError};
use huntmap_system::{Linearize, Mode, VectorField};

/// The variational extension of a field: state `[x; V]` with V n×m stored row-major
/// (`V[i][j]` at `n + i*m + j`).
#[derive(Debug, Clone)]
pub struct Tangent<F: Linearize> {
    field: F,
    n: usize,
    m: usize,
}

impl<F: Linearize> Tangent<F> {
    /// Full tangent block, m = n (for the monodromy matrix).
    pub fn full(field: F) -> Self {
        let n = field.dim();
        Tangent { field, n, m: n }
    }

    /// A block of m tangent vectors.
    pub fn new(field: F, m: usize) -> Self {
        let n = field.dim();
        Tangent { field, n, m }
    }

    /// The base field.
    pub fn base(&self) -> &F {
        &self.field
    }

    /// The base field, mutable.
    pub fn base_mut(&mut self) -> &mut F {
        &mut self.field
    }

    /// Gives the base field back.
    pub fn into_base(self) -> F {
        self.field
    }

    /// Base dimension n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of tangent vectors m.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Writes [x0; I] (the first m columns of the n×n identity) into `out`.
    pub fn initial_state_into(&self, x0: &[f64], out: &mut [f64]) -> Result<(), OdeError> {
        let (n, m) = (self.n, self.m);
        DimensionMismatch::check(n, x0.len())?;
        DimensionMismatch::check(n + n * m, out.len())?;
        out[..n].copy_from_slice(x0);
        let v = &mut out[n..];
        v.fill(0.0);
        for i in 0..n.min(m) {
            v[i * m + i] = 1.0;
        }
        Ok(())
    }

    /// [x0; I] as a new vector.
    pub fn initial_state(&self, x0: &[f64]) -> Result<Vec<f64>, OdeError> {
        let mut out = vec![0.0; self.n + self.n * self.m];
        self.initial_state_into(x0, &mut out)?;
        Ok(out)
    }

    /// [x0; V0] with V0 given n×m row-major.
    pub fn state_with(&self, x0: &[f64], v0: &[f64]) -> Result<Vec<f64>, OdeError> {
        let (n, m) = (self.n, self.m);
        DimensionMismatch::check(n, x0.len())?;
        DimensionMismatch::check(n * m, v0.len())?;
        let mut out = Vec::with_capacity(n + n * m);
        out.extend_from_slice(x0);
        out.extend_from_slice(v0);
        Ok(out)
    }

    /// Splits an augmented state into (x, V).
    pub fn split<'a>(&self, z: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        z.split_at(self.n)
    }
}

impl<F: Linearize> VectorField for Tangent<F> {
    fn dim(&self) -> usize {
        self.n + self.n * self.m
    }

    #[inline]
    fn rhs(&self, t: f64, x: &[f64], mode: Mode, out: &mut [f64]) {
        let (xs, v) = x.split_at(self.n);
        let (fo, jvo) = out.split_at_mut(self.n);
        self.field.rhs_and_jv(t, xs, mode, v, self.m, fo, jvo);
    }

    fn n_switch(&self) -> usize {
        self.field.n_switch()
    }

    #[inline]
    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        self.field.switch_fn(k, &x[..self.n])
    }

    #[inline]
    fn switch_rate(&self, k: usize, x: &[f64], f: &[f64]) -> Option<f64> {
        self.field.switch_rate(k, &x[..self.n], &f[..self.n])
    }

    fn tangent_columns(&self) -> usize {
        self.m
    }
}
