//! Dense output: the coefficients of the 7th-order interpolant of a step (3 more stages), or
//! of the cubic Hermite interpolant where the step does not need the 7th-order one, and their
//! evaluation at a fraction θ of the step.

use super::rk::stage;
use super::Dop853;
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

impl<F: VectorField> Dop853<F> {
    /// The dense output of the last accepted step at time t (7th order; cubic Hermite when
    /// `dense_output` is off and nothing else needed it). Extrapolates outside
    /// `t_prev()..t()`. Before any step it is the current state.
    ///
    /// # Panics
    /// If `out` is shorter than the dimension.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let out = &mut out[..self.n];
        if self.h_dense == 0.0 {
            out.copy_from_slice(&self.x);
        } else {
            dense_state(&self.cont, (t - self.t_old) / self.h_dense, out);
        }
    }

    /// One component of [`Dop853::interpolate`].
    pub fn interpolate_component(&self, t: f64, index: usize) -> f64 {
        if self.h_dense == 0.0 {
            self.x[index]
        } else {
            let c = &self.cont[index * tb::N_CONT..(index + 1) * tb::N_CONT];
            dense_value(c, (t - self.t_old) / self.h_dense)
        }
    }
    /// Dense-output coefficients of the step of size h held in `x_old`, `x_new`, `k`.
    pub(super) fn dense(&mut self, h: f64, full: bool) {
        dense_coeffs(
            &self.field,
            self.mode,
            self.t,
            h,
            &self.x_old,
            &self.x_new,
            &mut self.k,
            &mut self.y,
            &mut self.cont,
            full,
        );
        if full {
            self.tally.stats.rhs_evals += 3;
            self.tally.stats.dense += 1;
        }
    }
}
