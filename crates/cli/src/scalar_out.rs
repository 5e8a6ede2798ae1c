//! The outputs of a scan with a scalar objective: values.csv (one row per cell), lines.csv (per
//! line, the linear critical speed and the fold where the ramp is v) and a continuous colour
//! map with contours.
//! - objective = "disturbance": A_min in mm (mm/s for a velocity kick), cells below the fold
//!   without a value, cells with no hunting up to the largest amplitude marked, the Hopf and
//!   fold curves over a v axis;
//! - objective = "instability": v_instability in m/s with contours every 5 m/s, the cells whose
//!   value is the onset of hunting (kind `onset-not-period-1`) marked.

use crate::output::{f, opt, Csv};
use huntmap_model::Param;
use huntmap_plot::{save_scalar_map, MapAxes, MapCurve, Marker, ScalarMap};
use huntmap_scan::objective::{Objective, ScalarCell};
use huntmap_scan::{LineResult, ScanSpec};
use std::path::{Path, PathBuf};

/// Each finished line's cells with the line value.
fn cells<'a>(
    lines: &'a [Option<LineResult>],
) -> impl Iterator<Item = (&'a LineResult, &'a ScalarCell)> {
    lines
        .iter()
        .flatten()
        .filter_map(|l| l.scalar.as_ref().map(|s| (l, s)))
        .flat_map(|(l, s)| s.cells.iter().map(move |c| (l, c)))
}

/// Column names of (result, status, lo, hi, reference, classes) per objective.
fn columns(spec: &ScanSpec) -> [&'static str; 6] {
    match spec.objective {
        Objective::Instability(_) => [
            "v_instability",
            "instability_kind",
            "v_onset",
            "unused",
            "v_linear",
            "onset_class",
        ],
        _ => [
            "a_min",
            "status",
            "a_lo",
            "a_hi",
            "separatrix_extent",
            "class",
        ],
    }
}

/// values.csv and lines.csv.
pub fn write_tables(
    dir: &Path,
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
) -> Result<(), String> {
    let (ramp, line) = spec.axes();
    let [res, status, lo, hi, reference, class] = columns(spec);
    let c1 = format!("{class}_w1");
    let c2 = format!("{class}_w2");
    let c3 = format!("{class}_w3");
    let mut header = vec![line.param.name(), ramp.param.name(), status, res, lo];
    if hi != "unused" {
        header.push(hi);
    }
    header.extend([reference, c1.as_str(), c2.as_str(), c3.as_str()]);
    let disturbance = matches!(spec.objective, Objective::Disturbance(_));
    if disturbance {
        header.push("simulations");
    }
    header.push("error");
    let mut csv = Csv::new(&header);
    for (l, c) in cells(lines) {
        let class = |k: usize| c.classes.get(k).cloned().unwrap_or_default();
        let mut row = vec![
            f(l.value),
            f(c.value),
            c.status.clone(),
            opt(c.result.map(f)),
            opt(c.lo.map(f)),
        ];
        if hi != "unused" {
            row.push(opt(c.hi.map(f)));
        }
        row.extend([opt(c.reference.map(f)), class(0), class(1), class(2)]);
        if disturbance {
            row.push(c.simulations.to_string());
        }
        row.push(c.error.clone().unwrap_or_default().replace(',', ";"));
        csv.row(row);
    }
    csv.write(&dir.join("values.csv"))?;
    if disturbance {
        let mut per_line = Csv::new(&[line.param.name(), "v_linear", "v_fold"]);
        for l in lines.iter().flatten() {
            if let Some(s) = &l.scalar {
                per_line.row([f(l.value), opt(s.v_linear.map(f)), opt(s.v_fold.map(f))]);
            }
        }
        per_line.write(&dir.join("lines.csv"))?;
    }
    Ok(())
}

/// The scalar field of a scan on its (x, y) grid, in picture units, row-major by y; with the
/// axes' display scales.
pub struct Field {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub values: Vec<Option<f64>>,
    pub cells: Vec<Option<ScalarCell>>,
    pub sx: f64,
    pub sy: f64,
}

/// The field of a scalar scan, values multiplied by `scale`.
pub fn field(spec: &ScanSpec, lines: &[Option<LineResult>], scale: f64) -> Field {
    let (ramp, _) = spec.axes();
    let ramp_is_x = ramp.param == spec.x.param;
    let (sx, _) = spec.x.param.display();
    let (sy, _) = spec.y.param.display();
    let xs = spec.x.values();
    let ys = spec.y.values();
    let (nx, ny) = (xs.len(), ys.len());
    let mut values = vec![None; nx * ny];
    let mut cs = vec![None; nx * ny];
    for l in lines.iter().flatten() {
        let Some(s) = &l.scalar else { continue };
        for (i, c) in s.cells.iter().enumerate() {
            let (ix, iy) = if ramp_is_x {
                (i, l.index)
            } else {
                (l.index, i)
            };
            if ix < nx && iy < ny {
                values[iy * nx + ix] = c.result.map(|a| a * scale);
                cs[iy * nx + ix] = Some(c.clone());
            }
        }
    }
    Field {
        x: xs.iter().map(|x| x * sx).collect(),
        y: ys.iter().map(|y| y * sy).collect(),
        values,
        cells: cs,
        sx,
        sy,
    }
}

