//! Settings of pseudo-arclength continuation, with `Default` and `validate()` naming the field.

use crate::error::ContError;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContSettings {
    /// First step (scaled arclength).
    pub ds0: f64,
    /// Smallest step before giving up.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Most points on a branch.
    pub max_steps: usize,
    /// Newton converges when the scaled correction and the residual are below this.
    pub newton_tol: f64,
    /// Newton iterations per corrector.
    pub max_newton: usize,
    /// The branch stops when p leaves [p_min, p_max].
    pub p_min: f64,
    pub p_max: f64,
    /// Scale of p in the arclength (p / p_scale is continued).
    pub p_scale: f64,
    /// +1: start towards increasing p; -1: decreasing.
    pub direction: f64,
}

impl Default for ContSettings {
    fn default() -> Self {
        ContSettings {
            ds0: 0.01,
            ds_min: 1e-8,
            ds_max: 0.1,
            max_steps: 2000,
            newton_tol: 1e-10,
            max_newton: 10,
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            p_scale: 1.0,
            direction: 1.0,
        }
    }
}

impl ContSettings {
    pub fn validate(&self) -> Result<(), ContError> {
        let bad = |field, value, reason| {
            Err(ContError::InvalidSetting {
                field,
                value,
                reason,
            })
        };
        for (f, v) in [
            ("ds0", self.ds0),
            ("ds_min", self.ds_min),
            ("ds_max", self.ds_max),
            ("newton_tol", self.newton_tol),
            ("p_scale", self.p_scale),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(f, v, "must be a positive number");
            }
        }
        if self.ds_min > self.ds0 || self.ds0 > self.ds_max {
            return bad("ds0", self.ds0, "must lie in [ds_min, ds_max]");
        }
        if self.max_newton == 0 {
            return bad("max_newton", 0.0, "must be at least 1");
        }
        if self.p_min.is_nan() || self.p_max.is_nan() || self.p_min >= self.p_max {
            return bad("p_max", self.p_max, "must exceed p_min");
        }
        if self.direction != 1.0 && self.direction != -1.0 {
            return bad("direction", self.direction, "must be +1 or -1");
        }
        Ok(())
    }
}
