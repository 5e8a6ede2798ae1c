//! The instability speed as a function of a second parameter (`huntmap instability --axis`);
//! the suspension match over (K_px, K_py) is in `matching`.

use crate::instability::{instability, InstabilitySettings};
use huntmap_model::{Param, Params};
use rayon::prelude::*;
use serde::Serialize;

/// One point of an instability curve.
#[derive(Clone, Debug, Serialize)]
pub struct CurvePoint {
    pub value: f64,
    pub v_instability: Option<f64>,
    pub instability_kind: Option<String>,
    pub v_symmetry_breaking: Option<f64>,
    pub v_nonlinear_critical: Option<f64>,
    pub v_linear: Option<f64>,
    /// Why the point could not be computed.
    pub error: Option<String>,
}

/// The instability analysis at each value of `axis` (in parallel; the order of `values` kept).
pub fn along(
    base: &Params,
    axis: Param,
    values: &[f64],
    s: &InstabilitySettings,
) -> Vec<CurvePoint> {
    values
        .par_iter()
        .map(|&value| {
            let mut p = base.clone();
            if let Err(e) = p.set(axis, value) {
                return CurvePoint {
                    value,
                    v_instability: None,
                    instability_kind: None,
                    v_symmetry_breaking: None,
                    v_nonlinear_critical: None,
                    v_linear: None,
                    error: Some(e.to_string()),
                };
            }
            match instability(&p, s) {
                Ok(r) => CurvePoint {
                    value,
                    v_instability: r.v_instability,
                    instability_kind: r.instability_kind,
                    v_symmetry_breaking: r.v_symmetry_breaking,
                    v_nonlinear_critical: r.v_nonlinear_critical,
                    v_linear: Some(r.v_linear),
                    error: None,
                },
                Err(e) => CurvePoint {
                    value,
                    v_instability: None,
                    instability_kind: None,
                    v_symmetry_breaking: None,
                    v_nonlinear_critical: None,
                    v_linear: None,
                    error: Some(e.to_string()),
                },
            }
        })
        .collect()
}
