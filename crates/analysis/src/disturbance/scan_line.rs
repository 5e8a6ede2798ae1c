//! The scan objective "disturbance": the settings and family of a scan's `[disturbance]`
//! table, and A_min at every cell of one line.

use super::band::band;
use super::family::Family;
use super::outcome::Disturbance;
use super::search::disturbance_at;
use super::settings::DisturbanceSettings;
use crate::error::AnalysisError;
use huntmap_model::Param;

/// The settings and family of a scan's `[disturbance]` table.
pub fn from_objective(
    spec: &huntmap_scan::ScanSpec,
    o: &huntmap_scan::objective::DisturbanceObjective,
) -> Result<(Family, DisturbanceSettings), AnalysisError> {
    let family = Family::parse(&o.family, o.direction.as_deref())
        .map_err(|e| format!("disturbance: {e}"))?;
    let s = DisturbanceSettings {
        rel_tol: o.rel_tol,
        ratio: o.ratio,
        max_simulations: o.max_simulations,
        max_amplitude: o.max_amplitude,
        cap: o.cap,
        orbit_check: false,
        rtol: spec.sim.rtol,
        atol: spec.sim.atol,
        ..DisturbanceSettings::default()
    };
    s.validate()
        .map_err(|e| e.text(|field| format!("disturbance.{field}")))?;
    Ok((family, s))
}

fn scalar_cell(
    value: f64,
    r: Result<Disturbance, AnalysisError>,
) -> huntmap_scan::objective::ScalarCell {
    use huntmap_scan::objective::ScalarCell;
    match r {
        Ok(d) => ScalarCell {
            value,
            result: d.a_min,
            status: d.status,
            lo: d.bracket.0,
            hi: d.bracket.1,
            classes: d.class_reached.unwrap_or_default(),
            reference: d.separatrix.map(|s| s.extent),
            simulations: d.simulations,
            error: None,
            speeds: vec![],
        },
        Err(e) => ScalarCell::failed(value, e.to_string()),
    }
}

/// One line of a scan with objective = "disturbance": A_min at every cell. Along v the
/// period-1 family is continued once for the line (its v_L and fold are the line's); along
/// another axis once per cell. A cell whose computation fails keeps the error as its status.
pub fn scan_line(
    job: &huntmap_scan::grid::ObjectiveLine,
) -> Result<huntmap_scan::objective::ScalarLine, huntmap_scan::ScanError> {
    use huntmap_scan::cell::params_at;
    use huntmap_scan::objective::{Objective, ScalarLine};
    let Objective::Disturbance(o) = &job.spec.objective else {
        return Err(job.wrong_objective("disturbance"));
    };
    let (family, s) =
        from_objective(job.spec, o).map_err(|e| huntmap_scan::ScanError::Other(e.to_string()))?;
    let (ramp, _) = job.spec.axes();
    let mut line = ScalarLine::default();
    if ramp.param == Param::v {
        let top = job.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let base = params_at(job.spec, job.line_value, top)?;
        match band(&base, top) {
            Ok(b) => {
                line.v_linear = Some(b.v_linear);
                line.v_fold = b.v_fold;
                for &v in job.values {
                    line.cells
                        .push(scalar_cell(v, disturbance_at(&base, &b, v, &family, &s)));
                    (job.cell_done)();
                }
            }
            Err(e) => {
                for &v in job.values {
                    line.cells.push(scalar_cell(
                        v,
                        Err(format!("the period-1 family: {e}").into()),
                    ));
                    (job.cell_done)();
                }
            }
        }
    } else {
        for &value in job.values {
            let p = params_at(job.spec, job.line_value, value)?;
            let v = p.get(Param::v);
            let r = band(&p, v).and_then(|b| disturbance_at(&p, &b, v, &family, &s));
            line.cells.push(scalar_cell(value, r));
            (job.cell_done)();
        }
    }
    Ok(line)
}
