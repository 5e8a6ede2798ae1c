//! Tolerances and limits of shooting ([`ShootingSettings`]) and their validation: each setting
//! out of range is reported as [`ShootingError::InvalidSetting`] naming the field and its
//! value, e.g. `newton_tol = -1: must be positive and finite`.

use crate::ShootingError;
use huntmap_ode::settings::{
    at_least_one, positive_finite, positive_or_infinite, relative_tolerance,
};
use huntmap_ode::{InvalidSetting, Settings};

/// Tolerances and limits of [`crate::SingleShooting`] and [`crate::MultipleShooting`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingSettings {
    /// Relative tolerance of the integrator (applied to the state and to the fundamental
    /// matrix alike). Must be well below `newton_tol`: the return map is only as smooth as
    /// the integration.
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    pub atol: f64,
    /// Tolerance in t of the location of section crossings and switching surfaces, in seconds.
    pub event_tol: f64,
    /// Newton stops when the scaled residual max_i |r_i| / (1 + |u_i|) is below this.
    pub newton_tol: f64,
    /// Most Newton iterations (Jacobian evaluations after the one at the guess).
    pub max_iter: usize,
    /// Smallest fraction of the Newton step the backtracking line search tries before giving
    /// up with [`ShootingError::NewtonDiverged`].
    pub min_damping: f64,
    /// Longest time to wait for the n-th return to the section, in seconds; beyond it,
    /// [`ShootingError::NoReturn`].
    pub t_max: f64,
    /// Number of shooting segments per period m (1 = single shooting; used by
    /// [`crate::shoot`] to choose, and by [`crate::MultipleShooting`]).
    pub segments: usize,
    /// Step attempts allowed to the integrator per integration (one return, one segment).
    pub max_steps: u64,
    /// |x_i| above this (state components only) is a blow-up of the integration.
    pub blowup: f64,
    /// A converged solution whose monodromy has no multiplier within this distance of 1 is
    /// not a periodic orbit (typically an equilibrium on the section, where the return map of
    /// the linear spiral has the fixed point 0): [`ShootingError::Degenerate`]. Raise it for
    /// strongly unstable orbits, whose multiplier 1 is computed less accurately (its error
    /// grows like the largest multiplier times the integration tolerance).
    pub trivial_tol: f64,
    /// An orbit is called symmetric when max_i |x(T/2) − S x(0)|_i / (1 + |x(0)_i|) is below
    /// this (see [`crate::floquet::is_symmetric`]).
    pub symmetry_tol: f64,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        ShootingSettings {
            rtol: 1e-11,
            atol: 1e-12,
            event_tol: 1e-12,
            newton_tol: 1e-10,
            max_iter: 30,
            min_damping: 1.0 / 1024.0,
            t_max: 100.0,
            segments: 1,
            max_steps: 1_000_000,
            blowup: 1e6,
            trivial_tol: 1e-5,
            symmetry_tol: 1e-7,
        }
    }
}

impl ShootingSettings {
    /// Checks every field; the first one out of range is returned as
    /// [`ShootingError::InvalidSetting`] with its name and value.
    pub fn validate(&self) -> Result<(), ShootingError> {
        relative_tolerance(self.rtol)?;
        positive_finite("atol", self.atol)?;
        positive_finite("event_tol", self.event_tol)?;
        positive_finite("newton_tol", self.newton_tol)?;
        at_least_one("max_iter", self.max_iter as u64)?;
        if !(self.min_damping > 0.0 && self.min_damping <= 1.0) {
            return Err(
                InvalidSetting::new("min_damping", self.min_damping, "must lie in (0, 1]").into(),
            );
        }
        positive_finite("t_max", self.t_max)?;
        at_least_one("segments", self.segments as u64)?;
        at_least_one("max_steps", self.max_steps)?;
        positive_or_infinite("blowup", self.blowup)?;
        positive_or_infinite("trivial_tol", self.trivial_tol)?;
        positive_finite("symmetry_tol", self.symmetry_tol)?;
        Ok(())
    }

    /// The integrator settings for the variational system of a field of dimension `n`
    /// (blow-up checked on the n state components only).
    pub fn ode_settings(&self, n: usize) -> Settings {
        Settings {
            rtol: self.rtol,
            atol: self.atol,
            event_tol: self.event_tol,
            max_steps: self.max_steps,
            blowup: self.blowup,
            blowup_dim: n,
            // The monodromy block is controlled 10 times more loosely than the state: the step
            // sizes follow the state (the multipliers keep 1e-9 accuracy; the tests check
            // the trivial multiplier and closed-form monodromies).
            error_dim: n,
            tail_tol_factor: 10.0,
            ..Settings::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        ShootingSettings::default().validate().unwrap();
        ShootingSettings::default()
            .ode_settings(18)
            .validate()
            .unwrap();
    }

    #[test]
    fn message_names_field_and_value() {
        let s = ShootingSettings {
            newton_tol: -1.0,
            ..ShootingSettings::default()
        };
        let e = s.validate().unwrap_err();
        assert_eq!(
            e,
            ShootingError::InvalidSetting(InvalidSetting {
                field: "newton_tol",
                value: -1.0,
                reason: "must be positive and finite"
            })
        );
        assert_eq!(
            e.to_string(),
            "invalid setting newton_tol = -1: must be positive and finite"
        );
    }

    #[test]
    fn each_field_is_checked() {
        let d = ShootingSettings::default();
        let cases: [(ShootingSettings, &str); 13] = [
            (ShootingSettings { rtol: 0.0, ..d }, "rtol"),
            (ShootingSettings { rtol: 1e-17, ..d }, "rtol"),
            (
                ShootingSettings {
                    atol: f64::NAN,
                    ..d
                },
                "atol",
            ),
            (
                ShootingSettings {
                    event_tol: -1.0,
                    ..d
                },
                "event_tol",
            ),
            (
                ShootingSettings {
                    newton_tol: f64::INFINITY,
                    ..d
                },
                "newton_tol",
            ),
            (ShootingSettings { max_iter: 0, ..d }, "max_iter"),
            (
                ShootingSettings {
                    min_damping: 2.0,
                    ..d
                },
                "min_damping",
            ),
            (
                ShootingSettings {
                    t_max: f64::INFINITY,
                    ..d
                },
                "t_max",
            ),
            (ShootingSettings { segments: 0, ..d }, "segments"),
            (ShootingSettings { max_steps: 0, ..d }, "max_steps"),
            (ShootingSettings { blowup: 0.0, ..d }, "blowup"),
            (
                ShootingSettings {
                    trivial_tol: 0.0,
                    ..d
                },
                "trivial_tol",
            ),
            (
                ShootingSettings {
                    symmetry_tol: 0.0,
                    ..d
                },
                "symmetry_tol",
            ),
        ];
        for (s, name) in cases {
            match s.validate() {
                Err(ShootingError::InvalidSetting(InvalidSetting { field, .. })) => {
                    assert_eq!(field, name)
                }
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
