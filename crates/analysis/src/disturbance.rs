//! The critical disturbance amplitude: at one design and speed, the smallest amplitude A_min of
//! a disturbance x0 = A·d (d a named direction in state space: the leading wheelset displaced
//! laterally, all wheelsets displaced, a lateral velocity kick, or any state vector) from which
//! the bogie goes on to sustained hunting instead of returning to the centred state.
//!
//! Between the fold of the period-1 family (the nonlinear critical speed v_N) and the Hopf point
//! of the centred equilibrium (the linear critical speed v_L) the centred state and hunting
//! coexist; the boundary of the centred state's basin is the stable manifold of the unstable
//! period-1 orbit on the branch born at the Hopf point (subcritical, it runs down from v_L to
//! the fold and turns back up as the stable hunting). So:
//! - above v_L the centred state is unstable: A_min = 0, nothing is simulated;
//! - below v_N there is no period-1 hunting to reach: A_min does not exist (one simulation
//!   from the largest amplitude allowed says where that disturbance ends);
//! - in between, the unstable orbit (the separatrix) is computed by continuation from the Hopf
//!   point and shooting at v, and its extent in the disturbed coordinate (max over the orbit
//!   of the coefficient of d) is the first amplitude tried. From there a walk in ratios of
//!   `ratio` brackets the first amplitude that hunts, and bisection on a log scale narrows the
//!   bracket to `rel_tol`; at most `max_simulations` simulations in all.
//!
//! # The fate of one simulation
//! The motion from A·d is integrated in chunks of `chunk` seconds; m_k is the largest |y_wi|
//! of chunk k, U the largest |y_wi| on the unstable orbit, H that of the period-1 hunting at v.
//! From the second chunk on (the first one holds the kick's fast transient):
//! - **centred** when m_k < U/2 and m_k < m_(k-1): the fast modes have died out, so the motion
//!   is near the plane of the weakly damped hunting mode, where the basin boundary is the
//!   unstable orbit itself; at half its size and shrinking, the motion is inside;
//! - **hunting** when m_k and m_(k-1) are both above (U + H)/2, nearer the hunting than the
//!   separatrix, and m_k >= 0.99·m_(k-1) (not decaying);
//! - **derailed** when |y_wi| exceeds the derailment limit (an unsafe outcome, like hunting);
//! - **undecided** when `cap` seconds pass without either (the motion lingers on the
//!   separatrix: the amplitude is A_min to within the bracket).
//!
//! The basin need not be a star about the centre along d: a larger disturbance may return to
//! the centre again (at 95 m/s the leading-wheelset kicks of 15 mm hunt and of 20 mm do not).
//! A_min is the smallest hunting amplitude the walk meets; a hunting window narrower than one
//! `ratio` step below it can be missed (a smaller `ratio` finds it).

use crate::branches::at_speed;
use crate::branches::{bogie_surfaces, follow_from, start_orbit, Formulation};
use crate::error::AnalysisError;
use crate::switching::hopf_begin;
use huntmap_detect::orbits::OrbitPoint;
use huntmap_detect::Kind as SpecialKind;
use huntmap_model::state::*;
use huntmap_model::{Bogie, Param, Params};
use huntmap_scan::classify::{classify, ClassifySettings};
use huntmap_scan::label::region_label;
use huntmap_scan::simulate::{simulate, Outcome, SimSettings};
use serde::Serialize;

/// The disturbance directions a user can name.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Lateral displacement of the leading wheelset, y_w1 = A [m].
    Leading,
    /// The same lateral displacement of the three wheelsets, y_wi = A [m].
    Wheelsets,
    /// The whole bogie shifted laterally, y_w1 = y_w2 = y_w3 = y_t = A [m].
    Bogie,
    /// A lateral velocity kick of the leading wheelset, ydot_w1 = A [m/s].
    Velocity,
    /// The least damped mode of the centred equilibrium at the speed (the linear hunting
    /// mode; its real part at the phase of its largest component), scaled to max |y_wi| = A [m].
    Mode,
    /// Any state vector d (scaled so that its largest component is 1; A multiplies it).
    Direction(Vec<f64>),
}

impl Family {
    /// Parses a family name (`leading`, `wheelsets`, `velocity`, or `direction` with the vector
    /// in `direction`, e.g. "y_w1=1,psi_w1=0.002").
    pub fn parse(name: &str, direction: Option<&str>) -> Result<Family, AnalysisError> {
        let f = match name {
            "leading" => Family::Leading,
            "wheelsets" => Family::Wheelsets,
            "bogie" => Family::Bogie,
            "velocity" => Family::Velocity,
            "mode" => Family::Mode,
            "direction" => {
                let text = direction.ok_or(
                    "--family direction needs --direction, e.g. --direction y_w1=1,psi_w1=0.002",
                )?;
                Family::Direction(parse_vector(text)?)
            }
            other => {
                return Err(format!(
                    "--family {other:?}: expected leading, wheelsets, bogie, velocity, mode or direction"
                ).into())
            }
        };
        if direction.is_some() && !matches!(f, Family::Direction(_)) {
            return Err(
                format!("--direction is for --family direction, not --family {name}").into(),
            );
        }
        Ok(f)
    }

