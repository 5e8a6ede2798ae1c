//! Seeds for two-parameter tracing from a scan (`huntmap trace --from results/<scan>`): which
//! bifurcation a refined class change of the scan is, judged from its two region labels; the
//! attractor the scan found next to it, located on its family by one-parameter continuation in
//! v; and, once a curve is traced, its distance from the scan's boundaries of the same kind.

use crate::branches::{bogie_surfaces, follow, section_point, start_orbit};
use crate::error::AnalysisError;
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Param, Params};
use huntmap_scan::label::RegionLabel;
use huntmap_scan::{Boundary, LineResult, ScanSpec};

/// A class change of a scan read as a bifurcation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BoundaryKind {
    /// The centred state gives way to hunting: the Hopf point of the equilibrium (v_L).
    Hopf,
    /// Hunting gives way to the centred state: the fold of the period-n family (the nonlinear
    /// critical speed when ramped down).
    Fold,
    /// Same period and symmetry, another flange-contact count of one wheelset.
    Grazing,
    /// A symmetric orbit becomes asymmetric (same period).
    Pitchfork,
    /// The period doubles (or halves, ramped the other way).
    PeriodDoubling,
    /// Period-n motion gives way to quasi-periodic motion (a torus born at a Neimark-Sacker
    /// point), or back.
    NeimarkSacker,
}

impl BoundaryKind {
    pub fn name(self) -> &'static str {
        match self {
            BoundaryKind::Hopf => "hopf",
            BoundaryKind::Fold => "fold",
            BoundaryKind::Grazing => "grazing",
            BoundaryKind::Pitchfork => "pitchfork",
            BoundaryKind::PeriodDoubling => "period-doubling",
            BoundaryKind::NeimarkSacker => "neimark-sacker",
        }
    }

    /// The special point of a followed branch that is this boundary (None: Hopf, a point of the
    /// equilibrium, not of an orbit).
    pub fn special(self) -> Option<Kind> {
        match self {
            BoundaryKind::Hopf => None,
            BoundaryKind::Fold => Some(Kind::Fold),
            BoundaryKind::Grazing => Some(Kind::Grazing),
            BoundaryKind::Pitchfork => Some(Kind::Pitchfork),
            BoundaryKind::PeriodDoubling => Some(Kind::PeriodDoubling),
            BoundaryKind::NeimarkSacker => Some(Kind::NeimarkSacker),
        }
    }
}

/// A region label of a scan, as far as tracing needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Label {
    /// "SHM and 1-0-0": no flange contact (centred or a contact-free orbit).
    Centred,
    Periodic {
        n: u64,
        p: u64,
        q: u64,
        symmetric: bool,
    },
    QuasiPeriodic,
    /// Chaotic, unresolved, diverged.
    Other,
}

/// The tracing view of a label's text (read by the scan's own [`RegionLabel::parse`]).
fn parse_label(l: &str) -> Label {
    match RegionLabel::parse(l) {
        Some(RegionLabel::NoContact) => Label::Centred,
        Some(r @ RegionLabel::Periodic { n, p, q, .. }) => Label::Periodic {
            n,
            p,
            q,
            // A one-sided contact count (p != q) is asymmetric by itself.
            symmetric: r.is_symmetric(),
        },
        Some(RegionLabel::QuasiPeriodic) => Label::QuasiPeriodic,
        _ => Label::Other,
    }
}

