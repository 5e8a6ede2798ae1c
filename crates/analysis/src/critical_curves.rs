//! The two curves that bound the bistable band of a (v, *) scan, computed exactly and set
//! beside the scan's own boundaries: the Hopf curve of the centred equilibrium (the linear
//! critical speed v_L, bisected on the spectral abscissa of the exact Jacobian) and the fold
//! of the period-1 hunting family (the nonlinear critical speed), located by one-parameter
//! continuation in v from the lowest hunting cell of each line's down ramp. Between the two
//! the centred running and hunting coexist.

use crate::from_scan::locate_on_family;
use huntmap_detect::Kind as Special;
use huntmap_model::linear::linear_critical_speed;
use huntmap_model::Param;
use huntmap_scan::cell::params_at;
use huntmap_scan::classify::Kind;
use huntmap_scan::{LineResult, ScanSpec};
use rayon::prelude::*;

/// The curves of a scan, one entry per line (line-axis value).
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalCurves {
    /// The line axis' values.
    pub line_values: Vec<f64>,
    /// v_L on each line [m/s] (None: no Hopf point in (1, 500) m/s).
    pub v_linear: Vec<Option<f64>>,
    /// The fold of the period-1 family on each line [m/s] (None: no down ramp, no period-1
    /// hunting at its lowest hunting cell, or no fold on that family).
    pub v_fold: Vec<Option<f64>>,
    /// The scan's up-ramp boundary where the centred state gives way to motion [m/s] (the
    /// first mapped wheelset's labels).
    pub v_leave_scan: Vec<Option<f64>>,
    /// The scan's down-ramp boundary where hunting gives way to the centred state [m/s]: the
    /// refined boundary, or, where the refinement of the last interval stopped at an
    /// intermediate class, the lowest hunting cell (then `fold_scan_refined` is false).
    pub v_fold_scan: Vec<Option<f64>>,
    pub fold_scan_refined: Vec<bool>,
}

fn centred(k: Kind) -> bool {
    matches!(k, Kind::Stationary)
}

/// The lowest hunting cell of a down ramp (ascending cells): the cell above the first
/// stationary one met going down.
fn lowest_hunting(down: &[huntmap_scan::Cell]) -> Option<usize> {
    let k = (0..down.len())
        .rev()
        .find(|&i| centred(down[i].attractor.kind))?;
    (k + 1 < down.len()).then_some(k + 1)
}

/// The first boundary of wheelset `w` in `bs` where the centred state gives way to motion
/// (`leaving`), or motion to the centred state, in ramp order.
fn scanned(bs: &[huntmap_scan::Boundary], w: usize, leaving: bool) -> Option<f64> {
    bs.iter()
        .filter(|b| b.wheelset == w)
        .find(|b| {
            let shm = |l: &str| l.starts_with("SHM");
            if leaving {
                shm(&b.before) && !shm(&b.after)
            } else {
                !shm(&b.before) && shm(&b.after)
            }
        })
        .map(|b| b.at())
}

/// The critical curves of a scan ramped in v; None when v is not the ramped axis.
pub fn critical_curves(spec: &ScanSpec, lines: &[LineResult]) -> Option<CriticalCurves> {
    let (ramp, _) = spec.axes();
    if ramp.param != Param::v {
        return None;
    }
    let w = spec.wheelsets.first().copied().unwrap_or(0);
    #[allow(clippy::type_complexity)]
    let per_line: Vec<(
        f64,
        Option<f64>,
        Option<f64>,
        Option<f64>,
        Option<f64>,
        bool,
    )> = lines
        .par_iter()
        .with_max_len(1)
        .map(|l| {
            let base = params_at(spec, l.value, ramp.from).ok();
            let v_l = base
                .as_ref()
                .and_then(|p| linear_critical_speed(p, 500.0).ok())
                .map(|c| c.v_linear);
            let down: &[huntmap_scan::Cell] = if spec.both {
                &l.down
            } else if !spec.up {
                &l.cells
            } else {
                &[]
            };
            let fold = lowest_hunting(down).and_then(|i| {
                let c = &down[i];
                if c.attractor.kind != Kind::Periodic || c.attractor.n != Some(1) {
                    return None;
                }
                let p = params_at(spec, l.value, c.value).ok()?;
                let lo = (ramp.from - 0.25 * (ramp.to - ramp.from)).max(1.0);
                locate_on_family(
                    &p,
                    &c.end_state,
                    (Special::Fold, -1.0),
                    (lo, c.value),
                    &|s| s.kind == Special::Fold,
                    "no fold",
                )
                .ok()
                .map(|(s, _)| s.param)
            });
            let (up_b, down_b) = if spec.both {
                (&l.boundaries, &l.down_boundaries)
            } else if spec.up {
                (&l.boundaries, &l.down_boundaries)
            } else {
                (&l.down_boundaries, &l.boundaries)
            };
            let refined = scanned(down_b, w, false);
            let fold_scan = refined.or_else(|| lowest_hunting(down).map(|i| down[i].value));
            (
                l.value,
                v_l,
                fold,
                scanned(up_b, w, true),
                fold_scan,
                refined.is_some(),
            )
        })
        .collect();
    Some(CriticalCurves {
        line_values: per_line.iter().map(|r| r.0).collect(),
        v_linear: per_line.iter().map(|r| r.1).collect(),
        v_fold: per_line.iter().map(|r| r.2).collect(),
        v_leave_scan: per_line.iter().map(|r| r.3).collect(),
        v_fold_scan: per_line.iter().map(|r| r.4).collect(),
        fold_scan_refined: per_line.iter().map(|r| r.5).collect(),
    })
}

/// v_L along the other axis of a plane with v on one axis, at `n` evenly spaced values of it:
/// (value, v_L), v_L NaN where no Hopf point lies in (1, 500) m/s; None without a v axis.
pub fn hopf_samples(spec: &ScanSpec, n: usize) -> Option<Vec<(f64, f64)>> {
    let other = if spec.x.param == Param::v {
        &spec.y
    } else if spec.y.param == Param::v {
        &spec.x
    } else {
        return None;
    };
    let n = n.clamp(2, 1000);
    Some(
        (0..n)
            .into_par_iter()
            .map(|k| {
                let o = other.from + (other.to - other.from) * k as f64 / (n - 1) as f64;
                let mut p = spec.params.clone();
                let v = p
                    .set(other.param, o)
                    .ok()
                    .and_then(|_| linear_critical_speed(&p, 500.0).ok())
                    .map_or(f64::NAN, |c| c.v_linear);
                (o, v)
            })
            .collect(),
    )
}