    /// The short name (JSON, file names).
    pub fn name(&self) -> &'static str {
        match self {
            Family::Leading => "leading",
            Family::Wheelsets => "wheelsets",
            Family::Bogie => "bogie",
            Family::Velocity => "velocity",
            Family::Mode => "mode",
            Family::Direction(_) => "direction",
        }
    }

    /// The unit of the amplitude A.
    pub fn unit(&self) -> &'static str {
        match self {
            Family::Velocity => "m/s",
            Family::Direction(d) if d.iter().take(DOF).any(|v| *v != 0.0) => "",
            _ => "m",
        }
    }

    /// Whether A is a displacement (A_max defaults to 3 eta, the order of the flange height).
    fn displacement(&self) -> bool {
        match self {
            Family::Leading | Family::Wheelsets | Family::Bogie | Family::Mode => true,
            Family::Velocity => false,
            Family::Direction(d) => d.iter().take(DOF).all(|v| *v == 0.0),
        }
    }

    /// The direction d at the design `params` (the mode depends on it): x0 = A·d.
    pub fn vector(&self, params: &Params) -> Result<[f64; DIM], AnalysisError> {
        let mut d = [0.0; DIM];
        match self {
            Family::Leading => d[y_w(0)] = 1.0,
            Family::Wheelsets => (0..3).for_each(|i| d[y_w(i)] = 1.0),
            Family::Bogie => {
                (0..3).for_each(|i| d[y_w(i)] = 1.0);
                d[Y_T] = 1.0;
            }
            Family::Velocity => d[vy_w(0)] = 1.0,
            Family::Mode => d = huntmap_model::linear::least_stable_mode(params)?.direction,
            Family::Direction(v) => d.copy_from_slice(v),
        }
        Ok(d)
    }

    /// A one-line description.
    pub fn describe(&self) -> String {
        match self {
            Family::Leading => "lateral displacement of the leading wheelset y_w1".into(),
            Family::Wheelsets => "lateral displacement of all wheelsets y_w1 = y_w2 = y_w3".into(),
            Family::Bogie => "lateral shift of the whole bogie y_w1 = y_w2 = y_w3 = y_t".into(),
            Family::Velocity => "lateral velocity kick of the leading wheelset ydot_w1".into(),
            Family::Mode => "the least damped linear mode of the centred state, max |y_wi|".into(),
            Family::Direction(d) => {
                let parts: Vec<String> = d
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| **v != 0.0)
                    .map(|(k, v)| format!("{}={v}", NAMES[k]))
                    .collect();
                format!("the state direction {}", parts.join(","))
            }
        }
    }
}

/// "y_w1=1,psi_w1=0.002" as a state vector scaled to a largest |component| of 1.
fn parse_vector(text: &str) -> Result<Vec<f64>, AnalysisError> {
    let mut d = vec![0.0; DIM];
    for part in text.split(',').filter(|p| !p.trim().is_empty()) {
        let (name, value) = part
            .split_once('=')
            .ok_or_else(|| format!("--direction {part:?}: expected NAME=VALUE"))?;
        let k = index_of(name.trim())
            .ok_or_else(|| format!("--direction {name:?}: not a state component of Eq.(13)"))?;
        let v: f64 = value
            .trim()
            .parse()
            .map_err(|_| format!("--direction {name}={value:?}: not a number"))?;
        if !v.is_finite() {
            return Err(format!("--direction {name}={value}: must be finite").into());
        }
        d[k] = v;
    }
    let top = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if top == 0.0 {
        return Err(format!("--direction {text:?}: the vector is zero").into());
    }
    Ok(d.iter().map(|v| v / top).collect())
}

/// Limits and tolerances of the search.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DisturbanceSettings {
    /// The bracket [lo, hi] is narrowed until hi/lo <= 1 + rel_tol.
    pub rel_tol: f64,
    /// Ratio of the walk that brackets the first hunting amplitude.
    pub ratio: f64,
    /// Simulations allowed for one speed (walk and bisection).
    pub max_simulations: usize,
    /// Largest amplitude tried (None: 3 eta for a displacement, else 4 times the separatrix'
    /// extent at the fold).
    pub max_amplitude: Option<f64>,
    /// Length of one chunk of a simulation [s].
    pub chunk: f64,
    /// Simulated time after which a motion is `undecided` [s].
    pub cap: f64,
    /// Also simulate from the unstable orbit shrunk and grown by `orbit_check_delta`.
    pub orbit_check: bool,
    pub orbit_check_delta: f64,
    /// Integrator tolerances.
    pub rtol: f64,
    pub atol: f64,
}

