//! The instability speed of period-1 hunting in the paper's sense: starting from the period-1
//! attractor found by simulation, follow the stable period-1 family up in v; through a
//! symmetry-breaking pitchfork switch to the stable asymmetric branch and go on, to the speed
//! where no stable period-1 orbit remains (a period-doubling, fold or Neimark-Sacker point).
//! On the way: the symmetry-breaking speed; down from the start: the fold where the family
//! turns back, the lowest speed of period-1 hunting (the nonlinear critical speed).

use crate::branches::{follow, section_point, start_orbit, Formulation, Start};
use huntmap_detect::orbits::{OrbitBranch, OrbitPoint};
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_model::linear::critical_speed;
use huntmap_model::state::*;
use huntmap_model::{Bogie, Param, Params};
use serde::Serialize;

/// Limits of the search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstabilitySettings {
    /// Lowest speed followed [m/s].
    pub v_min: f64,
    /// Highest speed followed [m/s].
    pub v_max: f64,
    /// Speed of the starting simulation (None: tried near v_L).
    pub v_start: Option<f64>,
}

impl Default for InstabilitySettings {
    fn default() -> Self {
        InstabilitySettings {
            v_min: 10.0,
            v_max: 400.0,
            v_start: None,
        }
    }
}

/// The result (JSON fields of `huntmap instability`).
#[derive(Clone, Debug, Serialize)]
pub struct Instability {
    /// Where no stable period-1 orbit remains [m/s].
    pub v_instability: Option<f64>,
    /// "period-doubling", "fold", "neimark-sacker" (or "pitchfork" when the asymmetric pair
    /// born there is not stable).
    pub instability_kind: Option<String>,
    /// The symmetry-breaking pitchfork on the way [m/s], null if none.
    pub v_symmetry_breaking: Option<f64>,
    /// The fold where the period-1 family turns back [m/s].
    pub v_nonlinear_critical: Option<f64>,
    /// The linear critical speed [m/s].
    pub v_linear: f64,
    /// The speed of the starting attractor [m/s].
    pub v_start: f64,
    pub start_symmetric: bool,
    /// Precision of the located points [m/s].
    pub precision: f64,
    /// What else a user should know (fallbacks taken).
    pub notes: Vec<String>,
    /// The branches followed: (name, branch).
    #[serde(skip)]
    pub branches: Vec<(String, OrbitBranch)>,
}

fn bogie_at(base: &Params, v: f64) -> Result<Bogie, String> {
    let mut p = base.clone();
    p.set(Param::v, v).map_err(|e| e.to_string())?;
    Ok(Bogie::new(p))
}

fn initial_state() -> [f64; DIM] {
    let mut x = [0.0; DIM];
    x[y_w(0)] = 0.005;
    x
}

/// A stable period-1 orbit by simulation at one of the candidate speeds.
fn find_start(base: &Params, candidates: &[f64]) -> Result<Start, String> {
    let mut why = vec![];
    for &v in candidates {
        let b = bogie_at(base, v)?;
        let guess = match section_point(&b, &initial_state(), 60.0) {
            Ok(g) => g,
            Err(e) => {
                why.push(format!("{v:.2} m/s: {e}"));
                continue;
            }
        };
        match start_orbit(&b, &guess, v) {
            Ok(s)
                if s.orbit
                    .multipliers
                    .iter()
                    .filter(|z| z.norm() > 1.0 + 1e-6)
                    .count()
                    == 0 =>
            {
                return Ok(s)
            }
            Ok(_) => why.push(format!(
                "{v:.2} m/s: the orbit near the attractor is unstable (not period 1)"
            )),
            Err(e) => why.push(format!("{v:.2} m/s: {e}")),
        }
    }
    Err(format!(
        "no stable period-1 hunting found by simulation ({})",
        why.join("; ")
    ))
}

/// The kind of a loss of stability read off the multiplier that left the unit circle.
fn loss_kind(o: &OrbitPoint) -> Kind {
    let z = o
        .multipliers
        .iter()
        .copied()
        .max_by(|a, b| a.0.hypot(a.1).total_cmp(&b.0.hypot(b.1)))
        .unwrap_or((0.0, 0.0));
    if z.1.abs() > 1e-7 * z.0.hypot(z.1) {
        Kind::NeimarkSacker
    } else if z.0 > 0.0 {
        Kind::Fold
    } else {
        Kind::PeriodDoubling
    }
}

