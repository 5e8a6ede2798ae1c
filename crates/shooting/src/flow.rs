//! The flow and its Jacobian: integrating the variational equations
//!
//! x' = f(x),  Φ' = J(x) Φ,  x(0) = x0,  Φ(0) = I,
//!
//! with the DOP853 stepper ([`huntmap_ode::Tangent::full`]) gives φ_t(x0) and the fundamental
//! matrix Φ(t) = ∂φ_t/∂x0, either over a fixed time t or up to the n-th crossing of a
//! Poincaré section. The stepper stops exactly on every switching surface of a
//! piecewise-smooth field and restarts there on the new piece; the field being continuous
//! across those surfaces, the saltation matrix is the identity, so Φ needs no jump and stays
//! exact (to the integration tolerance) across them.

use crate::{PoincareSection, ShootingError, ShootingSettings};
use huntmap_ode::settings::{at_least_one, finite_non_negative};
use huntmap_ode::{DimensionMismatch, Dop853, InvalidSetting, Stats, Tangent};
use huntmap_system::Linearize;

/// A point of the flow with its fundamental matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowPoint {
    /// φ_t(x0).
    pub x: Vec<f64>,
    /// The time t integrated over.
    pub t: f64,
    /// Φ(t) = ∂φ_t/∂x0, n×n row-major.
    pub fundamental: Vec<f64>,
    /// f(φ_t(x0)), on the piece the integration ended on (the field is continuous).
    pub field: Vec<f64>,
}

/// A reusable integrator of the flow and its variational equations (owns the stepper and its
/// buffers, so repeated shots do not re-allocate them).
#[derive(Debug, Clone)]
pub struct Flow<F: Linearize> {
    ode: Dop853<Tangent<F>>,
    n: usize,
    z0: Vec<f64>,
    t_max: f64,
}

impl<F: Linearize> Flow<F> {
    /// A flow integrator for `field` with the tolerances and limits of `settings`.
    pub fn new(field: F, settings: &ShootingSettings) -> Result<Self, ShootingError> {
        settings.validate()?;
        let n = field.dim();
        if n == 0 {
            return Err(
                InvalidSetting::new("dim", 0.0, "the field must have at least one state").into(),
            );
        }
        let tangent = Tangent::full(field);
        let z0 = tangent.initial_state(&vec![0.0; n])?;
        let ode = Dop853::new(tangent, 0.0, &z0, settings.t_max, settings.ode_settings(n))?;
        Ok(Flow {
            ode,
            n,
            z0,
            t_max: settings.t_max,
        })
    }

    /// State dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The field.
    pub fn field(&self) -> &F {
        self.ode.field().base()
    }

    /// The field, for changing parameters (every integration restarts from scratch).
    pub fn field_mut(&mut self) -> &mut F {
        self.ode.field_mut().base_mut()
    }

    /// Gives the field back.
    pub fn into_field(self) -> F {
        self.ode.into_field().into_base()
    }

    /// Longest return time waited for by [`Flow::to_section`].
    pub fn t_max(&self) -> f64 {
        self.t_max
    }

    /// Integrator work counters, cumulative.
    pub fn stats(&self) -> Stats {
        self.ode.stats()
    }

    fn start(&mut self, x0: &[f64], t_end: f64) -> Result<(), ShootingError> {
        DimensionMismatch::check(self.n, x0.len())?;
        self.z0[..self.n].copy_from_slice(x0);
        // [x0; I]: the identity block is never overwritten.
        self.ode.set_t_end(t_end)?;
        self.ode.reset(0.0, &self.z0)?;
        Ok(())
    }

    fn point(&self, t: f64) -> FlowPoint {
        let n = self.n;
        let z = self.ode.state();
        let x = z[..n].to_vec();
        let mut field = vec![0.0; n];
        self.ode
            .field()
            .base()
            .rhs(t, &x, self.ode.mode(), &mut field);
        FlowPoint {
            x,
            t,
            fundamental: z[n..].to_vec(),
            field,
        }
    }

    /// φ_t(x0) and Φ(t) over the fixed time t ≥ 0.
    pub fn flow(&mut self, x0: &[f64], t: f64) -> Result<FlowPoint, ShootingError> {
        finite_non_negative("t", t, "flow time must be finite and non-negative")?;
        self.start(x0, t)?;
        self.ode.set_sections(Vec::new())?;
        if t > 0.0 {
            self.ode.run_to_end()?;
        }
        Ok(self.point(t))
    }

    /// Integrates from x0 to the `n_returns`-th crossing of `section` (in its direction; x0
    /// itself, if on the section, does not count) within `t_max`. The end point is moved
    /// along the flow onto the plane (a correction of the order of `event_tol`·|f|), so that
    /// `x[index]` = value exactly.
    pub fn to_section(
        &mut self,
        x0: &[f64],
        section: &PoincareSection,
        n_returns: usize,
    ) -> Result<FlowPoint, ShootingError> {
        section.check(self.n)?;
        at_least_one("n_returns", n_returns as u64)?;
        self.start(x0, self.t_max)?;
        self.ode.set_sections(vec![section.terminal()])?;
        let mut t = 0.0;
        for _ in 0..n_returns {
            match self.ode.step_to_event(0)? {
                Some(te) => t = te,
                None => return Err(ShootingError::NoReturn { t: self.ode.t() }),
            }
        }
        let mut p = self.point(t);
        let k = section.index;
        let g = section.g(&p.x);
        let dt = g / p.field[k];
        if dt.is_finite() && dt.abs() <= 1e3 * self.ode.settings().event_tol {
            for (xi, fi) in p.x.iter_mut().zip(&p.field) {
                *xi -= fi * dt;
            }
            p.t -= dt;
        }
        p.x[k] = section.value;
        Ok(p)
    }
}
