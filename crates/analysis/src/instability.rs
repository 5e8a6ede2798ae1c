//! The instability speed of period-1 hunting in the paper's sense: starting from the period-1
//! attractor found by simulation, follow the stable period-1 family up in v; through a
//! symmetry-breaking pitchfork switch to the stable asymmetric branch and go on, to the speed
//! where no stable period-1 orbit remains (a period-doubling, fold or Neimark-Sacker point).
//! On the way: the symmetry-breaking speed; down from the start: the fold where the family
//! turns back, the lowest speed of period-1 hunting (the nonlinear critical speed).

use crate::branches::{
    at_speed, follow_from, section_point, start_orbit, Begin, Formulation, Start,
};
use crate::error::AnalysisError;
use crate::nonlinear_critical::{
    lowest_stable, nonlinear_critical, ramp_from_above, LowerEnd, NonlinearCritical,
    NonlinearCriticalKind,
};
use crate::switching::pitchfork_begin;
use huntmap_continuation::End;
use huntmap_detect::orbits::{OrbitBranch, OrbitPoint};
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_model::linear::linear_critical_speed;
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
    /// Speed of the starting simulation (None: the onset rule, just above v_L).
    pub v_start: Option<f64>,
    /// Also look for the other period-1 families in the window (simulations from several
    /// starts near v_L, each family followed both ways while stable; `huntmap instability`
    /// does unless --no-families, the library default does not).
    pub families: bool,
    /// Also follow the family used down to its fold (the nonlinear critical speed).
    pub down: bool,
}

impl Default for InstabilitySettings {
    fn default() -> Self {
        InstabilitySettings {
            v_min: 10.0,
            v_max: 400.0,
            v_start: None,
            families: false,
            down: true,
        }
    }
}

/// The result (JSON fields of `huntmap instability`).
#[derive(Clone, Debug, Serialize)]
pub struct Instability {
    /// Where period-1 hunting stops being what the bogie does on an up-ramp from its onset at
    /// v_L (see [`instability`]); defined at every design whose centred state loses stability
    /// below `v_max`, and `v_max` (kind `stable-to-v-max`) otherwise [m/s].
    pub v_instability: Option<f64>,
    /// "period-doubling", "fold", "neimark-sacker", "pitchfork" (the asymmetric pair born
    /// there is not stable), "grazing" (stability lost at a grazing, without a smooth
    /// bifurcation), "onset-not-period-1" (the motion at the onset is not period 1:
    /// v_instability = v_L), "stable-to-v-max".
    pub instability_kind: Option<String>,
    /// The onset of hunting on the up ramp (just above v_L) [m/s] and the class found there,
    /// per wheelset.
    pub v_onset: Option<f64>,
    pub onset_class: Vec<String>,
    /// How the onset attractor was found: `continuation` (the stable family of a supercritical
    /// Hopf point) or `simulation`.
    pub onset_by: Option<OnsetBy>,
    /// The family v_instability was read on ("the period-1 orbit reached at the onset ...").
    pub family_used: Option<String>,
    /// The other stable period-1 families found in the window.
    pub other_families: Vec<OtherFamily>,
    /// The symmetry-breaking pitchfork on the way [m/s], null if none.
    pub v_symmetry_breaking: Option<f64>,
    /// The nonlinear critical speed [m/s]: the lowest speed at which a stable hunting motion
    /// exists, over every family found, confirmed by a down ramp (see
    /// [`crate::nonlinear_critical`]); with `families` off, the family used's lowest end only.
    pub v_nonlinear_critical: Option<f64>,
    /// What ends the lowest stable hunting there (fold, period-doubling, ..., hopf, ramp).
    pub nonlinear_critical_kind: Option<NonlinearCriticalKind>,
    /// How v_nc was found: the family, the precision, the down ramp's check.
    pub nonlinear_critical: Option<NonlinearCritical>,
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
    /// The lower ends of stable hunting of the families followed (for v_nc).
    #[serde(skip)]
    pub lower_ends: Vec<LowerEnd>,
    /// Where the onset simulation ended, if the motion there hunts (speed, state).
    #[serde(skip)]
    pub onset_state: Option<(f64, [f64; DIM])>,
}

impl Instability {
    /// Nothing found yet.
    fn empty() -> Instability {
        Instability {
            v_instability: None,
            instability_kind: None,
            v_onset: None,
            onset_class: vec![],
            onset_by: None,
            family_used: None,
            other_families: vec![],
            v_symmetry_breaking: None,
            v_nonlinear_critical: None,
            nonlinear_critical_kind: None,
            nonlinear_critical: None,
            v_linear: f64::NAN,
            v_start: f64::NAN,
            start_symmetric: false,
            precision: 0.0,
            notes: vec![],
            branches: vec![],
            lower_ends: vec![],
            onset_state: None,
        }
    }

    /// The first branch followed whose name ("up-0-symmetric", "up-1-asymmetric", "down",
    /// ...) contains `part`.
    pub fn branch(&self, part: &str) -> Option<&OrbitBranch> {
        self.branches
            .iter()
            .find(|(n, _)| n.contains(part))
            .map(|(_, b)| b)
    }
}

/// A stable period-1 family other than the one used.
#[derive(Clone, Debug, Serialize)]
pub struct OtherFamily {
    /// Where it was found (speed, start) and whether its orbit is symmetric.
    pub found_at: f64,
    pub found_from: String,
    pub symmetric: bool,
    /// The orbit's period where it was found [s].
    pub period: f64,
    /// Its stable interval [m/s] and how it ends at each side: a bifurcation's kind (at its
    /// located speed), "grazing", "range" (the end of the window), "rejoins-symmetric" (an
    /// asymmetric orbit that meets the symmetric family), "step-limit" (the branch's 2000
    /// points) or "continuation-failed" (at the last stable point).
    pub stable_from: f64,
    pub from_kind: String,
    pub stable_to: f64,
    pub to_kind: String,
}

fn bogie_at(base: &Params, v: f64) -> Result<Bogie, AnalysisError> {
    Ok(Bogie::new(at_speed(base, v)?))
}