/// The bifurcation a class change `before` → `after` (in ramp order) is, if it is one that
/// can be traced: the centred state to any other motion (Hopf), period-n hunting back to it
/// (fold); within period-n motion a
/// change of symmetry (pitchfork), of one wheelset's contact count (grazing), or of the period
/// by a factor of two (period doubling); between period-n and quasi-periodic motion
/// (Neimark-Sacker). Changes to or from chaotic, unresolved or diverged motion are not.
pub fn boundary_kind(before: &str, after: &str) -> Option<BoundaryKind> {
    match (parse_label(before), parse_label(after)) {
        // Whatever follows (a transient too slow to classify, even): the centred state has
        // lost its stability.
        (Label::Centred, Label::Centred) => None,
        (Label::Centred, _) => Some(BoundaryKind::Hopf),
        (Label::Periodic { .. }, Label::Centred) => Some(BoundaryKind::Fold),
        (Label::Periodic { .. }, Label::QuasiPeriodic)
        | (Label::QuasiPeriodic, Label::Periodic { .. }) => Some(BoundaryKind::NeimarkSacker),
        (
            Label::Periodic {
                n: n1,
                p: p1,
                q: q1,
                symmetric: s1,
            },
            Label::Periodic {
                n: n2,
                p: p2,
                q: q2,
                symmetric: s2,
            },
        ) => {
            if n2 == 2 * n1 || n1 == 2 * n2 {
                Some(BoundaryKind::PeriodDoubling)
            } else if n1 != n2 {
                None
            } else if s1 != s2 {
                Some(BoundaryKind::Pitchfork)
            } else if (p1, q1) != (p2, q2) {
                Some(BoundaryKind::Grazing)
            } else {
                None
            }
        }
        _ => None,
    }
}

/// Boundaries of one kind that one curve should explain: grazing boundaries of one wheelset
/// between one pair of labels; other kinds (the same event for every wheelset) from the first
/// mapped wheelset, all label pairs with the same period before the boundary together.
#[derive(Clone, Debug)]
pub struct Group {
    pub kind: BoundaryKind,
    /// The wheelset whose boundaries these are (0-based).
    pub wheelset: usize,
    /// The label pair (grazing only; empty otherwise).
    pub labels: (String, String),
    /// The period n of the motion before the boundaries (0: the centred state).
    pub period: u64,
    /// (line index, boundary), in line order.
    pub boundaries: Vec<(usize, Boundary)>,
}

/// The scan's refined boundaries grouped by what they are (see [`Group`]), in a stable order;
/// `wheelsets` restricts the grazing groups (all mapped ones when empty).
pub fn group_boundaries(spec: &ScanSpec, lines: &[LineResult], wheelsets: &[usize]) -> Vec<Group> {
    let first = spec.wheelsets.first().copied().unwrap_or(0);
    let mut groups: Vec<Group> = Vec::new();
    for l in lines {
        for b in &l.boundaries {
            let Some(kind) = boundary_kind(&b.before, &b.after) else {
                continue;
            };
            let period = match parse_label(&b.before) {
                Label::Periodic { n, .. } => n,
                _ => 0,
            };
            let (wheelset, labels) = if kind == BoundaryKind::Grazing {
                if !wheelsets.is_empty() && !wheelsets.contains(&b.wheelset) {
                    continue;
                }
                (b.wheelset, (b.before.clone(), b.after.clone()))
            } else {
                if b.wheelset != first {
                    continue;
                }
                (first, (String::new(), String::new()))
            };
            match groups.iter_mut().find(|g| {
                g.kind == kind && g.wheelset == wheelset && g.labels == labels && g.period == period
            }) {
                Some(g) => g.boundaries.push((l.index, b.clone())),
                None => groups.push(Group {
                    kind,
                    wheelset,
                    labels,
                    period,
                    boundaries: vec![(l.index, b.clone())],
                }),
            }
        }
    }
    groups.sort_by(|a, b| {
        (a.kind, a.period, a.wheelset, &a.labels).cmp(&(b.kind, b.period, b.wheelset, &b.labels))
    });
    groups
}

/// Where a traced curve starts: the scan's attractor just before a boundary.
#[derive(Clone, Debug)]
pub struct ScanSeed {
    /// The parameters of the boundary's line, v at the cell.
    pub params: Params,
    /// The cell's end state (on the attractor before the boundary).
    pub state: [f64; DIM],
    /// The ramp direction (+1 up in v, -1 down).
    pub dir: f64,
}

