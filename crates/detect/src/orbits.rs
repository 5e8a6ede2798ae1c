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
use huntmap_continuation::{
    ContError, ContSettings, End, HalfPeriodProblem, Palc, PeriodicProblem, Point, Start, Step,
};
use huntmap_ode::{Direction, Dop853, OdeError, Section, Settings, StopReason};
use huntmap_shooting::floquet::half_period;
use huntmap_shooting::PeriodicOrbit;
use huntmap_system::{Lens, Linearize, Symmetric};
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

impl GrazingSurface {
    /// The surface x[coord] = level, crossed at the rate x[rate], reported with `label`.
    pub fn new(coord: usize, rate: usize, level: f64, label: usize) -> Self {
        GrazingSurface {
            coord,
            rate,
            level,
            label,
        }
    }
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
    /// Locate only these kinds (None: all).
    pub only: Option<Vec<Kind>>,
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
            only: None,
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
    /// Non-trivial multipliers of H (symmetric orbits).
    pub h_multipliers: Option<Vec<(f64, f64)>>,
    /// Per grazing surface: extrema of x[coord] beyond the level in one period (contacts).
    pub contacts: Vec<usize>,
    /// Per grazing surface: signed distance of the extremum nearest the level (> 0: beyond).
    pub nearest: Vec<f64>,
    /// Per grazing surface: the signed distances of all extrema of its side, in time order.
    pub extrema: Vec<Vec<f64>>,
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
    /// Why it ended (a parameter bound, the step limit, a stop, the orbit shrinking onto the
    /// equilibrium, or a numerical failure).
    pub end: End,
}

/// Extrema of each surface's coordinate on one period from x0.
fn observe<F: Linearize + Clone>(
    field: &F,
    x0: &[f64],
    period: f64,
    surfaces: &[GrazingSurface],
    rtol: f64,
) -> Result<(Vec<Vec<f64>>, Vec<f64>), OdeError> {
    // Nothing to watch: no integration.
    if surfaces.is_empty() {
        return Ok((vec![], vec![]));
    }
    let mut rates: Vec<usize> = surfaces.iter().map(|s| s.rate).collect();
    rates.sort_unstable();
    rates.dedup();
    let sections: Vec<Section> = rates
        .iter()
        .map(|&r| Section::new(r, 0.0, Direction::Both))
        .collect();
    // One period, shifted by 5 % so that an extremum at the section point (t = 0) is seen at
    // t = T instead of being lost at the start.
    let shift = 0.05 * period;
    let mut st = Dop853::new(
        field.clone(),
        0.0,
        x0,
        period + shift,
        Settings::with_tol(rtol, rtol * 1e-2),
    )?
    .with_sections(sections)?;
    let n = surfaces.len();
    let (mut extrema, mut max_abs) = (vec![Vec::new(); n], vec![0.0_f64; n]);
    let mut visit = |x: &[f64]| {
        for (k, s) in surfaces.iter().enumerate() {
            max_abs[k] = max_abs[k].max(x[s.coord].abs());
        }
    };
    visit(x0);
    loop {
        match st.step()? {
            StopReason::Done => break,
            StopReason::Event { section, t, rising } => {
                if t < shift {
                    continue;
                }
                let x = st.event_state().to_vec();
                visit(&x);
                let rate = rates[section];
                for (k, s) in surfaces.iter().enumerate().filter(|(_, s)| s.rate == rate) {
                    // Maxima (the rate falls through 0) for a positive level, minima for a
                    // negative one: d > 0 is beyond the level.
                    if rising == (s.level < 0.0) {
                        extrema[k].push(s.level.signum() * x[s.coord] - s.level.abs());
                    }
                }
            }
            _ => visit(st.state()),
        }
    }
    Ok((extrema, max_abs))
}

/// What the detectors need of an orbit at (u, p).
#[derive(Clone, Debug)]
pub struct OrbitInfo {
    pub x0: Vec<f64>,
    pub period: f64,
    /// Non-trivial multipliers of the full period map, by modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// Non-trivial multipliers of the half-period map, for symmetric orbits.
    pub h_multipliers: Option<Vec<(f64, f64)>>,
    pub symmetric: bool,
    pub trivial_multiplier_error: f64,
}