impl Default for DisturbanceSettings {
    fn default() -> Self {
        DisturbanceSettings {
            rel_tol: 0.01,
            ratio: 1.05,
            max_simulations: 40,
            max_amplitude: None,
            chunk: 5.0,
            cap: 300.0,
            orbit_check: false,
            orbit_check_delta: 0.05,
            rtol: 1e-8,
            atol: 1e-10,
        }
    }
}

/// Bounds of the settings: no value can make a search run without end.
const MAX_SIMULATIONS: usize = 100;
const MAX_CAP: f64 = 1e4;

impl DisturbanceSettings {
    /// Checks every field; the message names it and its value.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        let bad = |f: &str, v: f64, why: &str| Err(format!("{f} = {v}: {why}").into());
        if !(self.rel_tol.is_finite() && self.rel_tol >= 1e-6 && self.rel_tol <= 1.0) {
            return bad("rel_tol", self.rel_tol, "must lie in [1e-6, 1]");
        }
        if !(self.ratio.is_finite() && self.ratio > 1.01 && self.ratio <= 10.0) {
            return bad("ratio", self.ratio, "must lie in (1.01, 10]");
        }
        if self.max_simulations < 2 || self.max_simulations > MAX_SIMULATIONS {
            return bad(
                "max_simulations",
                self.max_simulations as f64,
                "must be between 2 and 100",
            );
        }
        if let Some(a) = self.max_amplitude {
            if !(a.is_finite() && a > 0.0) {
                return bad("max_amplitude", a, "must be a positive number");
            }
        }
        if !(self.chunk.is_finite() && self.chunk >= 0.5 && self.chunk <= 100.0) {
            return bad("chunk", self.chunk, "must lie in [0.5, 100] s");
        }
        if !(self.cap.is_finite() && self.cap >= 2.0 * self.chunk && self.cap <= MAX_CAP) {
            return bad("cap", self.cap, "must lie in [2 chunks, 1e4] s");
        }
        if !(self.orbit_check_delta > 0.0 && self.orbit_check_delta < 0.5) {
            return bad(
                "orbit_check_delta",
                self.orbit_check_delta,
                "must lie in (0, 0.5)",
            );
        }
        if !(self.rtol > 1e-14 && self.rtol < 1e-3) {
            return bad("rtol", self.rtol, "must lie in (1e-14, 1e-3)");
        }
        if !(self.atol > 0.0 && self.atol < 1e-3) {
            return bad("atol", self.atol, "must lie in (0, 1e-3)");
        }
        Ok(())
    }
}

/// Where one simulation from a disturbance ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fate {
    Centred,
    Hunting,
    Derailed,
    Undecided,
}

impl Fate {
    /// Hunting or derailed: the disturbance was too large.
    pub fn unsafe_(self) -> bool {
        matches!(self, Fate::Hunting | Fate::Derailed)
    }
    pub fn name(self) -> &'static str {
        match self {
            Fate::Centred => "centred",
            Fate::Hunting => "hunting",
            Fate::Derailed => "derailed",
            Fate::Undecided => "undecided",
        }
    }
}

/// One simulation of the search.
#[derive(Clone, Debug, Serialize)]
pub struct Trial {
    pub amplitude: f64,
    pub fate: Fate,
    /// Simulated time to the decision [s].
    pub t: f64,
    #[serde(skip)]
    end: [f64; DIM],
}

/// The period-1 family at the design: the linear and nonlinear critical speeds and the branch
/// from the Hopf point down to the fold and back up.
#[derive(Clone, Debug)]
pub struct Band {
    pub v_linear: f64,
    /// The fold where the branch turns back (None: not reached in the range).
    pub v_fold: Option<f64>,
    /// The branch's points, from the Hopf point on.
    pub points: Vec<OrbitPoint>,
    /// Index of the fold in `points` (the lowest speed).
    fold_index: usize,
}

/// The unstable period-1 orbit at one speed: the separatrix.
#[derive(Clone, Debug, Serialize)]
pub struct Separatrix {
    pub v: f64,
    pub period: f64,
    /// The orbit's point on sigma_t.
    pub x0: Vec<f64>,
    /// max over the orbit of the coefficient of d (the amplitude of the family that the
    /// orbit reaches) [unit of A].
    pub extent: f64,
    /// max |y_wi| over the orbit and the wheelsets (U) [m].
    pub amplitude: f64,
    /// max |y_wi| of the period-1 hunting at v on the branch beyond the fold (H) [m].
    pub hunting_amplitude: f64,
    /// Its unstable Floquet multiplier (largest modulus).
    pub multiplier: f64,
}

