//! What each cell computes (`objective`): the classes, or a scalar objective with its table
//! (`[disturbance]`, `[instability]`), which excludes the class objective's refinement and
//! starts.

use super::error::{key_err, SpecError};
use super::table::Table;
use crate::objective::{DisturbanceObjective, InstabilityObjective, Objective, FAMILIES};
use huntmap_model::error::{cut, short, toml_value};
use huntmap_model::state::DIM;
use huntmap_model::Param;

/// The objective named `objective_name`, with its table; `refine_tol` and `starts` are the
/// scan's (refused for a scalar objective).
pub(super) fn objective(
    t: &mut Table,
    objective_name: &str,
    refine_tol: f64,
    starts: &[[f64; DIM]],
) -> Result<Objective, SpecError> {
    let objective = match objective_name {
        "classes" => {
            for k in ["disturbance", "instability"] {
                if t.take(k).is_some() {
                    return Err(key_err(k, format!("is for objective = {k:?}")));
                }
            }
            Objective::Classes
        }
        "disturbance" | "instability" => {
            if refine_tol > 0.0 {
                return Err(key_err(
                    "refine.tolerance",
                    format!("refines class boundaries: not for objective = {objective_name:?} (give 0 or leave it out)"),
                ));
            }
            if !starts.is_empty() {
                return Err(key_err(
                    "starts",
                    format!(
                        "are starts of the class objective: not for objective = {objective_name:?}"
                    ),
                ));
            }
            if objective_name == "disturbance" {
                if t.take("instability").is_some() {
                    return Err(key_err("instability", "is for objective = \"instability\""));
                }
                Objective::Disturbance(disturbance_table(t)?)
            } else {
                if t.take("disturbance").is_some() {
                    return Err(key_err("disturbance", "is for objective = \"disturbance\""));
                }
                Objective::Instability(instability_table(t)?)
            }
        }
        other => {
            return Err(key_err(
                "objective",
                format!(
                    "{:?} must be \"classes\", \"disturbance\" or \"instability\"",
                    cut(other)
                ),
            ))
        }
    };
    Ok(objective)
}

/// The `[instability]` table of objective = "instability".
fn instability_table(t: &mut Table) -> Result<InstabilityObjective, SpecError> {
    let mut d = t.table("instability", false)?;
    let v_min = d.positive("v_min", 10.0)?;
    let v_max = d.positive("v_max", 400.0)?;
    d.done()?;
    for (k, v) in [("v_min", v_min), ("v_max", v_max)] {
        Param::v
            .check_physical(v)
            .map_err(|e| key_err(&format!("instability.{k}"), e.to_string()))?;
    }
    if v_max <= v_min {
        return Err(key_err(
            "instability.v_max",
            format!("{} must exceed v_min = {}", short(v_max), short(v_min)),
        ));
    }
    Ok(InstabilityObjective { v_min, v_max })
}

/// The `[disturbance]` table of objective = "disturbance".
fn disturbance_table(t: &mut Table) -> Result<DisturbanceObjective, SpecError> {
    let mut d = t.table("disturbance", false)?;
    let family = d.string("family", Some("leading"))?;
    if !FAMILIES.contains(&family.as_str()) {
        return Err(key_err(
            "disturbance.family",
            format!("{:?} must be one of {}", cut(&family), FAMILIES.join(", ")),
        ));
    }
    let direction = match d.take("direction") {
        None => None,
        Some(toml::Value::String(s)) => Some(s),
        Some(v) => {
            return Err(key_err(
                "disturbance.direction",
                format!(
                    "{} is not a string like \"y_w1=1,psi_w1=0.002\"",
                    toml_value(&v)
                ),
            ))
        }
    };
    if (family == "direction") != direction.is_some() {
        return Err(key_err(
            "disturbance.direction",
            "is given exactly when family = \"direction\"",
        ));
    }
    let rel_tol = d.positive("rel_tol", 0.01)?;
    let ratio = d.positive("ratio", 1.05)?;
    let max_simulations = d.count("max_simulations", Some(40))?;
    let max_amplitude = match d.take("max_amplitude") {
        None => None,
        Some(v) => match v.as_float().or(v.as_integer().map(|i| i as f64)) {
            Some(a) if a.is_finite() && a > 0.0 => Some(a),
            _ => {
                return Err(key_err(
                    "disturbance.max_amplitude",
                    format!("{} must be a positive number", toml_value(&v)),
                ))
            }
        },
    };
    let cap = d.positive("cap", 300.0)?;
    d.done()?;
    let checks: [(&str, f64, f64, f64); 4] = [
        ("rel_tol", rel_tol, 1e-6, 1.0),
        ("ratio", ratio, 1.011, 10.0),
        ("max_simulations", max_simulations as f64, 2.0, 100.0),
        ("cap", cap, 10.0, 1e4),
    ];
    for (k, v, lo, hi) in checks {
        if !(v >= lo && v <= hi) {
            return Err(key_err(
                &format!("disturbance.{k}"),
                format!("{} must lie in [{}, {}]", short(v), short(lo), short(hi)),
            ));
        }
    }
    Ok(DisturbanceObjective {
        family,
        direction,
        rel_tol,
        ratio,
        max_simulations,
        max_amplitude,
        cap,
    })
}
