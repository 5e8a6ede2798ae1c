//! The trajectories that show an answer: y_wi(t) from the two ends of the bracket and from the
//! unstable orbit shrunk and grown (the data of the CLI's `separatrix` picture).

use super::family::Family;
use super::outcome::Disturbance;
use super::settings::DEFAULT_ORBIT_CHECK_DELTA;
use crate::branches::at_speed;
use crate::error::AnalysisError;
use huntmap_model::state::{y_w, DIM};
use huntmap_model::{Bogie, Params};
use huntmap_scan::simulate::{simulate, Outcome, SimSettings};

/// y_wi [m] against t over `t_end` seconds (samples every `dt`) from each state: the
/// trajectories that show a bracket or the orbit check.
pub fn trajectories(
    base: &Params,
    v: f64,
    wheelset: usize,
    starts: &[[f64; DIM]],
    t_end: f64,
    dt: f64,
) -> Result<Vec<Vec<(f64, f64)>>, AnalysisError> {
    let bogie = Bogie::new(at_speed(base, v)?);
    let sim = SimSettings {
        transient: 0.0,
        record: t_end,
        lyapunov: false,
        sample_dt: dt,
        ..SimSettings::default()
    };
    starts
        .iter()
        .map(|x0| {
            let rec = match simulate(&bogie, x0, &sim)? {
                Outcome::Finished(r) => r,
                Outcome::Diverged { partial, .. } => partial,
            };
            Ok(rec
                .samples
                .iter()
                .map(|(t, x)| (*t, x[y_w(wheelset)]))
                .collect())
        })
        .collect()
}

impl Disturbance {
    /// The states at the bracket's ends (largest centred, smallest hunting amplitude).
    pub fn bracket_states(
        &self,
        base: &Params,
        family: &Family,
    ) -> Result<Option<[[f64; DIM]; 2]>, AnalysisError> {
        let (Some(lo), Some(hi)) = self.bracket else {
            return Ok(None);
        };
        let d = family.vector(&at_speed(base, self.v)?)?;
        Ok(Some([d.map(|c| c * lo), d.map(|c| c * hi)]))
    }
}

/// How long the basin pictures simulate [s] and their sampling step [s].
pub const PICTURE_T_END: f64 = 30.0;
pub const PICTURE_DT: f64 = 0.01;

/// y_w1(t) [m] on both sides of the basin boundary at the speed of an answer.
#[derive(Clone, Debug)]
pub struct BasinSides {
    /// From the bracket's ends: [centred (lo), hunting (hi)].
    pub bracket: [Vec<(f64, f64)>; 2],
    /// From the unstable orbit scaled by [1 - delta, 1 + delta].
    pub orbit: [Vec<(f64, f64)>; 2],
    /// The orbit check's delta (its default without the check).
    pub delta: f64,
}

/// The trajectories of [`BasinSides`] for the answer `r` of the design `base` along `family`
/// (None without a separatrix or a bracket): the same starts as the bracket and the orbit check.
pub fn basin_sides(
    base: &Params,
    family: &Family,
    r: &Disturbance,
) -> Result<Option<BasinSides>, AnalysisError> {
    let (Some(sep), Some(ends)) = (&r.separatrix, r.bracket_states(base, family)?) else {
        return Ok(None);
    };
    let delta = r
        .orbit_check
        .as_ref()
        .map_or(DEFAULT_ORBIT_CHECK_DELTA, |c| c.delta);
    let mut on = [[0.0; DIM]; 2];
    for (k, f) in [(0, 1.0 - delta), (1, 1.0 + delta)] {
        for (o, x) in on[k].iter_mut().zip(&sep.x0) {
            *o = f * x;
        }
    }
    let pair = |mut v: Vec<Vec<(f64, f64)>>| -> [Vec<(f64, f64)>; 2] {
        let b = v.pop().unwrap_or_default();
        let a = v.pop().unwrap_or_default();
        [a, b]
    };
    let bracket = pair(trajectories(
        base,
        r.v,
        0,
        &ends,
        PICTURE_T_END,
        PICTURE_DT,
    )?);
    let orbit = pair(trajectories(base, r.v, 0, &on, PICTURE_T_END, PICTURE_DT)?);
    Ok(Some(BasinSides {
        bracket,
        orbit,
        delta,
    }))
}
