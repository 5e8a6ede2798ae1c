//! The suspension match (the paper's section 4, made to answer a designer's question): the
//! (K_px, K_py) that maximises a chosen speed ([`Speed`]: by default the nonlinear critical
//! speed, below which every disturbance dies out; the paper's instability speed is kept) for
//! the worst wheel state, subject to requirements on the others (`linear-critical>=120`).
//! Every design carries every speed of every wheel state ([`StateSpeeds`]), so that a report
//! shows what the chosen optimum costs elsewhere. The grid is a scan (objective =
//! "instability", which stores every speed per cell); here: the objective, one design
//! evaluated for every wheel state, the Nelder-Mead refinement from the grid's best cells, the
//! jumps where families end.

use crate::speeds::{design_speeds, Speed, StateSpeeds};
use huntmap_model::{Param, Params};
use rayon::prelude::*;
use serde::Serialize;

/// The paper's matched box (section 4): K_px 18-22 MN/m, K_py 6-6.5 MN/m [N/m].
pub const PAPER_KPX: (f64, f64) = (18e6, 22e6);
pub const PAPER_KPY: (f64, f64) = (6e6, 6.5e6);

/// A requirement on a design: `speed` at least `min` [m/s] for every wheel state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Requirement {
    pub speed: Speed,
    pub min: f64,
}

impl Requirement {
    /// `SPEED>=V`, e.g. `linear-critical>=120`; the error names what is wrong.
    pub fn parse(s: &str) -> Result<Requirement, String> {
        let (name, v) = s
            .split_once(">=")
            .ok_or_else(|| format!("{s:?}: expected SPEED>=V, e.g. linear-critical>=120"))?;
        let speed = Speed::parse(name.trim()).ok_or_else(|| {
            format!(
                "{s:?}: unknown speed {:?} (expected {})",
                name.trim(),
                speed_names()
            )
        })?;
        let min: f64 = v
            .trim()
            .parse()
            .ok()
            .filter(|m: &f64| m.is_finite() && *m > 0.0)
            .ok_or_else(|| format!("{s:?}: {:?} is not a positive speed [m/s]", v.trim()))?;
        Ok(Requirement { speed, min })
    }

    pub fn met_by(&self, states: &[StateSpeeds]) -> bool {
        states
            .iter()
            .all(|s| s.get(self.speed).is_some_and(|v| v >= self.min))
    }
}

/// The speeds' names, for messages.
pub fn speed_names() -> String {
    Speed::ALL.map(|s| s.name()).join(", ")
}

/// What the match maximises: the worst (smallest) of `speed` over the wheel states, among the
/// designs that meet every requirement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Objective {
    pub speed: Speed,
    pub require: Vec<Requirement>,
}

impl Default for Objective {
    fn default() -> Self {
        Objective {
            speed: Speed::NonlinearCritical,
            require: vec![],
        }
    }
}

impl Objective {
    /// The objective's value of a design's states: the smallest of the speed over them; None
    /// where a state has no value or a requirement is not met.
    pub fn value(&self, states: &[StateSpeeds]) -> Option<f64> {
        if states.is_empty() || !self.require.iter().all(|r| r.met_by(states)) {
            return None;
        }
        states
            .iter()
            .map(|s| s.get(self.speed))
            .collect::<Option<Vec<f64>>>()?
            .into_iter()
            .reduce(f64::min)
    }
}

/// One design: per wheel state every speed with its kind, and the objective's value (None
/// where a state has no value or a requirement fails).
#[derive(Clone, Debug, Serialize)]
pub struct Design {
    pub k_px: f64,
    pub k_py: f64,
    pub states: Vec<StateSpeeds>,
    pub objective: Option<f64>,
}

impl Design {
    pub fn new(k_px: f64, k_py: f64, states: Vec<StateSpeeds>, o: &Objective) -> Design {
        let objective = o.value(&states);
        Design {
            k_px,
            k_py,
            states,
            objective,
        }
    }

