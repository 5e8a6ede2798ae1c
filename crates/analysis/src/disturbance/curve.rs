//! A_min along the speed axis: one continuation of the period-1 family for the whole range (at
//! its top), then the speeds in parallel.

use super::band::{band, Band};
use super::family::Family;
use super::outcome::Disturbance;
use super::search::disturbance_at;
use super::settings::DisturbanceSettings;
use crate::error::AnalysisError;
use huntmap_model::Params;
use rayon::prelude::*;

/// What a curve of A_min computes.
#[derive(Clone, Debug)]
pub struct DisturbanceCurveRequest {
    /// The design (its speed is replaced by each of `speeds`).
    pub base: Params,
    pub family: Family,
    /// The speeds [m/s], in the order of the answers.
    pub speeds: Vec<f64>,
    /// The top of the speed range [m/s]: the period-1 family is continued up to it (at least
    /// to v_L + 5 m/s).
    pub v_top: f64,
    pub settings: DisturbanceSettings,
}

impl DisturbanceCurveRequest {
    /// The curve over `speeds` with the default settings, the family continued to the largest
    /// speed.
    pub fn new(base: Params, family: Family, speeds: Vec<f64>) -> Self {
        let v_top = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        DisturbanceCurveRequest {
            base,
            family,
            speeds,
            v_top,
            settings: DisturbanceSettings::default(),
        }
    }
}

/// The answers of a curve, one per speed of the request (a speed whose search failed keeps
/// its error), beside the band they share.
#[derive(Debug)]
pub struct DisturbanceCurve {
    pub band: Band,
    pub results: Vec<Result<Disturbance, AnalysisError>>,
}

/// A_min at every speed of `req`: the band once, the speeds in parallel (one speed a task).
pub fn disturbance_curve(req: &DisturbanceCurveRequest) -> Result<DisturbanceCurve, AnalysisError> {
    req.settings.validate()?;
    let b = band(&req.base, req.v_top)?;
    let results = req
        .speeds
        .par_iter()
        .with_max_len(1)
        .map(|&v| disturbance_at(&req.base, &b, v, &req.family, &req.settings))
        .collect();
    Ok(DisturbanceCurve { band: b, results })
}