/// A stable period-1 orbit by simulation at one of the candidate speeds.
fn find_start(base: &Params, candidates: &[f64]) -> Result<Start, AnalysisError> {
    let mut why = vec![];
    for &v in candidates {
        let b = bogie_at(base, v)?;
        let guess = match section_point(&b, &hunting_start(), 60.0) {
            Ok(g) => g,
            Err(e) => {
                why.push(format!("{v:.2} m/s: {e}"));
                continue;
            }
        };
        match start_orbit(&b, &guess, v) {
            Ok(s) if s.is_stable() => return Ok(s),
            Ok(_) => why.push(format!(
                "{v:.2} m/s: the orbit near the attractor is unstable (not period 1)"
            )),
            Err(e) => why.push(format!("{v:.2} m/s: {e}")),
        }
    }
    Err(format!(
        "no stable period-1 hunting found by simulation ({})",
        why.join("; ")
    )
    .into())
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

/// How a followed branch ended.
enum Followed {
    /// It lost stability: the special points found in that step, the last stable and the
    /// first unstable point.
    Lost(Vec<SpecialPoint>, OrbitPoint, OrbitPoint),
    /// Its first point was already unstable.
    NeverStable,
    /// It stayed stable to the end of the range.
    Stable,
    /// An asymmetric branch (on the full map) met the symmetric family again and goes on
    /// along it: this point, symmetric, to go on from on the half-period map.
    Rejoined(OrbitPoint),
    /// The continuation failed (Newton diverged, the step underflowed) after this stable
    /// point: a classified end, not an error.
    Failed(OrbitPoint, String),
    /// The branch's step limit came before the end of the range, at this stable point (the
    /// family goes on, from here).
    StepLimit(OrbitPoint),
    /// An asymmetric branch (on the full map) going the chase's way turned back in v at this
    /// located point and stayed stable through the turn, after the last stable point before
    /// it: not a fold (which exchanges stability) but the far end of a bubble of asymmetric
    /// orbits, where the pair meets the symmetric family again at a pitchfork and the
    /// continuation goes on along the mirror image, back the way it came.
    Vertex(SpecialPoint, OrbitPoint),
}

/// First step of a branch switched at a pitchfork (scaled arclength: relative to the orbit).
const SWITCH_STEP: f64 = 2e-4;

/// Retries of a switched branch whose continuation fails at its start, each from 4 times
/// farther out.
const SWITCH_RETRIES: usize = 2;

/// Unstable points a switched branch may start with before it counts as born unstable (at
/// the bogie's pitchforks the asymmetric branch can first turn at a small fold, with a
/// grazing, before it becomes stable).
const UNSTABLE_START: usize = 40;

/// Follows a branch from `begin` (in direction `dir`; a switched branch goes its own way,
/// through an unstable start if need be) until its first unstable point after a stable one.
fn until_unstable(
    base: &Params,
    begin: &Begin,
    f: Formulation,
    dir: f64,
    s: &InstabilitySettings,
) -> Result<(OrbitBranch, Followed), AnalysisError> {
    let p0 = begin.p();
    let r = until_unstable_in_steps(base, begin, f, dir, s, crate::branches::STEPS)?;
    match &r.1 {
        // Back on the symmetric family no farther than the start: the corrector jumped there
        // from the asymmetric orbit next to its pitchfork (a real return lies ahead); again
        // in steps 10 times shorter.
        Followed::Rejoined(o) if (o.p - p0) * dir <= 0.0 => {
            until_unstable_in_steps(base, begin, f, dir, s, 0.1)
        }
        _ => Ok(r),
    }
}

/// [`until_unstable`] in steps `steps` times the usual (see [`follow_from`]).
fn until_unstable_in_steps(
    base: &Params,
    begin: &Begin,
    f: Formulation,
    dir: f64,
    s: &InstabilitySettings,
    steps: f64,
) -> Result<(OrbitBranch, Followed), AnalysisError> {
    let mut last_stable: Option<OrbitPoint> = None;
    let mut end = Followed::Stable;
    let switched = matches!(begin, Begin::Switch { .. });
    let mut unstable_start = 0;
    let mut was_asymmetric = false;
    let r = follow_from(
        base,
        Param::v,
        begin,
        f,
        1,
        dir,
        (s.v_min, s.v_max),
        vec![],
        None,
        steps,
        &mut |o, sp| {
            if f == Formulation::Full {
                if !o.symmetric {
                    was_asymmetric = true;
                } else if was_asymmetric && o.stable {
                    end = Followed::Rejoined(o.clone());
                    return false;
                }
                // A stable turn reached going the chase's way (one reached going back, as a
                // switched branch's first small turn next to its pitchfork, is passed).
                if let (true, true, Some(prev)) = (was_asymmetric, o.stable, &last_stable) {
                    if let Some(turn) = sp
                        .iter()
                        .find(|p| p.kind == Kind::Fold && (p.param - prev.p) * dir > 0.0)
                    {
                        end = Followed::Vertex(turn.clone(), prev.clone());
                        return false;
                    }
                }
            }
            if o.stable {
                last_stable = Some(o.clone());
                true
            } else if switched && last_stable.is_none() && unstable_start < UNSTABLE_START {
                unstable_start += 1;
                true
            } else {
                end = match &last_stable {
                    Some(prev) => Followed::Lost(sp.to_vec(), prev.clone(), o.clone()),
                    None => Followed::NeverStable,
                };
                false
            }
        },
    );
    match (r, last_stable) {
        (Ok(br), Some(o)) if br.end == End::MaxSteps && matches!(end, Followed::Stable) => {
            Ok((br, Followed::StepLimit(o)))
        }
        (Ok(br), _) => Ok((br, end)),
        // A failure after stable points ends the branch there (classified), before any it
        // is an error of the start.
        (Err(e), Some(o)) => Ok((
            OrbitBranch {
                points: vec![o.clone()],
                special: vec![],
                end: End::Failed {
                    error: e.to_string(),
                },
            },
            Followed::Failed(o, e.to_string()),
        )),
        (Err(e), None) => Err(e),
    }
}

/// The bifurcation of a step's special points nearest its last stable point `a` (a step may
/// hold several; grazings are not bifurcations).
fn nearest_bifurcation<'a>(sp: &'a [SpecialPoint], a: &OrbitPoint) -> Option<&'a SpecialPoint> {
    sp.iter()
        .filter(|p| p.kind != Kind::Grazing)
        .min_by(|x, y| (x.param - a.p).abs().total_cmp(&(y.param - a.p).abs()))
}

/// The special point that explains a loss of stability (kind, speed, precision, state on
/// sigma_t, the point itself), or one read off the multipliers.
fn explain(
    sp: &[SpecialPoint],
    a: &OrbitPoint,
    b: &OrbitPoint,
    notes: &mut Vec<String>,
) -> (Kind, f64, f64, Vec<f64>, Option<SpecialPoint>) {
    if let Some(p) = nearest_bifurcation(sp, a) {
        return (
            p.kind,
            p.param,
            p.precision,
            crate::branches::sigma_t().embed(&p.u),
            Some(p.clone()),
        );
    }
    notes.push(format!("stability lost between {:.6} and {:.6} m/s without a located bifurcation (a grazing there makes the multipliers jump); kind read off the multipliers", a.p, b.p));
    (
        loss_kind(b),
        0.5 * (a.p + b.p),
        (b.p - a.p).abs(),
        a.x.clone(),
        None,
    )
}

fn kind_name(k: Kind) -> String {
    k.name().to_string()
}

/// The instability speed of period-1 hunting, the symmetry-breaking speed and the nonlinear
/// critical speed.
///
/// The definition (the up-ramp rule), total at every design:
/// - the onset of hunting on an up ramp is v_L, where the centred state loses stability; the
///   motion reached just above it (0.5 % above, from 1 mm along the unstable mode) is the
///   onset attractor;
/// - if it is stable period-1 hunting, its family is followed up in v; where it loses
///   stability the motion a simulation just beyond settles on (or the asymmetric branch of a
///   pitchfork) is followed on, while it is period 1; v_instability is where no stable
///   period-1 orbit is left, with the kind of that last loss (`stable-to-v-max` if none
///   before `v_max`);
/// - if it is not period 1, v_instability = v_L with kind `onset-not-period-1` and the
///   onset's class;
/// - if the centred state is stable up to `v_max`, v_instability = `v_max`, kind
///   `stable-to-v-max`.
///
/// With `v_start` the family is instead the stable period-1 orbit found by simulation at that
/// speed (the former rule, kept for comparison). With `families`, the other stable period-1
/// families of the window are looked for from several starts and listed with their stable
/// intervals; with `down`, the family used is followed down to its fold.
pub fn instability(base: &Params, s: &InstabilitySettings) -> Result<Instability, AnalysisError> {
    base.validate()?;
    let mut out = Instability::empty();
    let v_linear = match linear_critical_speed(base, s.v_max) {
        Ok(c) => c.v_linear,
        Err(e) => {
            let stable_at_top =
                huntmap_model::linear::spectral_abscissa(&at_speed(base, s.v_max)?)?.0 < 0.0;
            if !stable_at_top {
                return Err(e.into());
            }
            out.v_instability = Some(s.v_max);
            out.instability_kind = Some("stable-to-v-max".into());
            out.notes.push(format!("{e}: no hunting in the range"));
            return Ok(out);
        }
    };
    out.v_linear = v_linear;
    // The multi-start's last start, large-amplitude hunting ramped down from above, is
    // independent of the rest: beside it.
    let (rest, top) = rayon::join(
        || search(base, v_linear, s, &mut out),
        || {
            (s.families && s.down).then(|| {
                let refine = |v: f64, x: &[f64; DIM]| refine_on_family(base, s, v, x);
                ramp_from_above(base, v_linear, (s.v_min, s.v_max), &refine)
            })
        },
    );
    rest?;
    if s.down {
        lowest_hunting(base, s, top.transpose()?, &mut out)?;
    }
    Ok(out)
}

