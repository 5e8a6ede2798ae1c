//! `huntmap trace --from results/<scan>`: curves seeded from a scan's refined boundaries.
//! Each class change the scan found is read as a bifurcation (the centred state to hunting:
//! Hopf; back: fold; within period-n motion: pitchfork, grazing of one wheelset, period
//! doubling); per kind (and, for grazing, per wheelset and pair of classes) one boundary near
//! the middle of its lines seeds the curve: the scan's attractor next to it is located on its
//! family by continuation in v (within two cells past the boundary), and the special point
//! found there is traced across the group's lines and one line beyond (the Hopf curve across
//! the scan's whole range). The curves are written to `curves.csv`, compared with every
//! boundary of their group (`comparison.csv`, the difference v_scan - v_curve on each line),
//! and drawn over the scan's region maps (`regions_w<k>_traced.png/svg`).

use crate::output::{ensure_dir, f, Csv};
use crate::plot_cmd::{plot_point, region_map};
use crate::trace::TraceArgs;
use huntmap_analysis::curves::{bogie_hopf_curve, grazing_curve_through, singular_curve_through};
use huntmap_analysis::from_scan::{
    compare, group_boundaries, locate_on_family, seed_of, BoundaryKind, Comparison, Group,
};
use huntmap_plot::save_region_map;
use huntmap_scan::scanfile::parse;
use huntmap_scan::{store, LineResult, ScanSpec};
use std::path::Path;

/// One traced curve and how it compares with its group's boundaries.
struct Traced {
    kind: BoundaryKind,
    wheelset: usize,
    label: String,
    /// (v, line parameter).
    points: Vec<(f64, f64)>,
    /// What happened: the seed and the ends, or why there is no curve.
    note: String,
    comparisons: Vec<Comparison>,
}

