//! Boundary refinement by bisection along the ramped axis: where two neighbouring cells of a
//! line differ in a mapped wheelset's region label, the interval [a, b] (in ramp order) is halved
//! until it is no longer than the scan's tolerance, keeping a label change inside it:
//! label(m) = label(a) moves a to m, anything else moves b to m. Every evaluation starts from
//! the attractor of cell a (a ramp step from a straight to m), so the value m alone determines
//! it and evaluations are shared between the wheelsets of one interval.
//!
//! Changes between two of the paper's gray classes (quasi-periodic, chaotic, unresolved) and
//! diverged are not refined: inside a chaotic region the label flips from cell to cell and
//! bisection would only chase that.

use crate::cell::{evaluate_warm, params_at, warm_start, Cell};
use crate::classify::Kind;
use crate::error::ScanError;
use crate::label::region_label;
use crate::scanfile::ScanSpec;
use serde::{Deserialize, Serialize};

/// A located class change of one wheelset on one line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    /// 0-based wheelset.
    pub wheelset: usize,
    /// The line axis' value.
    pub line_value: f64,
    /// The final interval along the ramped axis, in ramp order: `from` has label `before`.
    pub from: f64,
    pub to: f64,
    pub before: String,
    pub after: String,
}

impl Boundary {
    /// The boundary's location: the middle of the final interval.
    pub fn at(&self) -> f64 {
        0.5 * (self.from + self.to)
    }
}

/// Bisection steps per interval at most (2^-64 of any interval is below the float spacing).
const MAX_HALVINGS: usize = 64;

/// Neither periodic nor stationary.
fn gray(a: &crate::classify::Attractor) -> bool {
    !matches!(a.kind, Kind::Periodic | Kind::Stationary)
}

/// Refines every label change of the line's sweep `cells` (made going up, or down); returns the
/// boundaries and the evaluations spent.
pub fn refine_line(
    spec: &ScanSpec,
    line_value: f64,
    cells: &[Cell],
    up: bool,
) -> Result<(Vec<Boundary>, usize), ScanError> {
    let mut order: Vec<usize> = (0..cells.len()).collect();
    if !up {
        order.reverse();
    }
    let mut out = Vec::new();
    let mut evals = 0;
    for w in order.windows(2) {
        let (a, b) = (&cells[w[0]], &cells[w[1]]);
        // Evaluations in this interval, by value (each depends only on the value).
        let mut memo: Vec<Cell> = Vec::new();
        for &ws in &spec.wheelsets {
            let (la, lb) = (
                region_label(&a.attractor, ws),
                region_label(&b.attractor, ws),
            );
            if la == lb || (gray(&a.attractor) && gray(&b.attractor)) {
                continue;
            }
            let (mut lo, mut hi) = (a.value, b.value);
            let mut l_hi = lb;
            // At most MAX_HALVINGS, none once the midpoint rounds onto an end: no tolerance
            // (one below the float spacing of the axis) can keep the loop going.
            for _ in 0..MAX_HALVINGS {
                let m = 0.5 * (lo + hi);
                if spec.refine_tol <= 0.0
                    || (hi - lo).abs() <= spec.refine_tol
                    || m == lo
                    || m == hi
                {
                    break;
                }
                let c = match memo.iter().find(|c| c.value.to_bits() == m.to_bits()) {
                    Some(c) => c.clone(),
                    None => {
                        let p = params_at(spec, line_value, m)?;
                        let c = evaluate_warm(spec, &p, m, warm_start(a))?;
                        evals += 1;
                        memo.push(c.clone());
                        c
                    }
                };
                let lm = region_label(&c.attractor, ws);
                if lm == la {
                    lo = m;
                } else {
                    hi = m;
                    l_hi = lm;
                }
            }
            out.push(Boundary {
                wheelset: ws,
                line_value,
                from: lo,
                to: hi,
                before: la,
                after: l_hi,
            });
        }
    }
    Ok((out, evals))
}

#[cfg(test)]
mod tests {
    use crate::scanfile::parse;

    /// A tolerance below the float spacing of the axis (the scan file refuses it; here it is
    /// forced past the check) ends after at most 64 halvings per boundary, with the final
    /// interval at the float spacing of v.
    #[test]
    fn bisection_ends_below_the_float_spacing() {
        let text = include_str!("../../../scans/quick-test.toml");
        let mut spec = parse(text).unwrap();
        spec.refine_tol = 1e-300;
        let line = crate::grid::run_line(&spec, 0, &|| {}).unwrap();
        assert!(!line.boundaries.is_empty());
        for b in &line.boundaries {
            let width = (b.to - b.from).abs();
            assert!(
                width > 0.0 && width <= 4.0 * f64::EPSILON * b.to.abs(),
                "{b:?}"
            );
        }
        let per_interval = 64 * spec.wheelsets.len();
        assert!(
            line.refine_evals <= per_interval * (spec.x.points - 1),
            "{}",
            line.refine_evals
        );
    }
}
