//! Newton's method on the section: single shooting for a fixed point of the n-th return map,
//!
//! G(u) = Π P^n(E u) − u = 0,  G'(u) = Π DP^n E − I,
//!
//! where u ∈ R^(n−1) are the free coordinates of the section point (E inserts x_k = c, Π
//! drops x_k; the phase condition x_k = c is built in, and the trivial multiplier with it).
//! Each iteration solves G'(u) δ = −G(u) (LU with partial pivoting) and takes the step
//! u + λδ with λ = 1, 1/2, 1/4, … (down to `min_damping`) until the scaled residual
//!
//! ‖G‖ = max_i |G_i| / (1 + |u_i|)
//!
//! decreases by the Armijo factor (1 − 10⁻⁴ λ); a trial whose integration fails (no return,
//! blow-up) counts as no decrease. Converged when ‖G‖ < `newton_tol`; otherwise
//! [`ShootingError::NewtonDiverged`] with the iteration count and the residual reached. The
//! same damped iteration serves [`crate::MultipleShooting`].
//!
//! A converged point whose monodromy has no multiplier within `trivial_tol` of 1 is not a
//! periodic orbit but, typically, an equilibrium on the section (near it the return map is
//! that of the linear spiral, with the fixed point 0): [`ShootingError::Degenerate`].

use crate::section::{Return, ReturnMap};
use crate::{PeriodicOrbit, PoincareSection, ShootingError, ShootingSettings};
use faer::linalg::solvers::Solve;
use faer::Mat;
use huntmap_system::{Linearize, Symmetric};

/// One linearization of a Newton problem: residual r(u), its Jacobian (row-major, square)
/// and the scale of each residual component.
pub(crate) struct Linearized {
    pub residual: Vec<f64>,
    pub scale: Vec<f64>,
    pub jacobian: Vec<f64>,
}

impl Linearized {
    fn norm(&self) -> f64 {
        self.residual
            .iter()
            .zip(&self.scale)
            .map(|(r, s)| (r / s).abs())
            .fold(0.0, f64::max)
    }
}

/// The solution of a Newton problem with what the last evaluation computed alongside.
pub(crate) struct Converged<A> {
    pub aux: A,
    pub iterations: usize,
    pub residual: f64,
}

/// Solves J δ = −r; `None` when the solution is not finite (singular J).
fn newton_step(lin: &Linearized) -> Option<Vec<f64>> {
    let m = lin.residual.len();
    let a = Mat::<f64>::from_fn(m, m, |i, j| lin.jacobian[i * m + j]);
    let mut b = Mat::<f64>::from_fn(m, 1, |i, _| -lin.residual[i]);
    a.partial_piv_lu().solve_in_place(&mut b);
    let d: Vec<f64> = (0..m).map(|i| b[(i, 0)]).collect();
    d.iter().all(|v| v.is_finite()).then_some(d)
}

/// Damped Newton from u0 (see the module docs). `eval` linearizes the problem at u; an error
/// at u0 is returned as is, an error at a trial point only shortens the step.
pub(crate) fn damped_newton<A>(
    u0: Vec<f64>,
    settings: &ShootingSettings,
    mut eval: impl FnMut(&[f64]) -> Result<(Linearized, A), ShootingError>,
) -> Result<Converged<A>, ShootingError> {
    let mut u = u0;
    let (mut lin, mut aux) = eval(&u)?;
    let mut res = lin.norm();
    let mut iterations = 0;
    loop {
        if res < settings.newton_tol {
            return Ok(Converged {
                aux,
                iterations,
                residual: res,
            });
        }
        if iterations == settings.max_iter || !res.is_finite() {
            return Err(ShootingError::NewtonDiverged {
                iterations,
                residual: res,
            });
        }
        let delta = newton_step(&lin).ok_or(ShootingError::SingularJacobian {
            iteration: iterations,
        })?;
        iterations += 1;
        let mut lambda = 1.0;
        loop {
            let trial: Vec<f64> = u.iter().zip(&delta).map(|(a, d)| a + lambda * d).collect();
            if let Ok((l, a)) = eval(&trial) {
                let r = l.norm();
                if r < (1.0 - 1e-4 * lambda) * res {
                    (u, lin, aux, res) = (trial, l, a, r);
                    break;
                }
            }
            lambda *= 0.5;
            if lambda < settings.min_damping {
                return Err(ShootingError::NewtonDiverged {
                    iterations,
                    residual: res,
                });
            }
        }
    }
}

/// Single shooting on a Poincaré section: the periodic orbit through the section as a fixed
/// point of P^n, by damped Newton on the section's free coordinates (module docs).
#[derive(Debug, Clone)]
pub struct SingleShooting<F: Linearize> {
    map: ReturnMap<F>,
    settings: ShootingSettings,
}