/// The answer at one speed (JSON of `huntmap disturbance`).
#[derive(Clone, Debug, Serialize)]
pub struct Disturbance {
    pub v: f64,
    pub family: String,
    pub family_description: String,
    /// Unit of the amplitudes ("m", "m/s"; "" for a mixed direction).
    pub unit: String,
    /// "found", "zero-above-linear-critical", "none-below-fold", "not-reached" (no hunting up
    /// to the largest amplitude), "budget" (the simulations ran out before the bracket was
    /// narrow).
    pub status: String,
    /// The critical amplitude (the bracket's geometric mean).
    pub a_min: Option<f64>,
    /// The largest amplitude seen to return to the centre and the smallest seen to hunt.
    pub bracket: (Option<f64>, Option<f64>),
    /// The largest amplitude tried.
    pub a_max: f64,
    /// Per wheelset, the class of the hunting reached from the bracket's upper end.
    pub class_reached: Option<Vec<String>>,
    pub v_linear: f64,
    pub v_fold: Option<f64>,
    /// The unstable orbit at v (between the fold and v_L).
    pub separatrix: Option<Separatrix>,
    /// a_min / the separatrix' extent.
    pub ratio_to_separatrix: Option<f64>,
    /// With `orbit_check`: fates from the unstable orbit shrunk and grown by delta.
    pub orbit_check: Option<OrbitCheck>,
    pub simulations: usize,
    pub trials: Vec<Trial>,
    pub notes: Vec<String>,
}

/// Simulations started on the unstable orbit (its sigma_t point, scaled about the centre).
#[derive(Clone, Debug, Serialize)]
pub struct OrbitCheck {
    pub delta: f64,
    /// From (1 - delta)·x_orbit.
    pub inside: Fate,
    /// From (1 + delta)·x_orbit.
    pub outside: Fate,
}

impl Disturbance {
    /// The one-line summary.
    pub fn summary(&self) -> String {
        let u = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let fold = self
            .v_fold
            .map(|f| format!("{f:.4}"))
            .unwrap_or_else(|| "-".into());
        let band = format!("fold {fold} m/s, v_L {:.4} m/s", self.v_linear);
        match self.status.as_str() {
            "zero-above-linear-critical" => format!(
                "v = {} m/s: A_min = 0 (above v_L: the centred state is unstable; {band})",
                self.v
            ),
            "none-below-fold" => format!(
                "v = {} m/s: no A_min (below the fold of period-1 hunting; {band})",
                self.v
            ),
            "not-reached" => format!(
                "v = {} m/s: no hunting up to A = {:.4e}{u} ({band})",
                self.v, self.a_max
            ),
            _ => {
                let (lo, hi) = self.bracket;
                let class = self
                    .class_reached
                    .as_ref()
                    .map(|c| format!(", reaches {}", c.join(" / ")))
                    .unwrap_or_default();
                let sep = self
                    .separatrix
                    .as_ref()
                    .map(|s| format!(", separatrix extent {:.4e}{u}", s.extent))
                    .unwrap_or_default();
                format!(
                    "v = {} m/s: A_min = {:.4e}{u} in [{}, {}]{class}{sep}; {} simulations ({band})",
                    self.v,
                    self.a_min.unwrap_or(f64::NAN),
                    lo.map(|a| format!("{a:.4e}")).unwrap_or("-".into()),
                    hi.map(|a| format!("{a:.4e}")).unwrap_or("-".into()),
                    self.simulations
                )
            }
        }
    }
}

/// Largest |y_wi| of a point on the branch.
fn point_amplitude(o: &OrbitPoint) -> f64 {
    o.max_abs.iter().fold(0.0, |m: f64, a| m.max(*a))
}

/// The period-1 family of the design: v_L, and the branch born there followed down to the
/// fold and back up to `v_top` (at least v_L + 5 m/s).
pub fn band(base: &Params, v_top: f64) -> Result<Band, AnalysisError> {
    base.validate()?;
    let v_linear = huntmap_model::linear::linear_critical_speed(base, 500.0)?.v_linear;
    let begin = hopf_begin(base, Param::v, v_linear, 2e-4)?;
    let top = v_top.max(v_linear + 5.0);
    let mut lowest = f64::INFINITY;
    let mut turned = false;
    let br = follow_from(
        base,
        Param::v,
        &begin,
        Formulation::Symmetric,
        1,
        -1.0,
        (5.0, top),
        bogie_surfaces(base.eta),
        Some(vec![SpecialKind::Fold]),
        crate::branches::STEPS,
        &mut |o, _| {
            if o.p < lowest {
                lowest = o.p;
            } else if o.p > lowest + 1e-3 && o.p < v_linear - 1.0 {
                turned = true;
            }
            // Back above v_L on the upper (hunting) part: enough.
            !(turned && o.p >= top - 1e-9)
        },
    )?;
    let fold_index = br
        .points
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.p.total_cmp(&b.1.p))
        .map(|(i, _)| i)
        .unwrap_or(0);
    // The located fold at the lowest speed, else the lowest point when the branch turned.
    let fold = br
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .map(|s| s.param)
        .fold(f64::INFINITY, f64::min);
    let v_fold = if fold.is_finite() && fold < v_linear - 1e-6 {
        Some(fold)
    } else if turned {
        Some(br.points[fold_index].p)
    } else {
        None
    };
    Ok(Band {
        v_linear,
        v_fold,
        points: br.points,
        fold_index,
    })
}