/// Follows a branch in direction `dir` until its first unstable point; returns (branch, the
/// special points found in the step that lost stability, the last stable and the first
/// unstable point).
fn until_unstable(
    base: &Params,
    start: &Start,
    f: Formulation,
    dir: f64,
    s: &InstabilitySettings,
) -> Result<
    (
        OrbitBranch,
        Vec<SpecialPoint>,
        Option<(OrbitPoint, OrbitPoint)>,
    ),
    String,
> {
    let mut last_stable: Option<OrbitPoint> = None;
    let mut lost: Option<(Vec<SpecialPoint>, OrbitPoint, OrbitPoint)> = None;
    let br = follow(
        base,
        Param::v,
        start,
        f,
        dir,
        (s.v_min, s.v_max),
        vec![],
        None,
        &mut |o, sp| {
            if o.stable {
                last_stable = Some(o.clone());
                true
            } else {
                if let Some(prev) = &last_stable {
                    lost = Some((sp.to_vec(), prev.clone(), o.clone()));
                }
                false
            }
        },
    )?;
    Ok(match lost {
        Some((sp, a, b)) => (br, sp, Some((a, b))),
        None => (br, vec![], None),
    })
}

/// The special point that explains a loss of stability, or one read off the multipliers.
fn explain(
    sp: &[SpecialPoint],
    pair: &(OrbitPoint, OrbitPoint),
    notes: &mut Vec<String>,
) -> (Kind, f64, f64, Vec<f64>) {
    let (a, b) = pair;
    // The bifurcation nearest the last stable point (a step may hold several special points).
    let nearest = sp
        .iter()
        .filter(|p| p.kind != Kind::Grazing)
        .min_by(|x, y| (x.param - a.p).abs().total_cmp(&(y.param - a.p).abs()));
    if let Some(p) = nearest {
        return (
            p.kind,
            p.param,
            p.precision,
            crate::branches::sigma_t().embed(&p.u),
        );
    }
    notes.push(format!("stability lost between {:.6} and {:.6} m/s without a located bifurcation (a grazing there makes the multipliers jump); kind read off the multipliers", a.p, b.p));
    (
        loss_kind(b),
        0.5 * (a.p + b.p),
        (b.p - a.p).abs(),
        a.x.clone(),
    )
}

fn kind_name(k: Kind) -> String {
    k.name().to_string()
}

