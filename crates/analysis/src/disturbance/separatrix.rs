//! The separatrix at one speed: the unstable period-1 orbit between the fold and v_L, shot
//! from the band, with its extent along the disturbance and the size of the hunting beyond.

use super::band::{crossing, point_amplitude, Band};
use super::family::Family;
use crate::branches::{at_speed, start_orbit};
use crate::error::AnalysisError;
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Params};
use huntmap_scan::simulate::{simulate, Outcome, SimSettings};
use serde::Serialize;

/// The unstable period-1 orbit at one speed: the separatrix.
#[derive(Clone, Debug, Serialize)]
pub struct Separatrix {
    pub v: f64,
    pub period: f64,
    /// The orbit's point on sigma_t.
    pub x0: Vec<f64>,
    /// max over the orbit of the coefficient of d (the amplitude of the family that the
    /// orbit reaches) [unit of A].
    pub extent: f64,
    /// max |y_wi| over the orbit and the wheelsets (U) [m].
    pub amplitude: f64,
    /// max |y_wi| of the period-1 hunting at v on the branch beyond the fold (H) [m].
    pub hunting_amplitude: f64,
    /// Its unstable Floquet multiplier (largest modulus).
    pub multiplier: f64,
}

/// The unstable orbit at v (between the fold and v_L), shot from the branch, with its extent
/// along `family`.
pub fn separatrix(
    base: &Params,
    band: &Band,
    v: f64,
    family: &Family,
) -> Result<Separatrix, AnalysisError> {
    let fold = band
        .v_fold
        .ok_or("the branch from the Hopf point has no fold in range")?;
    if !(v > fold && v < band.v_linear) {
        return Err(format!(
            "v = {v} m/s lies outside the band ({fold:.4}, {:.4}) m/s",
            band.v_linear
        )
        .into());
    }
    let lower = band.lower();
    // The last descending crossing before the fold (the branch may first rise a little above
    // v_L through a small stable segment before it runs down).
    let guess: Vec<f64> = match lower
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].p >= v && w[1].p <= v && w[0].p > w[1].p)
        .last()
        .map(|(i, _)| i)
        .and_then(|i| crossing(&lower[i..], v, true))
    {
        Some((a, b, s)) => a.x.iter().zip(&b.x).map(|(p, q)| p + s * (q - p)).collect(),
        // Between the located fold and the branch's lowest point (within one step of the
        // fold): the lowest point, checked to shoot onto the unstable orbit below.
        None => band.lowest().x.clone(),
    };
    let params = at_speed(base, v)?;
    let bogie = Bogie::new(params.clone());
    let st = start_orbit(&bogie, &guess, v)?;
    let multiplier = st
        .orbit
        .multipliers
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if multiplier <= 1.0 {
        return Err(format!(
            "at v = {v} m/s, {:.2e} m/s above the fold, shooting found the stable orbit, not the unstable one",
            v - fold
        ).into());
    }
    // The orbit sampled over one period: its extent along d and its largest |y_wi|.
    let d = family.vector(&params)?;
    let dd: f64 = d.iter().map(|v| v * v).sum();
    let sim = SimSettings {
        transient: 0.0,
        record: st.orbit.period,
        lyapunov: false,
        sample_dt: st.orbit.period / 4000.0,
        ..SimSettings::default()
    };
    let mut x0 = [0.0; DIM];
    x0.copy_from_slice(&st.orbit.x0[..DIM]);
    let rec = match simulate(&bogie, &x0, &sim)? {
        Outcome::Finished(r) => r,
        Outcome::Diverged { reason, .. } => {
            return Err(format!("the unstable orbit at {v} m/s diverged: {reason}").into())
        }
    };
    let extent = rec
        .samples
        .iter()
        .map(|(_, x)| (x.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>() / dd).abs())
        .fold(0.0, f64::max);
    let amplitude = rec.max_abs_y.iter().fold(0.0, |m: f64, a| m.max(*a));
    let upper = band.upper();
    let hunting_amplitude = crossing(upper, v, false)
        .map(|(a, b, s)| point_amplitude(a) + s * (point_amplitude(b) - point_amplitude(a)))
        .unwrap_or(2.0 * amplitude);
    Ok(Separatrix {
        v,
        period: st.orbit.period,
        x0: st.orbit.x0.clone(),
        extent,
        amplitude,
        hunting_amplitude,
        multiplier,
    })
}