/// Linear interpolation between the two points of `pts` (consecutive) whose speeds bracket v.
fn crossing<'a>(
    pts: &'a [OrbitPoint],
    v: f64,
    descending: bool,
) -> Option<(&'a OrbitPoint, &'a OrbitPoint, f64)> {
    let w = pts.windows(2).find(|w| {
        let (a, b) = (w[0].p, w[1].p);
        if descending {
            a >= v && b <= v && a > b
        } else {
            a <= v && b >= v && b > a
        }
    })?;
    let s = if w[1].p == w[0].p {
        0.0
    } else {
        (v - w[0].p) / (w[1].p - w[0].p)
    };
    Some((&w[0], &w[1], s))
}

/// The unstable orbit at v (between the fold and v_L), shot from the branch, with its extent
/// along `family`.
pub fn separatrix(
    base: &Params,
    band: &Band,
    v: f64,
    family: &Family,
) -> Result<Separatrix, AnalysisError> {
    let fold = band
        .v_fold
        .ok_or("the branch from the Hopf point has no fold in range")?;
    if !(v > fold && v < band.v_linear) {
        return Err(format!(
            "v = {v} m/s lies outside the band ({fold:.4}, {:.4}) m/s",
            band.v_linear
        )
        .into());
    }
    let lower = &band.points[..=band.fold_index];
    // The last descending crossing before the fold (the branch may first rise a little above
    // v_L through a small stable segment before it runs down).
    let guess: Vec<f64> = match lower
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].p >= v && w[1].p <= v && w[0].p > w[1].p)
        .last()
        .map(|(i, _)| i)
        .and_then(|i| crossing(&lower[i..], v, true))
    {
        Some((a, b, s)) => a.x.iter().zip(&b.x).map(|(p, q)| p + s * (q - p)).collect(),
        // Between the located fold and the branch's lowest point (within one step of the
        // fold): the lowest point, checked to shoot onto the unstable orbit below.
        None => band.points[band.fold_index].x.clone(),
    };
    let params = at_speed(base, v)?;
    let bogie = Bogie::new(params.clone());
    let st = start_orbit(&bogie, &guess, v)?;
    let multiplier = st
        .orbit
        .multipliers
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if multiplier <= 1.0 {
        return Err(format!(
            "at v = {v} m/s, {:.2e} m/s above the fold, shooting found the stable orbit, not the unstable one",
            v - fold
        ).into());
    }
    // The orbit sampled over one period: its extent along d and its largest |y_wi|.
    let d = family.vector(&params)?;
    let dd: f64 = d.iter().map(|v| v * v).sum();
    let sim = SimSettings {
        transient: 0.0,
        record: st.orbit.period,
        lyapunov: false,
        sample_dt: st.orbit.period / 4000.0,
        ..SimSettings::default()
    };
    let mut x0 = [0.0; DIM];
    x0.copy_from_slice(&st.orbit.x0[..DIM]);
    let rec = match simulate(&bogie, &x0, &sim)? {
        Outcome::Finished(r) => r,
        Outcome::Diverged { reason, .. } => {
            return Err(format!("the unstable orbit at {v} m/s diverged: {reason}").into())
        }
    };
    let extent = rec
        .samples
        .iter()
        .map(|(_, x)| (x.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>() / dd).abs())
        .fold(0.0, f64::max);
    let amplitude = rec.max_abs_y.iter().fold(0.0, |m: f64, a| m.max(*a));
    let upper = &band.points[band.fold_index..];
    let hunting_amplitude = crossing(upper, v, false)
        .map(|(a, b, s)| point_amplitude(a) + s * (point_amplitude(b) - point_amplitude(a)))
        .unwrap_or(2.0 * amplitude);
    Ok(Separatrix {
        v,
        period: st.orbit.period,
        x0: st.orbit.x0.clone(),
        extent,
        amplitude,
        hunting_amplitude,
        multiplier,
    })
}

fn largest_y(r: &[f64; 3]) -> f64 {
    r.iter().fold(0.0, |m: f64, a| m.max(*a))
}

