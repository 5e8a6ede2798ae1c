//! Period-1 branches of the bogie: a start orbit found by simulation and shooting, and its
//! continuation in one parameter with the bogie's grazing surfaces |y_wi| = eta watched.

use crate::error::AnalysisError;
use huntmap_continuation::{ContSettings, HalfPeriodProblem, PeriodicProblem};
use huntmap_detect::orbits::{
    continue_orbit, GrazingSurface, OrbitBranch, OrbitPoint, OrbitSettings,
};
use huntmap_detect::SpecialPoint;
use huntmap_model::state::*;
use huntmap_model::{Bogie, Param, Params};
use huntmap_ode::{Direction, Dop853, Section, Settings};
use huntmap_shooting::floquet::symmetry_error;
use huntmap_shooting::{shoot, Flow, PeriodicOrbit, PoincareSection, ReturnMap, ShootingSettings};

/// The section sigma_t of Eq.(15): y_t = 0 with ydot_t > 0.
pub fn sigma_t() -> PoincareSection {
    PoincareSection::rising(Y_T, 0.0)
}

/// The grazing surfaces y_wi = ±eta of the three wheelsets (label = wheelset): the model's
/// [`huntmap_model::flange_surfaces`], as the detectors watch them.
pub fn bogie_surfaces(eta: f64) -> Vec<GrazingSurface> {
    huntmap_model::flange_surfaces(eta)
        .iter()
        .map(|s| GrazingSurface::new(s.coord, s.rate, s.level, s.wheelset))
        .collect()
}

/// The arclength scales of a branch's unknowns (the state on sigma_t less y_t) at the orbit
/// through `x0` (on sigma_t): each coordinate's amplitude over one period, max |x_i| at the
/// integrator's steps until the orbit returns to sigma_t (at most 10 s).
///
/// The orbit's own size in each coordinate, not the value at the section point: a coordinate
/// near zero there (a yaw rate crossing zero) with a large amplitude would otherwise count its
/// changes relative to a floor, and cut every step to a fraction of what the orbit allows.
pub fn orbit_scale(b: &Bogie, x0: &[f64]) -> Result<Vec<f64>, AnalysisError> {
    let mut st = Dop853::new(b.clone(), 0.0, x0, ORBIT_SCALE_T_MAX, Settings::default())?
        .with_sections(vec![Section::new(Y_T, 0.0, Direction::Rising)])?;
    let mut amp: Vec<f64> = x0.iter().map(|v| v.abs()).collect();
    let mut visit = |x: &[f64]| {
        for (a, v) in amp.iter_mut().zip(x) {
            *a = a.max(v.abs());
        }
    };
    loop {
        let reason = st.step()?;
        if reason == huntmap_ode::StopReason::Done {
            break;
        }
        visit(st.state());
        // The return (a crossing at the start itself is not one).
        if matches!(reason, huntmap_ode::StopReason::Event { t, .. } if t > ORBIT_SCALE_T_MIN) {
            break;
        }
    }
    Ok(sigma_t()
        .reduce(&amp)
        .into_iter()
        .map(|a| a.max(ORBIT_SCALE_FLOOR))
        .collect())
}

/// The longest integration of [`orbit_scale`] [s] (hunting periods are 0.2-1 s).
const ORBIT_SCALE_T_MAX: f64 = 10.0;
/// Crossings of sigma_t before this time [s] are the start's own, not the return.
const ORBIT_SCALE_T_MIN: f64 = 1e-3;
/// The smallest scale of [`orbit_scale`] (a coordinate the orbit does not move).
const ORBIT_SCALE_FLOOR: f64 = 1e-9;

/// A start orbit: shot from a simulated state.
#[derive(Clone, Debug)]
pub struct Start {
    pub orbit: PeriodicOrbit,
    pub symmetric: bool,
    pub p: f64,
}

impl Start {
    /// Whether the orbit is stable: no multiplier outside the unit circle (to 1e-6).
    pub fn is_stable(&self) -> bool {
        self.orbit
            .multipliers
            .iter()
            .all(|z| z.norm() <= 1.0 + 1e-6)
    }

