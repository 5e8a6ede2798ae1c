//! The instability speed as a function of a second parameter (issue: "instability speed along
//! an axis"), and the paper's section-4 suspension matching automated: the instability-speed
//! surface over a box of (K_px, K_py), refined around its maximum.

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
                    error: Some(e),
                },
            }
        })
        .collect()
}

/// One evaluated point of the matching surface.
#[derive(Clone, Debug, Serialize)]
pub struct MatchPoint {
    pub k_px: f64,
    pub k_py: f64,
    /// The instability speed for each wheel state (new, worn, ...), None where not found.
    pub v_instability: Vec<Option<f64>>,
    /// The objective: the smallest of them (the design must hold for every wheel state).
    pub objective: Option<f64>,
}

/// The matching result.
#[derive(Clone, Debug, Serialize)]
pub struct Match {
    pub points: Vec<MatchPoint>,
    pub best: Option<MatchPoint>,
    /// The (K_px, K_py) ranges of the evaluated points within 1 m/s of the best objective.
    pub k_px_range: Option<(f64, f64)>,
    pub k_py_range: Option<(f64, f64)>,
    /// Runs of the instability analysis.
    pub runs: usize,
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![0.5 * (lo + hi)];
    }
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn evaluate(states: &[Params], pts: &[(f64, f64)], s: &InstabilitySettings) -> Vec<MatchPoint> {
    pts.par_iter()
        .map(|&(kx, ky)| {
            let v: Vec<Option<f64>> = states
                .iter()
                .map(|base| {
                    let mut p = base.clone();
                    p.set(Param::K_px, kx).ok()?;
                    p.set(Param::K_py, ky).ok()?;
                    instability(&p, s).ok()?.v_instability
                })
                .collect();
            let objective = if v.iter().all(|x| x.is_some()) {
                v.iter().flatten().copied().reduce(f64::min)
            } else {
                None
            };
            MatchPoint {
                k_px: kx,
                k_py: ky,
                v_instability: v,
                objective,
            }
        })
        .collect()
}

/// Maximises the instability speed of period-1 hunting (the smallest over `states`) over the box
/// [kpx] × [kpy]: an n×n grid, then `rounds` of an n×n grid over the cell box around the best.
pub fn suspension_match(
    states: &[Params],
    kpx: (f64, f64),
    kpy: (f64, f64),
    n: usize,
    rounds: usize,
    s: &InstabilitySettings,
) -> Match {
    let mut points: Vec<MatchPoint> = vec![];
    let (mut bx, mut by) = (kpx, kpy);
    for round in 0..=rounds {
        let gx = grid(bx.0, bx.1, n);
        let gy = grid(by.0, by.1, n);
        let pts: Vec<(f64, f64)> = gy
            .iter()
            .flat_map(|&y| gx.iter().map(move |&x| (x, y)))
            .filter(|(x, y)| !points.iter().any(|p| p.k_px == *x && p.k_py == *y))
            .collect();
        points.extend(evaluate(states, &pts, s));
        let Some(best) = points
            .iter()
            .filter(|p| p.objective.is_some())
            .max_by(|a, b| {
                a.objective
                    .unwrap_or(f64::NEG_INFINITY)
                    .total_cmp(&b.objective.unwrap_or(f64::NEG_INFINITY))
            })
            .cloned()
        else {
            break;
        };
        if round == rounds {
            break;
        }
        // Zoom on the cells around the best point.
        let (dx, dy) = (
            (bx.1 - bx.0) / (n.max(2) - 1) as f64,
            (by.1 - by.0) / (n.max(2) - 1) as f64,
        );
        bx = ((best.k_px - dx).max(kpx.0), (best.k_px + dx).min(kpx.1));
        by = ((best.k_py - dy).max(kpy.0), (best.k_py + dy).min(kpy.1));
    }
    let best = points
        .iter()
        .filter(|p| p.objective.is_some())
        .max_by(|a, b| {
            a.objective
                .unwrap_or(f64::NEG_INFINITY)
                .total_cmp(&b.objective.unwrap_or(f64::NEG_INFINITY))
        })
        .cloned();
    let near: Vec<&MatchPoint> = match &best {
        Some(b) => points
            .iter()
            .filter(|p| {
                p.objective
                    .is_some_and(|o| o >= b.objective.unwrap_or(f64::INFINITY) - 1.0)
            })
            .collect(),
        None => vec![],
    };
    let range = |f: &dyn Fn(&MatchPoint) -> f64| -> Option<(f64, f64)> {
        if near.is_empty() {
            None
        } else {
            Some((
                near.iter().map(|p| f(p)).fold(f64::INFINITY, f64::min),
                near.iter().map(|p| f(p)).fold(f64::NEG_INFINITY, f64::max),
            ))
        }
    };
    let runs = points.len() * states.len();
    Match {
        k_px_range: range(&|p| p.k_px),
        k_py_range: range(&|p| p.k_py),
        best,
        points,
        runs,
    }
}