/// A continuation problem whose solutions are periodic orbits.
pub trait OrbitProblem: huntmap_continuation::Problem {
    type Field: Linearize + Clone;
    fn info(&mut self, u: &[f64], p: f64, symmetry_tol: f64) -> Result<OrbitInfo, ContError>;
    /// The orbit's full section point and period by the plain flow (no multipliers): what a
    /// grazing test needs.
    fn section_orbit(&mut self, u: &[f64], p: f64) -> Result<(Vec<f64>, f64), ContError>;
    /// The field at the parameter of the last `info` or `section_orbit` call.
    fn field(&self) -> &Self::Field;
}

/// max_i |x(t) - S x0|_i / (1 + |x0_i|) with the plain flow (the measure of
/// `huntmap_shooting::floquet::symmetry_error`).
fn plain_symmetry_defect<F: Linearize + Symmetric + Clone>(
    field: &F,
    x0: &[f64],
    t: f64,
    p: f64,
) -> Result<f64, ContError> {
    let ode = |source| ContError::Integration { p, source };
    let mut st =
        Dop853::new(field.clone(), 0.0, x0, t, Settings::with_tol(1e-10, 1e-12)).map_err(ode)?;
    st.run_to_end().map_err(ode)?;
    let mut sx0 = vec![0.0; x0.len()];
    field.apply_symmetry(x0, &mut sx0);
    Ok(st
        .state()
        .iter()
        .zip(&sx0)
        .zip(x0)
        .map(|((a, b), c)| (a - b).abs() / (1.0 + c.abs()))
        .fold(0.0, f64::max))
}

fn eval_err(p: f64) -> impl Fn(huntmap_shooting::ShootingError) -> ContError {
    move |source| ContError::Shooting { p, source }
}

impl<F: Linearize + Symmetric + Clone, S: Lens<F>> OrbitProblem for PeriodicProblem<F, S> {
    type Field = F;

    fn info(&mut self, u: &[f64], p: f64, symmetry_tol: f64) -> Result<OrbitInfo, ContError> {
        let r = self.orbit(u, p)?.clone();
        let x0 = self.embed(u);
        let n = x0.len();
        let dp = self.section().reduce_matrix(&r.jacobian, n);
        let multipliers = eigenvalues(&dp, n - 1).ok_or(ContError::Evaluation {
            p,
            reason: "eigenvalues of DP failed".into(),
        })?;
        let orbit = PeriodicOrbit::from_monodromy(
            x0.clone(),
            r.point.t,
            self.n_returns(),
            r.point.fundamental.clone(),
            0,
            0.0,
        )
        .map_err(eval_err(p))?;
        // Symmetric? A plain integration over T/2 tells; only a symmetric orbit needs the
        // half-period map's multipliers (a variational integration).
        let clearly_asymmetric =
            plain_symmetry_defect(self.field(), &x0, 0.5 * r.point.t, p)? > 100.0 * symmetry_tol;
        let (symmetric, h_multipliers) = if clearly_asymmetric {
            (false, None)
        } else {
            let h = half_period(self.flow_mut(), &orbit).map_err(eval_err(p))?;
            let symmetric = h.symmetry_error < symmetry_tol;
            let hm: Vec<(f64, f64)> = h.multipliers.iter().map(|z| (z.re, z.im)).collect();
            (symmetric, symmetric.then(|| h_nontrivial(&hm)))
        };
        Ok(OrbitInfo {
            x0,
            period: r.point.t,
            multipliers,
            h_multipliers,
            symmetric,
            trivial_multiplier_error: orbit.trivial_multiplier_error,
        })
    }

    fn section_orbit(&mut self, u: &[f64], p: f64) -> Result<(Vec<f64>, f64), ContError> {
        let period = self.plain_period(u, p)?;
        Ok((self.embed(u), period))
    }

    fn field(&self) -> &F {
        PeriodicProblem::field(self)
    }
}

impl<F: Linearize + Symmetric + Clone, S: Lens<F>> OrbitProblem for HalfPeriodProblem<F, S> {
    type Field = F;

