//! The instability speed as a function of a second parameter (`huntmap instability --axis`);
//! the suspension match over (K_px, K_py) is in `matching`.

use crate::instability::{instability, Instability, InstabilitySettings};
use huntmap_model::{Param, Params};
use rayon::prelude::*;
use serde::Serialize;

/// One point of an instability curve (JSON: `value`, the speeds, `error`).
#[derive(Clone, Debug, Serialize)]
pub struct CurvePoint {
    pub value: f64,
    /// What the instability search found there (all null where it failed).
    #[serde(flatten)]
    pub speeds: Speeds,
    /// Why the point could not be computed.
    pub error: Option<String>,
}

/// The speeds of an instability search, as its [`Instability`] has them [m/s].
#[derive(Clone, Debug, Default, Serialize)]
pub struct Speeds {
    pub v_instability: Option<f64>,
    pub instability_kind: Option<String>,
    pub v_symmetry_breaking: Option<f64>,
    pub v_nonlinear_critical: Option<f64>,
    pub v_linear: Option<f64>,
}

impl From<Instability> for Speeds {
    fn from(r: Instability) -> Self {
        Speeds {
            v_instability: r.v_instability,
            instability_kind: r.instability_kind,
            v_symmetry_breaking: r.v_symmetry_breaking,
            v_nonlinear_critical: r.v_nonlinear_critical,
            v_linear: Some(r.v_linear),
        }
    }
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
            let r = p
                .set(axis, value)
                .map_err(|e| e.to_string())
                .and_then(|()| instability(&p, s).map_err(|e| e.to_string()));
            match r {
                Ok(r) => CurvePoint {
                    value,
                    speeds: r.into(),
                    error: None,
                },
                Err(e) => CurvePoint {
                    value,
                    speeds: Speeds::default(),
                    error: Some(e),
                },
            }
        })
        .collect()
}