    /// The worst (smallest) of a speed over the wheel states (None if a state has none).
    pub fn worst(&self, s: Speed) -> Option<f64> {
        self.states
            .iter()
            .map(|x| x.get(s))
            .collect::<Option<Vec<f64>>>()?
            .into_iter()
            .reduce(f64::min)
    }
}

/// The settings of a design's speeds (the window of `huntmap instability`, with the family
/// search and the way down).
pub fn objective_settings() -> crate::InstabilitySettings {
    let d = crate::InstabilitySettings::default();
    crate::speeds::objective_settings(d.v_min, d.v_max)
}

/// Every speed of the design (k_px, k_py) for each wheel state (in parallel), valued by `o`.
pub fn evaluate(states: &[Params], k_px: f64, k_py: f64, o: &Objective) -> Design {
    let r: Vec<StateSpeeds> = states
        .par_iter()
        .map(|base| {
            let mut p = base.clone();
            if let Err(e) = p
                .set(Param::K_px, k_px)
                .and_then(|_| p.set(Param::K_py, k_py))
            {
                return StateSpeeds::failed(format!("error: {e}"));
            }
            design_speeds(&p).unwrap_or_else(|e| StateSpeeds::failed(format!("error: {e}")))
        })
        .collect();
    Design::new(k_px, k_py, r, o)
}

/// An axis of a trade-off: a speed's worst case over the wheel states (the more the better),
/// or the primary yaw stiffness K_px itself (the less the better: curving wants it soft).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TradeOff {
    Speed(Speed),
    KPx,
}

impl TradeOff {
    /// `nonlinear-critical`, `linear-critical`, `instability` or `K_px`.
    pub fn parse(s: &str) -> Option<TradeOff> {
        if s == "K_px" {
            return Some(TradeOff::KPx);
        }
        Speed::parse(s).map(TradeOff::Speed)
    }

    pub fn name(self) -> &'static str {
        match self {
            TradeOff::Speed(s) => s.name(),
            TradeOff::KPx => "K_px",
        }
    }

    /// The value to maximise (K_px counts negatively).
    fn score(self, d: &Design) -> Option<f64> {
        match self {
            TradeOff::Speed(s) => d.worst(s),
            TradeOff::KPx => Some(-d.k_px),
        }
    }

    /// The value as reported (K_px in N/m, a speed in m/s).
    pub fn value(self, d: &Design) -> Option<f64> {
        match self {
            TradeOff::Speed(s) => d.worst(s),
            TradeOff::KPx => Some(d.k_px),
        }
    }
}

/// The designs no other design beats on both axes (at least as good on each, better on one),
/// among those with both values and meeting the objective's requirements (`objective` is
/// Some), ordered by the first axis, best first; each (K_px, K_py) once.
pub fn pareto_front(designs: &[Design], a: TradeOff, b: TradeOff) -> Vec<Design> {
    let scored: Vec<(&Design, f64, f64)> = designs
        .iter()
        .filter(|d| d.objective.is_some())
        .filter_map(|d| Some((d, a.score(d)?, b.score(d)?)))
        .collect();
    let mut front: Vec<(&Design, f64, f64)> = scored
        .iter()
        .filter(|(_, x, y)| {
            !scored
                .iter()
                .any(|(_, u, v)| u >= x && v >= y && (u > x || v > y))
        })
        .copied()
        .collect();
    front.sort_by(|p, q| q.1.total_cmp(&p.1).then(q.2.total_cmp(&p.2)));
    let mut out: Vec<Design> = vec![];
    for (d, _, _) in front {
        if !out.iter().any(|o| o.k_px == d.k_px && o.k_py == d.k_py) {
            out.push(d.clone());
        }
    }
    out
}

/// A design and its worst case over a tolerance box: the corners and centre of +-`tolerance`
/// (relative) around (K_px, K_py), each clamped into the match's box.
#[derive(Clone, Debug, Serialize)]
pub struct Robust {
    pub nominal: Design,
    pub tolerance: f64,
    /// The box's corners (the centre is the nominal design).
    pub corners: Vec<Design>,
    /// The smallest objective over the centre and corners (None where one has none).
    pub robust: Option<f64>,
}

