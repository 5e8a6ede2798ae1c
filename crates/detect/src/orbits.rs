//! Continuation of a periodic-orbit branch with detection of its special points:
//! fold (a real multiplier through +1), period doubling (through -1), Neimark-Sacker (a complex
//! pair through the unit circle), pitchfork of a symmetric orbit (a real multiplier of the
//! half-period map H = S·phi_{T/2} through -1; through +1 it is a fold), and grazing (a local
//! extremum of a switching coordinate on the orbit reaching the switching level, which changes
//! the number of contacts without changing the period). Each is located by bisection on the
//! branch to `tol` in the parameter. Continuation goes on through grazings and stability changes.

use crate::locate::{locate, TestFn};
use crate::special::{Kind, SpecialPoint};
use crate::spectrum::{eigenvalues, map_tests, unstable_count};
use huntmap_continuation::{ContError, ContSettings, Palc, PeriodicProblem, Point, Step};
use huntmap_ode::{Direction, Dop853, Section, Settings, StopReason};
use huntmap_shooting::floquet::half_period;
use huntmap_shooting::PeriodicOrbit;
use huntmap_system::{Linearize, Symmetric};
use serde::{Deserialize, Serialize};

/// A switching coordinate watched for grazing: g = x[coord] - level, with dg/dt = x[rate].
/// `label` says whose it is (for the bogie: the wheelset).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrazingSurface {
    pub coord: usize,
    pub rate: usize,
    pub level: f64,
    pub label: usize,
}

/// Settings of an orbit branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitSettings {
    pub cont: ContSettings,
    /// Location tolerance in the parameter.
    pub tol: f64,
    /// x(T/2) = S x(0) to this (scaled) makes the orbit symmetric.
    pub symmetry_tol: f64,
    pub surfaces: Vec<GrazingSurface>,
    /// Relative tolerance of the observation integrations.
    pub rtol: f64,
    /// Locate special points (off: just follow the branch).
    pub locate: bool,
}

impl Default for OrbitSettings {
    fn default() -> Self {
        OrbitSettings {
            cont: ContSettings::default(),
            tol: 1e-6,
            symmetry_tol: 1e-6,
            surfaces: vec![],
            rtol: 1e-10,
            locate: true,
        }
    }
}

/// One point of an orbit branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitPoint {
    pub p: f64,
    /// The orbit's point on the section.
    pub x: Vec<f64>,
    pub period: f64,
    /// Non-trivial Floquet multipliers (eigenvalues of DP on the section), (re, im), by modulus.
    pub multipliers: Vec<(f64, f64)>,
    pub stable: bool,
    /// x(T/2) = S x(0).
    pub symmetric: bool,
    /// Multipliers of H (symmetric orbits), the trivial one included.
    pub h_multipliers: Option<Vec<(f64, f64)>>,
    /// Per grazing surface: extrema of x[coord] beyond the level in one period (contacts).
    pub contacts: Vec<usize>,
    /// Per grazing surface: signed distance of the extremum nearest the level (> 0: beyond).
    pub nearest: Vec<f64>,
    /// Per grazing surface: max |x[coord]| on the orbit.
    pub max_abs: Vec<f64>,
    /// Distance of the full monodromy's multiplier nearest 1 from 1 (quality figure).
    pub trivial_multiplier_error: f64,
}

/// A computed orbit branch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OrbitBranch {
    pub points: Vec<OrbitPoint>,
    pub special: Vec<SpecialPoint>,
    /// Why it ended (a parameter bound, the step limit, or a numerical failure).
    pub end: String,
}

