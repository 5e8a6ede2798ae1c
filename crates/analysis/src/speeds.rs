//! The speeds a designer signs a bogie off against, for one design and wheel state, in one
//! place: the linear critical speed v_L (the Hopf point of the centred state), the nonlinear
//! critical speed v_nc (the lowest speed at which stable hunting exists: below it every
//! disturbance dies out) and the paper's instability speed of period-1 hunting, each with its
//! kind. The suspension match ranks designs by any of them (or their worst case), and a scan
//! with objective = "instability" stores all of them per cell ([`scan_line`]).

use crate::error::AnalysisError;
use crate::instability::{instability, Instability, InstabilitySettings};
use huntmap_model::Params;
use huntmap_scan::objective::NamedSpeed;
use serde::{Deserialize, Serialize};

/// A speed of a design.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Speed {
    /// v_L: the centred state loses stability (hunting starts by itself).
    LinearCritical,
    /// v_nc: the lowest speed at which a stable hunting motion exists (True's definition; a
    /// large enough disturbance starts hunting from here).
    NonlinearCritical,
    /// The paper's instability speed of period-1 hunting (where the up ramp from the onset
    /// leaves period 1).
    Instability,
}

impl Speed {
    pub const ALL: [Speed; 3] = [
        Speed::LinearCritical,
        Speed::NonlinearCritical,
        Speed::Instability,
    ];

    /// The name on the command line, in scan files and in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Speed::LinearCritical => "linear-critical",
            Speed::NonlinearCritical => "nonlinear-critical",
            Speed::Instability => "instability",
        }
    }

    /// The symbol in tables and on pictures.
    pub fn symbol(self) -> &'static str {
        match self {
            Speed::LinearCritical => "v_L",
            Speed::NonlinearCritical => "v_nc",
            Speed::Instability => "v_instability",
        }
    }

    /// What the speed means, in a few words (for reports).
    pub fn meaning(self) -> &'static str {
        match self {
            Speed::LinearCritical => "linear critical speed (the centred state loses stability)",
            Speed::NonlinearCritical => {
                "nonlinear critical speed (the lowest speed with stable hunting)"
            }
            Speed::Instability => "instability speed of period-1 hunting (the paper's)",
        }
    }

    pub fn parse(s: &str) -> Option<Speed> {
        Speed::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// One wheel state's speeds of a design, with their kinds (None where the speed does not
/// exist or its computation failed: `error` says why).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StateSpeeds {
    pub v_linear: Option<f64>,
    pub v_nonlinear_critical: Option<f64>,
    pub nonlinear_critical_kind: String,
    pub v_instability: Option<f64>,
    pub instability_kind: String,
    pub error: Option<String>,
}

impl StateSpeeds {
    /// The speeds of an instability search (with its way down and family search).
    pub fn of(r: &Instability) -> StateSpeeds {
        StateSpeeds {
            v_linear: r.v_linear.is_finite().then_some(r.v_linear),
            v_nonlinear_critical: r.v_nonlinear_critical,
            nonlinear_critical_kind: r
                .nonlinear_critical_kind
                .map(|k| {
                    serde_json::to_value(k)
                        .ok()
                        .and_then(|v| v.as_str().map(String::from))
                        .unwrap_or_default()
                })
                .unwrap_or_default(),
            v_instability: r.v_instability,
            instability_kind: r.instability_kind.clone().unwrap_or_default(),
            error: None,
        }
    }

    /// A state whose computation failed.
    pub fn failed(error: String) -> StateSpeeds {
        StateSpeeds {
            error: Some(error),
            ..StateSpeeds::default()
        }
    }

    pub fn get(&self, s: Speed) -> Option<f64> {
        match s {
            Speed::LinearCritical => self.v_linear,
            Speed::NonlinearCritical => self.v_nonlinear_critical,
            Speed::Instability => self.v_instability,
        }
    }

    /// The kind of a speed ("hopf" for v_L).
    pub fn kind(&self, s: Speed) -> &str {
        match s {
            Speed::LinearCritical => "hopf",
            Speed::NonlinearCritical => &self.nonlinear_critical_kind,
            Speed::Instability => &self.instability_kind,
        }
    }

    /// As a scan cell stores them.
    pub fn named(&self) -> Vec<NamedSpeed> {
        Speed::ALL
            .iter()
            .map(|&s| NamedSpeed {
                name: s.name().into(),
                value: self.get(s),
                kind: self.kind(s).into(),
            })
            .collect()
    }

    /// Back from a scan cell's speeds (a missing one is None).
    pub fn from_named(named: &[NamedSpeed], error: Option<String>) -> StateSpeeds {
        let find = |s: Speed| named.iter().find(|n| n.name == s.name());
        StateSpeeds {
            v_linear: find(Speed::LinearCritical).and_then(|n| n.value),
            v_nonlinear_critical: find(Speed::NonlinearCritical).and_then(|n| n.value),
            nonlinear_critical_kind: find(Speed::NonlinearCritical)
                .map_or(String::new(), |n| n.kind.clone()),
            v_instability: find(Speed::Instability).and_then(|n| n.value),
            instability_kind: find(Speed::Instability).map_or(String::new(), |n| n.kind.clone()),
            error,
        }
    }
}

/// The settings of a design's speeds: the up-ramp rule with the way down and the family search
/// (v_nc needs every family), in the window [v_min, v_max].
pub fn objective_settings(v_min: f64, v_max: f64) -> InstabilitySettings {
    InstabilitySettings {
        v_min,
        v_max,
        v_start: None,
        families: true,
        down: true,
    }
}

/// Every speed of one design and wheel state (the window of `huntmap instability`).
pub fn design_speeds(p: &Params) -> Result<StateSpeeds, AnalysisError> {
    let d = InstabilitySettings::default();
    Ok(StateSpeeds::of(&instability(
        p,
        &objective_settings(d.v_min, d.v_max),
    )?))
}

/// One line of a scan with objective = "instability": every speed of the design at every cell
/// (result: v_instability by the up-ramp rule; status: its kind; classes: the onset's;
/// reference: v_L; lo: the onset speed; speeds: v_L, v_nc and v_instability with their kinds).
/// A cell whose computation fails keeps the error as its status.
pub fn scan_line(
    job: &huntmap_scan::grid::ObjectiveLine,
) -> Result<huntmap_scan::objective::ScalarLine, huntmap_scan::ScanError> {
    use huntmap_scan::objective::{Objective, ScalarCell, ScalarLine};
    let Objective::Instability(o) = &job.spec.objective else {
        return Err(job.wrong_objective("instability"));
    };
    let s = objective_settings(o.v_min, o.v_max);
    let mut line = ScalarLine::default();
    for &value in job.values {
        let p = huntmap_scan::cell::params_at(job.spec, job.line_value, value)?;
        let cell = match instability(&p, &s) {
            Ok(r) => ScalarCell {
                value,
                result: r.v_instability,
                status: r.instability_kind.clone().unwrap_or_default(),
                lo: r.v_onset,
                hi: None,
                classes: r.onset_class.clone(),
                reference: r.v_linear.is_finite().then_some(r.v_linear),
                simulations: 0,
                error: None,
                speeds: StateSpeeds::of(&r).named(),
            },
            Err(e) => ScalarCell::failed(value, e.to_string()),
        };
        line.cells.push(cell);
        (job.cell_done)();
    }
    Ok(line)
}
