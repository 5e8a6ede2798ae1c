//! The fate of one simulation from a disturbance (see the module docs of `disturbance`):
//! centred, hunting, derailed or undecided, decided chunk by chunk; and the class of the hunting
//! reached.

use super::settings::DisturbanceSettings;
use crate::error::AnalysisError;
use huntmap_model::state::DIM;
use huntmap_model::Bogie;
use huntmap_scan::classify::{classify, ClassifySettings};
use huntmap_scan::label::region_label;
use huntmap_scan::simulate::{simulate, Outcome, SimSettings};
use serde::Serialize;

/// Where one simulation from a disturbance ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fate {
    Centred,
    Hunting,
    Derailed,
    Undecided,
}

impl Fate {
    /// Hunting or derailed: the disturbance was too large.
    pub fn unsafe_(self) -> bool {
        matches!(self, Fate::Hunting | Fate::Derailed)
    }
    pub fn name(self) -> &'static str {
        match self {
            Fate::Centred => "centred",
            Fate::Hunting => "hunting",
            Fate::Derailed => "derailed",
            Fate::Undecided => "undecided",
        }
    }
}

fn largest_y(r: &[f64; 3]) -> f64 {
    r.iter().fold(0.0, |m: f64, a| m.max(*a))
}

/// Where the motion from x0 ends (see the module docs): its fate, the simulated time and the
/// end state.
pub fn fate(
    bogie: &Bogie,
    x0: &[f64; DIM],
    u: f64,
    h: f64,
    s: &DisturbanceSettings,
) -> Result<(Fate, f64, [f64; DIM]), AnalysisError> {
    let sim = SimSettings {
        transient: 0.0,
        record: s.chunk,
        lyapunov: false,
        rtol: s.rtol,
        atol: s.atol,
        ..SimSettings::default()
    };
    let hunt = 0.5 * (u + h.max(u));
    let mut x = *x0;
    let mut t = 0.0;
    let mut prev: Option<f64> = None;
    let chunks = (s.cap / s.chunk).ceil() as usize;
    for _ in 0..chunks.min(20_000) {
        let out = simulate(bogie, &x, &sim)?;
        let rec = match out {
            Outcome::Finished(r) => r,
            Outcome::Diverged { t: td, .. } => return Ok((Fate::Derailed, t + td, x)),
        };
        t += s.chunk;
        x = rec.final_state;
        let m = largest_y(&rec.max_abs_y);
        if let Some(p) = prev {
            if m < 0.5 * u && m < p {
                return Ok((Fate::Centred, t, x));
            }
            if m > hunt && p > hunt && m >= 0.99 * p {
                return Ok((Fate::Hunting, t, x));
            }
        }
        prev = Some(m);
    }
    Ok((Fate::Undecided, t, x))
}

/// The class per wheelset of the hunting at the end state `x` (20 s transient, 20 s record).
pub(super) fn class_of(
    bogie: &Bogie,
    x: &[f64; DIM],
    s: &DisturbanceSettings,
) -> Result<Vec<String>, AnalysisError> {
    let sim = SimSettings {
        transient: 20.0,
        record: 20.0,
        lyapunov: false,
        rtol: s.rtol,
        atol: s.atol,
        ..SimSettings::default()
    };
    let out = simulate(bogie, x, &sim)?;
    let a = classify(&out, &ClassifySettings::default());
    Ok((0..3).map(|i| region_label(&a, i)).collect())
}