/// Where the motion from x0 ends (see the module docs): its fate, the simulated time and the
/// end state.
pub fn fate(
    bogie: &Bogie,
    x0: &[f64; DIM],
    u: f64,
    h: f64,
    s: &DisturbanceSettings,
) -> Result<(Fate, f64, [f64; DIM]), AnalysisError> {
    let sim = SimSettings {
        transient: 0.0,
        record: s.chunk,
        lyapunov: false,
        rtol: s.rtol,
        atol: s.atol,
        ..SimSettings::default()
    };
    let hunt = 0.5 * (u + h.max(u));
    let mut x = *x0;
    let mut t = 0.0;
    let mut prev: Option<f64> = None;
    let chunks = (s.cap / s.chunk).ceil() as usize;
    for _ in 0..chunks.min(20_000) {
        let out = simulate(bogie, &x, &sim)?;
        let rec = match out {
            Outcome::Finished(r) => r,
            Outcome::Diverged { t: td, .. } => return Ok((Fate::Derailed, t + td, x)),
        };
        t += s.chunk;
        x = rec.final_state;
        let m = largest_y(&rec.max_abs_y);
        if let Some(p) = prev {
            if m < 0.5 * u && m < p {
                return Ok((Fate::Centred, t, x));
            }
            if m > hunt && p > hunt && m >= 0.99 * p {
                return Ok((Fate::Hunting, t, x));
            }
        }
        prev = Some(m);
    }
    Ok((Fate::Undecided, t, x))
}

/// The class per wheelset of the hunting at the end state `x` (20 s transient, 20 s record).
fn class_of(
    bogie: &Bogie,
    x: &[f64; DIM],
    s: &DisturbanceSettings,
) -> Result<Vec<String>, AnalysisError> {
    let sim = SimSettings {
        transient: 20.0,
        record: 20.0,
        lyapunov: false,
        rtol: s.rtol,
        atol: s.atol,
        ..SimSettings::default()
    };
    let out = simulate(bogie, x, &sim)?;
    let a = classify(&out, &ClassifySettings::default());
    Ok((0..3).map(|i| region_label(&a, i)).collect())
}

/// The largest amplitude tried: `max_amplitude`, else 3 eta for a displacement family, else 4
/// times the separatrix' extent at the fold (its largest in the band).
fn amplitude_limit(
    base: &Params,
    family: &Family,
    s: &DisturbanceSettings,
    extent_near_fold: Option<f64>,
) -> f64 {
    if let Some(a) = s.max_amplitude {
        return a;
    }
    if family.displacement() {
        return 3.0 * base.eta;
    }
    let scale = match family {
        Family::Velocity => 0.1,
        _ => 1e-2,
    };
    4.0 * extent_near_fold.unwrap_or(scale)
}

