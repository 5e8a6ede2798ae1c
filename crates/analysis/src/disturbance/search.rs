//! The search at one speed: zero above v_L, one simulation below the fold, and in between a
//! walk in ratios of `ratio` from the separatrix' extent that brackets the first hunting
//! amplitude, then bisection on a log scale to `rel_tol`.

use super::band::{band, Band};
use super::family::Family;
use super::fate::{class_of, fate, Fate};
use super::orbit_check::orbit_check;
use super::outcome::{Disturbance, Note, Trial};
use super::separatrix::{separatrix, Separatrix};
use super::settings::DisturbanceSettings;
use crate::branches::at_speed;
use crate::error::AnalysisError;
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Params};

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

/// The answer before the search: no amplitude, no simulation.
fn empty(v: f64, band: &Band, family: &Family) -> Disturbance {
    Disturbance {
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
    }
}

/// Simulations from A·d, each recorded as a trial of `r`.
struct Trials<'a> {
    bogie: &'a Bogie,
    d: [f64; DIM],
    /// max |y_wi| of the unstable orbit (U) and of the hunting (H) [m].
    u: f64,
    h: f64,
    s: &'a DisturbanceSettings,
    r: Disturbance,
}

impl Trials<'_> {
    fn try_at(&mut self, a: f64) -> Result<Fate, AnalysisError> {
        let x0 = self.d.map(|c| c * a);
        let (f, t, end) = fate(self.bogie, &x0, self.u, self.h, self.s)?;
        self.r.simulations += 1;
        self.r.trials.push(Trial {
            amplitude: a,
            fate: f,
            t,
            end,
        });
        Ok(f)
    }

    /// Whether the simulations are spent.
    fn spent(&self) -> bool {
        self.r.simulations >= self.s.max_simulations
    }
}

/// The bracket [lo, hi] of the first hunting amplitude, or the amplitude whose motion stayed
/// undecided.
struct Bracket {
    lo: Option<f64>,
    hi: Option<f64>,
    undecided: Option<f64>,
}

/// The walk from `start` in ratios of `ratio` until the fate changes (down to `floor`, up to
/// `a_max`).
fn walk(t: &mut Trials, start: f64, a_max: f64, floor: f64) -> Result<Bracket, AnalysisError> {
    let mut b = Bracket {
        lo: None,
        hi: None,
        undecided: None,
    };
    let mut a = start;
    while !t.spent() {
        let f = t.try_at(a)?;
        if f == Fate::Undecided {
            b.undecided = Some(a);
            break;
        }
        if f.unsafe_() {
            b.hi = Some(a);
            if b.lo.is_some() {
                break;
            }
            let next = a / t.s.ratio;
            if next < floor {
                break;
            }
            a = next;
        } else {
            b.lo = Some(a);
            if b.hi.is_some() || a >= a_max {
                break;
            }
            a = (a * t.s.ratio).min(a_max);
        }
    }
    Ok(b)
}

/// Log-scale bisection of the walk's bracket to `rel_tol`.
fn bisect(t: &mut Trials, b: &mut Bracket) -> Result<(), AnalysisError> {
    if b.undecided.is_some() {
        return Ok(());
    }
    while let (Some(l), Some(h)) = (b.lo, b.hi) {
        if h / l <= 1.0 + t.s.rel_tol || t.spent() {
            break;
        }
        let mid = (l * h).sqrt();
        match t.try_at(mid)? {
            Fate::Undecided => {
                b.undecided = Some(mid);
                break;
            }
            f if f.unsafe_() => b.hi = Some(mid),
            _ => b.lo = Some(mid),
        }
    }
    Ok(())
}

/// The status, A_min and notes of `r` from the bracket.
fn conclude(r: &mut Disturbance, b: &Bracket, s: &DisturbanceSettings, a_max: f64, floor: f64) {
    r.bracket = (b.lo, b.hi);
    r.status = match (b.lo, b.hi, b.undecided) {
        (_, _, Some(a)) => {
            r.notes.push(Note::Lingered { a, cap: s.cap });
            r.a_min = Some(a);
            "found"
        }
        (Some(l), Some(h), None) => {
            r.a_min = Some((l * h).sqrt());
            if h / l <= 1.0 + s.rel_tol {
                "found"
            } else {
                r.notes.push(Note::Budget {
                    simulations: s.max_simulations,
                    lo: l,
                    hi: h,
                });
                "budget"
            }
        }
        (None, Some(h), None) => {
            r.notes.push(Note::AllHunt { lowest: h, floor });
            r.a_min = Some(h);
            "budget"
        }
        (Some(_), None, None) => {
            r.notes.push(Note::NotReached { a_max });
            "not-reached"
        }
        (None, None, None) => "budget",
    }
    .into();
}

/// The search between the fold and v_L: walk, bisection, the class reached from the bracket's
/// upper end and the orbit check.
fn between(t: &mut Trials, sep: Separatrix, a_max: f64, floor: f64) -> Result<(), AnalysisError> {
    let mut b = walk(t, sep.extent.min(a_max), a_max, floor)?;
    bisect(t, &mut b)?;
    conclude(&mut t.r, &b, t.s, a_max, floor);
    if let Some(h) = b.hi {
        let hunting =
            t.r.trials
                .iter()
                .find(|x| x.amplitude == h && x.fate == Fate::Hunting);
        t.r.class_reached = Some(match hunting {
            Some(x) => class_of(t.bogie, &x.end, t.s)?,
            None => vec!["derailed".into(); 3],
        });
    }
    t.r.ratio_to_separatrix = t.r.a_min.map(|a| a / sep.extent);
    if t.s.orbit_check {
        t.r.orbit_check = Some(orbit_check(t.bogie, &sep, t.u, t.h, t.s)?);
    }
    t.r.separatrix = Some(sep);
    Ok(())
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
    let mut r = empty(v, band, family);
    if v >= band.v_linear {
        let growth = huntmap_model::linear::least_stable_mode(&params)?.growth;
        r.status = "zero-above-linear-critical".into();
        r.a_min = Some(0.0);
        r.notes.push(Note::Unstable { growth });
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
    let (u, h) = match &sep {
        Some(x) => (x.amplitude, x.hunting_amplitude),
        // Below the fold: decide against the flange clearance (no unstable orbit to compare).
        None => (base.eta, 2.0 * base.eta),
    };
    let mut t = Trials {
        bogie: &bogie,
        d,
        u,
        h,
        s,
        r,
    };
    match sep {
        None => {
            let fate = t.try_at(a_max)?;
            t.r.status = "none-below-fold".into();
            t.r.notes.push(match band.v_fold {
                Some(fold) => Note::BelowFold { fold, a_max, fate },
                None => Note::NoFold,
            });
        }
        Some(sep) => between(&mut t, sep, a_max, a_max * 1e-6)?,
    }
    Ok(t.r)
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
