//! `huntmap trace --from results/<scan>`: curves seeded from a scan's refined boundaries.
//! Each class change the scan found is read as a bifurcation (the centred state to hunting:
//! Hopf; back: fold; within period-n motion: pitchfork, grazing of one wheelset, period
//! doubling) and traced by `huntmap_analysis::scan_curves` (the seeds, windows and stitching
//! live there). The curves are written to `curves.csv`, compared with every
//! boundary of their group (`comparison.csv`, the difference v_scan - v_curve on each line),
//! and drawn over the scan's region maps (`regions_w<k>_traced.png/svg`).

use crate::output::{ensure_dir, f, Csv};
use crate::plot_cmd::{plot_point, region_map};
use huntmap_analysis::from_scan::{group_boundaries, BoundaryKind, Group};
use huntmap_analysis::scan_curves::{trace_group, Traced};
use huntmap_plot::save_region_map;
use huntmap_scan::scanfile::parse;
use huntmap_scan::{store, LineResult, ScanSpec};
use std::path::Path;

/// What `huntmap trace --from` was asked for (the options of `huntmap trace` that apply).
pub struct FromScan<'a> {
    pub axis: Option<&'a str>,
    pub kind: Option<&'a str>,
    pub wheelset: Option<usize>,
    pub out: Option<&'a Path>,
    pub max_curves: usize,
}

pub fn run(a: &FromScan, dir: &Path, v_range: (f64, f64)) -> Result<(), String> {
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
    if let Some(ax) = a.axis {
        if ax != line_axis.param.name() {
            return Err(format!(
                "--axis {ax}: the scan's line parameter is {}",
                line_axis.param.name()
            ));
        }
    }
    let kinds: Option<BoundaryKind> = match a.kind {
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
    let out = a.out.map_or_else(|| dir.to_path_buf(), Path::to_path_buf);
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
            a.kind.map_or(String::new(), |k| format!(" of kind {k}"))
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