/// The instability speed of period-1 hunting, the symmetry-breaking speed and the nonlinear
/// critical speed.
pub fn instability(base: &Params, s: &InstabilitySettings) -> Result<Instability, String> {
    base.validate().map_err(|e| e.to_string())?;
    let v_linear = critical_speed(base, 1.0, 500.0, 1.0, 1e-6)
        .map_err(|e| e.to_string())?
        .v_linear;
    let candidates: Vec<f64> = match s.v_start {
        Some(v) => vec![v],
        None => [1.04, 1.08, 1.15, 1.01, 0.97, 1.25, 0.9, 1.4]
            .iter()
            .map(|f| f * v_linear)
            .filter(|v| *v >= s.v_min && *v <= s.v_max)
            .collect(),
    };
    let start = find_start(base, &candidates)?;
    let mut out = Instability {
        v_instability: None,
        instability_kind: None,
        v_symmetry_breaking: None,
        v_nonlinear_critical: None,
        v_linear,
        v_start: start.p,
        start_symmetric: start.symmetric,
        precision: 0.0,
        notes: vec![],
        branches: vec![],
    };
    let form = if start.symmetric {
        Formulation::Symmetric
    } else {
        Formulation::Full
    };
    // Up to the instability speed, down to the nonlinear critical speed.
    let mut precision: f64 = 0.0;
    let up = chase(base, &start, form, 1.0, s, &mut out)?;
    match up {
        Some((kind, v, prec)) => {
            out.v_instability = Some(v);
            out.instability_kind = Some(kind_name(kind));
            precision = precision.max(prec);
        }
        None => out.notes.push(format!(
            "period-1 hunting stays stable up to {} m/s",
            s.v_max
        )),
    }
    // Down: to the fold where the family turns back (the nonlinear critical speed); where there
    // is none (the family goes on, unstable), the lowest speed of the stable part reached from
    // the start.
    let mut fold: Option<(f64, f64)> = None;
    let mut lowest_stable = start.p;
    let mut stable_so_far = true;
    let br = follow(
        base,
        Param::v,
        &start,
        form,
        -1.0,
        (s.v_min, s.v_max),
        vec![],
        Some(vec![Kind::Fold]),
        &mut |o, sp| {
            if o.p > start.p + 1e-9 {
                // The family turned back up right away: no fold below the start on it.
                return false;
            }
            if let Some(f) = sp
                .iter()
                .find(|p| p.kind == Kind::Fold && p.param <= start.p)
            {
                fold = Some((f.param, f.precision));
                return false;
            }
            stable_so_far &= o.stable;
            if stable_so_far {
                lowest_stable = lowest_stable.min(o.p);
            }
            true
        },
    )?;
    match fold {
        Some((v, prec)) => {
            out.v_nonlinear_critical = Some(v);
            precision = precision.max(prec);
        }
        None => {
            out.notes.push(format!("the period-1 family going down has no fold down to {:.4} m/s ({}); the lowest speed of its stable part is given", br.points.iter().map(|o| o.p).fold(f64::INFINITY, f64::min), br.end));
            out.v_nonlinear_critical = Some(lowest_stable);
        }
    }
    out.branches.push(("down".into(), br));
    out.precision = precision;
    Ok(out)
}

/// Follows the stable period-1 family from `start` in direction `dir`; where it loses
/// stability (going down, a fold is where it turns back), looks for another stable period-1
/// orbit just beyond (the asymmetric pair born at a pitchfork, or a family the motion jumps to)
/// and follows that, until none is left. Returns the last loss: (kind, speed, precision).
fn chase(
    base: &Params,
    start: &Start,
    form: Formulation,
    dir: f64,
    s: &InstabilitySettings,
    out: &mut Instability,
) -> Result<Option<(Kind, f64, f64)>, String> {
    let mut current = start.clone();
    let mut form = form;
    let way = if dir > 0.0 { "up" } else { "down" };
    for jump in 0..8 {
        let (br, sp, pair) = until_unstable(base, &current, form, dir, s)?;
        let name = if form == Formulation::Symmetric {
            "symmetric"
        } else {
            "asymmetric"
        };
        out.branches.push((format!("{way}-{jump}-{name}"), br));
        let Some(pair) = pair else { return Ok(None) };
        let (kind, v, prec, x_at) = explain(&sp, &pair, &mut out.notes);
        if kind == Kind::Pitchfork && dir > 0.0 && out.v_symmetry_breaking.is_none() {
            out.v_symmetry_breaking = Some(v);
        }
        match jump_beyond(base, &x_at, v, prec, dir) {
            Ok(next) => {
                out.notes.push(format!("{} at {v:.6} m/s ({way}): the motion goes on to another stable period-1 orbit ({}), followed", kind.name(), if next.symmetric { "symmetric" } else { "asymmetric" }));
                form = if next.symmetric {
                    Formulation::Symmetric
                } else {
                    Formulation::Full
                };
                current = next;
            }
            Err(e) => {
                if kind == Kind::Pitchfork {
                    out.notes.push(format!(
                        "no stable period-1 orbit beyond the pitchfork at {v:.6} m/s ({e})"
                    ));
                }
                return Ok(Some((kind, v, prec)));
            }
        }
    }
    out.notes.push(format!(
        "more than 8 period-1 families followed {way}; stopped"
    ));
    Ok(None)
}