/// Extrema of each surface's coordinate on one period from x0.
fn observe<F: Linearize + Clone>(
    field: &F,
    x0: &[f64],
    period: f64,
    surfaces: &[GrazingSurface],
    rtol: f64,
) -> Result<(Vec<usize>, Vec<f64>, Vec<f64>), String> {
    let mut rates: Vec<usize> = surfaces.iter().map(|s| s.rate).collect();
    rates.sort_unstable();
    rates.dedup();
    let sections: Vec<Section> = rates
        .iter()
        .map(|&r| Section::new(r, 0.0, Direction::Both))
        .collect();
    let mut st = Dop853::new(
        field.clone(),
        0.0,
        x0,
        period,
        Settings::with_tol(rtol, rtol * 1e-2),
    )
    .map_err(|e| e.to_string())?
    .with_sections(sections)
    .map_err(|e| e.to_string())?;
    let n = surfaces.len();
    let (mut contacts, mut nearest, mut max_abs) =
        (vec![0usize; n], vec![f64::INFINITY; n], vec![0.0_f64; n]);
    let mut visit = |x: &[f64]| {
        for (k, s) in surfaces.iter().enumerate() {
            let y = x[s.coord];
            max_abs[k] = max_abs[k].max(y.abs());
        }
    };
    visit(x0);
    loop {
        match st.step().map_err(|e| e.to_string())? {
            StopReason::Done => break,
            StopReason::Event { section, .. } => {
                let x = st.event_state().to_vec();
                visit(&x);
                let rate = rates[section];
                for (k, s) in surfaces.iter().enumerate().filter(|(_, s)| s.rate == rate) {
                    // Maxima count for a positive level, minima for a negative one.
                    let d = s.level.signum() * x[s.coord] - s.level.abs();
                    let is_extremum_of_side = s.level.signum() * x[s.coord] > 0.0;
                    if is_extremum_of_side {
                        if d > 0.0 {
                            contacts[k] += 1;
                        }
                        if d.abs() < nearest[k].abs() {
                            nearest[k] = d;
                        }
                    }
                }
            }
            _ => visit(st.state()),
        }
    }
    Ok((contacts, nearest, max_abs))
}

type Prob<F, S> = PeriodicProblem<F, S>;

fn orbit_point<F: Linearize + Symmetric + Clone, S: FnMut(&mut F, f64) -> Result<(), String>>(
    pr: &mut Prob<F, S>,
    pt: &Point,
    s: &OrbitSettings,
) -> Result<OrbitPoint, ContError> {
    let p = pt.p;
    let n = pr.map.dim();
    let r = pr.orbit(&pt.u, p)?.clone();
    let x0 = pr.embed(&pt.u);
    let dp = pr.map.section().reduce_matrix(&r.jacobian, n);
    let multipliers = eigenvalues(&dp, n - 1).ok_or(ContError::Evaluation {
        p,
        reason: "eigenvalues of DP failed".into(),
    })?;
    let eval_err = |e: huntmap_shooting::ShootingError| ContError::Evaluation {
        p,
        reason: e.to_string(),
    };
    let orbit = PeriodicOrbit::from_monodromy(
        x0.clone(),
        r.time,
        pr.n_returns,
        r.fundamental.clone(),
        0,
        0.0,
    )
    .map_err(eval_err)?;
    let h = half_period(pr.map.flow_mut(), &orbit).map_err(eval_err)?;
    let symmetric = h.symmetry_error < s.symmetry_tol;
    let (contacts, nearest, max_abs) =
        observe(pr.map.flow().field(), &x0, r.time, &s.surfaces, s.rtol)
            .map_err(|reason| ContError::Evaluation { p, reason })?;
    Ok(OrbitPoint {
        p,
        x: x0,
        period: r.time,
        stable: unstable_count(&multipliers) == 0,
        multipliers,
        symmetric,
        h_multipliers: symmetric.then(|| h.multipliers.iter().map(|z| (z.re, z.im)).collect()),
        contacts,
        nearest,
        max_abs,
        trivial_multiplier_error: orbit.trivial_multiplier_error,
    })
}

/// H's multipliers without the trivial one (the one nearest +1).
fn h_nontrivial(h: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let k = h
        .iter()
        .enumerate()
        .min_by(|a, b| ((a.1 .0 - 1.0).hypot(a.1 .1)).total_cmp(&(b.1 .0 - 1.0).hypot(b.1 .1)))
        .map(|(k, _)| k);
    h.iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != k)
        .map(|(_, z)| *z)
        .collect()
}

/// The test values at a point: [fold, pd, ns, h-fold, h-pd].
fn tests(o: &OrbitPoint) -> [f64; 5] {
    let m = map_tests(&o.multipliers);
    let h = o
        .h_multipliers
        .as_ref()
        .map(|h| map_tests(&h_nontrivial(h)))
        .unwrap_or([f64::NAN; 3]);
    [m[0], m[1], m[2], h[0], h[1]]
}

/// Continues the periodic orbit from the section point with free coordinates u0 at p0.
pub fn continue_orbit<
    F: Linearize + Symmetric + Clone,
    S: FnMut(&mut F, f64) -> Result<(), String>,
