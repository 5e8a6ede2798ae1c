//! The nonlinear critical speed v_nc, one definition everywhere (True's, a railway's "critical
//! speed"): the lowest speed at which a stable hunting motion exists. Below it every
//! disturbance dies out.
//!
//! It is read off every hunting family the instability search found (the family reached at the
//! onset, followed down, and the other stable period-1 families found from several starts,
//! each followed down while stable): the lowest end of a stable stretch, whatever ends it there
//! (fold, period doubling, Neimark-Sacker, grazing), or v_L where the lowest family is born
//! stable at a supercritical Hopf point. Then a down ramp from the hunting state there confirms
//! it: one simulation just below, started on the lowest stable orbit. Where that still hunts
//! (hunting that is not period 1, or a family the starts missed), the ramp goes on down in
//! steps until the motion dies out and the last step is bisected, each trial started from the
//! hunting state of the last hunting speed above it; v_nc is then the ramp's lowest hunting
//! speed (kind `ramp`).

use crate::branches::at_speed;
use crate::error::AnalysisError;
use huntmap_detect::orbits::OrbitPoint;
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Params};
use huntmap_scan::diagram::attractor_split;
use huntmap_scan::{Attractor, ClassifySettings, EarlyStop, Kind as AKind, Outcome, SimSettings};
use serde::{Deserialize, Serialize};

/// What ends the lowest stable hunting going down.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NonlinearCriticalKind {
    /// The family turns back (saddle-node of cycles): the usual subcritical case.
    Fold,
    /// The stable stretch ends at a period doubling (the ramp found no hunting below).
    PeriodDoubling,
    /// ... at a Neimark-Sacker point.
    NeimarkSacker,
    /// ... at a symmetry-breaking pitchfork.
    Pitchfork,
    /// ... at a grazing, where the multipliers jump (no smooth bifurcation).
    Grazing,
    /// The lowest family is born stable at v_L (a supercritical Hopf point): v_nc = v_L.
    Hopf,
    /// The down ramp from the lowest stable orbit hunts below every family's end: the ramp's
    /// lowest hunting speed.
    Ramp,
    /// Hunting down to the window's lower end.
    Range,
    /// The continuation of the lowest family failed at its last stable point.
    ContinuationFailed,
}

impl NonlinearCriticalKind {
    /// The kind of a family's lower end as the instability search names it (a bifurcation's
    /// name, "grazing", "range", "continuation-failed", ...); None for ends that are not an end
    /// of stable hunting ("rejoins-symmetric": hunting goes on on the symmetric family;
    /// "step-limit": the branch goes on), which the ramp then follows.
    pub fn of_end(name: &str) -> Option<Self> {
        Some(match name {
            "fold" | "branch-point" => Self::Fold,
            "period-doubling" => Self::PeriodDoubling,
            "neimark-sacker" => Self::NeimarkSacker,
            "pitchfork" => Self::Pitchfork,
            "grazing" => Self::Grazing,
            "range" => Self::Range,
            "continuation-failed" => Self::ContinuationFailed,
            _ => return None,
        })
    }
}

/// The nonlinear critical speed and how it was found (JSON `nonlinear_critical` of
/// `huntmap instability`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NonlinearCritical {
    /// v_nc [m/s].
    pub v: f64,
    pub kind: NonlinearCriticalKind,
    /// Width of the bracket of v [m/s] (the located point's, or the ramp's bisection).
    pub precision: f64,
    /// The family whose stable stretch ends lowest ("the family used", "other family 2", ...).
    pub family: String,
    /// The down ramp's check.
    pub ramp: RampCheckBelow,
}

/// The down ramp below the lowest end of stable hunting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RampCheckBelow {
    /// The lowest stable orbit the ramp started on [m/s].
    pub from: f64,
    /// The first speed tried below the lowest end [m/s].
    pub checked_at: f64,
    /// Whether the motion still hunts there (then the ramp went on down).
    pub hunting_below: bool,
    /// The ramp's lowest end of hunting, where it hunted below.
    pub lowest_hunting: Option<f64>,
    /// Simulations spent.
    pub simulations: usize,
}