/// Beyond a loss of stability at `v_loss`: simulate from the (now unstable) orbit, slightly
/// perturbed, a little beyond `v_loss` (in direction `dir`), and shoot the orbit the motion settles on; it must be a
/// stable period-1 orbit.
fn jump_beyond(
    base: &Params,
    x_at: &[f64],
    v_loss: f64,
    precision: f64,
    dir: f64,
) -> Result<Start, String> {
    let delta = (2.0 * precision).max(5e-4 * v_loss.abs().max(1.0));
    let v = v_loss + dir * delta;
    let b = bogie_at(base, v)?;
    let mut x = x_at.to_vec();
    x[y_w(0)] += 1e-5;
    let guess = section_point(&b, &x, 40.0)?;
    let st = start_orbit(&b, &guess, v)?;
    if st.orbit.multipliers.iter().any(|z| z.norm() > 1.0 + 1e-6) {
        return Err(format!(
            "the orbit near the attractor at {v:.4} m/s is unstable (not period 1)"
        ));
    }
    Ok(st)
}

/// The built-in cross-check: the paper's ramp, up from the start across the instability speed
/// and down across the nonlinear critical speed, classified step by step.
#[derive(Clone, Debug, Serialize)]
pub struct RampCheck {
    pub step: f64,
    /// First speed of the up ramp whose attractor is no longer period-1 (n = 1) [m/s].
    pub ramp_instability: Option<f64>,
    /// Last speed of the down ramp with period-1 hunting [m/s].
    pub ramp_nonlinear_critical: Option<f64>,
    /// |continuation - ramp| <= one ramp step for both speeds.
    pub agree: bool,
}

/// Ramps the simulation in v and compares with `r` (see [`RampCheck`]).
pub fn ramp_check(base: &Params, r: &Instability, step: f64) -> Result<RampCheck, String> {
    use huntmap_scan::diagram::{ramp, RampSpec};
    use huntmap_scan::{ClassifySettings, Kind as AKind, SimSettings};
    let sim = SimSettings {
        transient: 10.0,
        record: 10.0,
        lyapunov: false,
        ..SimSettings::default()
    };
    let cls = ClassifySettings::default();
    let mut x0 = initial_state();
    // Start on the period-1 attractor at v_start.
    let b = bogie_at(base, r.v_start)?;
    if let Ok(x) = section_point(&b, &x0, 60.0) {
        x0.copy_from_slice(&x);
    }
    let period1 = |k: AKind, n: Option<usize>| k == AKind::Periodic && n == Some(1);
    let quiet = |_: usize, _: usize| {};
    let mut out = RampCheck {
        step,
        ramp_instability: None,
        ramp_nonlinear_critical: None,
        agree: false,
    };
    if let Some(vi) = r.v_instability {
        let spec = RampSpec {
            axis: Param::v,
            from: r.v_start,
            to: vi + 2.0,
            step,
            first_transient: 20.0,
            keep: 1,
        };
        let pts = ramp(base, &spec, &x0, &sim, &cls, &quiet).map_err(|e| e.to_string())?;
        out.ramp_instability = pts
            .iter()
            .find(|p| !period1(p.attractor.kind, p.attractor.n))
            .map(|p| p.value);
    }
    if let Some(vn) = r.v_nonlinear_critical {
        let spec = RampSpec {
            axis: Param::v,
            from: r.v_start,
            to: (vn - 2.0).max(1.0),
            step,
            first_transient: 20.0,
            keep: 1,
        };
        let pts = ramp(base, &spec, &x0, &sim, &cls, &quiet).map_err(|e| e.to_string())?;
        // The lowest speed of period-1 hunting: the last period-1 step before hunting stops.
        let stop = pts
            .iter()
            .position(|p| p.attractor.kind == AKind::Stationary)
            .unwrap_or(pts.len());
        out.ramp_nonlinear_critical = pts[..stop]
            .last()
            .filter(|p| period1(p.attractor.kind, p.attractor.n))
            .map(|p| p.value);
    }
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= step * 1.0001,
        (None, None) => true,
        _ => false,
    };
    // Agreement within the ramp's step (the ramp can only place a change between two steps,
    // and near a bifurcation its transients are slow).
    out.agree = close(out.ramp_instability, r.v_instability)
        && close(out.ramp_nonlinear_critical, r.v_nonlinear_critical);
    Ok(out)
}