/// The colour map of a scalar scan (without saving it).
pub fn scalar_map(spec: &ScanSpec, lines: &[Option<LineResult>]) -> Result<ScalarMap, String> {
    let (_, ux) = spec.x.param.display();
    let (_, uy) = spec.y.param.display();
    let x_label = format!("{} [{ux}]", spec.x.param.name());
    let y_label = format!("{} [{uy}]", spec.y.param.name());
    match &spec.objective {
        Objective::Classes => Err("not a scalar objective".into()),
        Objective::Instability(_) => {
            let fl = field(spec, lines, 1.0);
            let mut map = ScalarMap::new(
                MapAxes::new(
                    &format!("{}: instability speed of period-1 hunting", spec.name),
                    &x_label,
                    &y_label,
                    fl.x.clone(),
                    fl.y.clone(),
                ),
                fl.values.clone(),
                "v_instability [m/s]",
            )
            .with_contour_step(5.0);
            for (k, c) in fl.cells.iter().enumerate() {
                if c.as_ref().is_some_and(|c| c.status == "onset-not-period-1") {
                    map.markers
                        .push(Marker::new(fl.x[k % fl.x.len()], fl.y[k / fl.x.len()]));
                }
            }
            map.marker_label = Some("onset of hunting not period 1 (value = v_L)".into());
            map.no_value_label = "no value (error)".into();
            Ok(map)
        }
        Objective::Disturbance(o) => {
            let (scale, unit, short) = if o.family == "direction" {
                (1.0, "A_min", "")
            } else if o.family == "velocity" {
                (1e3, "A_min [mm/s]", " mm/s")
            } else {
                (1e3, "A_min [mm]", " mm")
            };
            let fl = field(spec, lines, scale);
            let family =
                huntmap_analysis::disturbance::Family::parse(&o.family, o.direction.as_deref())
                    .map_err(|e| format!("disturbance: {e}"))?;
            let mut map = ScalarMap::new(
                MapAxes::new(
                    &format!(
                        "{}: smallest {} that starts hunting",
                        spec.name,
                        family.describe()
                    ),
                    &x_label,
                    &y_label,
                    fl.x.clone(),
                    fl.y.clone(),
                ),
                fl.values.clone(),
                unit,
            );
            let mut a_max: f64 = 0.0;
            for (k, c) in fl.cells.iter().enumerate() {
                let Some(c) = c else { continue };
                if c.status == "not-reached" || c.status == "error" {
                    map.markers
                        .push(Marker::new(fl.x[k % fl.x.len()], fl.y[k / fl.x.len()]));
                }
                if c.status == "not-reached" {
                    a_max = a_max.max(c.lo.unwrap_or(0.0));
                }
            }
            map.marker_label = Some(if a_max > 0.0 {
                format!("no hunting up to {:.1}{short}", a_max * scale)
            } else {
                "no hunting up to the largest amplitude tried".into()
            });
            map.no_value_label = "no A_min (below the fold, or x)".into();
            let (ramp, _) = spec.axes();
            if ramp.param == Param::v {
                let ramp_is_x = ramp.param == spec.x.param;
                let mut hopf = vec![];
                let mut fold = vec![];
                for l in lines.iter().flatten() {
                    let Some(s) = &l.scalar else { continue };
                    let at = |v: f64| {
                        if ramp_is_x {
                            (v * fl.sx, l.value * fl.sy)
                        } else {
                            (l.value * fl.sx, v * fl.sy)
                        }
                    };
                    hopf.extend(s.v_linear.map(at));
                    fold.extend(s.v_fold.map(at));
                }
                for p in [&mut hopf, &mut fold] {
                    if ramp_is_x {
                        p.sort_by(|a, b| a.1.total_cmp(&b.1))
                    } else {
                        p.sort_by(|a, b| a.0.total_cmp(&b.0))
                    }
                }
                if hopf.len() >= 2 {
                    map.curves.push(MapCurve::hopf(hopf));
                }
                if fold.len() >= 2 {
                    map.curves.push(MapCurve::fold(fold));
                }
            }
            Ok(map)
        }
    }
}

/// File name of the objective's picture.
pub fn picture_name(spec: &ScanSpec) -> &'static str {
    match spec.objective {
        Objective::Instability(_) => "v_instability",
        _ => "a_min",
    }
}

/// Draws the scan's colour map.
pub fn draw(
    dir: &Path,
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
) -> Result<Vec<PathBuf>, String> {
    if spec.objective.is_classes() {
        return Ok(vec![]);
    }
    let map = scalar_map(spec, lines)?;
    save_scalar_map(&map, &dir.join(picture_name(spec))).map_err(|e| e.to_string())
}