/// The seed of boundary `b` on line `line` of a scan ramped in v: the last grid cell before
/// the boundary in ramp order, its end state and its parameters.
pub fn seed_of(
    spec: &ScanSpec,
    line: &LineResult,
    b: &Boundary,
) -> Result<ScanSeed, AnalysisError> {
    let (ramp, _) = spec.axes();
    if ramp.param != Param::v {
        return Err(format!(
            "the scan {} is ramped in {}, not v: seeds are located by continuation in v",
            spec.name,
            ramp.param.name()
        )
        .into());
    }
    let dir = if spec.up { 1.0 } else { -1.0 };
    let cell = line
        .cells
        .iter()
        .filter(|c| dir * (b.from - c.value) >= -1e-9 * c.value.abs().max(1.0))
        .min_by(|a, c| (dir * (b.from - a.value)).total_cmp(&(dir * (b.from - c.value))))
        .ok_or_else(|| format!("no cell of line {} lies before v = {}", line.index, b.from))?;
    let params = huntmap_scan::cell::params_at(spec, line.value, cell.value)?;
    Ok(ScanSeed {
        params,
        state: cell.end_state,
        dir,
    })
}

/// The first special point of `kind` that `pick` accepts on the period-1 family through the
/// attractor reached from `x0` (a 60 s transient) at `base`, followed in v in direction `dir`
/// (+1/-1), v kept in `v_range`; with whether the family was followed on the half-period map (a
/// symmetric start orbit) rather than the full return map. `none` says what is missing when no
/// point is found.
pub fn locate_on_family(
    base: &Params,
    x0: &[f64],
    (kind, dir): (Kind, f64),
    v_range: (f64, f64),
    pick: &dyn Fn(&SpecialPoint) -> bool,
    none: &str,
) -> Result<(SpecialPoint, bool), AnalysisError> {
    let v_start = base.v;
    let b = Bogie::new(base.clone());
    let guess =
        section_point(&b, x0, 60.0).map_err(|e| format!("no hunting at v = {v_start}: {e}"))?;
    let start = start_orbit(&b, &guess, v_start)?;
    let form = start.formulation();
    let mut seed: Option<SpecialPoint> = None;
    let br = follow(
        base,
        Param::v,
        &start,
        form,
        dir,
        v_range,
        bogie_surfaces(base.eta),
        Some(vec![kind]),
        &mut |_, sp| {
            if let Some(g) = sp.iter().find(|s| pick(s)) {
                seed = Some(g.clone());
                return false;
            }
            true
        },
    )?;
    let seed = seed.ok_or_else(|| {
        format!(
            "{none} on the period-1 family from v = {v_start} ({} points, {})",
            br.points.len(),
            br.end
        )
    })?;
    Ok((seed, start.symmetric))
}

/// A traced curve against a scan boundary on one line.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The line axis' value.
    pub line_value: f64,
    /// The boundary's refined interval in v (ramp order) and its middle.
    pub v_from: f64,
    pub v_to: f64,
    /// The curve's v at the line value nearest the boundary (None: the curve does not reach
    /// the line).
    pub v_curve: Option<f64>,
}

impl Comparison {
    /// v_scan - v_curve.
    pub fn difference(&self) -> Option<f64> {
        self.v_curve.map(|v| 0.5 * (self.v_from + self.v_to) - v)
    }
}

/// Every v where the polyline `curve` of (v, a) points crosses a = `a` (linear in between).
pub fn crossings(curve: &[(f64, f64)], a: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for w in curve.windows(2) {
        let ((v0, a0), (v1, a1)) = (w[0], w[1]);
        if a0 == a {
            out.push(v0);
        } else if (a0 - a) * (a1 - a) < 0.0 {
            out.push(v0 + (v1 - v0) * (a - a0) / (a1 - a0));
        }
    }
    if let Some(&(v, la)) = curve.last() {
        if la == a && curve.len() > 1 {
            out.push(v);
        }
    }
    out
}

