//! Tolerances and limits of the integrator ([`Settings`]) and their validation: each setting
//! out of range is reported as [`OdeError::InvalidSetting`] naming the field and its value; the
//! checks that shooting's settings share with these are public.

use crate::{InvalidSetting, OdeError};

/// Tolerances and limits of [`crate::Dop853`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance of the local error (per component, scaled by max(|x_old|, |x_new|)).
    pub rtol: f64,
    /// Absolute tolerance of the local error.
    pub atol: f64,
    /// First step size; 0 = automatic (Hairer's `hinit`). With `fixed_step` it is *the* step.
    pub h_init: f64,
    /// Largest step size (may be infinite).
    pub h_max: f64,
    /// Smallest step size the controller may ask for before giving up with
    /// [`OdeError::StepSizeUnderflow`]. Steps clipped to `t_end` or to an event may be smaller.
    pub h_min: f64,
    /// Step attempts (accepted + rejected) allowed between `new`/`reset`/`set_t_end` calls.
    pub max_steps: u64,
    /// Tolerance in t of event and switch location.
    pub event_tol: f64,
    /// |x_i| above this (or non-finite) is a blow-up.
    pub blowup: f64,
    /// Only components `0..blowup_dim` are compared with `blowup` (0 = all). Non-finite values
    /// are caught in every component. Useful for [`crate::Tangent`], whose tangent block may
    /// legitimately grow large: set it to the base dimension.
    pub blowup_dim: usize,
    /// Switching functions read only `x[..switch_dim]` (0 = all components; values above the
    /// dimension mean all). The switch tests then interpolate only these components of the
    /// dense output, and every call of [`huntmap_system::VectorField::switch_fn`] made by the
    /// stepper gets the slice `x[..switch_dim]`: a switching function that reads beyond it
    /// panics. For [`crate::Tangent`] states set it to the base dimension n (the tangent block
    /// is never read by the switching functions, and is most of the state).
    pub switch_dim: usize,
    /// Components from `error_dim` on (0 = none) have their local error controlled with the
    /// tolerances multiplied by `tail_tol_factor`. For [`crate::Tangent`] states set it to the
    /// base dimension n: the tangent block (n² of the n + n² components, integrated by the same
    /// method on the same steps) then gets a looser tolerance and shrinks the steps less,
    /// while it is still controlled where the state alone says nothing (a state at the noise
    /// level, e.g. an orbit shrinking onto an equilibrium).
    pub error_dim: usize,
    /// See `error_dim` (>= 1; infinite: the tail is not controlled at all).
    pub tail_tol_factor: f64,
    /// Take steps of exactly `h_init` without error control (convergence studies).
    pub fixed_step: bool,
    /// Compute the 7th-order dense output on every step (3 extra evaluations per step). When
    /// false (the default), it is computed only on the steps whose sections or switching
    /// surfaces need it (a cubic Hermite screen of their functions comes near zero); on the
    /// other steps [`crate::Dop853::interpolate`] gives the cubic Hermite interpolant (4th
    /// order). Set it for output at arbitrary times.
    pub dense_output: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rtol: 1e-8,
            atol: 1e-10,
            h_init: 0.0,
            h_max: f64::INFINITY,
            h_min: 1e-14,
            max_steps: 1_000_000,
            event_tol: 1e-12,
            blowup: 1e6,
            blowup_dim: 0,
            switch_dim: 0,
            error_dim: 0,
            tail_tol_factor: 1.0,
            fixed_step: false,
            dense_output: false,
        }
    }
}

fn invalid(field: &'static str, value: f64, reason: &'static str) -> OdeError {
    InvalidSetting::new(field, value, reason).into()
}

/// Refuses `value` for `field` unless it is positive and finite.
pub fn positive_finite(field: &'static str, value: f64) -> Result<(), InvalidSetting> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(InvalidSetting::new(
            field,
            value,
            "must be positive and finite",
        ))
    }
}

/// Refuses `value` for `field` unless it is positive (infinity allowed: no limit).
pub fn positive_or_infinite(field: &'static str, value: f64) -> Result<(), InvalidSetting> {
    if value.is_nan() || value <= 0.0 {
        Err(InvalidSetting::new(
            field,
            value,
            "must be positive (may be infinite)",
        ))
    } else {
        Ok(())
    }
}