    fn info(&mut self, u: &[f64], p: f64, _symmetry_tol: f64) -> Result<OrbitInfo, ContError> {
        let (hx, dh, t_half, sphi) = self.half_map(u, p)?;
        let n = hx.len();
        let x0 = self.section.embed(u);
        let dh_red = self.section.reduce_matrix(&dh, n);
        let h = eigenvalues(&dh_red, n - 1).ok_or(ContError::Evaluation {
            p,
            reason: "eigenvalues of DH failed".into(),
        })?;
        let mut multipliers: Vec<(f64, f64)> = h
            .iter()
            .map(|z| (z.0 * z.0 - z.1 * z.1, 2.0 * z.0 * z.1))
            .collect();
        multipliers.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
        // Quality figure: the eigenvalue of S·Phi(T/2) nearest +1 (the flow direction).
        let full = eigenvalues(&sphi, n).unwrap_or_default();
        let trivial = full
            .iter()
            .map(|z| (z.0 - 1.0).hypot(z.1))
            .fold(f64::INFINITY, f64::min);
        Ok(OrbitInfo {
            x0,
            period: 2.0 * t_half,
            multipliers,
            h_multipliers: Some(h),
            symmetric: true,
            trivial_multiplier_error: trivial,
        })
    }

    fn section_orbit(&mut self, u: &[f64], p: f64) -> Result<(Vec<f64>, f64), ContError> {
        let period = self.plain_period(u, p)?;
        Ok((self.embed(u), period))
    }

    fn field(&self) -> &F {
        HalfPeriodProblem::field(self)
    }
}

fn orbit_point<P: OrbitProblem>(
    pr: &mut P,
    pt: &Point,
    s: &OrbitSettings,
) -> Result<OrbitPoint, ContError> {
    let p = pt.p;
    let info = pr.info(&pt.u, p, s.symmetry_tol)?;
    let (extrema, max_abs) = observe(pr.field(), &info.x0, info.period, &s.surfaces, s.rtol)
        .map_err(|source| ContError::Integration { p, source })?;
    Ok(OrbitPoint {
        p,
        x: info.x0,
        period: info.period,
        stable: unstable_count(&info.multipliers) == 0,
        multipliers: info.multipliers,
        symmetric: info.symmetric,
        h_multipliers: info.h_multipliers,
        contacts: extrema
            .iter()
            .map(|e| e.iter().filter(|d| **d > 0.0).count())
            .collect(),
        nearest: extrema.iter().map(|e| nearest_extremum(e)).collect(),
        extrema,
        max_abs,
        trivial_multiplier_error: info.trivial_multiplier_error,
    })
}

/// The signed distance of the extremum nearest the level (NaN without extrema).
fn nearest_extremum(extrema: &[f64]) -> f64 {
    extrema
        .iter()
        .copied()
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(f64::NAN)
}

/// A grazing test's value: the distance of extremum `track` (by its place in time order) of
/// one surface, or of the extremum nearest the level where it is not tracked.
fn grazing_value(extrema: &[f64], track: Option<usize>) -> f64 {
    match track {
        Some(j) if extrema.len() > j => extrema[j],
        _ => nearest_extremum(extrema),
    }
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

/// Continues the periodic orbit from `start`: the section point with free coordinates u0 at
/// p0, or a switch off the point (u_b, p_b) of another branch in direction `dir` of the
/// unknowns (see [`Palc::switch`]; `eps` is the first step, in scaled arclength) — the
/// periodic orbit born at a Hopf point (u_b the equilibrium, dir from
/// [`crate::switching::hopf_direction`]), the doubled orbit at a period doubling (the problem
/// with two returns, dir the eigenvector of DP for -1), the asymmetric pair at a pitchfork
/// (the full map, dir the eigenvector of DH for -1). `on_point(point, special points found
/// since the previous point)` sees every point; it returns false to stop the branch there.
pub fn continue_orbit<P: OrbitProblem>(
    problem: P,
    start: Start<'_>,
    u_scale: &[f64],
    s: &OrbitSettings,
    on_point: &mut dyn FnMut(&OrbitPoint, &[SpecialPoint]) -> bool,
) -> Result<OrbitBranch, ContError> {
    let palc = Palc::begin(problem, start, u_scale, s.cont.clone())?;
    walk(palc, s, on_point)
}

/// Walks a branch from the stepper's current point (see [`continue_orbit`]).
fn walk<P: OrbitProblem>(
    mut palc: Palc<P>,
    s: &OrbitSettings,
    on_point: &mut dyn FnMut(&OrbitPoint, &[SpecialPoint]) -> bool,
) -> Result<OrbitBranch, ContError> {
    let first = palc.current().clone();
    let o = orbit_point(&mut palc.problem, &first, s)?;
    let go_on = on_point(&o, &[]);
    let mut branch = OrbitBranch {
        points: vec![o],
        special: vec![],
        end: End::Open,
    };
    let mut prev_pt = first;
    if !go_on {
        branch.end = End::Stopped;
        return Ok(branch);
    }
    loop {
        let pt = match palc.step() {
            Ok(Step::Point(pt)) => pt,
            Ok(Step::Done(r)) => {
                branch.end = r.into();
                break;
            }
            Err(e) => {
                branch.end = e.into();
                break;
            }
        };
        let o = match orbit_point(&mut palc.problem, &pt, s) {
            Ok(o) => o,
            Err(e) => {
                branch.end = e.into();
                break;
            }
        };
        // Near a Hopf point the orbit shrinks onto the equilibrium; below this fraction of the
        // largest amplitude met the section point is noise: the branch ends there.
        let amplitude = |o: &OrbitPoint| o.x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let largest = branch.points.iter().map(amplitude).fold(0.0, f64::max);
        if amplitude(&o) < SHRUNK * largest {
            branch.end = End::Degenerate {
                why: format!(
                    "the orbit shrank onto the equilibrium near p = {:.6} (a Hopf point)",
                    branch.points.last().map_or(o.p, |q| q.p)
                ),
            };
            break;
        }
        let a = branch.points.last().expect("a point").clone();
        let before = branch.special.len();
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
                0,
                false,
            )?;
        }
        let go_on = on_point(&o, &branch.special[before..]);
        branch.points.push(o);
        prev_pt = pt;
        if !go_on {
            branch.end = End::Stopped;
            break;
        }
    }
    Ok(branch)
}

