//! Dense output: the coefficients of the 7th-order interpolant of a step (3 more stages), or
//! of the cubic Hermite interpolant where the step does not need the 7th-order one, and their
//! evaluation at a fraction θ of the step; [`Dense`] holds them with the step they cover.

use super::rk::stage;
use super::state::State;
use super::stats::Stats;
use crate::tableau as tb;
use huntmap_system::{Mode, VectorField};

/// The dense-output coefficients of the step (t, x0) → (t + h, x1), stored 8 per component.
/// With `full`, the three extra stages are evaluated (7th order); otherwise the last four
/// coefficients are zero and the polynomial is the cubic Hermite interpolant.
#[allow(clippy::too_many_arguments)]
fn dense_coeffs<F: VectorField>(
    field: &F,
    mode: Mode,
    t: f64,
    h: f64,
    x0: &[f64],
    x1: &[f64],
    k: &mut [f64],
    y: &mut [f64],
    cont: &mut [f64],
    full: bool,
) {
    let n = x0.len();
    if full {
        stage(field, mode, t, h, 13, &tb::A13, x0, k, y);
        stage(field, mode, t, h, 14, &tb::A14, x0, k, y);
        stage(field, mode, t, h, 15, &tb::A15, x0, k, y);
    }
    for i in 0..n {
        let c = &mut cont[i * tb::N_CONT..(i + 1) * tb::N_CONT];
        let dx = x1[i] - x0[i];
        let bspl = h * k[i] - dx;
        c[0] = x0[i];
        c[1] = dx;
        c[2] = bspl;
        c[3] = dx - h * k[12 * n + i] - bspl;
        for (r, row) in tb::D.iter().enumerate() {
            c[4 + r] = if full {
                h * row.iter().map(|&(j, d)| d * k[j * n + i]).sum::<f64>()
            } else {
                0.0
            };
        }
    }
}

/// One component of the dense output at fraction θ of the step.
#[inline(always)]
pub(super) fn dense_value(c: &[f64], theta: f64) -> f64 {
    let th1 = 1.0 - theta;
    let conpar = c[4] + theta * (c[5] + th1 * (c[6] + theta * c[7]));
    c[0] + theta * (c[1] + th1 * (c[2] + theta * (c[3] + th1 * conpar)))
}

/// The dense output at fraction θ of the step, into `out`.
pub(super) fn dense_state(cont: &[f64], theta: f64, out: &mut [f64]) {
    for (o, c) in out.iter_mut().zip(cont.chunks_exact(tb::N_CONT)) {
        *o = dense_value(c, theta);
    }
}

/// The dense output of the last accepted step: its coefficients and the step they cover.
#[derive(Debug, Clone)]
pub(super) struct Dense {
    /// Dense-output coefficients, 8 per component.
    pub(super) cont: Vec<f64>,
    /// Start of the step the dense output covers.
    pub(super) t_old: f64,
    /// Signed size of the step the dense output covers (0: none yet).
    pub(super) h: f64,
}

impl Dense {
    /// Zero coefficients for dimension n, covering no step, at t0.
    #[inline]
    pub(super) fn new(n: usize, t0: f64) -> Self {
        Dense {
            cont: vec![0.0; tb::N_CONT * n],
            t_old: t0,
            h: 0.0,
        }
    }

    /// No step covered: at (t, x), the constant polynomial x.
    #[inline]
    pub(super) fn restart(&mut self, t: f64, x: &[f64]) {
        self.t_old = t;
        self.h = 0.0;
        for (i, c) in self.cont.chunks_exact_mut(tb::N_CONT).enumerate() {
            c.fill(0.0);
            c[0] = x[i];
        }
    }

    /// The dense output at time t (the current state `x` before any step). Extrapolates
    /// outside the step covered.
    #[inline]
    pub(super) fn interpolate(&self, x: &[f64], t: f64, out: &mut [f64]) {
        let out = &mut out[..x.len()];
        if self.h == 0.0 {
            out.copy_from_slice(x);
        } else {
            dense_state(&self.cont, (t - self.t_old) / self.h, out);
        }
    }

    /// One component of [`Dense::interpolate`].
    #[inline]
    pub(super) fn interpolate_component(&self, x: &[f64], t: f64, index: usize) -> f64 {
        if self.h == 0.0 {
            x[index]
        } else {
            let c = &self.cont[index * tb::N_CONT..(index + 1) * tb::N_CONT];
            dense_value(c, (t - self.t_old) / self.h)
        }
    }

    /// Dense-output coefficients of the trial step of size h held in `st` (`x_old`, `x_new`,
    /// `k`); with `full` the 7th-order ones (3 evaluations).
    #[inline]
    pub(super) fn compute<F: VectorField>(
        &mut self,
        field: &F,
        st: &mut State,
        h: f64,
        full: bool,
        stats: &mut Stats,
    ) {
        dense_coeffs(
            field,
            st.mode,
            st.t,
            h,
            &st.x_old,
            &st.x_new,
            &mut st.k,
            &mut st.y,
            &mut self.cont,
            full,
        );
        if full {
            stats.rhs_evals += 3;
            stats.dense += 1;
        }
    }
}