pub fn run(a: &TraceArgs, dir: &Path, v_range: (f64, f64)) -> Result<(), String> {
    let path = dir.join("map.bin");
    let map = store::load(&path)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| {
            format!(
                "--from {}: no map.bin there (run huntmap scan first)",
                dir.display()
            )
        })?;
    let spec = parse(&map.spec_text).map_err(|e| format!("{}: scan file: {e}", path.display()))?;
    let (ramp, line_axis) = spec.axes();
    if ramp.param != huntmap_model::Param::v {
        return Err(format!(
            "--from {}: the scan is ramped in {}; tracing from a scan needs a plane ramped in v",
            dir.display(),
            ramp.param.name()
        ));
    }
    if let Some(ax) = &a.axis {
        if ax != line_axis.param.name() {
            return Err(format!(
                "--axis {ax}: the scan's line parameter is {}",
                line_axis.param.name()
            ));
        }
    }
    let kinds: Option<BoundaryKind> = match a.kind.as_deref() {
        None | Some("all") => None,
        Some(k) => Some(
            [
                BoundaryKind::Hopf,
                BoundaryKind::Fold,
                BoundaryKind::Grazing,
                BoundaryKind::Pitchfork,
                BoundaryKind::PeriodDoubling,
                BoundaryKind::NeimarkSacker,
            ]
            .into_iter()
            .find(|b| b.name() == k)
            .ok_or_else(|| {
                format!(
                    "--kind {k:?}: with --from a scan, expected all, hopf, fold, grazing, pitchfork, period-doubling or neimark-sacker"
                )
            })?,
        ),
    };
    let lines: Vec<LineResult> = map.lines.iter().flatten().cloned().collect();
    if lines.is_empty() {
        return Err(format!(
            "--from {}: the scan has no finished line",
            dir.display()
        ));
    }
    let wheelsets: Vec<usize> = match a.wheelset {
        Some(w) if (1..=3).contains(&w) => vec![w - 1],
        Some(w) => return Err(format!("--wheelset {w}: expected 1, 2 or 3")),
        None => vec![],
    };
    let out = a.out.clone().unwrap_or_else(|| dir.to_path_buf());
    ensure_dir(&out)?;
    let range = (
        line_axis.from.min(line_axis.to),
        line_axis.from.max(line_axis.to),
    );
    let started = std::time::Instant::now();
    let groups: Vec<Group> = group_boundaries(&spec, &lines, &wheelsets)
        .into_iter()
        .filter(|g| kinds.is_none_or(|k| g.kind == k))
        .collect();
    if groups.is_empty() {
        return Err(format!(
            "--from {}: no boundary of the scan is a traceable bifurcation{}",
            dir.display(),
            a.kind
                .as_deref()
                .map_or(String::new(), |k| format!(" of kind {k}"))
        ));
    }
    // Hopf once, whatever the label pairs.
    let mut traced: Vec<Traced> = Vec::new();
    for g in groups.iter().take(a.max_curves) {
        let t0 = std::time::Instant::now();
        let mut t = trace_group(&spec, &lines, g, range, v_range);
        t.note = format!("{} ({:.1} s)", t.note, t0.elapsed().as_secs_f64());
        crate::say!("{}: {}", t.label, t.note);
        traced.push(t);
    }
    if groups.len() > a.max_curves {
        crate::say!(
            "{} more boundary groups not traced (--max-curves {})",
            groups.len() - a.max_curves,
            a.max_curves
        );
    }
    write(&out, &spec, &map.lines, line_axis.param.name(), &traced)?;
    crate::say!(
        "trace: {} curves from {} in {:.1} s, written to {}",
        traced.iter().filter(|t| !t.points.is_empty()).count(),
        dir.display(),
        started.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

/// Traces the curve of one group from its seed across `range` of the line parameter.
fn trace_group(
    spec: &ScanSpec,
    lines: &[LineResult],
    g: &Group,
    range: (f64, f64),
    v_range: (f64, f64),
) -> Traced {
    let label = match g.kind {
        BoundaryKind::Grazing => format!(
            "grazing w{} ({} / {})",
            g.wheelset + 1,
            g.labels.0,
            g.labels.1
        ),
        k if g.period > 1 => format!("{} of period {}", k.name(), g.period),
        k => k.name().to_string(),
    };
    let mut t = Traced {
        kind: g.kind,
        wheelset: g.wheelset,
        label,
        points: Vec::new(),
        note: String::new(),
        comparisons: Vec::new(),
    };
    let result = curve_of(spec, lines, g, range, v_range);
    match result {
        Ok((points, note)) => {
            let bs: Vec<_> = g.boundaries.iter().map(|(_, b)| b).collect();
            t.comparisons = compare(&points, &bs);
            let diffs: Vec<f64> = t
                .comparisons
                .iter()
                .filter_map(|c| c.difference())
                .map(f64::abs)
                .collect();
            // The scan's boundaries are located to its refinement tolerance (half a cell
            // without refinement).
            let tol = if spec.refine_tol > 0.0 {
                spec.refine_tol
            } else {
                0.5 * spec.axes().0.spacing()
            };
            let within = diffs.iter().filter(|d| **d <= tol).count();
            let worst = diffs.iter().copied().fold(0.0, f64::max);
            t.note = format!(
                "{note}; {} points; against {} scan boundaries: {} on the curve's lines, {within} within {tol} m/s, largest |v_scan - v_curve| {worst:.3} m/s",
                points.len(),
                t.comparisons.len(),
                diffs.len(),
            );
            t.points = points;
        }
        Err(e) => t.note = format!("not traced: {e}"),
    }
    t
}

/// The curve (v, a) of a group and a note on its seed and ends.
fn curve_of(
    spec: &ScanSpec,
    lines: &[LineResult],
    g: &Group,
    (lo, hi): (f64, f64),
    v_range: (f64, f64),
) -> Result<(Vec<(f64, f64)>, String), String> {
    let axis = spec.axes().1.param;
    if g.kind == BoundaryKind::Hopf {
        let c = bogie_hopf_curve(&spec.params, axis, (lo, hi), v_range)?;
        let pts = c.points.iter().map(|q| (q.p2, q.p1)).collect();
        return Ok((
            pts,
            format!("Hopf curve of the centred equilibrium, ended: {}", c.end),
        ));
    }
    if g.period == 0 {
        return Err(
            "the motion before these boundaries is not periodic (seeds start on the periodic side)"
                .into(),
        );
    }
    if g.period != 1 {
        return Err(format!(
            "the motion before these boundaries has period {}: only period-1 families are followed",
            g.period
        ));
    }
    // The seed: the group's boundary on its middle line.
    let (li, b) = &g.boundaries[g.boundaries.len() / 2];
    let line = lines
        .iter()
        .find(|l| l.index == *li)
        .ok_or("the seed's line is missing")?;
    let seed = seed_of(spec, line, b)?;
    let kind = g.kind.special().ok_or("no special point")?;
    let w = g.wheelset;
    let pick = move |s: &huntmap_detect::SpecialPoint| {
        kind != huntmap_detect::Kind::Grazing || s.wheelset == Some(w)
    };
    // The point must explain the boundary: it is looked for up to two cells past it.
    let reach = b.to + seed.dir * 2.0 * spec.axes().0.spacing();
    let window = if seed.dir > 0.0 {
        (v_range.0, v_range.1.min(reach))
    } else {
        (v_range.0.max(reach), v_range.1)
    };
    let (sp, symmetric) = locate_on_family(
        &seed.params,
        &seed.state,
        (kind, seed.dir),
        window,
        &pick,
        &format!(
            "no {} up to v = {reach:.3} (the boundary at line {} = {}: {:.3}..{:.3} m/s)",
            g.kind.name(),
            axis.name(),
            b.line_value,
            b.from,
            b.to
        ),
    )?;
    let mut at = seed.params.clone();
    let a0 = at.get(axis);
    at.set(huntmap_model::Param::v, sp.param)
        .map_err(|e| e.to_string())?;
    // Both ways from the seed's line across the group's lines and one line beyond, within the
    // scan's range.
    let step = spec.axes().1.spacing();
    let (glo, ghi) = g
        .boundaries
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (_, b)| {
            (l.min(b.line_value), h.max(b.line_value))
        });
    let (lo, hi) = ((glo - step).max(lo), (ghi + step).min(hi));
    let mut halves = Vec::new();
    let mut ends = Vec::new();
    for to in [lo, hi] {
        if to == a0 {
            halves.push(vec![(sp.param, a0)]);
            continue;
        }
        let (pts, end) = match g.kind {
            BoundaryKind::Grazing => {
                let c = grazing_curve_through(&seed.params, axis, to, w, &sp, v_range)?;
                (
                    c.points.iter().map(|q| (q.p1, q.p2)).collect::<Vec<_>>(),
                    c.end,
                )
            }
            _ => {
                let c = singular_curve_through(
                    &seed.params,
                    axis,
                    to,
                    (&sp, symmetric),
                    kind,
                    v_range,
                )?;
                (
                    c.points.iter().map(|q| (q.p1, q.p2)).collect::<Vec<_>>(),
                    c.end,
                )
            }
        };
        halves.push(pts);
        ends.push(end);
    }
    let mut pts: Vec<(f64, f64)> = halves[0].iter().rev().copied().collect();
    pts.extend(halves[1].iter().skip(1).copied());
    Ok((
        pts,
        format!(
            "seeded on line {} = {} at v = {:.4} m/s (scan boundary {:.4}..{:.4}), ends: {}",
            axis.name(),
            a0,
            sp.param,
            b.from,
            b.to,
            ends.join("; ")
        ),
    ))
}