/// Amplitude (max |x| on the section), relative to the largest on the branch, below which
/// the orbit has shrunk onto the equilibrium.
const SHRUNK: f64 = 1e-3;

/// The test index of a fold: the tangent's parameter component (not a multiplier test).
const TURN: usize = usize::MAX;

/// The grazing surface of a test index (5 + surface), if it is one.
fn grazing_of(which: usize) -> Option<usize> {
    (5..TURN).contains(&which).then(|| which - 5)
}

/// The parameter component of a point's unit tangent.
fn tangent_p(pt: &Point) -> f64 {
    pt.tangent.last().copied().unwrap_or(f64::NAN)
}

#[allow(clippy::too_many_arguments)]
fn detect_between<P: OrbitProblem>(
    palc: &mut Palc<P>,
    from: &Point,
    to: &Point,
    a: &OrbitPoint,
    b: &OrbitPoint,
    s: &OrbitSettings,
    index: usize,
    out: &mut Vec<SpecialPoint>,
    depth: usize,
    turned_outer: bool,
) -> Result<(), ContError> {
    let (ta, tb) = (tests(a), tests(b));
    let flipped =
        |k: usize| ta[k].is_finite() && tb[k].is_finite() && ta[k].signum() != tb[k].signum();
    let both_symmetric = a.symmetric && b.symmetric;
    let mut found: Vec<(Kind, usize, Option<usize>)> = vec![];
    // A fold is where the branch turns back in the parameter: the tangent's parameter component
    // changes sign (located on it; it is continuous through the turn even where a grazing makes
    // the multipliers jump). A multiplier through +1 without a turn is a branch point, unless
    // the enclosing step turned (then it is the fold's own multiplier, split off from it).
    let turned = tangent_p(from) * tangent_p(to) < 0.0;
    if turned {
        found.push((Kind::Fold, TURN, None));
    }
    let plus_one = if both_symmetric {
        flipped(3)
    } else {
        flipped(0)
    };
    if both_symmetric && flipped(4) {
        found.push((Kind::Pitchfork, 4, None));
    } else if plus_one && !turned && !turned_outer {
        found.push((Kind::BranchPoint, if both_symmetric { 3 } else { 0 }, None));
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
    if let Some(only) = &s.only {
        found.retain(|(k, _, _)| only.contains(k));
    }
    // Several events in one step, or a grazing whose extremum cannot be followed (the extrema
    // lists differ in length): halve the step and look at each half, so that each event is
    // located on its own.
    let untracked = found
        .iter()
        .any(|(_, w, _)| grazing_of(*w).is_some_and(|g| a.extrema[g].len() != b.extrema[g].len()));
    if (found.len() > 1 || untracked) && depth < 6 && (to.p - from.p).abs() > 10.0 * s.tol {
        let mid = palc.correct_from(from, 0.5 * to.ds)?;
        let o_mid = orbit_point(&mut palc.problem, &mid, s)?;
        // The second half is stepped from mid: the step that reaches `to` from mid along mid's
        // tangent (near a fold the tangents turn, and half of the whole step would not).
        let mut rest = to.clone();
        rest.ds = palc.arclength_along(&mid, to);
        let t = turned || turned_outer;
        detect_between(palc, from, &mid, a, &o_mid, s, index, out, depth + 1, t)?;
        return detect_between(palc, &mid, &rest, &o_mid, b, s, index, out, depth + 1, t);
    }
    for (kind, which, label) in found {
        // Grazing: follow the extremum (by its place in time order) whose distance changes
        // sign, so that the test function stays continuous.
        let track = grazing_of(which)
            .map(|g| {
                let (ea, eb) = (&a.extrema[g], &b.extrema[g]);
                (ea.len() == eb.len())
                    .then(|| (0..ea.len()).find(|&j| ea[j].signum() != eb[j].signum()))
                    .flatten()
            })
            .flatten();
        let value = |o: &OrbitPoint| -> f64 {
            if which == TURN {
                f64::NAN
            } else if which < 5 {
                tests(o)[which]
            } else {
                grazing_value(&o.extrema[which - 5], track)
            }
        };
        let mut test = |pr: &mut P, pt: &Point| -> Result<f64, ContError> {
            if which == TURN {
                return Ok(tangent_p(pt));
            }
            if let Some(g) = grazing_of(which) {
                // Only the extrema: the plain flow, no multipliers.
                let (x0, period) = pr.section_orbit(&pt.u, pt.p)?;
                let (extrema, _) = observe(pr.field(), &x0, period, &s.surfaces, s.rtol)
                    .map_err(|source| ContError::Integration { p: pt.p, source })?;
                return Ok(grazing_value(&extrema[g], track));
            }
            Ok(value(&orbit_point(pr, pt, s)?))
        };
        let (t_a, t_b) = if which == TURN {
            (tangent_p(from), tangent_p(to))
        } else {
            (value(a), value(b))
        };
        let test: &mut TestFn<'_, P> = &mut test;
        let (at, precision) = match locate(palc, from, to, t_a, t_b, test, s.tol, which == TURN) {
            Ok(r) => r,
            // The location failed (Newton near a barely smooth map): the special point is
            // reported at the step's end with the whole step as its precision.
            Err(_) => (to.clone(), (to.p - from.p).abs()),
        };
        let o = orbit_point(&mut palc.problem, &at, s)?;
        // A location that did not bring the test value near zero (a jump inside the bracket,
        // or a corrector that left the branch) gets the whole step as its precision.
        let t_at = if which == TURN {
            tangent_p(&at)
        } else {
            value(&o)
        };
        let precision = if t_at.abs() > 1e-2 * t_a.abs().max(t_b.abs()) {
            precision.max((to.p - from.p).abs())
        } else {
            precision
        };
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
            jump: crossing_gap(which, &o).is_some_and(|g| g > JUMP_GAP),
        });
    }
    Ok(())
}

/// A located multiplier crossing whose nearest multiplier is farther than this from the
/// critical value was a jump of the test function (see [`SpecialPoint::jump`]).
const JUMP_GAP: f64 = 0.05;

/// Distance of the multiplier nearest the critical value of test `which` at `o`
/// (None for tests that are not multiplier crossings).
fn crossing_gap(which: usize, o: &OrbitPoint) -> Option<f64> {
    let h = o.h_multipliers.as_ref().map(|h| h_nontrivial(h));
    let real = |m: &[(f64, f64)], c: f64| {
        m.iter()
            .map(|z| (z.0 - c).hypot(z.1))
            .fold(f64::INFINITY, f64::min)
    };
    match which {
        0 => Some(real(&o.multipliers, 1.0)),
        1 => Some(real(&o.multipliers, -1.0)),
        2 => crate::spectrum::nearest_complex_to_circle(&o.multipliers).map(|(d, _)| d.abs()),
        3 => h.map(|h| real(&h, 1.0)),
        4 => h.map(|h| real(&h, -1.0)),
        _ => None,
    }
}