impl<F: Linearize> SingleShooting<F> {
    /// Shooting for `field` on `section`, with `settings` (validated here).
    pub fn new(
        field: F,
        section: PoincareSection,
        settings: ShootingSettings,
    ) -> Result<Self, ShootingError> {
        let map = ReturnMap::new(field, section, &settings)?;
        Ok(SingleShooting { map, settings })
    }

    /// The settings.
    pub fn settings(&self) -> &ShootingSettings {
        &self.settings
    }

    /// The return map.
    pub fn return_map(&self) -> &ReturnMap<F> {
        &self.map
    }

    /// The return map, mutable (to evaluate P^n and DP^n directly).
    pub fn return_map_mut(&mut self) -> &mut ReturnMap<F> {
        &mut self.map
    }

    /// The flow integrator (for fixed-time flows and [`crate::floquet`]).
    pub fn flow_mut(&mut self) -> &mut crate::Flow<F> {
        self.map.flow_mut()
    }

    /// The field.
    pub fn field(&self) -> &F {
        self.map.flow().field()
    }

    /// The field, for changing parameters between solves.
    pub fn field_mut(&mut self) -> &mut F {
        self.map.flow_mut().field_mut()
    }

    /// The periodic orbit near `guess` that returns to the section `n_returns` times per
    /// period. The guess is put on the section (its x_k replaced by c); its other
    /// coordinates are the Newton unknowns. The orbit's monodromy is Φ over the period at the
    /// solution, its multipliers computed by [`crate::floquet::multipliers`].
    pub fn solve(
        &mut self,
        guess: &[f64],
        n_returns: usize,
    ) -> Result<PeriodicOrbit, ShootingError> {
        let n = self.map.dim();
        let section = *self.map.section();
        let guess = section.put_on(guess, n)?;
        let map = &mut self.map;
        let sol = damped_newton(section.reduce(&guess), &self.settings, |u| {
            let x = section.embed(u);
            let ret: Return = map.eval(&x, n_returns)?;
            let pu = section.reduce(&ret.point.x);
            let residual: Vec<f64> = pu.iter().zip(u).map(|(p, u)| p - u).collect();
            let scale: Vec<f64> = u.iter().map(|u| 1.0 + u.abs()).collect();
            let mut jacobian = section.reduce_matrix(&ret.jacobian, n);
            for i in 0..n - 1 {
                jacobian[i * (n - 1) + i] -= 1.0;
            }
            Ok((
                Linearized {
                    residual,
                    scale,
                    jacobian,
                },
                (x, ret),
            ))
        })?;
        let (x0, ret) = sol.aux;
        PeriodicOrbit::from_monodromy(
            x0,
            ret.point.t,
            n_returns,
            ret.point.fundamental,
            sol.iterations,
            sol.residual,
        )?
        .check_trivial(self.settings.trivial_tol)
    }
}

solve_with_half_period!(
    SingleShooting,
    /// [`SingleShooting::solve`], then the half-period map H = S Φ(T/2) when the orbit is
    /// symmetric to `symmetry_tol` (`half_period` stays `None` otherwise); one more
    /// integration over T/2.
);

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton on a scalar problem u² = 2 (no integration): quadratic convergence, and the
    /// failure outcomes.
    #[test]
    fn damped_newton_on_a_scalar_root() {
        let s = ShootingSettings::default();
        let f = |u: &[f64]| {
            Ok((
                Linearized {
                    residual: vec![u[0] * u[0] - 2.0],
                    scale: vec![1.0],
                    jacobian: vec![2.0 * u[0]],
                },
                u[0],
            ))
        };
        let c = damped_newton(vec![1.0], &s, f).unwrap();
        // |u² − 2| < newton_tol = 1e-10 means |u − √2| < 1e-10 / (2√2).
        assert!((c.aux - 2f64.sqrt()).abs() < 4e-11);
        assert!(c.residual < 1e-10);
        assert!(c.iterations <= 6);
        // No real root: the line search gives up.
        let g = |u: &[f64]| {
            Ok((
                Linearized {
                    residual: vec![u[0] * u[0] + 1.0],
                    scale: vec![1.0],
                    jacobian: vec![2.0 * u[0]],
                },
                (),
            ))
        };
        assert!(matches!(
            damped_newton(vec![0.5], &s, g),
            Err(ShootingError::NewtonDiverged { .. })
        ));
        // Singular at the guess.
        assert!(matches!(
            damped_newton(vec![0.0], &s, g),
            Err(ShootingError::SingularJacobian { iteration: 0 })
        ));
    }
}
