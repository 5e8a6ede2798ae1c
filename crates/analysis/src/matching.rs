//! The paper's section-4 suspension matching: the (K_px, K_py) that maximises the instability
//! speed of period-1 hunting (by the up-ramp rule of [`crate::instability`]) for the worst
//! wheel state. The grid is a scan (objective = "instability", run by the scan engine); here:
//! one design evaluated for every wheel state, the Nelder-Mead refinement from the grid's best
//! cells, and the regions within a margin of the optimum as contours of the grid.

use crate::instability::{instability, InstabilitySettings};
use huntmap_model::{Param, Params};
use rayon::prelude::*;
use serde::Serialize;

/// One design: per wheel state the instability speed and its kind; the objective is their
/// minimum (None where a state has no value).
#[derive(Clone, Debug, Serialize)]
pub struct Design {
    pub k_px: f64,
    pub k_py: f64,
    pub v_instability: Vec<Option<f64>>,
    pub kind: Vec<String>,
    pub objective: Option<f64>,
}

/// The settings of the objective: the up-ramp rule without the family listing or the way
/// down (the match needs only v_instability).
pub fn objective_settings() -> InstabilitySettings {
    InstabilitySettings {
        families: false,
        down: false,
        ..InstabilitySettings::default()
    }
}

/// Evaluates the design (k_px, k_py) for each wheel state (in parallel).
pub fn evaluate(states: &[Params], k_px: f64, k_py: f64) -> Design {
    let s = objective_settings();
    let r: Vec<(Option<f64>, String)> = states
        .par_iter()
        .map(|base| {
            let mut p = base.clone();
            if let Err(e) = p
                .set(Param::K_px, k_px)
                .and_then(|_| p.set(Param::K_py, k_py))
            {
                return (None, format!("error: {e}"));
            }
            match instability(&p, &s) {
                Ok(r) => (r.v_instability, r.instability_kind.unwrap_or_default()),
                Err(e) => (None, format!("error: {e}")),
            }
        })
        .collect();
    let objective = if r.iter().all(|x| x.0.is_some()) {
        r.iter().filter_map(|x| x.0).reduce(f64::min)
    } else {
        None
    };
    Design {
        k_px,
        k_py,
        v_instability: r.iter().map(|x| x.0).collect(),
        kind: r.into_iter().map(|x| x.1).collect(),
        objective,
    }
}

/// Where the surface jumps: two neighbouring designs of the grid (along K_px or K_py) whose
/// instability speeds for one wheel state differ by more than the threshold. On a smooth part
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
pub fn jumps(designs: &[Design], nx: usize, ny: usize, threshold: f64) -> Vec<Jump> {
    let mut out = Vec::new();
    if designs.len() != nx * ny {
        return out;
    }
    let states = designs.first().map_or(0, |d| d.v_instability.len());
    for state in 0..states {
        for j in 0..ny {
            for i in 0..nx {
                let a = &designs[j * nx + i];
                let right = (i + 1 < nx).then(|| &designs[j * nx + i + 1]);
                let up = (j + 1 < ny).then(|| &designs[(j + 1) * nx + i]);
                for b in [right, up].into_iter().flatten() {
                    let (Some(va), Some(vb)) = (a.v_instability[state], b.v_instability[state])
                    else {
                        continue;
                    };
                    if (vb - va).abs() > threshold {
                        out.push(Jump {
                            state,
                            from: (a.k_px, a.k_py),
                            to: (b.k_px, b.k_py),
                            v_from: va,
                            v_to: vb,
                            kind_from: a.kind[state].clone(),
                            kind_to: b.kind[state].clone(),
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
        Design {
            k_px: x,
            k_py: y,
            v_instability: vec![v],
            kind: vec![],
            objective: v,
        }
    }

    fn graded(k_px: f64, k_py: f64, v: Option<f64>, kind: &str) -> Design {
        Design {
            k_px,
            k_py,
            v_instability: vec![v],
            kind: vec![kind.into()],
            objective: v,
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
        let j = jumps(&g, 3, 2, 5.0);
        assert_eq!(j.len(), 1, "{j:?}");
        assert_eq!((j[0].from, j[0].to), ((2.0, 1.0), (3.0, 1.0)));
        assert_eq!(
            (j[0].kind_from.as_str(), j[0].kind_to.as_str()),
            ("fold", "period-doubling")
        );
        assert!((j[0].size() - 39.0).abs() < 1e-12);
        // Below the smooth steps every pair is a jump (the 5 pairs with values on both sides).
        assert_eq!(jumps(&g, 3, 2, 0.1).len(), 5);
        // A grid that does not match its size gives nothing rather than a wrong pairing.
        assert!(jumps(&g, 2, 2, 0.1).is_empty());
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
