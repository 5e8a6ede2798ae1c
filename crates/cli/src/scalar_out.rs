//! The outputs of a scan with a scalar objective (objective = "disturbance"): values.csv (one
//! row per cell), lines.csv (per line, the linear critical speed and the fold where the ramp is
//! v) and a continuous colour map with contours.

use crate::output::{f, opt, Csv};
use huntmap_model::Param;
use huntmap_plot::{save_scalar_map, MapCurve, Marker, ScalarMap};
use huntmap_scan::objective::{Objective, ScalarCell};
use huntmap_scan::{LineResult, ScanSpec};
use std::path::{Path, PathBuf};

/// Each finished line's cells with the line value.
fn cells<'a>(lines: &'a [Option<LineResult>]) -> impl Iterator<Item = (&'a LineResult, &'a ScalarCell)> {
    lines
        .iter()
        .flatten()
        .filter_map(|l| l.scalar.as_ref().map(|s| (l, s)))
        .flat_map(|(l, s)| s.cells.iter().map(move |c| (l, c)))
}

/// values.csv and lines.csv.
pub fn write_tables(dir: &Path, spec: &ScanSpec, lines: &[Option<LineResult>]) -> Result<(), String> {
    let (ramp, line) = spec.axes();
    let mut csv = Csv::new(&[
        line.param.name(),
        ramp.param.name(),
        "status",
        "a_min",
        "a_lo",
        "a_hi",
        "separatrix_extent",
        "class_w1",
        "class_w2",
        "class_w3",
        "simulations",
        "error",
    ]);
    for (l, c) in cells(lines) {
        let class = |k: usize| c.classes.get(k).cloned().unwrap_or_default();
        csv.row([
            f(l.value),
            f(c.value),
            c.status.clone(),
            opt(c.result.map(f)),
            opt(c.lo.map(f)),
            opt(c.hi.map(f)),
            opt(c.reference.map(f)),
            class(0),
            class(1),
            class(2),
            c.simulations.to_string(),
            c.error.clone().unwrap_or_default().replace(',', ";"),
        ]);
    }
    csv.write(&dir.join("values.csv"))?;
    let mut per_line = Csv::new(&[line.param.name(), "v_linear", "v_fold"]);
    for l in lines.iter().flatten() {
        if let Some(s) = &l.scalar {
            per_line.row([f(l.value), opt(s.v_linear.map(f)), opt(s.v_fold.map(f))]);
        }
    }
    per_line.write(&dir.join("lines.csv"))
}

/// The colour map of the objective (A_min in mm or mm/s), with the Hopf and fold curves where
/// the ramp is v.
pub fn draw(dir: &Path, spec: &ScanSpec, lines: &[Option<LineResult>]) -> Result<Vec<PathBuf>, String> {
    let Objective::Disturbance(o) = &spec.objective else {
        return Ok(vec![]);
    };
    let (ramp, _) = spec.axes();
    let ramp_is_x = ramp.param == spec.x.param;
    let (sx, ux) = spec.x.param.display();
    let (sy, uy) = spec.y.param.display();
    let xs: Vec<f64> = spec.x.values();
    let ys: Vec<f64> = spec.y.values();
    let (nx, ny) = (xs.len(), ys.len());
    let mut values: Vec<Option<f64>> = vec![None; nx * ny];
    let mut markers = vec![];
    let velocity = o.family == "velocity";
    let (scale, unit, short) = if o.family == "direction" {
        (1.0, "A_min", "")
    } else if velocity {
        (1e3, "A_min [mm/s]", " mm/s")
    } else {
        (1e3, "A_min [mm]", " mm")
    };
    for l in lines.iter().flatten() {
        let Some(s) = &l.scalar else { continue };
        for (i, c) in s.cells.iter().enumerate() {
            let (ix, iy) = if ramp_is_x { (i, l.index) } else { (l.index, i) };
            if ix >= nx || iy >= ny {
                continue;
            }
            values[iy * nx + ix] = c.result.map(|a| a * scale);
            if c.status == "not-reached" || c.status == "error" {
                markers.push(Marker {
                    x: xs[ix] * sx,
                    y: ys[iy] * sy,
                });
            }
        }
    }
    let family = huntmap_analysis::disturbance::Family::parse(&o.family, o.direction.as_deref())?;
    let title = format!("{}: smallest {} that starts hunting", spec.name, family.describe());
    let mut map = ScalarMap::new(
        &title,
        &format!("{} [{ux}]", spec.x.param.name()),
        &format!("{} [{uy}]", spec.y.param.name()),
        xs.iter().map(|x| x * sx).collect(),
        ys.iter().map(|y| y * sy).collect(),
        values,
        unit,
    );
    map.markers = markers;
    let a_max = cells(lines)
        .filter(|(_, c)| c.status == "not-reached")
        .filter_map(|(_, c)| c.lo)
        .fold(0.0, f64::max);
    map.marker_label = Some(if a_max > 0.0 {
        format!("no hunting up to {:.1}{short}", a_max * scale)
    } else {
        "no hunting up to the largest amplitude tried".into()
    });
    map.no_value_label = "no A_min (below the fold, or x)".into();
    if ramp.param == Param::v {
        let mut hopf = vec![];
        let mut fold = vec![];
        for l in lines.iter().flatten() {
            let Some(s) = &l.scalar else { continue };
            let at = |v: f64| {
                if ramp_is_x {
                    (v * sx, l.value * sy)
                } else {
                    (l.value * sx, v * sy)
                }
            };
            if let Some(v) = s.v_linear {
                hopf.push(at(v));
            }
            if let Some(v) = s.v_fold {
                fold.push(at(v));
            }
        }
        let by_line = |p: &mut Vec<(f64, f64)>| {
            if ramp_is_x {
                p.sort_by(|a, b| a.1.total_cmp(&b.1))
            } else {
                p.sort_by(|a, b| a.0.total_cmp(&b.0))
            }
        };
        by_line(&mut hopf);
        by_line(&mut fold);
        if hopf.len() >= 2 {
            map.curves.push(MapCurve::hopf(hopf));
        }
        if fold.len() >= 2 {
            map.curves.push(MapCurve::fold(fold));
        }
    }
    save_scalar_map(&map, &dir.join("a_min")).map_err(|e| e.to_string())
}
