//! Multiple shooting: the period split into m segments of equal duration T/m, with unknowns
//! U = (x_0, …, x_{m−1}, T) ∈ R^(nm+1) and equations
//!
//! φ_{T/m}(x_i) − x_{i+1} = 0,  i = 0, …, m−1 (x_m = x_0),   `x_0[k]` − c = 0,
//!
//! the last one the phase condition on the section x_k = c. The Newton matrix is the cyclic
//! block matrix with Φ_i = ∂φ_{T/m}/∂x at x_i on the diagonal, −I on the block
//! super-diagonal (wrapping round), the column f(φ_{T/m}(x_i))/m for T and e_kᵀ in the phase
//! row. Each segment's Φ_i grows like the m-th root of the monodromy M = Φ_{m−1}⋯Φ_0, which
//! is what makes strongly unstable orbits computable. It is solved by the damped Newton of
//! [`crate::newton`], each residual block scaled by 1 + |x_{i+1}|.
//!
//! The crossing direction of the section is not imposed (only the plane): start near the
//! crossing you want.

use crate::flow::{Flow, FlowPoint};
use crate::newton::{damped_newton, Linearized};
use crate::{PeriodicOrbit, PoincareSection, ShootingError, ShootingSettings};
use huntmap_ode::settings::positive_finite;
use huntmap_ode::DimensionMismatch;
use huntmap_system::{Linearize, Symmetric};

/// Multiple shooting with `settings.segments` segments per period (module docs).
#[derive(Debug, Clone)]
pub struct MultipleShooting<F: Linearize> {
    flow: Flow<F>,
    section: PoincareSection,
    settings: ShootingSettings,
}

/// c = a·b for n×n row-major matrices.
fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for l in 0..n {
            let ail = a[i * n + l];
            if ail != 0.0 {
                for j in 0..n {
                    c[i * n + j] += ail * b[l * n + j];
                }
            }
        }
    }
    c
}

impl<F: Linearize> MultipleShooting<F> {
    /// Multiple shooting for `field` with the phase condition on `section`.
    pub fn new(
        field: F,
        section: PoincareSection,
        settings: ShootingSettings,
    ) -> Result<Self, ShootingError> {
        let flow = Flow::new(field, &settings)?;
        section.check(flow.dim())?;
        Ok(MultipleShooting {
            flow,
            section,
            settings,
        })
    }

    /// Segments per period m.
    pub fn segments(&self) -> usize {
        self.settings.segments
    }

    /// The section of the phase condition.
    pub fn section(&self) -> &PoincareSection {
        &self.section
    }

    /// The flow integrator (for [`crate::floquet`]).
    pub fn flow_mut(&mut self) -> &mut Flow<F> {
        &mut self.flow
    }

    /// The field.
    pub fn field(&self) -> &F {
        self.flow.field()
    }

    /// The field, for changing parameters between solves.
    pub fn field_mut(&mut self) -> &mut F {
        self.flow.field_mut()
    }

    /// The orbit near `guess`: the guess is put on the section, integrated to its
    /// `n_returns`-th return for the initial period T₀, and the segment starts are taken
    /// along that trajectory at T₀ i/m. For an orbit so unstable that one period from the
    /// guess is already far off, give the segment points with
    /// [`MultipleShooting::solve_segments`].
    pub fn solve(
        &mut self,
        guess: &[f64],
        n_returns: usize,
    ) -> Result<PeriodicOrbit, ShootingError> {
        let x = self.section.put_on(guess, self.flow.dim())?;
        let t0 = self.flow.to_section(&x, &self.section, n_returns)?.t;
        let m = self.settings.segments;
        let mut points = Vec::with_capacity(m);
        points.push(x);
        for i in 1..m {
            let next = self.flow.flow(&points[i - 1], t0 / m as f64)?.x;
            points.push(next);
        }
        self.solve_segments(&points, t0, n_returns)
    }