/// The family used (onset, up, down) and, with `families`, the other families, into `out`.
fn search(
    base: &Params,
    v_linear: f64,
    s: &InstabilitySettings,
    out: &mut Instability,
) -> Result<(), AnalysisError> {
    // The other families' start candidates (simulations from several starts, each shot)
    // are independent of the family used: the simulations run beside the onset, the shots
    // beside the chases of the family used up and down (the long sequential chains, first).
    let (start, settled) = rayon::join(
        || family_start(base, v_linear, s, out),
        || {
            if s.families {
                settle_tries(base, v_linear, s)
            } else {
                Ok(Settled::default())
            }
        },
    );
    let (start, settled) = (start?, settled?);
    let candidates = || family_candidates(&settled);
    let candidates = match start {
        Some(start) => both_ways(base, &start, s, out, candidates)?,
        None => candidates(),
    };
    if s.families {
        other_families(base, &candidates, s, out)?;
    }
    Ok(())
}

/// The nonlinear critical speed over every family followed (see [`crate::nonlinear_critical`]),
/// into `out`; with `families` off, over the family used only, and said so.
fn lowest_hunting(
    base: &Params,
    s: &InstabilitySettings,
    top: Option<(Option<LowerEnd>, usize)>,
    out: &mut Instability,
) -> Result<(), AnalysisError> {
    let refine = |v: f64, x: &[f64; DIM]| refine_on_family(base, s, v, x);
    let mut sims = 0;
    if let Some(top) = top {
        out.lower_ends.extend(top.0);
        sims = top.1;
    }
    let nc = nonlinear_critical(
        base,
        &out.lower_ends,
        out.v_linear,
        out.onset_state,
        s.v_min,
        &refine,
        sims,
    )?;
    if !s.families {
        out.notes.push("the nonlinear critical speed from the family used only (other families not searched): an upper bound".into());
    }
    if let Some(nc) = nc {
        out.v_nonlinear_critical = Some(nc.v);
        out.nonlinear_critical_kind = Some(nc.kind);
        out.nonlinear_critical = Some(nc);
    } else {
        out.v_nonlinear_critical = None;
    }
    Ok(())
}

/// The start of the family used (see [`instability`]): the period-1 orbit reached at the
/// onset, or found by simulation at `v_start`; None where the onset is not period 1 (the
/// result is then set in `out`).
fn family_start(
    base: &Params,
    v_linear: f64,
    s: &InstabilitySettings,
    out: &mut Instability,
) -> Result<Option<Start>, AnalysisError> {
    let start = match s.v_start {
        Some(v) => {
            out.family_used = Some(format!(
                "the stable period-1 orbit found by simulation at {v} m/s (--v-start)"
            ));
            find_start(base, &[v])?
        }
        None => {
            let o = onset(base, v_linear, s)?;
            out.v_onset = Some(o.v);
            out.onset_class = o.classes.clone();
            out.onset_state = o.state.map(|x| (o.v, x));
            out.onset_by = Some(o.by);
            match o.start {
                Some(st) => {
                    out.family_used = Some(format!(
                        "the {} period-1 orbit reached at the onset ({:.4} m/s, {})",
                        st.symmetry_name(),
                        o.v,
                        o.classes.join(" / ")
                    ));
                    st
                }
                None => {
                    out.v_instability = Some(v_linear);
                    out.instability_kind = Some("onset-not-period-1".into());
                    out.notes.push(format!(
                        "the motion reached at the onset ({:.4} m/s) is {}, not period 1: v_instability = v_L",
                        o.v,
                        o.classes.join(" / ")
                    ));
                    return Ok(None);
                }
            }
        }
    };
    out.v_start = start.p;
    out.start_symmetric = start.symmetric;
    Ok(Some(start))
}

/// The family used from its start (see [`instability`]), into `out`: chased up to its
/// instability speed and, with `s.down`, down to the nonlinear critical speed, the two ways
/// in parallel, with `side` (work of the lowest priority) beside them; returns `side`'s
/// result.
fn both_ways<R: Send>(
    base: &Params,
    start: &Start,
    s: &InstabilitySettings,
    out: &mut Instability,
    side: impl FnOnce() -> R + Send,
) -> Result<R, AnalysisError> {
    let form = start.formulation();
    // Up to the instability speed (chase). Down to the nonlinear critical speed: the lowest
    // speed at which period-1 hunting exists, the fold where the family turns back, if the
    // orbit is stable just above it (the family may be unstable on stretches above: a ramp
    // then shows other hunting there, and period 1 again below). Where it is not (or the
    // family has no fold), the stable period-1 motion is chased down as on the way up.
    let mut precision: f64 = 0.0;
    let n0 = out.notes.len();
    let mut out_down = out.clone();
    // A worker that steals the second half runs the way down first and `side` after it
    // (rayon runs a join's own second half last).
    let (up, (down, side)) = rayon::join(
        || chase(base, start, form, 1.0, s, out),
        || {
            rayon::join(
                || {
                    if s.down {
                        down_to_fold(base, start, form, s, &mut out_down).map(Some)
                    } else {
                        Ok(None)
                    }
                },
                side,
            )
        },
    );
    match up? {
        Some((kind, v, prec)) => {
            out.v_instability = Some(v);
            out.instability_kind = Some(kind);
            precision = precision.max(prec);
        }
        None => {
            out.v_instability = Some(s.v_max);
            out.instability_kind = Some("stable-to-v-max".into());
            out.notes.push(format!(
                "period-1 hunting stays stable up to {} m/s",
                s.v_max
            ));
        }
    }
    if let Some(down) = down? {
        let down_points = || {
            out_down
                .branches
                .iter()
                .filter(|(n, _)| n.starts_with("down"))
                .flat_map(|(_, b)| b.points.iter())
        };
        let lowest = lowest_stable(down_points());
        let shrank = out_down
            .branches
            .iter()
            .any(|(n, b)| n.starts_with("down") && matches!(b.end, End::Degenerate { .. }));
        // The last branch down ended by a numerical failure, not at the window's end.
        let failed = out_down
            .branches
            .iter()
            .rev()
            .find(|(n, _)| n.starts_with("down"))
            .and_then(|(_, b)| match &b.end {
                End::Failed { error } => Some(error.clone()),
                _ => None,
            });
        let family = "the family used".to_string();
        out.lower_ends.push(match &down {
            Some((kind, v, prec)) => LowerEnd {
                v: *v,
                kind: NonlinearCriticalKind::of_end(kind),
                precision: *prec,
                family,
                lowest_stable: lowest.clone(),
            },
            // Stable down to where it shrinks onto the centred state: born stable at v_L.
            None if shrank => LowerEnd {
                v: out.v_linear,
                kind: Some(NonlinearCriticalKind::Hopf),
                precision: 0.0,
                family,
                lowest_stable: lowest.clone(),
            },
            None => LowerEnd {
                v: lowest.as_ref().map_or(s.v_min, |l| l.0),
                kind: Some(if failed.is_some() {
                    NonlinearCriticalKind::ContinuationFailed
                } else {
                    NonlinearCriticalKind::Range
                }),
                precision: 0.0,
                family,
                lowest_stable: lowest.clone(),
            },
        });
        match down {
            Some((kind, v, prec)) => {
                if kind != kind_name(Kind::Fold) {
                    out_down.notes.push(format!(
                        "going down, period-1 hunting ends at a {kind} ({v:.6} m/s), not at a fold"
                    ));
                }
                out.v_nonlinear_critical = Some(v);
                precision = precision.max(prec);
            }
            None if failed.is_some() => out_down.notes.push(format!(
                "the continuation down failed after the stable orbit at {:.6} m/s ({}): followed no farther",
                lowest.as_ref().map_or(f64::NAN, |l| l.0),
                failed.unwrap_or_default()
            )),
            None => out_down.notes.push(format!(
                "period-1 hunting stays stable down to {} m/s",
                s.v_min
            )),
        }
        // The down chase's notes, marked as such (they describe the way down, not the loss).
        out.notes.extend(
            out_down
                .notes
                .into_iter()
                .skip(n0)
                .map(|n| format!("down: {n}")),
        );
        out.branches.extend(out_down.branches);
    }
    out.precision = precision;
    Ok(side)
}

