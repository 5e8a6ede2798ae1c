//! The critical curves beside a scan of classes: computed by the analysis layer
//! (`critical_curves`: v_L and the fold of the period-1 family per line; `hopf_samples`: the
//! Hopf curve the maps draw) into the form the scan engine stores (`critical.bin`, and in each
//! finished shard), once, when the scan's lines are all done; written as `critical.csv`; and
//! read back for a redraw.

use crate::output::{f, f7, opt, Csv};
use huntmap_analysis::critical_curves::{critical_curves, hopf_samples};
use huntmap_scan::critical::{self, LineCurves, StoredCurves};
use huntmap_scan::store::StoredMap;
use huntmap_scan::{LineResult, ScanSpec};
use std::path::Path;

/// The Hopf curve's samples along the other axis.
const HOPF_SAMPLES: usize = 41;

/// The critical curves of the finished lines of a scan (`None` for a line not done), in the
/// stored form; the engine's [`huntmap_scan::request::CurvesOf`].
pub fn compute(spec: &ScanSpec, lines: &[Option<LineResult>]) -> StoredCurves {
    let done: Vec<LineResult> = lines.iter().flatten().cloned().collect();
    let at: Vec<usize> = (0..lines.len()).filter(|&j| lines[j].is_some()).collect();
    let per_line = critical_curves(spec, &done).map(|c| {
        let mut v = vec![None; lines.len()];
        for (k, &j) in at.iter().enumerate() {
            v[j] = Some(LineCurves {
                line_value: c.line_values[k],
                v_linear: c.v_linear[k],
                v_fold: c.v_fold[k],
                v_leave_scan: c.v_leave_scan[k],
                v_fold_scan: c.v_fold_scan[k],
                fold_scan_refined: c.fold_scan_refined[k],
            });
        }
        v
    });
    StoredCurves {
        fingerprint: spec.fingerprint(),
        lines: per_line,
        hopf: hopf_samples(spec, HOPF_SAMPLES),
    }
}

/// The curves stored beside `map` in `dir`, or, where none fit it (a scan of an older
/// huntmap, a stopped one, a damaged file), computed now, with a note saying so.
pub fn stored_or_computed(dir: &Path, spec: &ScanSpec, map: &StoredMap) -> StoredCurves {
    let why = match critical::load(dir) {
        Ok(Some(c)) if c.fits(map) => return c,
        Ok(Some(_)) => "are of other lines than the map's".to_string(),
        Ok(None) => "are missing".to_string(),
        Err(e) => format!("cannot be used ({e})"),
    };
    eprintln!(
        "plot: the critical curves stored in {} {why}: computing them",
        dir.join(critical::FILE).display()
    );
    compute(spec, &map.lines)
}

/// `critical.csv`: per line, the linear critical speed v_L (Hopf of the centred equilibrium)
/// and the fold of the period-1 family (nonlinear critical speed, by continuation), beside the
/// scan's own boundaries where the centred state gives way (up ramp) and where hunting stops
/// (down ramp; the lowest hunting cell where the refinement stopped at an intermediate class,
/// `fold_scan_refined` false), and the width of the bistable band (v_L - fold). None is
/// written where v is not the ramped axis.
pub fn write_critical(dir: &Path, spec: &ScanSpec, c: &StoredCurves) -> Result<(), String> {
    let Some(rows) = c.per_line() else {
        return Ok(());
    };
    let (_, line) = spec.axes();
    let mut csv = Csv::new(&[
        line.param.name(),
        "v_linear",
        "v_fold",
        "v_leave_scan",
        "v_fold_scan",
        "fold_scan_refined",
        "bistable_width",
    ]);
    for r in rows {
        let width = match (r.v_linear, r.v_fold) {
            (Some(l), Some(f)) => Some(f7(l - f)),
            _ => None,
        };
        csv.row([
            f(r.line_value),
            opt(r.v_linear.map(f7)),
            opt(r.v_fold.map(f7)),
            opt(r.v_leave_scan.map(f7)),
            opt(r.v_fold_scan.map(f7)),
            r.fold_scan_refined.to_string(),
            opt(width),
        ]);
    }
    csv.write(&dir.join("critical.csv"))
}