    /// The orbit from m segment starts (`points`, x_0 near the section) and a period guess.
    /// `n_returns` is recorded in the result, not imposed.
    pub fn solve_segments(
        &mut self,
        points: &[Vec<f64>],
        period: f64,
        n_returns: usize,
    ) -> Result<PeriodicOrbit, ShootingError> {
        let n = self.flow.dim();
        let m = self.settings.segments;
        DimensionMismatch::check(m, points.len())?;
        for p in points {
            DimensionMismatch::check(n, p.len())?;
        }
        positive_finite("period", period)?;
        let big = n * m + 1;
        let mut u0: Vec<f64> = points.concat();
        u0.push(period);
        let section = self.section;
        let flow = &mut self.flow;
        let sol = damped_newton(u0, &self.settings, |u| {
            let t = u[n * m];
            positive_finite("period", t)?;
            let h = t / m as f64;
            let mut segs: Vec<FlowPoint> = Vec::with_capacity(m);
            for i in 0..m {
                segs.push(flow.flow(&u[i * n..(i + 1) * n], h)?);
            }
            let mut residual = vec![0.0; big];
            let mut scale = vec![1.0; big];
            let mut jac = vec![0.0; big * big];
            for (i, seg) in segs.iter().enumerate() {
                let next = ((i + 1) % m) * n;
                for r in 0..n {
                    let row = i * n + r;
                    residual[row] = seg.x[r] - u[next + r];
                    scale[row] = 1.0 + u[next + r].abs();
                    let jrow = &mut jac[row * big..(row + 1) * big];
                    jrow[i * n..(i + 1) * n].copy_from_slice(&seg.fundamental[r * n..(r + 1) * n]);
                    jrow[next + r] -= 1.0;
                    jrow[n * m] = seg.field[r] / m as f64;
                }
            }
            residual[n * m] = u[section.index] - section.value;
            scale[n * m] = 1.0 + section.value.abs();
            jac[n * m * big + section.index] = 1.0;
            Ok((
                Linearized {
                    residual,
                    scale,
                    jacobian: jac,
                },
                (u.to_vec(), segs),
            ))
        })?;
        let (u, segs) = sol.aux;
        let mut monodromy = segs[0].fundamental.clone();
        for seg in &segs[1..] {
            monodromy = matmul(&seg.fundamental, &monodromy, n);
        }
        let mut x0 = u[..n].to_vec();
        x0[section.index] = section.value;
        let orbit = PeriodicOrbit::from_monodromy(
            x0,
            u[n * m],
            n_returns,
            monodromy,
            sol.iterations,
            sol.residual,
        )?
        .check_trivial(self.settings.trivial_tol)?;
        // φ_0 is the identity, so T → 0 solves the segment equations for any x: a period
        // over which the state moves by less than Newton resolves is that trivial solution,
        // not an orbit (its monodromy ≈ I passes the trivial-multiplier test).
        let period = orbit.period;
        let speed = segs
            .iter()
            .flat_map(|s| s.x.iter().zip(&s.field))
            .map(|(x, f)| f.abs() / (1.0 + x.abs()))
            .fold(0.0, f64::max);
        let motion = period * speed;
        if motion.is_nan() || motion <= 10.0 * self.settings.newton_tol {
            return Err(ShootingError::Collapsed { period, motion });
        }
        Ok(orbit)
    }
}

solve_with_half_period!(
    MultipleShooting,
    /// [`MultipleShooting::solve`], then the half-period map when the orbit is symmetric to
    /// `symmetry_tol` (see [`crate::SingleShooting::solve_with_half_period`]).
);

#[cfg(test)]
mod tests {
    use super::matmul;
    use crate::{MultipleShooting, PoincareSection, ShootingError, ShootingSettings};
    /// x' = y, y' = -x (testkit's Harmonic).
    use huntmap_testkit::Harmonic as Rotation;

    #[test]
    fn a_collapsed_period_is_no_orbit() {
        let s = ShootingSettings {
            segments: 2,
            ..ShootingSettings::default()
        };
        let mut ms = MultipleShooting::new(Rotation, PoincareSection::rising(1, 0.0), s).unwrap();
        // Two equal segment starts and a period of 1e-13: every residual is already below
        // newton_tol, and the monodromy is I to rounding.
        let p = vec![-1.0, 0.0];
        match ms.solve_segments(&[p.clone(), p.clone()], 1e-13, 1) {
            Err(ShootingError::Collapsed { period, motion }) => {
                assert!(period < 1e-12 && motion < 1e-12, "{period} {motion}")
            }
            other => panic!("{other:?}"),
        }
        // The real orbit through the same point is found from a fair guess.
        let o = ms.solve(&p, 1).unwrap();
        assert!(
            (o.period - std::f64::consts::TAU).abs() < 1e-8,
            "{}",
            o.period
        );
    }

    #[test]
    fn matmul_order() {
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [0.0, 1.0, 1.0, 0.0];
        assert_eq!(matmul(&a, &b, 2), vec![2.0, 1.0, 4.0, 3.0]);
    }
}