/// A family's lower end of stable hunting: the speed, its kind (None: not an end of hunting,
/// see [`NonlinearCriticalKind::of_end`]), its precision, the family's name and its lowest
/// stable orbit (speed, state on sigma_t), which the ramp starts on.
#[derive(Clone, Debug)]
pub struct LowerEnd {
    pub v: f64,
    pub kind: Option<NonlinearCriticalKind>,
    pub precision: f64,
    pub family: String,
    pub lowest_stable: Option<(f64, Vec<f64>)>,
}

/// The lowest stable point of a set of branch points (speed, state), if any.
pub fn lowest_stable<'a>(
    points: impl IntoIterator<Item = &'a OrbitPoint>,
) -> Option<(f64, Vec<f64>)> {
    points
        .into_iter()
        .filter(|o| o.stable)
        .min_by(|a, b| a.p.total_cmp(&b.p))
        .map(|o| (o.p, o.x.clone()))
}

/// Below a lower end, the first ramp speed: this far below it (relative, at least
/// [`CONFIRM_MIN`] m/s). Far enough that the motion leaves the ghost of a fold's orbit within
/// the settling time, near enough that no other hunting hides in between at the precision the
/// scans and the match resolve (their refinement is 0.25 m/s).
const CONFIRM_REL: f64 = 2.5e-3;
const CONFIRM_MIN: f64 = 0.2;

fn just_below(v: f64) -> f64 {
    v - (CONFIRM_REL * v).max(CONFIRM_MIN)
}

/// The ramp's step [m/s].
pub const RAMP_STEP: f64 = 2.0;
/// Bisections of the ramp's last step (the bracket shrinks to step / 2^6).
const BISECTIONS: usize = 6;
/// The longest ramp (steps and jumps), whatever the window.
const MAX_RAMP_STEPS: usize = 500;
/// The ramp from above starts at this multiple of v_L (within the window), from y_w1 = 9 mm:
/// the large-amplitude hunting that a start near the centre line does not reach.
pub const TOP_RAMP_FACTOR: f64 = 1.25;
pub const TOP_RAMP_Y_W1: f64 = 0.009;

/// The simulation of one ramp speed: 10 s of transient and 10 s of record, stopped early on a
/// periodic attractor (the paper's ramp).
fn ramp_sim() -> SimSettings {
    SimSettings {
        transient: 10.0,
        record: 10.0,
        lyapunov: false,
        early_stop: Some(EarlyStop {
            tol: 1e-6,
            n_max: ClassifySettings::default().n_max,
        }),
        ..SimSettings::default()
    }
}

/// Time a motion that is neither periodic nor centred is given more where it matters (the
/// ramp's start, the bisection's trials, the first speed below a family's end) [s]: near a fold
/// the motion lingers on the ghost of the orbit for long before it dies out.
const SETTLE: f64 = 120.0;

/// Hunting: any motion but the centred state (SHM); a derailment counts (it is not safe).
fn hunts(a: &Attractor) -> bool {
    a.kind != AKind::Stationary
}

/// The motion at v from x.
struct Fate {
    hunts: bool,
    period1: bool,
    end: [f64; DIM],
}

/// Where the motion from x at v goes ([`ramp_sim`]; with `careful`, [`SETTLE`] s more where it
/// is not centred, without the early stop: on the ghost of a fold's orbit the section points
/// drift so slowly that they look periodic).
fn fate(base: &Params, v: f64, x: &[f64; DIM], careful: bool) -> Result<Fate, AnalysisError> {
    let b = Bogie::new(at_speed(base, v)?);
    let cls = ClassifySettings::default();
    let (mut a, mut o) = attractor_split(&b, x, &ramp_sim(), &cls, false)?;
    let mut end = match &o {
        Outcome::Finished(rec) => rec.final_state,
        _ => *x,
    };
    let alive = !matches!(a.kind, AKind::Diverged | AKind::Stationary);
    let small_unresolved = a.kind == AKind::Unresolved && a.amplitude() < 1e-3;
    if alive && (careful || small_unresolved) {
        let longer = SimSettings {
            transient: SETTLE,
            early_stop: None,
            ..ramp_sim()
        };
        (a, o) = attractor_split(&b, &end, &longer, &cls, false)?;
        if let Outcome::Finished(rec) = &o {
            end = rec.final_state;
        }
    }
    Ok(Fate {
        hunts: hunts(&a),
        period1: a.kind == AKind::Periodic && a.n == Some(1),
        end,
    })
}

