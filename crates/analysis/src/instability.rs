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

/// Follows a branch up until its first unstable point; returns (branch, the special points
/// found in the step that lost stability, the last stable and the first unstable point).
fn up_until_unstable(
    base: &Params,
    start: &Start,
    f: Formulation,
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
        1.0,
        (s.v_min, s.v_max),
        vec![],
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
) -> (Kind, f64, f64) {
    let order = [
        Kind::Pitchfork,
        Kind::PeriodDoubling,
        Kind::NeimarkSacker,
        Kind::Fold,
    ];
    for k in order {
        if let Some(p) = sp.iter().find(|p| p.kind == k) {
            return (k, p.param, p.precision);
        }
    }
    let (a, b) = pair;
    notes.push(format!("stability lost between {:.6} and {:.6} m/s without a located bifurcation (a grazing there makes the multipliers jump); kind read off the multipliers", a.p, b.p));
    (loss_kind(b), 0.5 * (a.p + b.p), (b.p - a.p).abs())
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
    // Up.
    let (br, sp, pair) = up_until_unstable(base, &start, form, s)?;
    out.branches.push((
        if start.symmetric {
            "symmetric"
        } else {
            "asymmetric"
        }
        .into(),
        br,
    ));
    let mut precision: f64 = 0.0;
    if let Some(pair) = pair {
        let (kind, v, prec) = explain(&sp, &pair, &mut out.notes);
        precision = precision.max(prec);
        if kind == Kind::Pitchfork {
            out.v_symmetry_breaking = Some(v);
            match switch_to_asymmetric(base, &pair.1, v) {
                Ok(asym) => {
                    let (br, sp, pair) = up_until_unstable(base, &asym, Formulation::Full, s)?;
                    out.branches.push(("asymmetric".into(), br));
                    match pair {
                        Some(pair) => {
                            let (kind, v, prec) = explain(&sp, &pair, &mut out.notes);
                            precision = precision.max(prec);
                            out.v_instability = Some(v);
                            out.instability_kind = Some(kind_name(kind));
                        }
                        None => out.notes.push(format!(
                            "the asymmetric branch stays stable up to {} m/s",
                            s.v_max
                        )),
                    }
                }
                Err(e) => {
                    out.notes.push(format!("no stable asymmetric period-1 orbit beyond the pitchfork ({e}): hunting leaves period 1 there"));
                    out.v_instability = Some(v);
                    out.instability_kind = Some(kind_name(Kind::Pitchfork));
                }
            }
        } else {
            out.v_instability = Some(v);
            out.instability_kind = Some(kind_name(kind));
        }
    } else {
        out.notes.push(format!(
            "period-1 hunting stays stable up to {} m/s",
            s.v_max
        ));
    }
    // Down: to the fold where the family turns back.
    let mut fold: Option<(f64, f64)> = None;
    let br = follow(
        base,
        Param::v,
        &start,
        form,
        -1.0,
        (s.v_min, s.v_max),
        vec![],
        &mut |_, sp| {
            if let Some(f) = sp.iter().find(|p| p.kind == Kind::Fold) {
                fold = Some((f.param, f.precision));
                return false;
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
            let lowest = br.points.iter().map(|o| o.p).fold(f64::INFINITY, f64::min);
            out.notes.push(format!(
                "the period-1 family going down ended without a fold at {lowest:.4} m/s ({})",
                br.end
            ));
            out.v_nonlinear_critical = Some(lowest);
        }
    }
    out.branches.push(("down".into(), br));
    out.precision = precision;
    Ok(out)
}

/// Beyond a pitchfork: simulate from the (now unstable) symmetric orbit, slightly perturbed,
/// a little above the pitchfork, and shoot the asymmetric orbit it settles on.
fn switch_to_asymmetric(base: &Params, beyond: &OrbitPoint, v_pf: f64) -> Result<Start, String> {
    let v = beyond.p.max(v_pf + 1e-3 * v_pf.abs().max(1.0) * 0.1);
    let b = bogie_at(base, v)?;
    let mut x = beyond.x.clone();
    x[y_w(0)] += 1e-5;
    let guess = section_point(&b, &x, 40.0)?;
    let st = start_orbit(&b, &guess, v)?;
    if st.symmetric {
        return Err(format!(
            "the simulation at {v:.4} m/s went back to a symmetric orbit"
        ));
    }
    if st.orbit.multipliers.iter().any(|z| z.norm() > 1.0 + 1e-6) {
        return Err(format!("the asymmetric orbit at {v:.4} m/s is unstable"));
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
    /// |continuation - ramp| within one ramp step for both speeds.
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
        out.ramp_nonlinear_critical = pts
            .iter()
            .take_while(|p| period1(p.attractor.kind, p.attractor.n))
            .last()
            .map(|p| p.value);
    }
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= step * 1.0001,
        (None, None) => true,
        _ => false,
    };
    // The ramp sees the change at the first step past the continuation's speed.
    out.agree = close(
        out.ramp_instability.map(|v| v - 0.5 * step),
        r.v_instability.map(|v| v),
    ) && close(
        out.ramp_nonlinear_critical.map(|v| v - 0.5 * step),
        r.v_nonlinear_critical,
    );
    Ok(out)
}