/// Refuses `value` for `field`, saying it `reason`, unless it is finite and non-negative.
pub fn finite_non_negative(
    field: &'static str,
    value: f64,
    reason: &'static str,
) -> Result<(), InvalidSetting> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(InvalidSetting::new(field, value, reason))
    }
}

/// Refuses a count of 0 for `field`.
pub fn at_least_one(field: &'static str, count: u64) -> Result<(), InvalidSetting> {
    if count == 0 {
        Err(InvalidSetting::new(field, 0.0, "must be at least 1"))
    } else {
        Ok(())
    }
}

/// Refuses a relative tolerance `rtol` that is not positive and finite, or below what double
/// precision resolves (1e-15).
pub fn relative_tolerance(rtol: f64) -> Result<(), InvalidSetting> {
    positive_finite("rtol", rtol)?;
    if rtol < 1e-15 {
        return Err(InvalidSetting::new(
            "rtol",
            rtol,
            "must be at least 1e-15 (double precision)",
        ));
    }
    Ok(())
}

impl Settings {
    /// Settings with the given tolerances and the defaults otherwise.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Settings {
            rtol,
            atol,
            ..Settings::default()
        }
    }

    /// Fixed steps of size `h`, no error control.
    pub fn fixed(h: f64) -> Self {
        Settings {
            h_init: h,
            fixed_step: true,
            ..Settings::default()
        }
    }

    /// Checks every field; the first one out of range is returned as
    /// [`OdeError::InvalidSetting`], e.g. `rtol = -1: must be positive and finite`.
    pub fn validate(&self) -> Result<(), OdeError> {
        relative_tolerance(self.rtol)?;
        positive_finite("atol", self.atol)?;
        finite_non_negative(
            "h_init",
            self.h_init,
            "must be finite and non-negative (0 = automatic)",
        )?;
        if self.fixed_step && self.h_init <= 0.0 {
            return Err(invalid(
                "h_init",
                self.h_init,
                "must be positive when fixed_step is set",
            ));
        }
        positive_or_infinite("h_max", self.h_max)?;
        finite_non_negative("h_min", self.h_min, "must be finite and non-negative")?;
        if self.h_min > self.h_max {
            return Err(invalid("h_min", self.h_min, "must not exceed h_max"));
        }
        at_least_one("max_steps", self.max_steps)?;
        positive_finite("event_tol", self.event_tol)?;
        positive_or_infinite("blowup", self.blowup)?;
        if self.tail_tol_factor.is_nan() || self.tail_tol_factor < 1.0 {
            return Err(invalid(
                "tail_tol_factor",
                self.tail_tol_factor,
                "must be at least 1 (may be infinite)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        Settings::default().validate().unwrap();
        Settings::fixed(0.1).validate().unwrap();
    }

    #[test]
    fn message_names_field_and_value() {
        let s = Settings {
            rtol: -1.0,
            ..Settings::default()
        };
        let e = s.validate().unwrap_err();
        assert_eq!(
            e,
            OdeError::InvalidSetting(InvalidSetting {
                field: "rtol",
                value: -1.0,
                reason: "must be positive and finite"
            })
        );
        assert_eq!(
            e.to_string(),
            "invalid setting rtol = -1: must be positive and finite"
        );
    }

    #[test]
    fn each_field_is_checked() {
        let d = Settings::default();
        let cases: [(Settings, &str); 10] = [
            (Settings { atol: 0.0, ..d }, "atol"),
            (
                Settings {
                    rtol: f64::NAN,
                    ..d
                },
                "rtol",
            ),
            (Settings { rtol: 1e-17, ..d }, "rtol"),
            (Settings { h_init: -1.0, ..d }, "h_init"),
            (
                Settings {
                    fixed_step: true,
                    ..d
                },
                "h_init",
            ),
            (Settings { h_max: 0.0, ..d }, "h_max"),
            (
                Settings {
                    h_min: 1.0,
                    h_max: 0.5,
                    ..d
                },
                "h_min",
            ),
            (Settings { max_steps: 0, ..d }, "max_steps"),
            (
                Settings {
                    event_tol: f64::INFINITY,
                    ..d
                },
                "event_tol",
            ),
            (
                Settings {
                    blowup: f64::NAN,
                    ..d
                },
                "blowup",
            ),
        ];
        for (s, name) in cases {
            match s.validate() {
                Err(OdeError::InvalidSetting(InvalidSetting { field, .. })) => {
                    assert_eq!(field, name)
                }
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
