//! The parsed, checked scan: its axes, which one is ramped, and the settings of every table.

use crate::classify::ClassifySettings;
use crate::objective::Objective;
use crate::simulate::SimSettings;
use huntmap_model::state::DIM;
use huntmap_model::{Param, Params, Preset};
use serde::Serialize;

/// One axis of the plane: `points` values evenly spaced from `from` to `to`, both included, or
/// the increasing list `list` (a scan file's `values = [..]`; then `from`, `to` and `points`
/// are its first, last and count).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    pub param: Param,
    pub from: f64,
    pub to: f64,
    pub points: usize,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub list: Vec<f64>,
}

impl Axis {
    /// An evenly spaced axis.
    pub fn uniform(param: Param, from: f64, to: f64, points: usize) -> Axis {
        Axis {
            param,
            from,
            to,
            points,
            list: vec![],
        }
    }
    pub fn values(&self) -> Vec<f64> {
        if !self.list.is_empty() {
            return self.list.clone();
        }
        let n = self.points;
        (0..n)
            .map(|k| {
                if k + 1 == n {
                    self.to
                } else {
                    self.from + (self.to - self.from) * k as f64 / (n - 1) as f64
                }
            })
            .collect()
    }
    /// Distance between neighbouring values (the smallest, for a list).
    pub fn spacing(&self) -> f64 {
        if !self.list.is_empty() {
            return self
                .list
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min);
        }
        (self.to - self.from) / (self.points - 1) as f64
    }
}

/// Which axis is ramped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Which {
    X,
    Y,
}

/// A parsed, checked scan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScanSpec {
    pub name: String,
    pub description: String,
    pub preset: Preset,
    /// The base parameters: the preset with the `[params]` overrides.
    pub params: Params,
    pub x: Axis,
    pub y: Axis,
    /// The ramped axis; the other one numbers the lines.
    pub ramp: Which,
    /// Ramp from `from` to `to` (true) or back (false): the primary ramp, whose attractors
    /// make the map of the paper's convention.
    pub up: bool,
    /// Each line is also ramped back down, from the hunting state found at its top (only with
    /// `up`).
    pub both: bool,
    /// Extra initial states tried cold at every cell (`[[starts]]`).
    pub starts: Vec<[f64; DIM]>,
    /// Extra simulated time, in chunks of `sim.transient` (or 10 s), for a cell whose period
    /// detector has not converged [s].
    pub extend_cap: f64,
    /// Simulated time allowed for leaving an unstable centred equilibrium [s].
    pub centre_cap: f64,
    /// Transient at the first cell of a line (and after a diverged cell) [s].
    pub first_transient: f64,
    pub sim: SimSettings,
    pub cls: ClassifySettings,
    pub init: [f64; DIM],
    /// Mapped wheelsets, 0-based.
    pub wheelsets: Vec<usize>,
    /// Boundary tolerance along the ramped axis, in its units (0: no refinement).
    pub refine_tol: f64,
    /// Parameters outside their physical ranges allowed (`allow_unphysical = true`; not in the
    /// fingerprint when false, so older checkpoints stay valid).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_unphysical: bool,
    /// What each cell computes (`objective`; not in the fingerprint for the default
    /// `classes`, so older checkpoints stay valid).
    #[serde(skip_serializing_if = "Objective::is_classes")]
    pub objective: Objective,
}

impl ScanSpec {
    /// The ramped axis and the line axis.
    pub fn axes(&self) -> (&Axis, &Axis) {
        match self.ramp {
            Which::X => (&self.x, &self.y),
            Which::Y => (&self.y, &self.x),
        }
    }

    /// A 64-bit fingerprint of everything that determines the results (not the name or the
    /// description): a checkpoint is resumed only under the same fingerprint.
    pub fn fingerprint(&self) -> u64 {
        let mut s = self.clone();
        s.name.clear();
        s.description.clear();
        let text = serde_json::to_string(&s).unwrap_or_default();
        crate::checksum::fnv1a64(text.as_bytes())
    }
}