/// The tolerance box of a design: its four corners at (1 +- tolerance) K_px, (1 +- tolerance)
/// K_py, clamped into [x0, x1] x [y0, y1].
pub fn tolerance_corners(
    (k_px, k_py): (f64, f64),
    tolerance: f64,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> [(f64, f64); 4] {
    let x = |f: f64| (k_px * f).clamp(x0, x1);
    let y = |f: f64| (k_py * f).clamp(y0, y1);
    let (lo, hi) = (1.0 - tolerance, 1.0 + tolerance);
    [
        (x(lo), y(lo)),
        (x(hi), y(lo)),
        (x(lo), y(hi)),
        (x(hi), y(hi)),
    ]
}

/// The worst case of `nominal` over its tolerance box, the corners evaluated by `eval`.
pub fn robust(
    eval: &(dyn Fn(f64, f64) -> Design + Sync),
    nominal: &Design,
    tolerance: f64,
    boxes: ((f64, f64), (f64, f64)),
) -> Robust {
    let corners: Vec<Design> =
        tolerance_corners((nominal.k_px, nominal.k_py), tolerance, boxes.0, boxes.1)
            .par_iter()
            .map(|&(x, y)| eval(x, y))
            .collect();
    let robust = std::iter::once(nominal)
        .chain(&corners)
        .map(|d| d.objective)
        .collect::<Option<Vec<f64>>>()
        .and_then(|v| v.into_iter().reduce(f64::min));
    Robust {
        nominal: nominal.clone(),
        tolerance,
        corners,
        robust,
    }
}

/// Where the surface jumps: two neighbouring designs of the grid (along K_px or K_py) whose
/// speeds (the objective's) for one wheel state differ by more than the threshold. On a smooth part
/// of the surface neighbours lie on one family and differ little; a jump is where the family
/// the up-ramp rule follows ends (or changes kind) and another takes over.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Jump {
    /// The wheel state (index into the states of the designs).
    pub state: usize,
    /// (K_px, K_py) of the two designs [N/m].
    pub from: (f64, f64),
    pub to: (f64, f64),
    pub v_from: f64,
    pub v_to: f64,
    pub kind_from: String,
    pub kind_to: String,
}

impl Jump {
    /// The size of the jump [m/s].
    pub fn size(&self) -> f64 {
        (self.v_to - self.v_from).abs()
    }
}

/// The jumps of more than `threshold` [m/s] between neighbouring designs of an `nx` x `ny` grid
/// (`designs` row by row, K_px fastest), per wheel state; designs without a value for the
/// state are left out. Largest first.
pub fn jumps(
    designs: &[Design],
    speed: Speed,
    (nx, ny): (usize, usize),
    threshold: f64,
) -> Vec<Jump> {
    let mut out = Vec::new();
    if designs.len() != nx * ny {
        return out;
    }
    let states = designs.first().map_or(0, |d| d.states.len());
    for state in 0..states {
        for j in 0..ny {
            for i in 0..nx {
                let a = &designs[j * nx + i];
                let right = (i + 1 < nx).then(|| &designs[j * nx + i + 1]);
                let up = (j + 1 < ny).then(|| &designs[(j + 1) * nx + i]);
                for b in [right, up].into_iter().flatten() {
                    let (sa, sb) = (&a.states[state], &b.states[state]);
                    let (Some(va), Some(vb)) = (sa.get(speed), sb.get(speed)) else {
                        continue;
                    };
                    if (vb - va).abs() > threshold {
                        out.push(Jump {
                            state,
                            from: (a.k_px, a.k_py),
                            to: (b.k_px, b.k_py),
                            v_from: va,
                            v_to: vb,
                            kind_from: sa.kind(speed).to_string(),
                            kind_to: sb.kind(speed).to_string(),
                        });
                    }
                }
            }
        }
    }
    out.sort_by(|p, q| q.size().total_cmp(&p.size()));
    out
}

