//! Several starts per cell, and the distinct attractors they reach: the multi-start machinery
//! below the region maps (and the studies that need every coexisting attractor).
//!
//! A cell of a line may be reached by the up ramp, the down ramp and any extra start of the
//! scan file. Two attractors are the same when they are of the same kind and, for periodic
//! ones, have the same period n, the same sigma_t points (ydot_t on y_t = 0, as a set, since a
//! period may be recorded from any of its points), the same flange impacts per wheelset and
//! period, and the same impact velocities, each to the relative tolerance [`SAME_TOL`]. An
//! asymmetric orbit and its mirror image under S = -I (Eq.(13) order; the left and right
//! flanges exchanged: p and q swapped, impact velocities negated) are one entry marked as a
//! mirror pair. Attractors that are neither periodic nor stationary are compared by kind only.

use crate::classify::{Attractor, Kind, WheelsetClass};
use serde::{Deserialize, Serialize};

/// Relative tolerance for two attractors' section values to agree: lists of values (impact
/// velocities, sigma_t points) are compared to this fraction of their largest magnitude, as
/// the classification compares section points to a fraction of their scale (a small impact
/// velocity near a grazing converges slowly, so a per-value relative test would split one
/// orbit recorded twice).
pub const SAME_TOL: f64 = 1e-2;
/// Absolute floor of that comparison [m/s, s].
const FLOOR: f64 = 1e-6;

/// Which start reached an attractor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Start {
    /// The up ramp (warm starts along the line from the scan's initial state).
    Up,
    /// The down ramp (from the hunting state found at the top of the line).
    Down,
    /// Extra start k (0-based) of the scan file's `[[starts]]`, cold at every cell.
    Extra(usize),
}

impl Start {
    /// "up", "down", "start1", ...
    pub fn name(&self) -> String {
        match self {
            Start::Up => "up".into(),
            Start::Down => "down".into(),
            Start::Extra(k) => format!("start{}", k + 1),
        }
    }
}

/// How two attractors relate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    Same,
    /// Each is the other's mirror image under S.
    Mirror,
    Different,
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_TOL * a.abs().max(b.abs()) + FLOOR
}

fn close_lists(a: &[f64], b: &[f64], sign: f64) -> bool {
    let scale = a.iter().chain(b).fold(0.0_f64, |m, v| m.max(v.abs()));
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - sign * y).abs() <= SAME_TOL * scale + FLOOR)
}

fn sorted(v: &[f64]) -> Vec<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s
}

fn same_wheelset(a: &WheelsetClass, b: &WheelsetClass) -> bool {
    a.p == b.p
        && a.q == b.q
        && close_lists(&a.impact_velocities_right, &b.impact_velocities_right, 1.0)
        && close_lists(&a.impact_velocities_left, &b.impact_velocities_left, 1.0)
        && close(a.max_abs_y, b.max_abs_y)
}

fn mirror_wheelset(a: &WheelsetClass, b: &WheelsetClass) -> bool {
    a.p == b.q
        && a.q == b.p
        && close_lists(&a.impact_velocities_right, &b.impact_velocities_left, -1.0)
        && close_lists(&a.impact_velocities_left, &b.impact_velocities_right, -1.0)
        && close(a.max_abs_y, b.max_abs_y)
}

/// How `a` and `b` relate (see the module docs).
pub fn relation(a: &Attractor, b: &Attractor) -> Relation {
    if a.kind != b.kind {
        return Relation::Different;
    }
    if a.kind != Kind::Periodic {
        return Relation::Same;
    }
    let period = match (a.period, b.period) {
        (Some(x), Some(y)) => close(x, y),
        _ => false,
    };
    if a.n != b.n || !period {
        return Relation::Different;
    }
    let pairs = || a.wheelsets.iter().zip(&b.wheelsets);
    if a.symmetric == b.symmetric
        && close_lists(&sorted(&a.sigma_t), &sorted(&b.sigma_t), 1.0)
        && pairs().all(|(x, y)| same_wheelset(x, y))
    {
        return Relation::Same;
    }
    if a.symmetric == Some(false)
        && b.symmetric == Some(false)
        && pairs().all(|(x, y)| mirror_wheelset(x, y))
    {
        return Relation::Mirror;
    }
    Relation::Different
}

