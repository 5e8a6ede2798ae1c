//! `huntmap instability`: the instability speed of period-1 hunting in the paper's sense.

use crate::params::ParamArgs;
use clap::Args;
use huntmap_analysis::{instability, ramp_check, InstabilitySettings};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct InstabilityArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Speed of the starting simulation [m/s] (default: tried near v_L).
    #[arg(long)]
    pub v_start: Option<f64>,
    /// Lowest speed followed [m/s].
    #[arg(long, default_value_t = 10.0)]
    pub v_min: f64,
    /// Highest speed followed [m/s].
    #[arg(long, default_value_t = 400.0)]
    pub v_max: f64,
    /// Also ramp the simulation up and down across both speeds and compare.
    #[arg(long)]
    pub check: bool,
    /// Step of the --check ramp [m/s].
    #[arg(long, default_value_t = 0.1)]
    pub check_step: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: &InstabilityArgs) -> Result<(), String> {
    let p = a.params.resolve()?;
    for (name, v) in [
        ("--v-min", a.v_min),
        ("--v-max", a.v_max),
        ("--check-step", a.check_step),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} = {v}: must be a positive number"));
        }
    }
    if a.v_max <= a.v_min {
        return Err(format!(
            "--v-max = {} must exceed --v-min = {}",
            a.v_max, a.v_min
        ));
    }
    if let Some(v) = a.v_start {
        if !(v.is_finite() && v >= a.v_min && v <= a.v_max) {
            return Err(format!("--v-start = {v}: must lie in [--v-min, --v-max]"));
        }
    }
    let s = InstabilitySettings {
        v_min: a.v_min,
        v_max: a.v_max,
        v_start: a.v_start,
    };
    let r = instability(&p, &s)?;
    let check = if a.check {
        Some(ramp_check(&p, &r, a.check_step)?)
    } else {
        None
    };
    if a.json {
        let mut j = serde_json::to_value(&r).map_err(|e| e.to_string())?;
        if let Some(c) = &check {
            j["check"] = serde_json::to_value(c).map_err(|e| e.to_string())?;
        }
        crate::say!(
            "{}",
            serde_json::to_string_pretty(&j).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let f = |v: Option<f64>| {
        v.map(|x| format!("{x:.4} m/s"))
            .unwrap_or_else(|| "none".into())
    };
    crate::say!("linear critical speed v_L            {:.4} m/s", r.v_linear);
    crate::say!(
        "period-1 start (simulation)          {:.4} m/s, {}",
        r.v_start,
        if r.start_symmetric {
            "symmetric"
        } else {
            "asymmetric"
        }
    );
    crate::say!(
        "nonlinear critical speed (fold)      {}",
        f(r.v_nonlinear_critical)
    );
    crate::say!(
        "symmetry breaking (pitchfork)        {}",
        f(r.v_symmetry_breaking)
    );
    crate::say!(
        "instability speed of period 1        {} ({})",
        f(r.v_instability),
        r.instability_kind.as_deref().unwrap_or("-")
    );
    crate::say!(
        "located to                           {:.1e} m/s",
        r.precision
    );
    for n in &r.notes {
        crate::say!("note: {n}");
    }
    if let Some(c) = check {
        crate::say!(
            "ramp check (step {} m/s): period 1 lost at {} going up, last at {} going down: {}",
            c.step,
            f(c.ramp_instability),
            f(c.ramp_nonlinear_critical),
            if c.agree {
                "agrees within one step"
            } else {
                "DISAGREES"
            }
        );
    }
    Ok(())
}