/// Each boundary against the curve (v, a): the curve's crossing of its line nearest to it.
pub fn compare(curve: &[(f64, f64)], boundaries: &[&Boundary]) -> Vec<Comparison> {
    boundaries
        .iter()
        .map(|b| {
            let at = b.at();
            let v_curve = crossings(curve, b.line_value)
                .into_iter()
                .min_by(|x, y| (x - at).abs().total_cmp(&(y - at).abs()));
            Comparison {
                line_value: b.line_value,
                v_from: b.from,
                v_to: b.to,
                v_curve,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_changes_read_as_bifurcations() {
        use BoundaryKind::*;
        assert_eq!(boundary_kind("SHM and 1-0-0", "1-2-2"), Some(Hopf));
        assert_eq!(boundary_kind("1-3-3 AS", "SHM and 1-0-0"), Some(Fold));
        assert_eq!(boundary_kind("1-2-2", "1-2-2 AS"), Some(Pitchfork));
        // A one-sided count is asymmetric: symmetric 1-2-2 to 1-2-1 breaks the symmetry.
        assert_eq!(boundary_kind("1-2-2", "1-2-1"), Some(Pitchfork));
        assert_eq!(boundary_kind("1-2-2", "1-1-1"), Some(Grazing));
        assert_eq!(boundary_kind("1-1-2", "1-2-2 AS"), Some(Grazing));
        assert_eq!(boundary_kind("1-2-2 AS", "2-4-4"), Some(PeriodDoubling));
        assert_eq!(boundary_kind("2-3-3", "1-2-2"), Some(PeriodDoubling));
        assert_eq!(boundary_kind("1-2-2", "3-6-6"), None);
        assert_eq!(boundary_kind("1-2-2", "chaotic"), None);
        assert_eq!(
            boundary_kind("quasi-periodic", "1-2-2"),
            Some(NeimarkSacker)
        );
        assert_eq!(
            boundary_kind("1-1-1 AS", "quasi-periodic"),
            Some(NeimarkSacker)
        );
        assert_eq!(boundary_kind("chaotic", "quasi-periodic"), None);
        assert_eq!(boundary_kind("1-2-2", "1-2-2"), None);
        assert_eq!(boundary_kind("SHM and 1-0-0", "unresolved"), Some(Hopf));
        assert_eq!(boundary_kind("SHM and 1-0-0", "SHM and 1-0-0"), None);
        assert_eq!(boundary_kind("unresolved", "SHM and 1-0-0"), None);
    }

    #[test]
    fn label_periods() {
        assert_eq!(
            parse_label("2-2-4"),
            Label::Periodic {
                n: 2,
                p: 2,
                q: 4,
                symmetric: false
            }
        );
        assert_eq!(
            parse_label("1-2-2"),
            Label::Periodic {
                n: 1,
                p: 2,
                q: 2,
                symmetric: true
            }
        );
        assert_eq!(parse_label("SHM and 1-0-0"), Label::Centred);
        assert_eq!(parse_label("1-2"), Label::Other);
        assert_eq!(parse_label("chaotic"), Label::Other);
    }

    #[test]
    fn crossings_of_a_polyline_and_the_nearest_one() {
        // A curve that turns back in a: v = 100 + 10 (a - 1)^2 for a in [0, 2] runs down and up.
        let curve: Vec<(f64, f64)> = (0..=20)
            .map(|i| {
                let a = i as f64 * 0.1;
                (100.0 + 10.0 * (a - 1.0) * (a - 1.0), a)
            })
            .collect();
        // Linear in between: exact at the vertices, within the chord's error between them.
        let c = crossings(&curve, 0.5);
        assert_eq!(c.len(), 1);
        assert!((c[0] - 102.5).abs() < 1e-9, "{c:?}");
        let folded: Vec<(f64, f64)> = curve.iter().map(|&(v, a)| (a * 10.0 + 90.0, v)).collect();
        // Now a = 100 + 10 (s - 1)^2 with v = 90 + 10 s: a = 102.5 at s = 0.5 and 1.5.
        let c = crossings(&folded, 102.5);
        assert_eq!(c.len(), 2, "{c:?}");
        let b = Boundary {
            wheelset: 0,
            line_value: 102.5,
            from: 104.0,
            to: 104.2,
            before: "1-2-2".into(),
            after: "1-1-1".into(),
        };
        let cmp = compare(&folded, &[&b]);
        assert!((cmp[0].v_curve.unwrap() - 105.0).abs() < 0.05, "{cmp:?}");
        assert!((cmp[0].difference().unwrap() + 0.9).abs() < 0.05);
        let far = Boundary {
            line_value: 200.0,
            ..b
        };
        assert_eq!(compare(&folded, &[&far])[0].v_curve, None);
    }
}