/// How the onset attractor was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OnsetBy {
    /// The stable family born at a supercritical Hopf point, followed by branch switching.
    Continuation,
    /// A simulation from 1 mm along the unstable mode (the Hopf point is subcritical, or its
    /// family is not stable there).
    Simulation,
    /// That simulation, still spiralling out slowly without flange contact, closed by
    /// shooting onto the stable orbit it approaches.
    Shooting,
}

/// The onset attractor: the family born at v_L where it is stable there (a supercritical Hopf
/// point, [`onset_by_continuation`]), else the motion 0.5 % (at least 0.3 m/s) above v_L from
/// 1 mm along the unstable mode.
struct Onset {
    v: f64,
    classes: Vec<String>,
    start: Option<Start>,
    by: OnsetBy,
    /// Where the simulation ended, if the motion hunts (not the centred state).
    state: Option<[f64; DIM]>,
}

/// The family born at the Hopf point followed by branch switching up to the onset speed `v`:
/// the stable period-1 orbit there where the Hopf point is supercritical (the family grows
/// from v_L upwards and is stable); None where it is not (subcritical: the family turns down
/// first, or the orbit at `v` is unstable), where the simulation decides.
fn onset_by_continuation(base: &Params, v_linear: f64, v: f64) -> Option<Start> {
    let begin = crate::switching::hopf_begin(base, Param::v, v_linear, 2e-4).ok()?;
    let mut reached: Option<OrbitPoint> = None;
    let mut went_down = false;
    follow_from(
        base,
        Param::v,
        &begin,
        Formulation::Symmetric,
        1,
        1.0,
        (v_linear - 1.0, v + 1.0),
        vec![],
        Some(vec![]),
        crate::branches::STEPS,
        &mut |o, _| {
            if o.p < v_linear - 1e-9 {
                went_down = true;
                return false;
            }
            if o.p >= v {
                reached = Some(o.clone());
                return false;
            }
            true
        },
    )
    .ok()?;
    let o = reached.filter(|o| !went_down && o.stable)?;
    let st = start_orbit(&bogie_at(base, v).ok()?, &o.x, v).ok()?;
    st.is_stable().then_some(st)
}

fn onset(base: &Params, v_linear: f64, s: &InstabilitySettings) -> Result<Onset, AnalysisError> {
    use huntmap_scan::diagram::attractor_at;
    use huntmap_scan::{ClassifySettings, EarlyStop, Kind as AKind, Outcome, SimSettings};
    let v = (v_linear + (0.005 * v_linear).max(0.3)).min(s.v_max);
    // A supercritical Hopf point: its stable family is the onset attractor (just above v_L
    // the growth onto it is so slow that a simulation can end while still spiralling out).
    if let Some(st) = onset_by_continuation(base, v_linear, v) {
        let (classes, state) = orbit_classes(&bogie_at(base, v)?, &st)?;
        return Ok(Onset {
            v,
            classes,
            start: Some(st),
            state,
            by: OnsetBy::Continuation,
        });
    }
    let p = at_speed(base, v)?;
    let mode = huntmap_model::linear::least_stable_mode(&p)?;
    let b = Bogie::new(p);
    let x0 = mode.direction.map(|d| d * 1e-3);
    let cls = ClassifySettings::default();
    let sim = SimSettings {
        transient: 60.0,
        record: 20.0,
        lyapunov: false,
        early_stop: Some(EarlyStop {
            tol: 1e-6,
            n_max: cls.n_max,
        }),
        ..SimSettings::default()
    };
    let (mut a, mut o) = attractor_at(&b, &x0, &sim, &cls)?;
    // Growth just above v_L is slow: a motion still near the centre line is given longer.
    for _ in 0..3 {
        let near = matches!(a.kind, AKind::Stationary)
            || (a.kind == AKind::Unresolved && a.amplitude() < 1e-3);
        let Outcome::Finished(rec) = &o else { break };
        if !near {
            break;
        }
        let x = rec.final_state;
        (a, o) = attractor_at(&b, &x, &sim, &cls)?;
    }
    let classes: Vec<String> = (0..3).map(|i| huntmap_scan::region_label(&a, i)).collect();
    let mut start = None;
    let mut by = OnsetBy::Simulation;
    // Still spiralling out slowly without flange contact (a supercritical Hopf point whose
    // family the continuation could not follow): the orbit it approaches, closed by shooting.
    let spiralling = !matches!(
        a.kind,
        AKind::Periodic | AKind::Stationary | AKind::Diverged
    ) && a.amplitude() < base.eta;
    if (a.kind == AKind::Periodic && a.n == Some(1)) || spiralling {
        if let Outcome::Finished(rec) = &o {
            if let Ok(g) = section_point(&b, &rec.final_state, 0.1) {
                match start_orbit(&b, &g, v) {
                    Ok(st) if st.is_stable() => {
                        if spiralling {
                            by = OnsetBy::Shooting;
                        }
                        start = Some(st);
                    }
                    _ => {}
                }
            }
        }
    }
    let (classes, state) = match (&start, by) {
        (Some(st), OnsetBy::Shooting) => orbit_classes(&b, st)?,
        _ => (
            classes,
            match &o {
                Outcome::Finished(rec) if a.kind != AKind::Stationary => Some(rec.final_state),
                _ => None,
            },
        ),
    };
    Ok(Onset {
        v,
        classes,
        start,
        state,
        by,
    })
}