/// A_min at speed `v` of the design `base` along `family`; `band` from [`band`] (shared by the
/// speeds of a curve).
pub fn disturbance_at(
    base: &Params,
    band: &Band,
    v: f64,
    family: &Family,
    s: &DisturbanceSettings,
) -> Result<Disturbance, AnalysisError> {
    s.validate()?;
    let params = at_speed(base, v)?;
    params.validate()?;
    let mut r = Disturbance {
        v,
        family: family.name().into(),
        family_description: family.describe(),
        unit: family.unit().into(),
        status: String::new(),
        a_min: None,
        bracket: (None, None),
        a_max: 0.0,
        class_reached: None,
        v_linear: band.v_linear,
        v_fold: band.v_fold,
        separatrix: None,
        ratio_to_separatrix: None,
        orbit_check: None,
        simulations: 0,
        trials: vec![],
        notes: vec![],
    };
    if v >= band.v_linear {
        let growth = huntmap_model::linear::least_stable_mode(&params)?.growth;
        r.status = "zero-above-linear-critical".into();
        r.a_min = Some(0.0);
        r.notes.push(format!(
            "the centred state is unstable (growth {growth:.4e} 1/s): any disturbance grows, A_min = 0"
        ));
        return Ok(r);
    }
    let bogie = Bogie::new(params);
    let below_fold = band.v_fold.is_none_or(|f| v <= f);
    let sep = if below_fold {
        None
    } else {
        Some(separatrix(base, band, v, family)?)
    };
    // The separatrix near the fold (its largest extent) bounds the amplitude of a mixed family.
    let a_max = amplitude_limit(base, family, s, sep.as_ref().map(|x| x.extent));
    r.a_max = a_max;
    let d = family.vector(&bogie.params)?;
    let (u, h_amp) = match &sep {
        Some(x) => (x.amplitude, x.hunting_amplitude),
        // Below the fold: decide against the flange clearance (no unstable orbit to compare).
        None => (base.eta, 2.0 * base.eta),
    };
    let try_at = |a: f64, r: &mut Disturbance| -> Result<Fate, AnalysisError> {
        let x0 = d.map(|c| c * a);
        let (f, t, end) = fate(&bogie, &x0, u, h_amp, s)?;
        r.simulations += 1;
        r.trials.push(Trial {
            amplitude: a,
            fate: f,
            t,
            end,
        });
        Ok(f)
    };
    if below_fold {
        let f = try_at(a_max, &mut r)?;
        r.status = "none-below-fold".into();
        r.notes.push(match band.v_fold {
            Some(fold) => format!(
                "below the fold of the period-1 family ({fold:.4} m/s) there is no period-1 hunting to reach; the largest disturbance A = {a_max:.4e} ends {}",
                f.name()
            ),
            None => "the branch from the Hopf point has no fold in range".into(),
        });
        return Ok(r);
    }
    let sep = sep.expect("between the fold and v_L");
    // Walk from the separatrix' extent until the fate changes.
    let mut lo: Option<f64> = None;
    let mut hi: Option<f64> = None;
    let mut a = sep.extent.min(a_max);
    let mut undecided: Option<f64> = None;
    let floor = a_max * 1e-6;
    while r.simulations < s.max_simulations {
        let f = try_at(a, &mut r)?;
        if f == Fate::Undecided {
            undecided = Some(a);
            break;
        }
        if f.unsafe_() {
            hi = Some(a);
            if lo.is_some() {
                break;
            }
            let next = a / s.ratio;
            if next < floor {
                break;
            }
            a = next;
        } else {
            lo = Some(a);
            if hi.is_some() || a >= a_max {
                break;
            }
            a = (a * s.ratio).min(a_max);
        }
    }
    // Log-scale bisection of [lo, hi].
    if undecided.is_none() {
        while let (Some(l), Some(h)) = (lo, hi) {
            if h / l <= 1.0 + s.rel_tol || r.simulations >= s.max_simulations {
                break;
            }
            let mid = (l * h).sqrt();
            match try_at(mid, &mut r)? {
                Fate::Undecided => {
                    undecided = Some(mid);
                    break;
                }
                f if f.unsafe_() => hi = Some(mid),
                _ => lo = Some(mid),
            }
        }
    }
    r.bracket = (lo, hi);
    r.status = match (lo, hi, undecided) {
        (_, _, Some(a)) => {
            r.notes.push(format!(
                "the motion from A = {a:.4e} lingered near the unstable orbit for {} s without leaving it: A_min = {a:.4e}, on the separatrix",
                s.cap
            ));
            r.a_min = Some(a);
            "found"
        }
        (Some(l), Some(h), None) => {
            r.a_min = Some((l * h).sqrt());
            if h / l <= 1.0 + s.rel_tol {
                "found"
            } else {
                r.notes.push(format!(
                    "the {} simulations ran out with the bracket [{l:.4e}, {h:.4e}]",
                    s.max_simulations
                ));
                "budget"
            }
        }
        (None, Some(h), None) => {
            r.notes.push(format!(
                "every amplitude tried down to {h:.4e} hunts (simulations or the floor {floor:.1e} ran out)"
            ));
            r.a_min = Some(h);
            "budget"
        }
        (Some(_), None, None) => {
            r.notes.push(format!(
                "no disturbance up to A = {a_max:.4e} starts hunting (raise --max-amplitude)"
            ));
            "not-reached"
        }
        (None, None, None) => "budget",
    }
    .into();
    if let Some(h) = hi {
        if let Some(t) = r
            .trials
            .iter()
            .find(|t| t.amplitude == h && t.fate == Fate::Hunting)
        {
            r.class_reached = Some(class_of(&bogie, &t.end, s)?);
        } else {
            r.class_reached = Some(vec!["derailed".into(); 3]);
        }
    }
    r.ratio_to_separatrix = r.a_min.map(|a| a / sep.extent);
    if s.orbit_check {
        let x: Vec<f64> = sep.x0.clone();
        let scaled = |k: f64| -> Result<Fate, AnalysisError> {
            let mut x0 = [0.0; DIM];
            for (o, v) in x0.iter_mut().zip(&x) {
                *o = k * v;
            }
            Ok(fate(&bogie, &x0, u, h_amp, s)?.0)
        };
        let inside = scaled(1.0 - s.orbit_check_delta)?;
        let outside = scaled(1.0 + s.orbit_check_delta)?;
        r.orbit_check = Some(OrbitCheck {
            delta: s.orbit_check_delta,
            inside,
            outside,
        });
    }
    r.separatrix = Some(sep);
    Ok(r)
}

/// A_min at one speed: the band, then the search.
pub fn disturbance(
    base: &Params,
    v: f64,
    family: &Family,
    s: &DisturbanceSettings,
) -> Result<Disturbance, AnalysisError> {
    s.validate()?;
    disturbance_at(base, &band(base, v)?, v, family, s)
}