/// Nelder-Mead maximisation of `f` over the box [x0, x1] x [y0, y1] (coordinates scaled to the
/// unit square, points clamped into it) from the simplex `start`, with at most `max_evals`
/// evaluations (whatever the tolerance); stops when the simplex is smaller than `tol` of the
/// box. Returns every evaluation in order. A point without a value counts as -infinity.
pub fn nelder_mead(
    f: &dyn Fn(f64, f64) -> Design,
    start: [(f64, f64); 3],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    max_evals: usize,
    tol: f64,
) -> Vec<Design> {
    let to_unit = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
    let from_unit = |(u, v): (f64, f64)| {
        (
            x0 + u.clamp(0.0, 1.0) * (x1 - x0),
            y0 + v.clamp(0.0, 1.0) * (y1 - y0),
        )
    };
    let mut evals: Vec<Design> = vec![];
    let max_evals = max_evals.min(500);
    let eval = |u: (f64, f64), evals: &mut Vec<Design>| -> Option<f64> {
        if evals.len() >= max_evals {
            return None;
        }
        let (x, y) = from_unit(u);
        let d = f(x, y);
        let v = d.objective.unwrap_or(f64::NEG_INFINITY);
        evals.push(d);
        Some(v)
    };
    let mut simplex: Vec<((f64, f64), f64)> = vec![];
    for p in start {
        let u = to_unit(p);
        let u = (u.0.clamp(0.0, 1.0), u.1.clamp(0.0, 1.0));
        match eval(u, &mut evals) {
            Some(v) => simplex.push((u, v)),
            None => return evals,
        }
    }
    let lerp = |a: (f64, f64), b: (f64, f64), t: f64| {
        let c = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        (c.0.clamp(0.0, 1.0), c.1.clamp(0.0, 1.0))
    };
    // Each iteration makes at least one evaluation, so max_evals bounds the loop.
    for _ in 0..max_evals {
        simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
        let size = simplex
            .iter()
            .map(|(u, _)| (u.0 - simplex[0].0 .0).hypot(u.1 - simplex[0].0 .1))
            .fold(0.0, f64::max);
        if size < tol {
            break;
        }
        let (best, worst) = (simplex[0], simplex[2]);
        let centroid = (
            0.5 * (simplex[0].0 .0 + simplex[1].0 .0),
            0.5 * (simplex[0].0 .1 + simplex[1].0 .1),
        );
        let Some(fr) = eval(lerp(centroid, worst.0, -1.0), &mut evals) else {
            break;
        };
        let r = lerp(centroid, worst.0, -1.0);
        if fr > best.1 {
            let e = lerp(centroid, worst.0, -2.0);
            let Some(fe) = eval(e, &mut evals) else {
                simplex[2] = (r, fr);
                break;
            };
            simplex[2] = if fe > fr { (e, fe) } else { (r, fr) };
        } else if fr > simplex[1].1 {
            simplex[2] = (r, fr);
        } else {
            let c = lerp(centroid, worst.0, 0.5);
            let Some(fc) = eval(c, &mut evals) else { break };
            if fc > worst.1 {
                simplex[2] = (c, fc);
            } else {
                // Shrink towards the best.
                for k in 1..3 {
                    let u = lerp(best.0, simplex[k].0, 0.5);
                    let Some(v) = eval(u, &mut evals) else {
                        return evals;
                    };
                    simplex[k] = (u, v);
                }
            }
        }
    }
    evals
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(x: f64, y: f64, v: Option<f64>) -> Design {
        graded(x, y, v, "")
    }

    fn graded(k_px: f64, k_py: f64, v: Option<f64>, kind: &str) -> Design {
        let s = StateSpeeds {
            v_instability: v,
            instability_kind: kind.into(),
            ..StateSpeeds::default()
        };
        Design {
            k_px,
            k_py,
            states: vec![s],
            objective: v,
        }
    }

    fn speeds(v_l: f64, v_nc: f64, v_i: f64) -> StateSpeeds {
        StateSpeeds {
            v_linear: Some(v_l),
            v_nonlinear_critical: Some(v_nc),
            v_instability: Some(v_i),
            ..StateSpeeds::default()
        }
    }

    #[test]
    fn the_objective_is_the_worst_state_among_designs_that_meet_the_requirements() {
        let new = speeds(107.0, 87.0, 116.0);
        let worn = speeds(74.0, 51.0, 119.0);
        let both = [new.clone(), worn.clone()];
        let o = Objective::default();
        assert_eq!(o.speed, Speed::NonlinearCritical);
        assert_eq!(o.value(&both), Some(51.0));
        let paper = Objective {
            speed: Speed::Instability,
            require: vec![],
        };
        assert_eq!(paper.value(&both), Some(116.0));
        // A requirement that a state misses makes the design infeasible (no value) ...
        let r = Requirement::parse("linear-critical>=80").unwrap();
        assert_eq!((r.speed, r.min), (Speed::LinearCritical, 80.0));
        let strict = Objective {
            speed: Speed::Instability,
            require: vec![r],
        };
        assert_eq!(strict.value(&both), None);
        assert_eq!(strict.value(std::slice::from_ref(&new)), Some(116.0));
        // ... and so does a state without the speed.
        let mut none = worn.clone();
        none.v_nonlinear_critical = None;
        assert_eq!(o.value(&[new, none]), None);
        assert_eq!(o.value(&[]), None);
    }

    fn two(k_px: f64, v_nc: f64, v_i: f64) -> Design {
        let s = speeds(100.0, v_nc, v_i);
        Design::new(k_px, 5e6, vec![s], &Objective::default())
    }

    #[test]
    fn the_pareto_front_keeps_the_designs_nothing_beats_on_both_axes() {
        let ds = vec![
            two(10e6, 90.0, 100.0),
            two(20e6, 95.0, 95.0),
            two(30e6, 85.0, 120.0),
            two(40e6, 84.0, 110.0), // beaten by 30e6 on both
            two(50e6, 95.0, 90.0),  // beaten by 20e6 on both
        ];
        let nc = TradeOff::parse("nonlinear-critical").unwrap();
        let inst = TradeOff::parse("instability").unwrap();
        let f = pareto_front(&ds, nc, inst);
        assert_eq!(
            f.iter().map(|d| d.k_px).collect::<Vec<_>>(),
            vec![20e6, 10e6, 30e6]
        );
        // Against K_px (the softer the better) the softest design always belongs.
        let k = TradeOff::parse("K_px").unwrap();
        let f = pareto_front(&ds, nc, k);
        assert_eq!(
            f.iter().map(|d| d.k_px).collect::<Vec<_>>(),
            vec![20e6, 10e6]
        );
        assert!(TradeOff::parse("kpx").is_none());
    }

    #[test]
    fn the_robust_value_is_the_worst_over_the_tolerance_box_clamped_into_the_box() {
        let c = tolerance_corners((20e6, 9.5e6), 0.1, (2e6, 100e6), (2e6, 10e6));
        assert_eq!(c[0], (18e6, 8.55e6));
        assert_eq!(c[3], (22e6, 10e6)); // clamped to the box's K_py 10 MN/m
                                        // A ridge: the objective falls off with K_py away from 9 MN/m.
        let eval = |x: f64, y: f64| {
            let v = 150.0 - 20.0 * ((y - 9e6) / 1e6).abs();
            Design::new(x, y, vec![speeds(100.0, v, v)], &Objective::default())
        };
        let nominal = eval(20e6, 9e6);
        let r = robust(&eval, &nominal, 0.1, ((2e6, 100e6), (2e6, 10e6)));
        assert_eq!(r.corners.len(), 4);
        assert!(
            (r.robust.unwrap() - (150.0 - 20.0 * 0.9)).abs() < 1e-9,
            "{r:?}"
        );
    }

    #[test]
    fn requirements_are_parsed_or_refused_with_the_reason() {
        let r = Requirement::parse(" nonlinear-critical >= 95.5 ").unwrap();
        assert_eq!((r.speed, r.min), (Speed::NonlinearCritical, 95.5));
        for (bad, says) in [
            ("linear-critical>120", "expected SPEED>=V"),
            ("linear>=120", "unknown speed \"linear\""),
            ("instability>=-3", "not a positive speed"),
            ("instability>=nan", "not a positive speed"),
        ] {
            let e = Requirement::parse(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn jumps_are_the_neighbour_pairs_beyond_the_threshold() {
        // A 3x2 grid, smooth (1 m/s a step) but for one family ending between columns 1 and 2
        // of the lower row, and one design without a value.
        let g = vec![
            graded(1.0, 1.0, Some(100.0), "fold"),
            graded(2.0, 1.0, Some(101.0), "fold"),
            graded(3.0, 1.0, Some(140.0), "period-doubling"),
            graded(1.0, 2.0, Some(100.5), "fold"),
            graded(2.0, 2.0, Some(101.5), "fold"),
            graded(3.0, 2.0, None, "error: x"),
        ];
        let j = jumps(&g, Speed::Instability, (3, 2), 5.0);
        assert_eq!(j.len(), 1, "{j:?}");
        assert_eq!((j[0].from, j[0].to), ((2.0, 1.0), (3.0, 1.0)));
        assert_eq!(
            (j[0].kind_from.as_str(), j[0].kind_to.as_str()),
            ("fold", "period-doubling")
        );
        assert!((j[0].size() - 39.0).abs() < 1e-12);
        // Below the smooth steps every pair is a jump (the 5 pairs with values on both sides).
        assert_eq!(jumps(&g, Speed::Instability, (3, 2), 0.1).len(), 5);
        // A grid that does not match its size gives nothing rather than a wrong pairing.
        assert!(jumps(&g, Speed::Instability, (2, 2), 0.1).is_empty());
    }

    #[test]
    fn nelder_mead_finds_the_top_of_a_hill_in_the_box() {
        // A smooth hill with its top at (30, 7) in a box of very different scales.
        let f = |x: f64, y: f64| {
            let v = 150.0 - ((x - 30.0) / 10.0).powi(2) - ((y - 7.0) / 0.5).powi(2);
            design(x, y, Some(v))
        };
        let e = nelder_mead(
            &f,
            [(20.0, 6.0), (25.0, 6.0), (20.0, 6.5)],
            (2.0, 100.0),
            (2.0, 10.0),
            200,
            1e-6,
        );
        let best = e
            .iter()
            .max_by(|a, b| a.objective.unwrap().total_cmp(&b.objective.unwrap()))
            .unwrap();
        assert!(
            (best.k_px - 30.0).abs() < 0.05 && (best.k_py - 7.0).abs() < 0.005,
            "{best:?}"
        );
        assert!(e.len() <= 200);
    }

    /// The search in the box [2, 10] x [2, 10] to a tolerance of 1e-9, in at most `max_evals`
    /// evaluations.
    fn in_square(
        f: &dyn Fn(f64, f64) -> Design,
        start: [(f64, f64); 3],
        max_evals: usize,
    ) -> Vec<Design> {
        nelder_mead(f, start, (2.0, 10.0), (2.0, 10.0), max_evals, 1e-9)
    }

    #[test]
    fn nelder_mead_stays_in_the_box_and_within_its_budget() {
        // The top lies outside the box: the search ends on its edge, never beyond.
        let f = |x: f64, y: f64| design(x, y, Some(x + y));
        let e = in_square(&f, [(5.0, 5.0), (6.0, 5.0), (5.0, 6.0)], 25);
        assert_eq!(e.len(), 25);
        assert!(e
            .iter()
            .all(|d| (2.0..=10.0).contains(&d.k_px) && (2.0..=10.0).contains(&d.k_py)));
        let best = e.iter().map(|d| d.objective.unwrap()).fold(0.0, f64::max);
        assert!(best > 19.0, "{best}");
        // Points without a value are never chosen over points with one.
        let g = |x: f64, y: f64| design(x, y, (x < 5.0).then_some(1.0 + y));
        let e = in_square(&g, [(4.0, 4.0), (6.0, 4.0), (4.0, 6.0)], 40);
        let top = e
            .iter()
            .filter_map(|d| d.objective.map(|o| (o, d.k_px)))
            .fold((0.0, 0.0), |m, p| if p.0 > m.0 { p } else { m });
        assert!(top.1 < 5.0 && top.0 > 8.0, "{top:?}");
    }
}