    /// "symmetric" or "asymmetric", as the notes say it.
    pub fn symmetry_name(&self) -> &'static str {
        if self.symmetric {
            "symmetric"
        } else {
            "asymmetric"
        }
    }

    /// The map the orbit's branch is continued on: the half-period map for a symmetric orbit
    /// (regular at its pitchforks), else the full return map.
    pub fn formulation(&self) -> Formulation {
        if self.symmetric {
            Formulation::Symmetric
        } else {
            Formulation::Full
        }
    }
}

/// Integrates `t` seconds from x0 and returns the state at the next sigma_t crossing.
pub fn section_point(b: &Bogie, x0: &[f64], t: f64) -> Result<Vec<f64>, AnalysisError> {
    section_point_with(b, x0, t, Settings::default())
}

/// [`section_point`] with the integrator's settings (e.g. a lower step limit).
pub fn section_point_with(
    b: &Bogie,
    x0: &[f64],
    t: f64,
    settings: Settings,
) -> Result<Vec<f64>, AnalysisError> {
    // The transient without the section: at a motion decaying onto the centred equilibrium
    // the state ends at the noise level, where y_t changes sign on almost every step, and a
    // section would cut every step into pieces (a million steps in 30 s).
    let mut st = Dop853::new(b.clone(), 0.0, x0, t, settings)?;
    st.run_to_end()?;
    let x_end = st.state().to_vec();
    let amplitude = x_end.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if amplitude < DECAYED {
        return Err(format!(
            "the motion decays onto the centred equilibrium (max |x| = {amplitude:.1e} after {t} s): stationary"
        ).into());
    }
    let mut st = Dop853::new(b.clone(), 0.0, &x_end, 100.0, settings)?
        .with_sections(vec![Section::terminal(Y_T, 0.0, Direction::Rising)])?;
    match st.step_to_event(0)? {
        Some(_) => Ok(st.state().to_vec()),
        None => Err("no sigma_t crossing: the motion is stationary".into()),
    }
}

/// A state with every component below this (m, rad, m/s, rad/s) has decayed onto the centred
/// equilibrium: hunting is millimetres.
const DECAYED: f64 = 1e-8;

/// Shoots the period-1 orbit through sigma_t near `guess` and tells whether it is symmetric.
pub fn start_orbit(b: &Bogie, guess: &[f64], p: f64) -> Result<Start, AnalysisError> {
    let ss = ShootingSettings::default();
    let orbit = shoot(b.clone(), sigma_t(), guess, 1, &ss)?;
    let mut flow = Flow::new(b.clone(), &ss)?;
    let symmetric = symmetry_error(&mut flow, &orbit)? < 1e-7;
    Ok(Start {
        orbit,
        symmetric,
        p,
    })
}

/// Which map the branch is continued on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// The half-period map H = S·P_half (symmetric orbits; continues through their pitchfork).
    Symmetric,
    /// The full return map (any orbit).
    Full,
}

/// Where a branch begins.
#[derive(Clone, Debug)]
pub enum Begin {
    /// At a shot orbit.
    At(Start),
    /// Branch switching at the point x_b (on sigma_t; the equilibrium at a Hopf point) of
    /// another branch at parameter p: the first point is predicted at x_b + eps·dir (dir in
    /// sigma_t's free coordinates, eps a scaled arclength; scale = the unknowns' scales).
    Switch {
        p: f64,
        x_b: Vec<f64>,
        dir: Vec<f64>,
        eps: f64,
        scale: Vec<f64>,
    },
}

impl Begin {
    /// The parameter value the branch begins at.
    pub fn p(&self) -> f64 {
        match self {
            Begin::At(st) => st.p,
            Begin::Switch { p, .. } => *p,
        }
    }
}

