//! What a scan computes at each cell. The default objective, `classes`, is the paper's region
//! map: attractors by simulation along ramps (grid.rs). A scalar objective computes one number
//! per cell instead, through the same engine (lines in parallel, checkpointed, resumable,
//! shardable): `disturbance`, the smallest disturbance amplitude that starts hunting
//! (`[disturbance]` table), and `instability`, the instability speed of period-1 hunting by
//! the up-ramp rule (`[instability]` table); both are evaluated by the analysis layer, which
//! the scan crate does not depend on: the caller hands the engine a `grid::LineObjective`.

use serde::{Deserialize, Serialize};

/// The objective of a scan file (`objective = "classes"` or `"disturbance"`).
#[derive(Clone, Debug, PartialEq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    #[default]
    Classes,
    Disturbance(DisturbanceObjective),
    Instability(InstabilityObjective),
}

impl Objective {
    pub fn is_classes(&self) -> bool {
        *self == Objective::Classes
    }
    /// The name in scan files and meta.json.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::Classes => "classes",
            Objective::Disturbance(_) => "disturbance",
            Objective::Instability(_) => "instability",
        }
    }
}

/// The `[disturbance]` table: the family and the search's limits (the fields of `huntmap
/// disturbance`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DisturbanceObjective {
    /// leading, wheelsets, bogie, velocity, mode or direction.
    pub family: String,
    /// With family = "direction": the state vector ("y_w1=1,psi_w1=0.002").
    pub direction: Option<String>,
    pub rel_tol: f64,
    pub ratio: f64,
    pub max_simulations: usize,
    pub max_amplitude: Option<f64>,
    pub cap: f64,
}

/// The `[instability]` table: the speed window of `huntmap instability` (the up-ramp rule;
/// no family listing and no way down, which the objective does not need).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstabilityObjective {
    pub v_min: f64,
    pub v_max: f64,
}

/// The disturbance families a scan file may name.
pub const FAMILIES: [&str; 6] = [
    "leading",
    "wheelsets",
    "bogie",
    "velocity",
    "mode",
    "direction",
];

/// One cell of a scalar objective.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalarCell {
    /// The ramped parameter's value.
    pub value: f64,
    /// The objective's value (None where it does not exist: the status says why).
    pub result: Option<f64>,
    /// Why the value is what it is ("found", "none-below-fold", ...).
    pub status: String,
    /// The bracket of the value, where it was bracketed.
    pub lo: Option<f64>,
    pub hi: Option<f64>,
    /// Per wheelset, the class of the motion reached (hunting for a disturbance).
    pub classes: Vec<String>,
    /// The objective's reference value (for a disturbance, the unstable orbit's extent).
    pub reference: Option<f64>,
    /// Simulations spent.
    pub simulations: usize,
    /// Why the cell failed, if it did (a classified outcome, not a stop of the scan).
    pub error: Option<String>,
    /// Every speed the cell's study located, by name (objective = "instability": v_L, the
    /// nonlinear critical speed, the instability speed, ... with their kinds), so that a study
    /// that ranks the cells by another speed re-reads the grid instead of recomputing it.
    pub speeds: Vec<NamedSpeed>,
}

/// One named speed of a cell: its value (None where it does not exist) and its kind.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NamedSpeed {
    pub name: String,
    pub value: Option<f64>,
    pub kind: String,
}

impl ScalarCell {
    /// The speed named `name`, if the cell has it.
    pub fn speed(&self, name: &str) -> Option<&NamedSpeed> {
        self.speeds.iter().find(|s| s.name == name)
    }
}

impl ScalarCell {
    /// The cell at `value` whose computation failed with `error` (status "error").
    pub fn failed(value: f64, error: String) -> ScalarCell {
        ScalarCell {
            value,
            result: None,
            status: "error".into(),
            lo: None,
            hi: None,
            classes: vec![],
            reference: None,
            simulations: 0,
            error: Some(error),
            speeds: vec![],
        }
    }
}

/// A line of a scalar objective: its cells, and values of the line as a whole (for the
/// disturbance along v: the linear critical speed and the fold).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ScalarLine {
    pub cells: Vec<ScalarCell>,
    pub v_linear: Option<f64>,
    pub v_fold: Option<f64>,
}