/// The family through a period-1 hunting state (speed, state), followed down while stable to
/// its lower end; None where it cannot be (not a stable period-1 orbit after all, the shot
/// fails).
pub type Refine<'a> = &'a (dyn Fn(f64, &[f64; DIM]) -> Option<LowerEnd> + Sync);

/// The paper's down ramp with continuation where it can: from (v0, x0) in steps of
/// [`RAMP_STEP`], each speed started from the end state of the one above; where the motion is
/// period-1 hunting its family is followed down while stable instead (`refine`) and the ramp
/// goes on just below that family's end, from its lowest stable orbit. Where the motion dies
/// out after a ramp step, the step is bisected ([`BISECTIONS`] times, each trial from the
/// state at the last hunting speed above it). Returns the lowest end of hunting: a family's
/// located end (below which nothing hunted), the ramp's lowest hunting speed (`ramp`), or
/// `range` at `v_min`; None where the motion dies out at v0 itself. `simulations` counts.
fn ramp_down(
    base: &Params,
    (v0, x0): (f64, [f64; DIM]),
    v_min: f64,
    family: &str,
    refine: Refine,
    simulations: &mut usize,
) -> Result<Option<LowerEnd>, AnalysisError> {
    *simulations += 1;
    let f0 = fate(base, v0, &x0, true)?;
    if !f0.hunts {
        return Ok(None);
    }
    let ramp_end = |v: f64, x: &[f64; DIM], kind, precision| LowerEnd {
        v,
        kind: Some(kind),
        precision,
        family: family.to_string(),
        lowest_stable: Some((v, x.to_vec())),
    };
    let (mut v, mut f) = (v0, f0);
    let mut dead = None;
    for _ in 0..MAX_RAMP_STEPS {
        if f.period1 {
            if let Some(e) = refine(v, &f.end).filter(|e| e.v <= v + 1e-9) {
                if let Some((_, x)) = &e.lowest_stable {
                    let mut s = [0.0; DIM];
                    s.copy_from_slice(x);
                    let below = just_below(e.v);
                    if below < v_min {
                        return Ok(Some(e));
                    }
                    *simulations += 1;
                    let fb = fate(base, below, &s, true)?;
                    if !fb.hunts {
                        return Ok(Some(e));
                    }
                    (v, f) = (below, fb);
                    continue;
                }
            }
        }
        let next = v - RAMP_STEP;
        if next < v_min {
            return Ok(Some(ramp_end(
                v,
                &f.end,
                NonlinearCriticalKind::Range,
                RAMP_STEP,
            )));
        }
        *simulations += 1;
        let fnext = fate(base, next, &f.end, false)?;
        if !fnext.hunts {
            dead = Some(next);
            break;
        }
        (v, f) = (next, fnext);
    }
    let Some(mut dead) = dead else {
        return Ok(Some(ramp_end(
            v,
            &f.end,
            NonlinearCriticalKind::Range,
            RAMP_STEP,
        )));
    };
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (v + dead);
        *simulations += 1;
        let fm = fate(base, mid, &f.end, true)?;
        if fm.hunts {
            (v, f) = (mid, fm);
        } else {
            dead = mid;
        }
    }
    // Period-1 hunting at the bracket's top: its family's located end, where it lies in the
    // bracket (the ramp cannot resolve the ghost of a fold finer).
    if f.period1 {
        if let Some(e) = refine(v, &f.end).filter(|e| e.v <= v + 1e-9 && e.v >= dead - 1e-9) {
            return Ok(Some(e));
        }
    }
    Ok(Some(ramp_end(
        v,
        &f.end,
        NonlinearCriticalKind::Ramp,
        v - dead,
    )))
}

