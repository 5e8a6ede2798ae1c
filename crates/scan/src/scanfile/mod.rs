//! Scan files: one TOML file per parameter plane (DESIGN.md, "Results"). A scan names two axes
//! (any model parameter), which of them is ramped with warm starts and in which direction, the
//! simulation and classification tolerances, the initial state, the wheelsets mapped and the
//! boundary-refinement tolerance. Unknown keys, empty or reversed ranges and non-physical values
//! are refused with one line naming the key.
//!
//! ```toml
//! name = "quick-vkpy"
//! preset = "new"              # or "worn"
//! wheelsets = [1, 2, 3]       # which wheelsets get a map
//! [params]                    # overrides, the paper's symbols
//! K_px = 4.113e7
//! [x]
//! param = "v"
//! from = 90.0
//! to = 130.0
//! points = 9
//! [y]
//! param = "K_py"
//! from = 4e6
//! to = 8e6
//! points = 3                  # or: values = [4e6, 5.2e6, 8e6] (increasing)
//! [sweep]
//! axis = "x"                  # the ramped axis: "x" or "y"
//! direction = "both"          # "up", "down", or "both" (default): each line up, then down
//!                             # from the hunting state found at its top
//! [simulation]
//! first_transient = 40.0      # at the first cell of a line [s]
//! transient = 10.0            # at each following cell [s]
//! record = 10.0               # [s]
//! rtol = 1e-8
//! atol = 1e-10
//! early_stop = 1e-6           # stop on section points repeating to this (0: off)
//! lyapunov = false            # true: at every cell; false: only where not periodic
//! extend_cap = 30.0           # extra simulated time for a cell whose period is not found [s]
//! centre_cap = 300.0          # time allowed to leave an unstable centred equilibrium [s]
//! [classify]
//! n_max = 16
//! period_tol = 1e-4
//! stationary_amplitude = 1e-6
//! chaos_threshold = 0.1
//! [refine]
//! tolerance = 0.05            # boundaries located to this along the ramped axis (0: off)
//! [init]                      # initial state (Eq.(13) names), default y_w1 = 5 mm
//! y_w1 = 0.005
//! [[starts]]                  # extra initial states tried at every cell (cold, first_transient)
//! y_w1 = 0.009
//! ```
//!
//! One file per step of the parse: `table.rs` (a table's keys, typed and checked), `top.rs`
//! (name, preset and `[params]`, wheelsets), `axes.rs` (`[x]`, `[y]`), `sweep.rs` (`[sweep]`,
//! `[refine]`), `simulation.rs` (`[simulation]`, `[classify]`), `starts.rs` (`[init]`,
//! `[[starts]]`), `objectives.rs` (`objective` and its table); `spec.rs` holds what they make.

mod axes;
mod error;
mod objectives;
mod simulation;
mod spec;
mod starts;
mod sweep;
mod table;
mod top;

pub use error::{SpecError, MIN_RELATIVE_RANGE, MIN_RELATIVE_SPACING};
pub use spec::{Axis, ScanSpec, Which};
use table::Table;

/// Parses and checks a scan file's text.
pub fn parse(text: &str) -> Result<ScanSpec, SpecError> {
    let table =
        huntmap_model::params::parse_toml(text).map_err(|e| SpecError::Syntax(e.to_string()))?;
    let mut t = Table::new("", table);
    let name = top::name(&mut t)?;
    let allow_unphysical = t.boolean("allow_unphysical", false)?;
    let objective_name = t.string("objective", Some("classes"))?;
    let description = t.string("description", Some(""))?;
    let (preset, params) = top::params(&mut t, allow_unphysical)?;
    let wheelsets = top::wheelsets(&mut t)?;
    let (x, y) = axes::plane(&mut t, allow_unphysical)?;
    let (ramp, up, both) = sweep::sweep(&mut t)?;
    let simulation::Simulation {
        first_transient,
        sim,
        cls,
        extend_cap,
        centre_cap,
    } = simulation::settings(&mut t)?;
    let refine_tol = sweep::tolerance(&mut t, if ramp == Which::X { &x } else { &y })?;
    let init = starts::init(&mut t)?;
    let starts = starts::starts(&mut t)?;
    let objective = objectives::objective(&mut t, &objective_name, refine_tol, &starts)?;
    // A scalar objective has no ramps: each cell is computed on its own.
    let (up, both) = if objective.is_classes() {
        (up, both)
    } else {
        (true, false)
    };
    t.done()?;
    Ok(ScanSpec {
        name,
        description,
        preset,
        params,
        x,
        y,
        ramp,
        up,
        both,
        starts,
        extend_cap,
        centre_cap,
        first_transient,
        sim,
        cls,
        init,
        wheelsets,
        refine_tol,
        allow_unphysical,
        objective,
    })
}

#[cfg(test)]
mod tests;
