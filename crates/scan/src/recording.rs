//! What a simulation records: the section points, the flange impacts and extrema after the
//! transient, and how the run ended. Plain data, below the simulation that fills it and the
//! classification that reads it.

use huntmap_model::state::DIM;
use serde::Serialize;

/// Side of a flange impact, in the sense of Eq.(14).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// y_wi = -eta crossed with ydot_wi < 0.
    Left,
    /// y_wi = +eta crossed with ydot_wi > 0.
    Right,
}

/// One crossing of sigma_wi.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Impact {
    pub t: f64,
    pub wheelset: usize,
    pub side: Side,
    /// ydot_wi at the crossing [m/s].
    pub velocity: f64,
}

/// A state on a section, with its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionPoint {
    pub t: f64,
    pub x: [f64; DIM],
}

/// What was recorded after the transient.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// Start and end of the record [s].
    pub t0: f64,
    pub t1: f64,
    /// sigma_t: y_t = 0, ydot_t > 0.
    pub sigma_t: Vec<SectionPoint>,
    /// y_t = 0, ydot_t < 0.
    pub sigma_t_falling: Vec<SectionPoint>,
    /// sigma_wi crossings, in time order.
    pub impacts: Vec<Impact>,
    /// Local extrema of y_wi: (t, wheelset, y_wi).
    pub extrema: Vec<(f64, usize, f64)>,
    /// max |y_wi| over the record [m].
    pub max_abs_y: [f64; 3],
    /// Largest Lyapunov exponent [1/s], when computed.
    pub lyapunov: Option<f64>,
    /// Trajectory samples (t, x) every `sample_dt`.
    pub samples: Vec<(f64, [f64; DIM])>,
    /// The state at the end.
    pub final_state: [f64; DIM],
    /// Steps taken and right-hand side evaluations, transient included.
    pub steps: u64,
    pub rhs_evals: u64,
}

/// How a simulation ended.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// It ran to the end.
    Finished(Recording),
    /// The bogie left the track or the integration blew up: a classified outcome.
    Diverged {
        t: f64,
        reason: String,
        partial: Recording,
    },
}

/// The reason of an outcome stopped by the step limit (classified `unresolved`).
pub const STEP_LIMIT: &str = "step limit";