fn write(
    out: &Path,
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
    axis: &str,
    traced: &[Traced],
) -> Result<(), String> {
    let mut csv = Csv::new(&["curve", "kind", "wheelset", "v", axis]);
    for (k, t) in traced.iter().enumerate() {
        for &(v, a) in &t.points {
            csv.row([
                k.to_string(),
                t.kind.name().to_string(),
                (t.wheelset + 1).to_string(),
                f(v),
                f(a),
            ]);
        }
    }
    csv.write(&out.join("curves.csv"))?;
    let mut cmp = Csv::new(&[
        "curve",
        "kind",
        "wheelset",
        axis,
        "v_scan",
        "v_from",
        "v_to",
        "v_curve",
        "difference",
    ]);
    for (k, t) in traced.iter().enumerate() {
        for c in &t.comparisons {
            cmp.row([
                k.to_string(),
                t.kind.name().to_string(),
                (t.wheelset + 1).to_string(),
                f(c.line_value),
                f(0.5 * (c.v_from + c.v_to)),
                f(c.v_from),
                f(c.v_to),
                c.v_curve.map_or(String::new(), f),
                c.difference().map_or(String::new(), f),
            ]);
        }
    }
    cmp.write(&out.join("comparison.csv"))?;
    // Bright hues that stand out from the class colours and the black boundaries; each map
    // numbers its own curves.
    const COLORS: [(u8, u8, u8); 8] = [
        (220, 20, 60),
        (255, 215, 0),
        (255, 0, 255),
        (0, 255, 255),
        (255, 140, 0),
        (0, 255, 0),
        (0, 90, 181),
        (139, 69, 19),
    ];
    for &w in &spec.wheelsets {
        let mut map = region_map(spec, lines, w, crate::plot_cmd::MapKind::Primary);
        let shown = traced.iter().filter(|t| {
            !t.points.is_empty() && (t.kind != BoundaryKind::Grazing || t.wheelset == w)
        });
        for (k, t) in shown.enumerate() {
            let pts = t
                .points
                .iter()
                .map(|&(v, a)| plot_point(spec, v, a))
                .collect();
            map = map.with_curve(
                format!("traced: {}", t.label),
                COLORS[k % COLORS.len()],
                pts,
            );
        }
        save_region_map(&map, &out.join(format!("regions_w{}_traced", w + 1)))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
