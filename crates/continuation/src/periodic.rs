//! Periodic orbits as a continuation problem: fixed points of the n-th return map P^n of a
//! Poincaré section x_k = c, F(u, p) = reduce(P^n(embed(u); p)) - u on the n - 1 free
//! coordinates u of the section. F_u = DP^n restricted to the section minus I, with DP^n from
//! the monodromy (exact across switching surfaces, the field being continuous); F_p by central
//! differences. The eigenvalues of F_u + I are the non-trivial Floquet multipliers.

use crate::error::ContError;
use crate::problem::Problem;
use huntmap_shooting::{Return, ReturnMap};
use huntmap_system::Linearize;

/// The periodic-orbit problem.
pub struct PeriodicProblem<F: Linearize, S> {
    pub map: ReturnMap<F>,
    set: S,
    /// Returns to the section per period (period-n hunting: n).
    pub n_returns: usize,
    /// Relative step of the parameter difference.
    pub dp_rel: f64,
    cache: Option<(Vec<f64>, f64, Return)>,
}

impl<F: Linearize, S: FnMut(&mut F, f64) -> Result<(), String>> PeriodicProblem<F, S> {
    pub fn new(map: ReturnMap<F>, set: S, n_returns: usize) -> Self {
        PeriodicProblem {
            map,
            set,
            n_returns,
            dp_rel: 1e-6,
            cache: None,
        }
    }

    fn at(&mut self, p: f64) -> Result<(), ContError> {
        (self.set)(self.map.flow_mut().field_mut(), p)
            .map_err(|reason| ContError::Evaluation { p, reason })
    }

    /// The return (P^n, period, fundamental matrix, DP^n) from the section point with free
    /// coordinates u, at parameter p (cached for the last (u, p)).
    pub fn orbit(&mut self, u: &[f64], p: f64) -> Result<&Return, ContError> {
        let hit = matches!(&self.cache, Some((cu, cp, _)) if cu.as_slice() == u && *cp == p);
        if !hit {
            self.at(p)?;
            let x0 = self.map.section().embed(u);
            let r = self
                .map
                .eval(&x0, self.n_returns)
                .map_err(|e| ContError::Evaluation {
                    p,
                    reason: e.to_string(),
                })?;
            self.cache = Some((u.to_vec(), p, r));
        }
        Ok(&self.cache.as_ref().expect("cached").2)
    }

    /// The full section point of u.
    pub fn embed(&self, u: &[f64]) -> Vec<f64> {
        self.map.section().embed(u)
    }

    fn reduced_image(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        let x = self.orbit(u, p)?.x.clone();
        Ok(self.map.section().reduce(&x))
    }
}

impl<F: Linearize, S: FnMut(&mut F, f64) -> Result<(), String>> Problem for PeriodicProblem<F, S> {
    fn dim(&self) -> usize {
        self.map.dim() - 1
    }

    fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
        let img = self.reduced_image(u, p)?;
        for i in 0..u.len() {
            f[i] = img[i] - u[i];
        }
        Ok(())
    }

    fn jacobian(
        &mut self,
        u: &[f64],
        p: f64,
        f: &mut [f64],
        ju: &mut [f64],
        jp: &mut [f64],
    ) -> Result<(), ContError> {
        let m = u.len();
        let h = self.dp_rel * (1.0 + p.abs());
        let plus = self.reduced_image(u, p + h)?;
        let minus = self.reduced_image(u, p - h)?;
        for i in 0..m {
            jp[i] = (plus[i] - minus[i]) / (2.0 * h);
        }
        let n = self.map.dim();
        let jac = self.orbit(u, p)?.jacobian.clone();
        let dp = self.map.section().reduce_matrix(&jac, n);
        let img = self.reduced_image(u, p)?;
        for i in 0..m {
            f[i] = img[i] - u[i];
            for j in 0..m {
                ju[i * m + j] = dp[i * m + j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        Ok(())
    }
}
