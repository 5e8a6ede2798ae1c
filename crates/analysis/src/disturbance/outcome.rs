//! The answer at one speed: the critical amplitude with its bracket, the separatrix, every
//! simulation tried, and typed notes on how the search ended (their words for a setting given
//! by the caller).

use super::fate::Fate;
use super::orbit_check::OrbitCheck;
use super::separatrix::Separatrix;
use huntmap_model::state::DIM;
use serde::Serialize;

/// One simulation of the search.
#[derive(Clone, Debug, Serialize)]
pub struct Trial {
    pub amplitude: f64,
    pub fate: Fate,
    /// Simulated time to the decision [s].
    pub t: f64,
    #[serde(skip)]
    pub(super) end: [f64; DIM],
}

/// The answer at one speed (JSON of `huntmap disturbance`).
#[derive(Clone, Debug, Serialize)]
pub struct Disturbance {
    pub v: f64,
    pub family: String,
    pub family_description: String,
    /// Unit of the amplitudes ("m", "m/s"; "" for a mixed direction).
    pub unit: String,
    /// "found", "zero-above-linear-critical", "none-below-fold", "not-reached" (no hunting up
    /// to the largest amplitude), "budget" (the simulations ran out before the bracket was
    /// narrow).
    pub status: String,
    /// The critical amplitude (the bracket's geometric mean).
    pub a_min: Option<f64>,
    /// The largest amplitude seen to return to the centre and the smallest seen to hunt.
    pub bracket: (Option<f64>, Option<f64>),
    /// The largest amplitude tried.
    pub a_max: f64,
    /// Per wheelset, the class of the hunting reached from the bracket's upper end.
    pub class_reached: Option<Vec<String>>,
    pub v_linear: f64,
    pub v_fold: Option<f64>,
    /// The unstable orbit at v (between the fold and v_L).
    pub separatrix: Option<Separatrix>,
    /// a_min / the separatrix' extent.
    pub ratio_to_separatrix: Option<f64>,
    /// With `orbit_check`: fates from the unstable orbit shrunk and grown by delta.
    pub orbit_check: Option<OrbitCheck>,
    pub simulations: usize,
    pub trials: Vec<Trial>,
    /// How the search ended, beyond the status (not serialized: their text names a setting, which
    /// the caller words; see [`Note::text`]).
    #[serde(skip)]
    pub notes: Vec<Note>,
}

/// A note on the answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Note {
    /// Above v_L: the centred state grows at this rate [1/s].
    Unstable { growth: f64 },
    /// Below the fold: the largest disturbance `a_max` ends in `fate`.
    BelowFold { fold: f64, a_max: f64, fate: Fate },
    /// The branch from the Hopf point has no fold in range.
    NoFold,
    /// The motion from `a` stayed near the unstable orbit for `cap` seconds.
    Lingered { a: f64, cap: f64 },
    /// The simulations ran out with the bracket [lo, hi].
    Budget {
        simulations: usize,
        lo: f64,
        hi: f64,
    },
    /// Every amplitude tried down to `lowest` hunts.
    AllHunt { lowest: f64, floor: f64 },
    /// No amplitude up to `a_max` hunts (the setting `max_amplitude` raises it).
    NotReached { a_max: f64 },
}

impl Note {
    /// The one-line text, a setting named by `key` (its field name, e.g. `max_amplitude`).
    pub fn text(&self, key: impl Fn(&'static str) -> String) -> String {
        match *self {
            Note::Unstable { growth } => format!(
                "the centred state is unstable (growth {growth:.4e} 1/s): any disturbance grows, A_min = 0"
            ),
            Note::BelowFold { fold, a_max, fate } => format!(
                "below the fold of the period-1 family ({fold:.4} m/s) there is no period-1 hunting to reach; the largest disturbance A = {a_max:.4e} ends {}",
                fate.name()
            ),
            Note::NoFold => "the branch from the Hopf point has no fold in range".into(),
            Note::Lingered { a, cap } => format!(
                "the motion from A = {a:.4e} lingered near the unstable orbit for {cap} s without leaving it: A_min = {a:.4e}, on the separatrix"
            ),
            Note::Budget { simulations, lo, hi } => format!(
                "the {simulations} simulations ran out with the bracket [{lo:.4e}, {hi:.4e}]"
            ),
            Note::AllHunt { lowest, floor } => format!(
                "every amplitude tried down to {lowest:.4e} hunts (simulations or the floor {floor:.1e} ran out)"
            ),
            Note::NotReached { a_max } => format!(
                "no disturbance up to A = {a_max:.4e} starts hunting (raise {})",
                key("max_amplitude")
            ),
        }
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text(|k| k.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_note_names_a_setting_as_the_caller_words_it() {
        let n = Note::NotReached { a_max: 0.0123 };
        assert_eq!(
            n.to_string(),
            "no disturbance up to A = 1.2300e-2 starts hunting (raise max_amplitude)"
        );
        assert!(n
            .text(|k| format!("--{k}"))
            .ends_with("(raise --max_amplitude)"));
    }
}
