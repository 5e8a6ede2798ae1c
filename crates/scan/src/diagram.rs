//! Brute-force bifurcation diagrams: the paper's ramp. The parameter steps from `from` to `to`
//! (or back down), the state at the end of each step starting the next, and the Poincaré
//! sections of every step are kept: sigma_t (ydot_t at y_t = 0, ydot_t > 0) and sigma_wi
//! (impact velocities), with the n-p-q class of each step.

use crate::classify::{classify, Attractor, ClassifySettings, Kind};
use crate::error::ScanError;
use crate::simulate::{simulate, Impact, Outcome, SimSettings};
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Param, Params};
use serde::Serialize;

/// Simulates from `x0` and classifies; when the attractor is neither periodic nor stationary
/// records once more from where the record ended, with the Lyapunov exponent to split the gray
/// class. Returns the attractor and the outcome of the last simulation.
pub fn attractor_at(
    bogie: &Bogie,
    x0: &[f64; DIM],
    sim: &SimSettings,
    cls: &ClassifySettings,
) -> Result<(Attractor, Outcome), ScanError> {
    attractor_split(bogie, x0, sim, cls, true)
}

/// `attractor_at`, with the exponent of the second record only where `split_gray` (without
/// it a gray attractor stays `unresolved`, and no exponent is computed unless `sim` asks).
/// The second record is taken whatever `sim.lyapunov` says, so that the periodic and
/// stationary classes do not depend on whether an exponent was asked for.
pub fn attractor_split(
    bogie: &Bogie,
    x0: &[f64; DIM],
    sim: &SimSettings,
    cls: &ClassifySettings,
    split_gray: bool,
) -> Result<(Attractor, Outcome), ScanError> {
    let out = simulate(bogie, x0, sim)?;
    let a = classify(&out, cls);
    if !matches!(
        a.kind,
        Kind::Unresolved | Kind::QuasiPeriodic | Kind::Chaotic
    ) {
        return Ok((a, out));
    }
    let Outcome::Finished(rec) = &out else {
        return Ok((a, out));
    };
    let again = SimSettings {
        transient: 0.0,
        lyapunov: sim.lyapunov || split_gray,
        ..sim.clone()
    };
    let out2 = simulate(bogie, &rec.final_state, &again)?;
    Ok((classify(&out2, cls), out2))
}

/// A ramp over one parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RampSpec {
    pub axis: Param,
    pub from: f64,
    pub to: f64,
    pub step: f64,
    /// Time discarded at the first value (from the initial state) [s].
    pub first_transient: f64,
    /// Section points kept per value: the last `keep` sigma_t crossings and the impacts since
    /// the first of them (0: all). Bounds the size of a diagram's files.
    pub keep: usize,
}

impl RampSpec {
    /// The values of the ramp, from `from` towards `to` (either order), `to` included.
    pub fn values(&self) -> Result<Vec<f64>, ScanError> {
        let bad = |field, value, reason| {
            Err(ScanError::InvalidSetting {
                field,
                value,
                reason,
            })
        };
        if !self.from.is_finite() {
            return bad("from", self.from, "must be a finite number");
        }
        if !self.to.is_finite() {
            return bad("to", self.to, "must be a finite number");
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return bad("step", self.step, "must be a positive number");
        }
        let n = ((self.to - self.from).abs() / self.step + 1e-9).floor() as usize;
        if n > 1_000_000 {
            return bad("step", self.step, "gives more than a million points");
        }
        self.axis.check(self.from)?;
        self.axis.check(self.to)?;
        let dir = if self.to >= self.from { 1.0 } else { -1.0 };
        let mut v: Vec<f64> = (0..=n)
            .map(|k| self.from + dir * self.step * k as f64)
            .collect();
        if (v[n] - self.to).abs() > 1e-9 * self.step {
            v.push(self.to);
        }
        Ok(v)
    }
}

/// One step of a ramp.
#[derive(Clone, Debug, Serialize)]
pub struct RampPoint {
    pub value: f64,
    pub attractor: Attractor,
    /// ydot_t at the recorded sigma_t points kept (see `RampSpec::keep`) [m/s].
    pub sigma_t: Vec<f64>,
    /// The impacts recorded since the first sigma_t point kept.
    pub impacts: Vec<Impact>,
}

/// Runs a ramp. `progress(done, total)` is called after each step. A diverged step restarts the
/// next one from the initial state.
pub fn ramp(
    base: &Params,
    spec: &RampSpec,
    x0: &[f64; DIM],
    sim: &SimSettings,
    cls: &ClassifySettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<RampPoint>, ScanError> {
    let values = spec.values()?;
    let mut bogie = Bogie::new(base.clone());
    let mut x = *x0;
    let mut out = Vec::with_capacity(values.len());
    for (k, &value) in values.iter().enumerate() {
        bogie.params.set(spec.axis, value)?;
        let s = if k == 0 {
            SimSettings {
                transient: spec.first_transient,
                ..sim.clone()
            }
        } else {
            sim.clone()
        };
        let (attractor, outcome) = attractor_at(&bogie, &x, &s, cls)?;
        let (sigma_t, impacts) = match &outcome {
            Outcome::Finished(rec) => {
                x = rec.final_state;
                let skip = if spec.keep == 0 {
                    0
                } else {
                    rec.sigma_t.len().saturating_sub(spec.keep)
                };
                let t_from = if skip == 0 {
                    f64::NEG_INFINITY
                } else {
                    rec.sigma_t[skip].t
                };
                (
                    rec.sigma_t[skip..]
                        .iter()
                        .map(|p| p.x[huntmap_model::state::VY_T])
                        .collect(),
                    rec.impacts
                        .iter()
                        .filter(|m| m.t >= t_from)
                        .copied()
                        .collect(),
                )
            }
            Outcome::Diverged { .. } => {
                x = *x0;
                (vec![], vec![])
            }
        };
        out.push(RampPoint {
            value,
            attractor,
            sigma_t,
            impacts,
        });
        progress(k + 1, values.len());
    }
    Ok(out)
}
