//! The `[simulation]` and `[classify]` tables: the transients, the record, the integrator's
//! tolerances, the early stop and the caps of a cell's extension and centre check, and the
//! classification's tolerances, checked together.

use super::error::{key_err, SpecError};
use super::table::Table;
use crate::classify::ClassifySettings;
use crate::simulate::{EarlyStop, SimSettings, MAX_SIMULATED};
use huntmap_model::error::short;

/// What `[simulation]` and `[classify]` set.
pub(super) struct Simulation {
    pub first_transient: f64,
    pub sim: SimSettings,
    pub cls: ClassifySettings,
    pub extend_cap: f64,
    pub centre_cap: f64,
}

/// `[simulation]` and `[classify]`.
pub(super) fn settings(t: &mut Table) -> Result<Simulation, SpecError> {
    let mut s = t.table("simulation", false)?;
    let d = SimSettings::default();
    let first_transient = s.nonneg("first_transient", 40.0)?;
    if first_transient > MAX_SIMULATED {
        return Err(key_err(
            "simulation.first_transient",
            format!(
                "{} must be at most 1e5 s of simulated time",
                short(first_transient)
            ),
        ));
    }
    let early = s.nonneg("early_stop", 1e-6)?;
    let cls_d = ClassifySettings::default();
    let sim = SimSettings {
        transient: s.nonneg("transient", 10.0)?,
        record: s.positive("record", 10.0)?,
        rtol: s.positive("rtol", d.rtol)?,
        atol: s.positive("atol", d.atol)?,
        lyapunov: s.boolean("lyapunov", false)?,
        lyapunov_renorm: s.positive("lyapunov_renorm", d.lyapunov_renorm)?,
        derail: s.positive("derail", d.derail)?,
        sample_dt: 0.0,
        early_stop: None,
    };
    let extend_cap = s.nonneg("extend_cap", 30.0)?;
    let centre_cap = s.nonneg("centre_cap", 300.0)?;
    for (k, v) in [("extend_cap", extend_cap), ("centre_cap", centre_cap)] {
        if v > 1e4 {
            return Err(key_err(
                &format!("simulation.{k}"),
                format!("{v} s must be at most 1e4 s"),
            ));
        }
    }
    s.done()?;
    let mut c = t.table("classify", false)?;
    let cls = ClassifySettings {
        n_max: c.count("n_max", Some(cls_d.n_max))?,
        period_tol: c.positive("period_tol", cls_d.period_tol)?,
        stationary_amplitude: c.positive("stationary_amplitude", cls_d.stationary_amplitude)?,
        chaos_threshold: c.nonneg("chaos_threshold", cls_d.chaos_threshold)?,
    };
    c.done()?;
    let sim = SimSettings {
        early_stop: (early > 0.0).then_some(EarlyStop {
            tol: early,
            n_max: cls.n_max,
        }),
        ..sim
    };
    let named = |e: crate::ScanError, table: &str| match e {
        crate::ScanError::InvalidSetting {
            field,
            value,
            reason,
        } => key_err(
            &format!("{table}.{field}"),
            format!("{} {reason}", short(value)),
        ),
        other => SpecError::Syntax(other.to_string()),
    };
    // The classification first: early_stop.n_max is a copy of classify.n_max.
    cls.validate().map_err(|e| named(e, "classify"))?;
    sim.validate().map_err(|e| named(e, "simulation"))?;
    if early >= cls.period_tol {
        return Err(key_err(
            "simulation.early_stop",
            format!(
                "{} must be below classify.period_tol = {} (or 0 for off)",
                short(early),
                short(cls.period_tol)
            ),
        ));
    }
    Ok(Simulation {
        first_transient,
        sim,
        cls,
        extend_cap,
        centre_cap,
    })
}