/// The ramp from above: from y_w1 = [`TOP_RAMP_Y_W1`] at [`TOP_RAMP_FACTOR`] v_L (within the
/// window), down to where hunting dies out ([`ramp_down`]), with the simulations it took;
/// None where nothing hunts from that start.
pub fn ramp_from_above(
    base: &Params,
    v_linear: f64,
    (v_min, v_max): (f64, f64),
    refine: Refine,
) -> Result<(Option<LowerEnd>, usize), AnalysisError> {
    let mut sims = 0;
    let v0 = (TOP_RAMP_FACTOR * v_linear).min(v_max);
    let mut x0 = [0.0; DIM];
    x0[huntmap_model::state::y_w(0)] = TOP_RAMP_Y_W1;
    let family = format!("the down ramp from {v0:.2} m/s");
    let r = ramp_down(base, (v0, x0), v_min, &family, refine, &mut sims)?;
    Ok((r, sims))
}

/// v_nc from the lower ends of stable hunting of the families followed and the ramp from
/// above (see the module's doc), confirmed below by a down ramp from the lowest stable orbit.
/// `v_linear` is v_L; `onset` where the onset simulation ended if it hunts (the ramp's start
/// when nothing else was found); `simulations` what the ramp from above took. None only where
/// nothing hunts at all.
pub fn nonlinear_critical(
    base: &Params,
    ends: &[LowerEnd],
    v_linear: f64,
    onset: Option<(f64, [f64; DIM])>,
    v_min: f64,
    refine: Refine,
    simulations: usize,
) -> Result<Option<NonlinearCritical>, AnalysisError> {
    let mut sims = simulations;
    // An end that is not one of hunting (an asymmetric orbit back on the symmetric family, a
    // step limit): hunting goes on from its lowest stable orbit, chased down.
    let ends: Vec<LowerEnd> = ends
        .iter()
        .map(|e| match (&e.kind, &e.lowest_stable) {
            (None, Some((p, x))) => {
                let mut s = [0.0; DIM];
                s.copy_from_slice(x);
                refine(*p, &s)
                    .filter(|r| r.v <= *p + 1e-9)
                    .unwrap_or_else(|| e.clone())
            }
            _ => e.clone(),
        })
        .collect();
    let onset_end = match (ends.is_empty(), onset) {
        // Hunting at the onset, no family: the ramp down from there decides.
        (true, Some(o)) => ramp_down(
            base,
            o,
            v_min,
            "the down ramp from the onset",
            refine,
            &mut sims,
        )?,
        _ => None,
    };
    let Some(lowest) = ends
        .iter()
        .chain(onset_end.as_ref())
        .min_by(|a, b| a.v.total_cmp(&b.v))
    else {
        return Ok(None);
    };
    let Some((from, x)) = &lowest.lowest_stable else {
        return Ok(None);
    };
    let mut start = [0.0; DIM];
    start.copy_from_slice(x);
    let checked_at = just_below(lowest.v).max(v_min);
    let below = ramp_down(
        base,
        (checked_at, start),
        v_min,
        "the down ramp below the lowest family",
        refine,
        &mut sims,
    )?;
    let ramp = RampCheckBelow {
        from: *from,
        checked_at,
        hunting_below: below.is_some(),
        lowest_hunting: below.as_ref().map(|r| r.v),
        simulations: sims,
    };
    let end = below.unwrap_or_else(|| lowest.clone());
    let kind = end.kind.unwrap_or(NonlinearCriticalKind::Ramp);
    // A ramp's bracket that holds v_L is the Hopf point itself (hunting shrinking onto the
    // centred state as v comes down to v_L: supercritical).
    let at_hopf = kind == NonlinearCriticalKind::Ramp
        && end.v - end.precision <= v_linear
        && v_linear <= end.v + 1e-9;
    Ok(Some(NonlinearCritical {
        v: if at_hopf { v_linear } else { end.v },
        kind: if at_hopf {
            NonlinearCriticalKind::Hopf
        } else {
            kind
        },
        precision: end.precision,
        family: end.family,
        ramp,
    }))
}
