//! The failures of shooting, as values: every way a periodic-orbit computation can go wrong is
//! a [`ShootingError`] variant carrying the numbers that locate it (iteration, residual, time,
//! setting). Nothing in this crate panics on a user's input, which it refuses with the
//! integrator's [`InvalidSetting`] and [`DimensionMismatch`].

use huntmap_ode::{DimensionMismatch, InvalidSetting, OdeError};
use thiserror::Error;

/// Why a periodic orbit could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShootingError {
    /// Newton's method stopped without reaching `newton_tol`: either `max_iter` iterations were
    /// used, or no damped step (down to `min_damping`) decreased the residual.
    #[error("Newton did not converge: scaled residual {residual:e} after {iterations} iterations")]
    NewtonDiverged {
        /// Iterations made (Jacobian evaluations after the first).
        iterations: usize,
        /// Scaled residual (max-norm, see [`crate::newton`]) at the last accepted iterate.
        residual: f64,
    },
    /// The trajectory did not come back to the section (as many times as asked) before
    /// `t_max`.
    #[error("no return to the section before t_max: integrated to t = {t}")]
    NoReturn {
        /// Time reached (= `t_max`).
        t: f64,
    },
    /// The Newton matrix is singular (or numerically so): its solution is not finite. Happens
    /// at a fold, or on a family of orbits (a conservative system) when the guess is not
    /// already a solution.
    #[error("singular Newton matrix at iteration {iteration}")]
    SingularJacobian {
        /// Iteration at which the linear solve failed.
        iteration: usize,
    },
    /// Newton converged, but to a point whose monodromy has no multiplier near 1: not a
    /// periodic orbit. Typically an equilibrium lying on the section (the return map of the
    /// spiral round it is linear, with the fixed point 0); the multipliers are then
    /// exp(λ T) of its eigenvalues λ.
    #[error(
        "Newton converged to a degenerate solution (an equilibrium on the section?): \
         no multiplier within {trivial_multiplier_error:e} of 1, period {period}"
    )]
    Degenerate {
        /// Distance from 1 of the multiplier closest to it.
        trivial_multiplier_error: f64,
        /// The return time found.
        period: f64,
    },
    /// Multiple shooting converged to a solution over whose period the state moves by less
    /// than Newton resolves: the trivial solution T → 0 of its equations (φ_0 is the
    /// identity), which Newton can slide onto from a guess near an equilibrium or on a slow
    /// drift, or an equilibrium. Its monodromy is ≈ I, so the trivial-multiplier test does
    /// not catch it; there is no periodic orbit near the guess.
    #[error(
        "multiple shooting converged to a point that does not move: period {period:e}, \
         motion {motion:e} (scaled; a collapsed period or an equilibrium), no periodic orbit \
         near the guess"
    )]
    Collapsed {
        /// The period Newton converged to.
        period: f64,
        /// T · max |f_i| / (1 + |x_i|) over the segment ends: how far the state moves.
        motion: f64,
    },
    /// A setting (or an argument such as a section index or a time) is out of range.
    #[error(transparent)]
    InvalidSetting(#[from] InvalidSetting),
    /// A state vector or matrix has the wrong length.
    #[error(transparent)]
    DimensionMismatch(#[from] DimensionMismatch),
    /// The eigenvalue solver did not converge on an n×n matrix (or it held non-finite
    /// entries).
    #[error("eigenvalue computation failed on a {n}×{n} matrix")]
    Eigenvalues {
        /// Matrix dimension.
        n: usize,
    },
    /// The integrator failed (step-size underflow, blow-up, step budget...).
    #[error("integration failed: {0}")]
    Integration(#[from] OdeError),
}

impl ShootingError {
    /// An integrator's refusal of a setting or a dimension as this crate's own
    /// [`ShootingError::InvalidSetting`] / [`ShootingError::DimensionMismatch`] (the user gave
    /// it to shooting); any other integrator error as [`ShootingError::Integration`].
    pub fn from_setting(e: OdeError) -> Self {
        match e {
            OdeError::InvalidSetting(e) => ShootingError::InvalidSetting(e),
            OdeError::DimensionMismatch(e) => ShootingError::DimensionMismatch(e),
            e => ShootingError::Integration(e),
        }
    }
}
