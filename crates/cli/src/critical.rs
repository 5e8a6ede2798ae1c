//! `huntmap critical`: the linear critical speed.

use crate::params::ParamArgs;
use clap::Args;
use huntmap_model::error::short;
use huntmap_model::linear::critical_speed;
use huntmap_model::Param;

/// The finest tolerance of a bisection, relative to the values bisected (about 4500 float
/// spacings: well above rounding, far below any physical resolution).
pub const RELATIVE_FLOOR: f64 = 1e-12;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct CriticalArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Lowest speed searched [m/s].
    #[arg(long, default_value_t = 1.0)]
    pub v_min: f64,
    /// Highest speed searched [m/s].
    #[arg(long, default_value_t = 500.0)]
    pub v_max: f64,
    /// Tolerance of the Newton iteration on the Hopf condition [m/s] (the default is the one
    /// every command locates v_L to).
    #[arg(long, default_value_t = huntmap_model::linear::V_LINEAR_TOL)]
    pub tol: f64,
    /// Print JSON: {"v_linear": .., "frequency_hz": ..}.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: &CriticalArgs) -> Result<(), String> {
    let p = a.params.resolve()?;
    for (name, v) in [("--v-min", a.v_min), ("--v-max", a.v_max), ("--tol", a.tol)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} = {}: must be a positive number", short(v)));
        }
    }
    for (name, v) in [("--v-min", a.v_min), ("--v-max", a.v_max)] {
        a.params
            .check(Param::v, v)
            .map_err(|e| format!("{name}: {e}"))?;
    }
    // Newton cannot resolve v more finely than the float spacing near --v-max.
    let floor = RELATIVE_FLOOR * a.v_max;
    if a.tol < floor {
        return Err(format!(
            "--tol = {}: below what v can resolve near --v-max = {} (at least {} m/s)",
            short(a.tol),
            short(a.v_max),
            short(floor)
        ));
    }
    if a.v_max <= a.v_min {
        return Err(format!(
            "--v-max = {} must exceed --v-min = {}",
            short(a.v_max),
            short(a.v_min)
        ));
    }
    let c = critical_speed(&p, a.v_min, a.v_max, 1.0, a.tol).map_err(|e| e.to_string())?;
    if a.json {
        crate::say!(
            "{}",
            serde_json::json!({ "v_linear": c.v_linear, "frequency_hz": c.frequency_hz })
        );
    } else {
        crate::say!(
            "linear critical speed v_L = {:.4} m/s ({:.2} km/h), hunting frequency {:.4} Hz",
            c.v_linear,
            c.v_linear * 3.6,
            c.frequency_hz
        );
    }
    Ok(())
}
