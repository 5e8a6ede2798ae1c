//! Curves traced from a scan's boundaries (`huntmap trace --from results/<scan>`). Each class
//! change the scan found is read as a bifurcation (the centred state to hunting: Hopf; back:
//! fold; within period-n motion: pitchfork, grazing of one wheelset, period doubling); per kind
//! (and, for grazing, per wheelset and pair of classes) one boundary near the middle of its lines
//! seeds the curve ([`crate::from_scan::group_boundaries`]): the scan's attractor next to it is
//! located on its family by continuation in v (within two cells past the boundary), and the
//! special point found there is traced both ways across the group's lines and one line beyond
//! (the Hopf curve across the scan's whole range), the halves stitched into one curve, which is
//! compared with every boundary of its group.

use crate::curves::{bogie_hopf_curve, grazing_curve_through, singular_curve_through};
use crate::error::AnalysisError;
use crate::from_scan::{compare, locate_on_family, seed_of, BoundaryKind, Comparison, Group};
use huntmap_scan::{LineResult, ScanSpec};

/// One traced curve and how it compares with its group's boundaries.
pub struct Traced {
    pub kind: BoundaryKind,
    pub wheelset: usize,
    pub label: String,
    /// (v, line parameter).
    pub points: Vec<(f64, f64)>,
    /// What happened: the seed and the ends, or why there is no curve.
    pub note: String,
    pub comparisons: Vec<Comparison>,
}

/// Traces the curve of one group from its seed across `range` of the line parameter (the
/// scan's), looking for special points in `v_range`.
pub fn trace_group(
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
) -> Result<(Vec<(f64, f64)>, String), AnalysisError> {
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
        )
        .into());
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
    at.set(huntmap_model::Param::v, sp.param)?;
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
        ends.push(end.to_string());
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