/// The settings and family of a scan's `[disturbance]` table.
pub fn from_objective(
    spec: &huntmap_scan::ScanSpec,
    o: &huntmap_scan::objective::DisturbanceObjective,
) -> Result<(Family, DisturbanceSettings), AnalysisError> {
    let family = Family::parse(&o.family, o.direction.as_deref())
        .map_err(|e| format!("disturbance: {}", e.to_string().replace("--", "")))?;
    let s = DisturbanceSettings {
        rel_tol: o.rel_tol,
        ratio: o.ratio,
        max_simulations: o.max_simulations,
        max_amplitude: o.max_amplitude,
        cap: o.cap,
        orbit_check: false,
        rtol: spec.sim.rtol,
        atol: spec.sim.atol,
        ..DisturbanceSettings::default()
    };
    s.validate().map_err(|e| format!("disturbance.{e}"))?;
    Ok((family, s))
}

fn scalar_cell(
    value: f64,
    r: Result<Disturbance, AnalysisError>,
) -> huntmap_scan::objective::ScalarCell {
    use huntmap_scan::objective::ScalarCell;
    match r {
        Ok(d) => ScalarCell {
            value,
            result: d.a_min,
            status: d.status,
            lo: d.bracket.0,
            hi: d.bracket.1,
            classes: d.class_reached.unwrap_or_default(),
            reference: d.separatrix.map(|s| s.extent),
            simulations: d.simulations,
            error: None,
            speeds: vec![],
        },
        Err(e) => ScalarCell::failed(value, e.to_string()),
    }
}

/// One line of a scan with objective = "disturbance": A_min at every cell. Along v the
/// period-1 family is continued once for the line (its v_L and fold are the line's); along
/// another axis once per cell. A cell whose computation fails keeps the error as its status.
pub fn scan_line(
    job: &huntmap_scan::grid::ObjectiveLine,
) -> Result<huntmap_scan::objective::ScalarLine, huntmap_scan::ScanError> {
    use huntmap_scan::cell::params_at;
    use huntmap_scan::objective::{Objective, ScalarLine};
    let Objective::Disturbance(o) = &job.spec.objective else {
        return Err(job.wrong_objective("disturbance"));
    };
    let (family, s) =
        from_objective(job.spec, o).map_err(|e| huntmap_scan::ScanError::Other(e.to_string()))?;
    let (ramp, _) = job.spec.axes();
    let mut line = ScalarLine::default();
    if ramp.param == Param::v {
        let top = job.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let base = params_at(job.spec, job.line_value, top)?;
        match band(&base, top) {
            Ok(b) => {
                line.v_linear = Some(b.v_linear);
                line.v_fold = b.v_fold;
                for &v in job.values {
                    line.cells
                        .push(scalar_cell(v, disturbance_at(&base, &b, v, &family, &s)));
                    (job.cell_done)();
                }
            }
            Err(e) => {
                for &v in job.values {
                    line.cells.push(scalar_cell(
                        v,
                        Err(format!("the period-1 family: {e}").into()),
                    ));
                    (job.cell_done)();
                }
            }
        }
    } else {
        for &value in job.values {
            let p = params_at(job.spec, job.line_value, value)?;
            let v = p.get(Param::v);
            let r = band(&p, v).and_then(|b| disturbance_at(&p, &b, v, &family, &s));
            line.cells.push(scalar_cell(value, r));
            (job.cell_done)();
        }
    }
    Ok(line)
}

/// y_wi [m] against t over `t_end` seconds (samples every `dt`) from each state: the
/// trajectories that show a bracket or the orbit check.
pub fn trajectories(
    base: &Params,
    v: f64,
    wheelset: usize,
    starts: &[[f64; DIM]],
    t_end: f64,
    dt: f64,
) -> Result<Vec<Vec<(f64, f64)>>, AnalysisError> {
    let bogie = Bogie::new(at_speed(base, v)?);
    let sim = SimSettings {
        transient: 0.0,
        record: t_end,
        lyapunov: false,
        sample_dt: dt,
        ..SimSettings::default()
    };
    starts
        .iter()
        .map(|x0| {
            let rec = match simulate(&bogie, x0, &sim)? {
                Outcome::Finished(r) => r,
                Outcome::Diverged { partial, .. } => partial,
            };
            Ok(rec
                .samples
                .iter()
                .map(|(t, x)| (*t, x[y_w(wheelset)]))
                .collect())
        })
        .collect()
}

impl Disturbance {
    /// The states at the bracket's ends (largest centred, smallest hunting amplitude).
    pub fn bracket_states(
        &self,
        base: &Params,
        family: &Family,
    ) -> Result<Option<[[f64; DIM]; 2]>, AnalysisError> {
        let (Some(lo), Some(hi)) = self.bracket else {
            return Ok(None);
        };
        let d = family.vector(&at_speed(base, self.v)?)?;
        Ok(Some([d.map(|c| c * lo), d.map(|c| c * hi)]))
    }
}