/// Follows the branch through `start` in `axis` within [p_min, p_max] in `direction` (+1/-1),
/// locating the special points of the kinds in `only` (None: all).
#[allow(clippy::too_many_arguments)]
pub fn follow(
    base: &Params,
    axis: Param,
    start: &Start,
    formulation: Formulation,
    direction: f64,
    range: (f64, f64),
    surfaces: Vec<GrazingSurface>,
    only: Option<Vec<huntmap_detect::Kind>>,
    on_point: &mut dyn FnMut(&OrbitPoint, &[SpecialPoint]) -> bool,
) -> Result<OrbitBranch, AnalysisError> {
    follow_from(
        base,
        axis,
        &Begin::At(start.clone()),
        formulation,
        1,
        direction,
        range,
        surfaces,
        only,
        STEPS,
        on_point,
    )
}

/// The usual steps of [`follow_from`]: the first 0.005 and the largest 0.03 of the scaled
/// arclength.
pub const STEPS: f64 = 1.0;

/// [`follow`] from a [`Begin`], for orbits of `n_returns` returns to sigma_t (the full map;
/// the symmetric formulation is for period 1). A switched branch leaves the switching point
/// along dir (`direction` is then ignored). The first and largest steps are `steps` times the
/// usual ([`STEPS`]): a branch whose corrector jumped onto a neighbouring one (an asymmetric
/// orbit next to its pitchfork, onto the symmetric family) is followed again in shorter steps.
#[allow(clippy::too_many_arguments)]
pub fn follow_from(
    base: &Params,
    axis: Param,
    begin: &Begin,
    formulation: Formulation,
    n_returns: usize,
    direction: f64,
    (p_min, p_max): (f64, f64),
    surfaces: Vec<GrazingSurface>,
    only: Option<Vec<huntmap_detect::Kind>>,
    steps: f64,
    on_point: &mut dyn FnMut(&OrbitPoint, &[SpecialPoint]) -> bool,
) -> Result<OrbitBranch, AnalysisError> {
    let p0 = begin.p();
    let mut params = base.clone();
    params.set(axis, p0)?;
    let b = Bogie::new(params);
    let sec = sigma_t();
    let ss = ShootingSettings::default();
    let (u0, scale) = match begin {
        Begin::At(st) => (sec.reduce(&st.orbit.x0), orbit_scale(&b, &st.orbit.x0)?),
        Begin::Switch { x_b, scale, .. } => (sec.reduce(x_b), scale.clone()),
    };
    let p_scale = p0.abs().max(1e-6);
    let s = OrbitSettings {
        cont: ContSettings {
            ds0: 0.005 * steps,
            ds_min: 1e-9,
            ds_max: 0.03 * steps,
            p_min,
            p_max,
            p_scale,
            newton_tol: 1e-11,
            direction,
            max_steps: 2000,
            ..ContSettings::default()
        },
        surfaces,
        only,
        ..OrbitSettings::default()
    };
    let set = axis;
    let start = match begin {
        Begin::At(st) => huntmap_continuation::Start::At { u0: &u0, p0: st.p },
        Begin::Switch { p, dir, eps, .. } => huntmap_continuation::Start::Switch {
            u_b: &u0,
            p_b: *p,
            dir,
            eps: *eps,
        },
    };
    let r = match formulation {
        Formulation::Symmetric => {
            if n_returns != 1 {
                return Err(format!(
                    "the symmetric formulation is for period-1 orbits, not {n_returns} returns"
                )
                .into());
            }
            let map = ReturnMap::new(b, PoincareSection::falling(Y_T, 0.0), &ss)?;
            let problem = HalfPeriodProblem::new(map, set, sec);
            continue_orbit(problem, start, &scale, &s, on_point)
        }
        Formulation::Full => {
            let map = ReturnMap::new(b, sec, &ss)?;
            let problem = PeriodicProblem::new(map, set, n_returns);
            continue_orbit(problem, start, &scale, &s, on_point)
        }
    };
    r.map_err(AnalysisError::from)
}

/// `base` with `axis` at `value`.
pub(crate) fn with_param(base: &Params, axis: Param, value: f64) -> Result<Params, AnalysisError> {
    let mut p = base.clone();
    p.set(axis, value)?;
    Ok(p)
}

/// `base` at speed v.
pub(crate) fn at_speed(base: &Params, v: f64) -> Result<Params, AnalysisError> {
    with_param(base, Param::v, v)
}