/// The class per wheelset of a periodic orbit, from a short simulation started on it, and the
/// state it ended in.
fn orbit_classes(
    b: &Bogie,
    st: &Start,
) -> Result<(Vec<String>, Option<[f64; DIM]>), AnalysisError> {
    use huntmap_scan::diagram::attractor_at;
    use huntmap_scan::{ClassifySettings, Outcome, SimSettings};
    let mut x0 = [0.0; DIM];
    x0.copy_from_slice(&st.orbit.x0);
    let sim = SimSettings {
        transient: 1.0,
        record: 10.0,
        lyapunov: false,
        ..SimSettings::default()
    };
    let (a, o) = attractor_at(b, &x0, &sim, &ClassifySettings::default())?;
    let classes = a.wheelsets.iter().map(|w| w.symbol.clone()).collect();
    let state = match &o {
        Outcome::Finished(rec) => Some(rec.final_state),
        _ => None,
    };
    Ok((classes, state))
}

/// Distance of `x` at speed `p` from a followed branch (interpolated at p), scaled by the
/// orbit's size; infinite if the branch does not pass p.
fn off_branch(br: &OrbitBranch, p: f64, x: &[f64]) -> f64 {
    br.points
        .windows(2)
        .filter(|w| (w[0].p - p) * (w[1].p - p) <= 0.0 && w[0].p != w[1].p)
        .map(|w| {
            let t = (p - w[0].p) / (w[1].p - w[0].p);
            let at: Vec<f64> = w[0]
                .x
                .iter()
                .zip(&w[1].x)
                .map(|(a, b)| a + t * (b - a))
                .collect();
            relative_distance(&at, x)
        })
        .fold(f64::INFINITY, f64::min)
}

/// A stable period-1 orbit found by simulation: the speed, the start's y_w1 and the orbit.
type Candidate = (f64, f64, Start);

/// The tries of [`family_candidates`]: (speed, start's y_w1), the bogie at that speed, and
/// where the motion from that start settles on sigma_t (see [`settled_section_point`]).
#[derive(Default)]
struct Settled {
    tries: Vec<(f64, f64)>,
    at: Vec<(Bogie, Option<Vec<f64>>)>,
}