>(
    problem: Prob<F, S>,
    u0: &[f64],
    p0: f64,
    u_scale: &[f64],
    s: &OrbitSettings,
    on_point: &mut dyn FnMut(&OrbitPoint),
) -> Result<OrbitBranch, ContError> {
    let mut palc = Palc::new(problem, u0, p0, u_scale, s.cont.clone())?;
    let first = palc.current().clone();
    let o = orbit_point(&mut palc.problem, &first, s)?;
    on_point(&o);
    let mut branch = OrbitBranch {
        points: vec![o],
        special: vec![],
        end: String::new(),
    };
    let mut prev_pt = first;
    loop {
        let pt = match palc.step() {
            Ok(Step::Point(pt)) => pt,
            Ok(Step::Done(r)) => {
                branch.end = format!("{r:?}");
                break;
            }
            Err(e) => {
                branch.end = e.to_string();
                break;
            }
        };
        let o = match orbit_point(&mut palc.problem, &pt, s) {
            Ok(o) => o,
            Err(e) => {
                branch.end = e.to_string();
                break;
            }
        };
        let a = branch.points.last().expect("a point").clone();
        if s.locate {
            detect_between(
                &mut palc,
                &prev_pt,
                &pt,
                &a,
                &o,
                s,
                branch.points.len() - 1,
                &mut branch.special,
            )?;
        }
        on_point(&o);
        branch.points.push(o);
        prev_pt = pt;
    }
    Ok(branch)
}

#[allow(clippy::too_many_arguments)]
fn detect_between<F: Linearize + Symmetric + Clone, S: FnMut(&mut F, f64) -> Result<(), String>>(
    palc: &mut Palc<Prob<F, S>>,
    from: &Point,
    to: &Point,
    a: &OrbitPoint,
    b: &OrbitPoint,
    s: &OrbitSettings,
    index: usize,
    out: &mut Vec<SpecialPoint>,
) -> Result<(), ContError> {
    let (ta, tb) = (tests(a), tests(b));
    let flipped =
        |k: usize| ta[k].is_finite() && tb[k].is_finite() && ta[k].signum() != tb[k].signum();
    let both_symmetric = a.symmetric && b.symmetric;
    let mut found: Vec<(Kind, usize, Option<usize>)> = vec![];
    if both_symmetric && flipped(4) {
        found.push((Kind::Pitchfork, 4, None));
    } else if both_symmetric && flipped(3) {
        found.push((Kind::Fold, 3, None));
    } else if flipped(0) && !both_symmetric {
        found.push((Kind::Fold, 0, None));
    }
    if flipped(1) {
        found.push((Kind::PeriodDoubling, 1, None));
    }
    // Neimark-Sacker only where a complex pair is near the circle (psi_NS also vanishes at a
    // neutral saddle).
    let near_circle = |o: &OrbitPoint| {
        crate::spectrum::nearest_complex_to_circle(&o.multipliers)
            .is_some_and(|(d, _)| d.abs() < 0.5)
    };
    if flipped(2) && (near_circle(a) || near_circle(b)) {
        found.push((Kind::NeimarkSacker, 2, None));
    }
    for k in 0..s.surfaces.len() {
        if a.contacts[k] != b.contacts[k] {
            found.push((Kind::Grazing, 5 + k, Some(s.surfaces[k].label)));
        }
    }
    for (kind, which, label) in found {
        let mut test = |pr: &mut Prob<F, S>, pt: &Point| -> Result<f64, ContError> {
            let o = orbit_point(pr, pt, s)?;
            Ok(if which < 5 {
                tests(&o)[which]
            } else {
                o.nearest[which - 5]
            })
        };
        let (t_a, t_b) = if which < 5 {
            (ta[which], tb[which])
        } else {
            (a.nearest[which - 5], b.nearest[which - 5])
        };
        let test: &mut TestFn<'_, Prob<F, S>> = &mut test;
        let (at, precision) = match locate(palc, from, to.ds, t_a, t_b, test, s.tol) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("location of {kind:?} failed: {e}");
                (to.clone(), (to.p - from.p).abs())
            }
        };
        let o = orbit_point(&mut palc.problem, &at, s)?;
        let spectrum = if kind == Kind::Pitchfork {
            o.h_multipliers.clone().unwrap_or_default()
        } else {
            o.multipliers.clone()
        };
        out.push(SpecialPoint {
            kind,
            param: at.p,
            precision,
            u: at.u.clone(),
            index,
            wheelset: label,
            spectrum,
        });
    }
    Ok(())
}
