//! The orbit check: simulations started on the unstable orbit itself, shrunk and grown about
//! the centre, which should fall on the two sides of the basin boundary.

use super::fate::{fate, Fate};
use super::separatrix::Separatrix;
use super::settings::DisturbanceSettings;
use crate::error::AnalysisError;
use huntmap_model::state::DIM;
use huntmap_model::Bogie;
use serde::Serialize;

/// Simulations started on the unstable orbit (its sigma_t point, scaled about the centre).
#[derive(Clone, Debug, Serialize)]
pub struct OrbitCheck {
    pub delta: f64,
    /// From (1 - delta)·x_orbit.
    pub inside: Fate,
    /// From (1 + delta)·x_orbit.
    pub outside: Fate,
}

/// The fates from the unstable orbit `sep` (its sigma_t point) scaled by 1 -/+
/// `s.orbit_check_delta`; `u` and `h` as for [`fate`].
pub fn orbit_check(
    bogie: &Bogie,
    sep: &Separatrix,
    u: f64,
    h: f64,
    s: &DisturbanceSettings,
) -> Result<OrbitCheck, AnalysisError> {
    let scaled = |k: f64| -> Result<Fate, AnalysisError> {
        let mut x0 = [0.0; DIM];
        for (o, v) in x0.iter_mut().zip(&sep.x0) {
            *o = k * v;
        }
        Ok(fate(bogie, &x0, u, h, s)?.0)
    };
    let inside = scaled(1.0 - s.orbit_check_delta)?;
    let outside = scaled(1.0 + s.orbit_check_delta)?;
    Ok(OrbitCheck {
        delta: s.orbit_check_delta,
        inside,
        outside,
    })
}