/// The simulations of [`family_candidates`]: from y_w1 = 5 and 9 mm at 0.97-1.4 v_L (within
/// the window), in parallel (a speed the parameters refuse is an error; a start that finds no
/// period-1 orbit is not).
fn settle_tries(
    base: &Params,
    v_linear: f64,
    s: &InstabilitySettings,
) -> Result<Settled, AnalysisError> {
    use rayon::prelude::*;
    let tries: Vec<(f64, f64)> = [1.04, 1.15, 1.25, 1.4, 0.97]
        .iter()
        .map(|f| f * v_linear)
        .filter(|v| *v >= s.v_min && *v <= s.v_max)
        .flat_map(|v| [(v, HUNTING_START_Y_W1), (v, 0.009)])
        .collect();
    let at = tries
        .par_iter()
        .map(|&(v, y0)| {
            let b = bogie_at(base, v)?;
            let mut x0 = [0.0; DIM];
            x0[y_w(0)] = y0;
            let g = settled_section_point(&b, &x0)?;
            Ok((b, g))
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    Ok(Settled { tries, at })
}

/// The starts of the other families: the [`settle_tries`] shot, in parallel; the stable
/// period-1 orbits in the tries' order. Where both starts at one speed settle on the same
/// point of sigma_t (the same period-1 orbit), it is shot once.
fn family_candidates(settled: &Settled) -> Vec<Candidate> {
    use rayon::prelude::*;
    let Settled { tries, at } = settled;
    // The first try that settled at the same speed on the same section point.
    let same_as = |i: usize| -> Option<usize> {
        let g = at[i].1.as_ref()?;
        (0..i).find(|&j| {
            tries[j].0 == tries[i].0
                && at[j]
                    .1
                    .as_ref()
                    .is_some_and(|h| relative_distance(g, h) < SAME_SETTLED_POINT)
        })
    };
    let same: Vec<Option<usize>> = (0..tries.len()).map(same_as).collect();
    let shots: Vec<Option<Start>> = (0..tries.len())
        .into_par_iter()
        .map(|i| {
            let (b, g) = &at[i];
            match (same[i], g) {
                (None, Some(g)) => start_orbit(b, g, tries[i].0).ok(),
                _ => None,
            }
        })
        .collect();
    (0..tries.len())
        .filter_map(|i| {
            let st = shots[same[i].unwrap_or(i)].clone()?;
            st.is_stable().then_some((tries[i].0, tries[i].1, st))
        })
        .collect()
}

/// Two settled section points closer than this (relative to the orbit's size, see
/// [`relative_distance`]) are the same period-1 orbit (they repeat to 1e-6 each).
const SAME_SETTLED_POINT: f64 = 1e-4;

/// max_i |a_i - b_i| / max(max_i |b_i|, 1e-6): how far a state is from the orbit through b,
/// relative to that orbit's size (the measure of [`off_branch`]).
fn relative_distance(a: &[f64], b: &[f64]) -> f64 {
    let size = b.iter().fold(1e-6_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / size
}

/// Where the motion from `x0` settles, on sigma_t: the simulation stops as soon as its sigma_t
/// points repeat to 1e-6 (a periodic attractor, which shooting then closes), else after 60 s.
/// None where the motion decays onto the centred state, derails, or crosses sigma_t no more.
fn settled_section_point(b: &Bogie, x0: &[f64; DIM]) -> Result<Option<Vec<f64>>, AnalysisError> {
    use huntmap_scan::{ClassifySettings, EarlyStop, Outcome, SimSettings};
    let sim = SimSettings {
        transient: 60.0,
        // Past the early stop, only to the next sigma_t crossing (section_point below).
        record: 1e-3,
        lyapunov: false,
        early_stop: Some(EarlyStop {
            tol: 1e-6,
            n_max: ClassifySettings::default().n_max,
        }),
        ..SimSettings::default()
    };
    let Outcome::Finished(rec) = huntmap_scan::simulate(b, x0, &sim)? else {
        return Ok(None);
    };
    Ok(section_point(b, &rec.final_state, 0.01).ok())
}

/// A candidate's family followed up and down while stable: the two branches and their ends.
type Followed2 = ((OrbitBranch, Followed), (OrbitBranch, Followed));

/// Other stable period-1 families of the window, from the [`family_candidates`], in their
/// order: each stable period-1 orbit not on a branch already followed (the family used's, or
/// an earlier listed family's), nor the mirror image of a listed one, is followed up and down
/// while stable, and listed (at most 4).
///
/// The candidates off the family used's branches are followed beforehand, all in parallel
/// (both ways of each), bar the same orbit or its mirror image found again at one speed;
/// the listing then applies the rule above in order, and follows a candidate left out
/// beforehand only if the rule lists it.
fn other_families(
    base: &Params,
    candidates: &[Candidate],
    s: &InstabilitySettings,
    out: &mut Instability,
) -> Result<(), AnalysisError> {
    use rayon::prelude::*;
    let on_used = |v: f64, st: &Start| {
        out.branches
            .iter()
            .any(|(_, br)| off_branch(br, v, &st.orbit.x0) < KNOWN)
    };
    // Which candidates to follow beforehand.
    let mut ahead: Vec<usize> = vec![];
    for (i, (v, _, st)) in candidates.iter().enumerate() {
        let again = ahead.iter().any(|&j| {
            let (vj, _, sj) = &candidates[j];
            *vj == *v
                && (relative_distance(&sj.orbit.x0, &st.orbit.x0) < KNOWN
                    || mirror_images((sj.symmetric, sj.orbit.period), st))
        });
        if !again && !on_used(*v, st) {
            ahead.push(i);
        }
    }
    let follow = |i: usize, dir: f64| {
        let (_, _, st) = &candidates[i];
        let form = st.formulation();
        until_unstable(base, &Begin::At(st.clone()), form, dir, s)
    };
    let both = |i: usize| -> Result<Followed2, AnalysisError> {
        let (up, down) = rayon::join(|| follow(i, 1.0), || follow(i, -1.0));
        Ok((up?, down?))
    };
    let mut followed: Vec<Option<Result<Followed2, AnalysisError>>> =
        (0..candidates.len()).map(|_| None).collect();
    let ahead_followed: Vec<_> = ahead.par_iter().map(|&i| both(i)).collect();
    for (&i, r) in ahead.iter().zip(ahead_followed) {
        followed[i] = Some(r);
    }
    let mut found: Vec<OrbitBranch> = vec![];
    for (i, (v, y0, st)) in candidates.iter().enumerate() {
        let (v, y0) = (*v, *y0);
        if out.other_families.len() >= 4 {
            return Ok(());
        }
        let known = on_used(v, st)
            || found
                .iter()
                .any(|br| off_branch(br, v, &st.orbit.x0) < KNOWN);
        let mirror = out
            .other_families
            .iter()
            .any(|o| o.found_at == v && mirror_images((o.symmetric, o.period), st));
        if known || mirror {
            continue;
        }
        let ((up, end_up), (down, end_down)) = followed[i].take().unwrap_or_else(|| both(i))?;
        let (hi, hi_kind) = edge(&up, &end_up, 1.0, v);
        let (lo, lo_kind) = edge(&down, &end_down, -1.0, v);
        out.lower_ends.push(lower_end(
            (&down, &end_down),
            &up,
            v,
            format!("the {} family found at {v:.2} m/s", st.symmetry_name()),
        ));
        out.other_families.push(OtherFamily {
            found_at: v,
            found_from: format!("y_w1 = {} mm", y0 * 1e3),
            symmetric: st.symmetric,
            period: st.orbit.period,
            stable_from: lo,
            from_kind: lo_kind,
            stable_to: hi,
            to_kind: hi_kind,
        });
        found.push(up);
        found.push(down);
    }
    Ok(())
}

/// Where a family followed from speed `v` in direction `dir` while stable ends, and how: at a
/// located bifurcation (its kind; the last stable point can lie a whole step before it), at a
/// grazing-induced loss (its last stable point), "rejoins-symmetric" (the far pitchfork of a
/// bubble of asymmetric orbits, or an asymmetric orbit back on the symmetric family),
/// "step-limit", "continuation-failed" or "range" (its farthest point).
fn edge(br: &OrbitBranch, end: &Followed, dir: f64, v: f64) -> (f64, String) {
    match end {
        Followed::Lost(sp, a, _) => nearest_bifurcation(sp, a)
            .map_or((a.p, "grazing".to_string()), |p| {
                (p.param, kind_name(p.kind))
            }),
        Followed::Vertex(turn, _) => (turn.param, "rejoins-symmetric".to_string()),
        _ => {
            let p =
                br.points.iter().map(|o| o.p).fold(
                    v,
                    |m, q| {
                        if dir > 0.0 {
                            m.max(q)
                        } else {
                            m.min(q)
                        }
                    },
                );
            let why = match end {
                Followed::StepLimit(_) => "step-limit",
                Followed::Failed(..) => "continuation-failed",
                Followed::Rejoined(_) => "rejoins-symmetric",
                _ => "range",
            };
            (p, why.into())
        }
    }
}

/// The lower end of stable hunting of a family followed down from `v` (the down branch and
/// how it ended; `up`, the branch followed up, adds its stable points to the ramp's start).
fn lower_end(
    (down, end_down): (&OrbitBranch, &Followed),
    up: &OrbitBranch,
    v: f64,
    family: String,
) -> LowerEnd {
    let (lo, lo_kind) = edge(down, end_down, -1.0, v);
    let precision = match end_down {
        Followed::Lost(sp, a, b) => {
            nearest_bifurcation(sp, a).map_or((a.p - b.p).abs(), |p| p.precision)
        }
        Followed::Vertex(turn, _) => turn.precision,
        _ => 0.0,
    };
    LowerEnd {
        v: lo,
        kind: NonlinearCriticalKind::of_end(&lo_kind),
        precision,
        family,
        lowest_stable: lowest_stable(down.points.iter().chain(up.points.iter())),
    }
}

/// The family through a period-1 hunting state (speed, state) found by a ramp, shot and
/// followed down while stable, as a lower end; None where it is not a stable period-1 orbit
/// after all or cannot be followed.
fn refine_on_family(
    base: &Params,
    s: &InstabilitySettings,
    v: f64,
    x: &[f64; DIM],
) -> Option<LowerEnd> {
    let b = bogie_at(base, v).ok()?;
    let g = section_point(&b, x, 0.1).ok()?;
    let st = start_orbit(&b, &g, v).ok()?;
    if !st.is_stable() {
        return None;
    }
    // Chased down as the family used is: on through pitchforks, rejoins and jumps to the
    // stable period-1 motion just beyond, to the last loss.
    let mut scratch = Instability::empty();
    let loss = chase(base, &st, st.formulation(), -1.0, s, &mut scratch).ok()?;
    let lowest = lowest_stable(scratch.branches.iter().flat_map(|(_, b)| b.points.iter()));
    let family = format!(
        "the {} family the down ramp reaches at {v:.2} m/s",
        st.symmetry_name()
    );
    Some(match loss {
        Some((kind, v, precision)) => LowerEnd {
            v,
            kind: NonlinearCriticalKind::of_end(&kind),
            precision,
            family,
            lowest_stable: lowest,
        },
        None => LowerEnd {
            v: lowest.as_ref().map_or(s.v_min, |l| l.0),
            kind: Some(NonlinearCriticalKind::Range),
            precision: 0.0,
            family,
            lowest_stable: lowest,
        },
    })
}

/// Whether an orbit (symmetric?, period) and the candidate `st` found at the same speed are
/// mirror images of each other: both asymmetric, with the same period (to 1e-6).
fn mirror_images((symmetric, period): (bool, f64), st: &Start) -> bool {
    !symmetric && !st.symmetric && (period - st.orbit.period).abs() < 1e-6 * period
}

/// A candidate closer than this to a followed branch (see [`off_branch`]) lies on it.
const KNOWN: f64 = 1e-3;

/// The family from `start` down to its fold, locating folds only: (fold, speed, precision)
/// when the orbit is stable just above the fold; else the chase down.
fn down_to_fold(
    base: &Params,
    start: &Start,
    form: Formulation,
    s: &InstabilitySettings,
    out: &mut Instability,
) -> Result<Option<(String, f64, f64)>, AnalysisError> {
    let mut fold: Option<(f64, f64, bool)> = None;
    let mut prev_stable = true;
    let br = follow_from(
        base,
        Param::v,
        &Begin::At(start.clone()),
        form,
        1,
        -1.0,
        (s.v_min, s.v_max),
        vec![],
        Some(vec![Kind::Fold]),
        crate::branches::STEPS,
        &mut |o, sp| {
            if let Some(f) = sp
                .iter()
                .find(|p| p.kind == Kind::Fold && p.param <= start.p)
            {
                fold = Some((f.param, f.precision, prev_stable));
                return false;
            }
            if o.p > start.p + 1e-9 {
                // The family turned back up right away: no fold below the start on it.
                return false;
            }
            prev_stable = o.stable;
            true
        },
    )?;
    out.branches.push(("down".into(), br));
    match fold {
        Some((v, prec, true)) => Ok(Some((kind_name(Kind::Fold), v, prec))),
        Some((v, _, false)) => {
            out.notes.push(format!("the period-1 family is unstable just above its fold at {v:.6} m/s: the stable period-1 motion is chased down instead"));
            chase(base, start, form, -1.0, s, out)
        }
        None => chase(base, start, form, -1.0, s, out),
    }
}

/// Follows the stable period-1 family from `start` in direction `dir`; where it loses
/// stability (going down, a fold is where it turns back), goes on along another stable
/// period-1 orbit just beyond: at a pitchfork of a symmetric orbit the asymmetric branch born
/// there (branch switching), elsewhere the orbit a simulation just beyond settles on (a family
/// the motion jumps to); follows that, until none is left. Returns the last loss: (kind, speed,
/// precision).
fn chase(
    base: &Params,
    start: &Start,
    form: Formulation,
    dir: f64,
    s: &InstabilitySettings,
    out: &mut Instability,
) -> Result<Option<(String, f64, f64)>, AnalysisError> {
    let mut current = Begin::At(start.clone());
    let mut form = form;
    let way = if dir > 0.0 { "up" } else { "down" };
    let mut last_loss: Option<(String, f64, f64)> = None;
    for jump in 0..8 {
        // A switched branch whose first corrections fail next to the singular branch point is
        // tried again from farther out (4 and 16 times the first step).
        let mut retries = 0;
        let followed = loop {
            match (until_unstable(base, &current, form, dir, s), &mut current) {
                (Err(_), Begin::Switch { eps, .. }) if retries < SWITCH_RETRIES => {
                    retries += 1;
                    *eps *= 4.0;
                }
                (r, _) => break r,
            }
        };
        let (br, end) = match followed {
            Ok(r) => r,
            Err(e) => {
                // The family followed on from the last loss cannot be continued: that loss
                // stands (a classified end); on the start family, the start's speed.
                out.notes.push(format!(
                    "the continuation ({way}) of the family followed after {} failed ({e}): followed no farther",
                    last_loss
                        .as_ref()
                        .map_or(format!("the start at {:.6} m/s", start.p), |l| format!(
                            "the {} at {:.6} m/s",
                            l.0, l.1
                        ))
                ));
                return Ok(last_loss.or(Some(("continuation-failed".into(), start.p, 0.0))));
            }
        };
        let name = if form == Formulation::Symmetric {
            "symmetric"
        } else {
            "asymmetric"
        };
        out.branches.push((format!("{way}-{jump}-{name}"), br));
        let (sp, a, b) = match end {
            Followed::Stable => return Ok(None),
            Followed::Rejoined(ref o) | Followed::StepLimit(ref o) => {
                // Back on the symmetric family: on the half-period map from here (cheaper,
                // and regular at its pitchforks). At the step limit: on from the last point.
                let b = bogie_at(base, o.p)?;
                let st = start_orbit(&b, &o.x, o.p)?;
                out.notes.push(if matches!(end, Followed::StepLimit(_)) {
                    format!(
                        "at {:.6} m/s ({way}) the branch reached its step limit while stable, followed on from there",
                        o.p
                    )
                } else {
                    format!(
                        "at {:.6} m/s ({way}) the asymmetric orbit rejoins the symmetric family, followed on",
                        o.p
                    )
                });
                form = st.formulation();
                current = Begin::At(st);
                continue;
            }
            Followed::Vertex(turn, prev) => {
                // Beyond the far pitchfork of a bubble, the way the branch went into it: the
                // orbit there (symmetric again, where the symmetric family restabilises).
                let way_in = (turn.param - prev.p).signum();
                match beyond_vertex(base, &turn, way_in) {
                    Ok(st) => {
                        out.notes.push(format!(
                            "at {:.6} m/s ({way}) the asymmetric orbits turn back stable, where they meet the symmetric family again (the far pitchfork of their bubble): followed on to the {} period-1 orbit beyond",
                            turn.param,
                            st.symmetry_name()
                        ));
                        form = st.formulation();
                        current = Begin::At(st);
                        continue;
                    }
                    Err(e) => {
                        out.notes.push(format!(
                            "at {:.6} m/s ({way}) the asymmetric orbits turn back, and no stable period-1 orbit lies beyond ({e})",
                            turn.param
                        ));
                        return Ok(Some((kind_name(Kind::Fold), turn.param, turn.precision)));
                    }
                }
            }
            Followed::NeverStable => {
                // A switched branch born unstable (a subcritical pitchfork): the loss stands.
                out.notes.push(
                    "the branch followed from there is unstable from its start (subcritical): no stable period-1 orbit beyond".into(),
                );
                return Ok(last_loss);
            }
            Followed::Lost(sp, a, b) => (sp, a, b),
            Followed::Failed(o, e) => {
                out.notes.push(format!(
                    "the continuation ({way}) failed after the stable orbit at {:.6} m/s ({e}): the family is followed no farther, and its last stable speed stands",
                    o.p
                ));
                return Ok(Some(("continuation-failed".into(), o.p, 0.0)));
            }
        };
        let (kind, v, prec, x_at, point) = explain(&sp, &a, &b, &mut out.notes);
        // A family that ends no farther than the one before it (the motion found just beyond
        // a loss leads back to it): no progress, the earlier loss stands.
        if let Some((_, v_prev, _)) = &last_loss {
            let v_prev = *v_prev;
            if (v - v_prev) * dir <= 1e-6 * v.abs().max(1.0) {
                out.notes.push(format!(
                    "the family followed from {v_prev:.6} m/s ends at {v:.6} m/s, no farther {way}: stopped"
                ));
                return Ok(last_loss);
            }
        }
        if kind == Kind::Pitchfork && dir > 0.0 && out.v_symmetry_breaking.is_none() {
            out.v_symmetry_breaking = Some(v);
        }
        last_loss = Some((kind_name(kind), v, prec));
        // A simulation just beyond first (cheap); at a pitchfork where it finds nothing (a
        // weakly unstable symmetric orbit holds the motion for long), branch switching onto
        // the asymmetric branch.
        let jumped = jump_beyond(base, &x_at, v, prec, dir);
        let next = match (&point, kind, &jumped) {
            (Some(pf), Kind::Pitchfork, Err(_)) => pitchfork_begin(base, Param::v, pf, SWITCH_STEP)
                .map(|(b, _)| (b, Formulation::Full, "asymmetric, by branch switching")),
            _ => jumped.map(|st| {
                let (f, what) = (st.formulation(), st.symmetry_name());
                (Begin::At(st), f, what)
            }),
        };
        match next {
            Ok((begin, f, what)) => {
                out.notes.push(format!(
                    "{} at {v:.6} m/s ({way}): followed on to another period-1 orbit ({what})",
                    kind.name()
                ));
                form = f;
                current = begin;
            }
            Err(e) => {
                out.notes.push(format!(
                    "no stable period-1 orbit beyond the {} at {v:.6} m/s ({e})",
                    kind.name()
                ));
                return Ok(last_loss);
            }
        }
    }
    out.notes.push(format!(
        "more than 8 period-1 families followed {way}; stopped"
    ));
    Ok(last_loss)
}

/// The stable period-1 orbit just beyond the turn `turn` of an asymmetric branch (see
/// [`Followed::Vertex`]), in direction `dir` (the way the branch went into the turn): shot
/// from the turn's orbit (beyond the far pitchfork of a bubble only the symmetric orbit lies
/// near it), else where a simulation from there settles ([`jump_beyond`]).
fn beyond_vertex(base: &Params, turn: &SpecialPoint, dir: f64) -> Result<Start, AnalysisError> {
    let x = crate::branches::sigma_t().embed(&turn.u);
    let v = just_beyond(turn.param, turn.precision, dir);
    match start_orbit(&bogie_at(base, v)?, &x, v) {
        Ok(st) if st.is_stable() => Ok(st),
        _ => jump_beyond(base, &x, turn.param, turn.precision, dir),
    }
}

/// A speed just beyond the located point `v` (of precision `precision`) in direction `dir`:
/// twice the precision, at least 0.05 % of v, farther.
fn just_beyond(v: f64, precision: f64, dir: f64) -> f64 {
    v + dir * (2.0 * precision).max(5e-4 * v.abs().max(1.0))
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
) -> Result<Start, AnalysisError> {
    let v = just_beyond(v_loss, precision, dir);
    let b = bogie_at(base, v)?;
    let mut x = x_at.to_vec();
    x[y_w(0)] += 1e-5;
    // 40 s of hunting take some 25 000 steps; a motion decaying onto the centred equilibrium
    // can take far more (the creep forces are not smooth at zero creepage): it has no hunting
    // to find, and the step limit says so early.
    let settings = huntmap_ode::Settings {
        max_steps: 150_000,
        ..huntmap_ode::Settings::default()
    };
    let guess = crate::branches::section_point_with(&b, &x, 40.0, settings)?;
    // Still on its way (leaving the ghost of a small orbit's fold takes long): 60 s more, once.
    let st = match start_orbit(&b, &guess, v) {
        Ok(st) => st,
        Err(_) => {
            let later = crate::branches::section_point_with(&b, &guess, 60.0, settings)?;
            start_orbit(&b, &later, v)?
        }
    };
    if !st.is_stable() {
        return Err(format!(
            "the orbit near the attractor at {v:.4} m/s is unstable (not period 1)"
        )
        .into());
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

/// The paper's ramp in v from `from` by `step` towards `to`, each value started from the end
/// of the one before and classified after `sim.transient` s, until the first value whose
/// attractor is `lost`: returns that value and whether the value before it was period 1
/// (n = 1), with that value. A value that looks lost is first given `settle` s more from where
/// it stands (near a fold or a bifurcation transients are slow, and the ramp would otherwise
/// place the change a step early); then the last step is bisected (each trial from the state
/// at the last value not lost), so the returned pair brackets the change to step / 64.
fn ramp_to_loss(
    base: &Params,
    x0: &[f64; DIM],
    (from, to, step): (f64, f64, f64),
    sim: &huntmap_scan::SimSettings,
    settle: f64,
    lost: &(dyn Fn(&huntmap_scan::Attractor) -> bool + Sync),
) -> Result<(Option<f64>, Option<f64>), AnalysisError> {
    use huntmap_scan::diagram::attractor_at;
    use huntmap_scan::{ClassifySettings, Kind as AKind, Outcome};
    let cls = ClassifySettings::default();
    let period1 = |a: &huntmap_scan::Attractor| a.kind == AKind::Periodic && a.n == Some(1);
    let n = ((to - from).abs() / step).floor() as usize;
    let dir = (to - from).signum();
    let mut x = *x0;
    let mut x_before = *x0;
    let mut last_period1: Option<f64> = None;
    for k in 0..=n {
        let v = from + dir * step * k as f64;
        let b = bogie_at(base, v)?;
        let (mut a, out) = attractor_at(&b, &x, sim, &cls)?;
        if let Outcome::Finished(rec) = &out {
            x = rec.final_state;
        }
        if lost(&a) {
            let longer = huntmap_scan::SimSettings {
                transient: settle,
                ..sim.clone()
            };
            let (a2, out2) = attractor_at(&b, &x, &longer, &cls)?;
            if let Outcome::Finished(rec) = &out2 {
                x = rec.final_state;
            }
            a = a2;
        }
        if lost(&a) {
            // Bisect the last step, each trial started from the state at the value before.
            let (mut lo, mut hi) = (v - dir * step, v);
            let mut lo_period1 = last_period1.is_some();
            if k > 0 {
                for _ in 0..BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    let b = bogie_at(base, mid)?;
                    let longer = huntmap_scan::SimSettings {
                        transient: sim.transient + settle,
                        ..sim.clone()
                    };
                    let (am, om) = attractor_at(&b, &x_before, &longer, &cls)?;
                    if lost(&am) {
                        hi = mid;
                    } else {
                        lo = mid;
                        lo_period1 = period1(&am);
                        if let Outcome::Finished(rec) = &om {
                            x_before = rec.final_state;
                        }
                    }
                }
            }
            return Ok((Some(hi), (k > 0 && lo_period1).then_some(lo)));
        }
        x_before = x;
        last_period1 = period1(&a).then_some(v);
    }
    Ok((None, last_period1))
}

/// Bisections of the ramp's last step in the check (the bracket shrinks to step / 2^6).
const BISECTIONS: usize = 6;

/// Ramps the simulation in v and compares with `r` (see [`RampCheck`]).
pub fn ramp_check(base: &Params, r: &Instability, step: f64) -> Result<RampCheck, AnalysisError> {
    use huntmap_scan::Kind as AKind;
    // Each step ends as soon as its sigma_t points repeat to 1e-6 (a periodic attractor is
    // then recognised as the full 10 + 10 s would recognise it; near a change of attractor
    // they do not repeat, and the step runs in full).
    let sim = huntmap_scan::SimSettings {
        transient: 10.0,
        record: 10.0,
        lyapunov: false,
        early_stop: Some(huntmap_scan::EarlyStop {
            tol: 1e-6,
            n_max: huntmap_scan::ClassifySettings::default().n_max,
        }),
        ..huntmap_scan::SimSettings::default()
    };
    let settle = 120.0;
    let mut x0 = hunting_start();
    // Start on the period-1 attractor at v_start.
    let b = bogie_at(base, r.v_start)?;
    if let Ok(x) = section_point(&b, &x0, 60.0) {
        x0.copy_from_slice(&x);
    }
    let mut out = RampCheck {
        step,
        ramp_instability: None,
        ramp_nonlinear_critical: None,
        agree: false,
    };
    // The two ramps, up across the instability speed and down across the nonlinear critical
    // speed, are independent: one per core.
    let not_period1 = |a: &huntmap_scan::Attractor| !(a.kind == AKind::Periodic && a.n == Some(1));
    // The lowest speed of period-1 hunting: the last step before hunting stops, if it is
    // period 1 (other hunting on the way does not end the ramp).
    let stationary = |a: &huntmap_scan::Attractor| a.kind == AKind::Stationary;
    let (up, down) = rayon::join(
        || {
            r.v_instability
                .map(|vi| {
                    ramp_to_loss(
                        base,
                        &x0,
                        (r.v_start, vi + 2.0, step),
                        &sim,
                        settle,
                        &not_period1,
                    )
                })
                .transpose()
        },
        || {
            r.v_nonlinear_critical
                .map(|vn| {
                    ramp_to_loss(
                        base,
                        &x0,
                        (r.v_start, (vn - 2.0).max(1.0), step),
                        &sim,
                        settle,
                        &stationary,
                    )
                })
                .transpose()
        },
    );
    out.ramp_instability = up?.and_then(|u| u.0);
    out.ramp_nonlinear_critical = down?.and_then(|d| d.1);
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= step * 1.0001,
        (None, None) => true,
        _ => false,
    };
    // Agreement within the ramp's step (the ramp can only place a change between two steps).
    out.agree = close(out.ramp_instability, r.v_instability)
        && close(out.ramp_nonlinear_critical, r.v_nonlinear_critical);
    Ok(out)
}
