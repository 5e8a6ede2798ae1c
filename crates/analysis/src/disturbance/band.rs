//! The band: the period-1 family of the design from the Hopf point at v_L down to its fold
//! (the nonlinear critical speed) and back up, where the centred state and hunting coexist.

use crate::branches::{bogie_surfaces, follow_from, Formulation};
use crate::error::AnalysisError;
use crate::switching::hopf_begin;
use huntmap_detect::orbits::OrbitPoint;
use huntmap_detect::Kind as SpecialKind;
use huntmap_model::{Param, Params};

/// The period-1 family at the design: the linear and nonlinear critical speeds and the branch
/// from the Hopf point down to the fold and back up.
#[derive(Clone, Debug)]
pub struct Band {
    pub v_linear: f64,
    /// The fold where the branch turns back (None: not reached in the range).
    pub v_fold: Option<f64>,
    /// The branch's points, from the Hopf point on.
    pub points: Vec<OrbitPoint>,
    /// Index of the fold in `points` (the lowest speed).
    fold_index: usize,
}

impl Band {
    /// The branch from the Hopf point down to the fold (the unstable orbits), fold included.
    pub fn lower(&self) -> &[OrbitPoint] {
        &self.points[..=self.fold_index]
    }
    /// The branch from the fold on (back up: the stable hunting).
    pub fn upper(&self) -> &[OrbitPoint] {
        &self.points[self.fold_index..]
    }
    /// The branch's lowest point (the fold, within one step).
    pub fn lowest(&self) -> &OrbitPoint {
        &self.points[self.fold_index]
    }
}

/// Largest |y_wi| of a point on the branch.
pub(super) fn point_amplitude(o: &OrbitPoint) -> f64 {
    o.max_abs.iter().fold(0.0, |m: f64, a| m.max(*a))
}

/// The period-1 family of the design: v_L, and the branch born there followed down to the
/// fold and back up to `v_top` (at least v_L + 5 m/s).
pub fn band(base: &Params, v_top: f64) -> Result<Band, AnalysisError> {
    base.validate()?;
    let v_linear = huntmap_model::linear::linear_critical_speed(base, 500.0)?.v_linear;
    let begin = hopf_begin(base, Param::v, v_linear, 2e-4)?;
    let top = v_top.max(v_linear + 5.0);
    let mut lowest = f64::INFINITY;
    let mut turned = false;
    let br = follow_from(
        base,
        Param::v,
        &begin,
        Formulation::Symmetric,
        1,
        -1.0,
        (5.0, top),
        bogie_surfaces(base.eta),
        Some(vec![SpecialKind::Fold]),
        crate::branches::STEPS,
        &mut |o, _| {
            if o.p < lowest {
                lowest = o.p;
            } else if o.p > lowest + 1e-3 && o.p < v_linear - 1.0 {
                turned = true;
            }
            // Back above v_L on the upper (hunting) part: enough.
            !(turned && o.p >= top - 1e-9)
        },
    )?;
    let fold_index = br
        .points
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.p.total_cmp(&b.1.p))
        .map(|(i, _)| i)
        .unwrap_or(0);
    // The located fold at the lowest speed, else the lowest point when the branch turned.
    let fold = br
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .map(|s| s.param)
        .fold(f64::INFINITY, f64::min);
    let v_fold = if fold.is_finite() && fold < v_linear - 1e-6 {
        Some(fold)
    } else if turned {
        Some(br.points[fold_index].p)
    } else {
        None
    };
    Ok(Band {
        v_linear,
        v_fold,
        points: br.points,
        fold_index,
    })
}

/// Linear interpolation between the two points of `pts` (consecutive) whose speeds bracket v.
pub(super) fn crossing<'a>(
    pts: &'a [OrbitPoint],
    v: f64,
    descending: bool,
) -> Option<(&'a OrbitPoint, &'a OrbitPoint, f64)> {
    let w = pts.windows(2).find(|w| {
        let (a, b) = (w[0].p, w[1].p);
        if descending {
            a >= v && b <= v && a > b
        } else {
            a <= v && b >= v && b > a
        }
    })?;
    let s = if w[1].p == w[0].p {
        0.0
    } else {
        (v - w[0].p) / (w[1].p - w[0].p)
    };
    Some((&w[0], &w[1], s))
}