/// One distinct attractor of a cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Found<'a> {
    /// The first start's attractor (in the order the starts were given).
    pub attractor: &'a Attractor,
    /// Every start that reached it or its mirror image, in order.
    pub starts: Vec<Start>,
    /// Its mirror image was reached too (folded into this entry).
    pub mirror_pair: bool,
}

/// The distinct attractors among those reached by the starts, in the order of first arrival.
pub fn distinct<'a>(reached: impl IntoIterator<Item = (Start, &'a Attractor)>) -> Vec<Found<'a>> {
    let mut out: Vec<Found<'a>> = Vec::new();
    for (start, a) in reached {
        let hit = out
            .iter_mut()
            .map(|f| {
                let r = relation(f.attractor, a);
                (f, r)
            })
            .find(|(_, r)| *r != Relation::Different);
        match hit {
            Some((f, r)) => {
                if !f.starts.contains(&start) {
                    f.starts.push(start);
                }
                f.mirror_pair |= r == Relation::Mirror;
            }
            None => out.push(Found {
                attractor: a,
                starts: vec![start],
                mirror_pair: false,
            }),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ws(p: usize, q: usize, right: Vec<f64>, left: Vec<f64>) -> WheelsetClass {
        WheelsetClass {
            symbol: format!("1-{p}-{q}"),
            p: Some(p),
            q: Some(q),
            symmetric: Some(false),
            impact_velocities_right: right,
            impact_velocities_left: left,
            max_abs_y: 0.0105,
        }
    }

    fn orbit(symmetric: bool, w: Vec<WheelsetClass>, sigma: Vec<f64>) -> Attractor {
        Attractor {
            kind: Kind::Periodic,
            n: Some(1),
            period: Some(0.31),
            symmetric: Some(symmetric),
            wheelsets: w,
            lyapunov: None,
            sigma_t: sigma,
            diverged: None,
            growth: None,
        }
    }

    fn asym() -> Attractor {
        let w = || ws(1, 2, vec![0.05, 0.02], vec![-0.04]);
        orbit(false, vec![w(), w(), w()], vec![0.12])
    }

    fn mirror() -> Attractor {
        let w = || ws(2, 1, vec![0.04], vec![-0.05, -0.02]);
        orbit(false, vec![w(), w(), w()], vec![0.09])
    }

    #[test]
    fn same_within_tolerance_and_not_beyond() {
        let a = asym();
        let mut b = asym();
        b.sigma_t[0] *= 1.0 + 0.5 * SAME_TOL;
        assert_eq!(relation(&a, &b), Relation::Same);
        b.sigma_t[0] = a.sigma_t[0] * (1.0 + 3.0 * SAME_TOL);
        assert_eq!(relation(&a, &b), Relation::Different);
    }

    #[test]
    fn mirror_images_are_one_entry() {
        let (a, m) = (asym(), mirror());
        assert_eq!(relation(&a, &m), Relation::Mirror);
        let d = distinct([(Start::Up, &a), (Start::Down, &m), (Start::Extra(0), &a)]);
        assert_eq!(d.len(), 1);
        assert!(d[0].mirror_pair);
        assert_eq!(d[0].starts, vec![Start::Up, Start::Down, Start::Extra(0)]);
        // A symmetric orbit with the same counts is no mirror of an asymmetric one.
        let mut s = mirror();
        s.symmetric = Some(true);
        assert_eq!(relation(&a, &s), Relation::Different);
    }

    #[test]
    fn kinds_and_periods_separate() {
        let a = asym();
        let mut b = asym();
        b.n = Some(2);
        assert_eq!(relation(&a, &b), Relation::Different);
        let mut c = asym();
        c.kind = Kind::Stationary;
        let d = distinct([(Start::Up, &c), (Start::Down, &a), (Start::Extra(1), &c)]);
        assert_eq!(d.len(), 2);
        assert_eq!(d[0].starts, vec![Start::Up, Start::Extra(1)]);
        assert!(!d[1].mirror_pair);
    }
}
