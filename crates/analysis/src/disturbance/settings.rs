//! The search's limits and tolerances: their defaults and ranges, in one place (the CLI's
//! flags read the defaults from here), and the check that refuses a value by its field name.

use crate::error::InvalidSetting;
use serde::Serialize;

/// The family when none is named.
pub const DEFAULT_FAMILY: &str = "leading";
/// The bracket's relative width; allowed in [1e-6, 1].
pub const DEFAULT_REL_TOL: f64 = 0.01;
pub const REL_TOL_RANGE: (f64, f64) = (1e-6, 1.0);
/// The walk's ratio; allowed in (1.01, 10].
pub const DEFAULT_RATIO: f64 = 1.05;
pub const RATIO_RANGE: (f64, f64) = (1.01, 10.0);
/// Simulations per speed; allowed from 2 to 100 (no value makes a search run without end).
pub const DEFAULT_MAX_SIMULATIONS: usize = 40;
pub const MAX_SIMULATIONS_RANGE: (usize, usize) = (2, 100);
/// A chunk of a simulation [s]; allowed in [0.5, 100].
pub const DEFAULT_CHUNK: f64 = 5.0;
pub const CHUNK_RANGE: (f64, f64) = (0.5, 100.0);
/// The simulated time after which a motion is undecided [s]; allowed from 2 chunks to 1e4 s.
pub const DEFAULT_CAP: f64 = 300.0;
pub const MAX_CAP: f64 = 1e4;
/// The orbit check's scale of the unstable orbit, 1 -/+ delta; delta allowed in (0, 0.5).
pub const DEFAULT_ORBIT_CHECK_DELTA: f64 = 0.05;
pub const ORBIT_CHECK_DELTA_RANGE: (f64, f64) = (0.0, 0.5);
/// Integrator tolerances; rtol allowed in (1e-14, 1e-3), atol in (0, 1e-3).
pub const DEFAULT_RTOL: f64 = 1e-8;
pub const DEFAULT_ATOL: f64 = 1e-10;
pub const RTOL_RANGE: (f64, f64) = (1e-14, 1e-3);
pub const ATOL_RANGE: (f64, f64) = (0.0, 1e-3);

/// Limits and tolerances of the search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DisturbanceSettings {
    /// The bracket [lo, hi] is narrowed until hi/lo <= 1 + rel_tol.
    pub rel_tol: f64,
    /// Ratio of the walk that brackets the first hunting amplitude.
    pub ratio: f64,
    /// Simulations allowed for one speed (walk and bisection).
    pub max_simulations: usize,
    /// Largest amplitude tried (None: 3 eta for a displacement, else 4 times the separatrix'
    /// extent at the fold).
    pub max_amplitude: Option<f64>,
    /// Length of one chunk of a simulation [s].
    pub chunk: f64,
    /// Simulated time after which a motion is `undecided` [s].
    pub cap: f64,
    /// Also simulate from the unstable orbit shrunk and grown by `orbit_check_delta`.
    pub orbit_check: bool,
    pub orbit_check_delta: f64,
    /// Integrator tolerances.
    pub rtol: f64,
    pub atol: f64,
}

impl Default for DisturbanceSettings {
    fn default() -> Self {
        DisturbanceSettings {
            rel_tol: DEFAULT_REL_TOL,
            ratio: DEFAULT_RATIO,
            max_simulations: DEFAULT_MAX_SIMULATIONS,
            max_amplitude: None,
            chunk: DEFAULT_CHUNK,
            cap: DEFAULT_CAP,
            orbit_check: false,
            orbit_check_delta: DEFAULT_ORBIT_CHECK_DELTA,
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
        }
    }
}

impl DisturbanceSettings {
    /// Checks every field; the error names it (its field name) and its value.
    pub fn validate(&self) -> Result<(), InvalidSetting> {
        let bad = |field: &'static str, value: f64, reason: &'static str| {
            Err(InvalidSetting {
                field,
                value,
                reason,
            })
        };
        let (lo, hi) = REL_TOL_RANGE;
        if !(self.rel_tol.is_finite() && self.rel_tol >= lo && self.rel_tol <= hi) {
            return bad("rel_tol", self.rel_tol, "must lie in [1e-6, 1]");
        }
        let (lo, hi) = RATIO_RANGE;
        if !(self.ratio.is_finite() && self.ratio > lo && self.ratio <= hi) {
            return bad("ratio", self.ratio, "must lie in (1.01, 10]");
        }
        let (lo, hi) = MAX_SIMULATIONS_RANGE;
        if self.max_simulations < lo || self.max_simulations > hi {
            return bad(
                "max_simulations",
                self.max_simulations as f64,
                "must be between 2 and 100",
            );
        }
        if let Some(a) = self.max_amplitude {
            if !(a.is_finite() && a > 0.0) {
                return bad("max_amplitude", a, "must be a positive number");
            }
        }
        let (lo, hi) = CHUNK_RANGE;
        if !(self.chunk.is_finite() && self.chunk >= lo && self.chunk <= hi) {
            return bad("chunk", self.chunk, "must lie in [0.5, 100] s");
        }
        if !(self.cap.is_finite() && self.cap >= 2.0 * self.chunk && self.cap <= MAX_CAP) {
            return bad("cap", self.cap, "must lie in [2 chunks, 1e4] s");
        }
        let (lo, hi) = ORBIT_CHECK_DELTA_RANGE;
        if !(self.orbit_check_delta > lo && self.orbit_check_delta < hi) {
            return bad(
                "orbit_check_delta",
                self.orbit_check_delta,
                "must lie in (0, 0.5)",
            );
        }
        let (lo, hi) = RTOL_RANGE;
        if !(self.rtol > lo && self.rtol < hi) {
            return bad("rtol", self.rtol, "must lie in (1e-14, 1e-3)");
        }
        let (lo, hi) = ATOL_RANGE;
        if !(self.atol > lo && self.atol < hi) {
            return bad("atol", self.atol, "must lie in (0, 1e-3)");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_pass_and_a_refusal_names_its_field() {
        let s = DisturbanceSettings::default();
        assert_eq!(s.validate(), Ok(()));
        assert_eq!((s.rel_tol, s.max_simulations), (DEFAULT_REL_TOL, 40));
        let e = DisturbanceSettings {
            max_amplitude: Some(-1.0),
            ..s
        }
        .validate()
        .unwrap_err();
        assert_eq!((e.field, e.value), ("max_amplitude", -1.0));
        assert_eq!(
            e.to_string(),
            "max_amplitude = -1: must be a positive number"
        );
        assert_eq!(
            e.text(|f| format!("--{}", f.replace('_', "-"))),
            "--max-amplitude = -1: must be a positive number"
        );
    }
}
