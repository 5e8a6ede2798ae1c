//! Two-parameter curves on the bogie, traced by pseudo-arclength continuation in the plane
//! (`huntmap trace`): the Hopf curve of the centred equilibrium (v_L against a second
//! parameter), the grazing curves of the period-1 family (where a wheelset's flange
//! contact count changes), and its curves of folds, pitchforks, period doublings and
//! Neimark-Sacker points (minimally augmented systems on the map the point was found on).

use crate::branches::{at_speed, bogie_surfaces, sigma_t, with_param};
use crate::error::AnalysisError;
use crate::from_scan::locate_on_family;
use crate::switching::hopf_point;
use huntmap_continuation::ContSettings;
use huntmap_detect::codim2::{
    grazing_curve, hopf_curve, singular_curve_of, GrazingCurve, HopfCurve, SingularCurve,
    Singularity,
};
use huntmap_detect::orbits::GrazingSurface;
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_model::state::{hunting_start, vy_w, y_w, DIM};
use huntmap_model::{Bogie, Param, Params};
use huntmap_shooting::{ReturnMap, ShootingSettings};

/// The Hopf curve (axis, v) of the centred equilibrium for `axis` in [from, to], seeded at
/// `from` by the Hopf point in v within `v_range`.
pub fn bogie_hopf_curve(
    base: &Params,
    axis: Param,
    (from, to): (f64, f64),
    v_range: (f64, f64),
) -> Result<HopfCurve, AnalysisError> {
    if axis == Param::v {
        return Err(
            "--axis: the Hopf curve is traced in (axis, v); choose an axis other than v".into(),
        );
    }
    let seed = with_param(base, axis, from)?;
    let v0 = hopf_point(&seed, Param::v, v_range.0, v_range.1, 1e-6)?;
    let s = ContSettings {
        ds0: 0.01,
        ds_min: 1e-9,
        ds_max: 0.05,
        newton_tol: 1e-9,
        max_steps: 5000,
        ..traced_range(from, to)
    };
    hopf_curve(
        Bogie::new(seed),
        (axis, Param::v),
        &[0.0; DIM],
        (from, v0),
        v_range,
        v0.abs().max(1.0),
        s,
    )
    .map_err(AnalysisError::from)
}

/// Continuation settings of a curve traced in its parameter from `from` to `to`: the range,
/// its scale and the direction (the steps and the tolerance are the caller's).
fn traced_range(from: f64, to: f64) -> ContSettings {
    ContSettings {
        p_min: from.min(to),
        p_max: from.max(to),
        p_scale: from.abs().max(to.abs()).max(1e-12),
        direction: if to >= from { 1.0 } else { -1.0 },
        ..ContSettings::default()
    }
}

/// Continuation settings of an orbit curve traced in the second parameter from `a0` to `to`.
fn orbit_curve_settings(a0: f64, to: f64, max_steps: usize) -> ContSettings {
    ContSettings {
        ds0: 0.005,
        ds_min: 1e-9,
        ds_max: 0.03,
        newton_tol: 1e-10,
        max_steps,
        ..traced_range(a0, to)
    }
}

/// The grazing curve (v, axis) of wheelset `wheelset` (0-based) on the period-1 family: the
/// family is followed in v from the attractor at `v_start` in `v_dir` (+1/-1) to the first
/// grazing of that wheelset (a local extremum of y_wi reaching ±eta), which seeds the curve;
/// the curve is traced in `axis` from its base value towards `to` on the full return map, v
/// kept in `v_range`. Returns the seed's grazing speed and the curve (p1 = v, p2 = axis).
pub fn bogie_grazing_curve(
    base: &Params,
    axis: Param,
    to: f64,
    wheelset: usize,
    (v_start, v_dir): (f64, f64),
    v_range: (f64, f64),
) -> Result<(f64, GrazingCurve), AnalysisError> {
    if axis == Param::v {
        return Err(
            "--axis: the grazing curve is traced in (v, axis); choose an axis other than v".into(),
        );
    }
    check_wheelset(wheelset)?;
    let (seed, _) = locate_on_family(
        &at_speed(base, v_start)?,
        &hunting_start(),
        (Kind::Grazing, v_dir),
        v_range,
        &|s: &SpecialPoint| s.wheelset == Some(wheelset),
        &format!("wheelset {} does not graze", wheelset + 1),
    )?;
    let c = grazing_curve_through(base, axis, to, wheelset, &seed, v_range)?;
    Ok((seed.param, c))
}

/// The grazing curve (v, axis) of wheelset `wheelset` (0-based) through `sp`, a grazing of that
/// wheelset on a period-1 branch in v at the base parameters (the base speed is replaced by
/// the point's), traced on the full return map in `axis` from its base value towards `to`, v
/// kept in `v_range`.
pub fn grazing_curve_through(
    base: &Params,
    axis: Param,
    to: f64,
    wheelset: usize,
    sp: &SpecialPoint,
    v_range: (f64, f64),
) -> Result<GrazingCurve, AnalysisError> {
    orbit_axis(axis)?;
    check_wheelset(wheelset)?;
    // Which side grazes: the surface of the wheelset whose extremum on the orbit comes nearest
    // its level.
    let sec = sigma_t();
    let x_sp = sec.embed(&sp.u);
    let at_sp = at_speed(base, sp.param)?;
    let surface = side_of_seed(&at_sp, &x_sp, wheelset)
        .ok_or("no extremum of the wheelset near its flange at the seed")?;
    let ss = ShootingSettings::default();
    let map = ReturnMap::new(Bogie::new(at_sp), sec, &ss)?;
    let a0 = base.get(axis);
    let u_scale: Vec<f64> = sp.u.iter().map(|v| v.abs().max(1e-3)).collect();
    let s = orbit_curve_settings(a0, to, 2000);
    grazing_curve(
        map,
        1,
        Param::v,
        axis,
        surface,
        (&sp.u, sp.param, a0),
        v_range,
        (&u_scale, sp.param.abs().max(1.0)),
        s,
    )
    .map_err(AnalysisError::from)
}

/// The surface (side) of wheelset `w` whose extremum on the orbit from x comes nearest its
/// level (the side that grazes).
fn side_of_seed(p: &Params, x: &[f64], w: usize) -> Option<GrazingSurface> {
    let b = Bogie::new(p.clone());
    let mut st = huntmap_ode::Dop853::new(
        b,
        0.0,
        x,
        2.0,
        huntmap_ode::Settings::with_tol(1e-10, 1e-12),
    )
    .ok()?
    .with_sections(vec![huntmap_ode::Section::new(
        vy_w(w),
        0.0,
        huntmap_ode::Direction::Both,
    )])
    .ok()?;
    let (mut best, mut dist) = (None, f64::INFINITY);
    loop {
        match st.step().ok()? {
            huntmap_ode::StopReason::Done => break,
            huntmap_ode::StopReason::Event { .. } => {
                let y = st.event_state()[y_w(w)];
                for s in bogie_surfaces(p.eta).into_iter().filter(|s| s.label == w) {
                    let d = (s.level.signum() * y - s.level.abs()).abs();
                    if (y > 0.0) == (s.level > 0.0) && d < dist {
                        dist = d;
                        best = Some(s);
                    }
                }
            }
            _ => {}
        }
    }
    best
}

/// Which singular curve: the nonlinear critical speed (fold of the period-1 family), the
/// symmetry-breaking speed (pitchfork) or the instability speed when it is a period doubling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Singular {
    Fold,
    Pitchfork,
    PeriodDoubling,
}

impl Singular {
    /// The special point's kind.
    pub fn kind(self) -> Kind {
        match self {
            Singular::Fold => Kind::Fold,
            Singular::Pitchfork => Kind::Pitchfork,
            Singular::PeriodDoubling => Kind::PeriodDoubling,
        }
    }
}

/// Where a fold, pitchfork or period-doubling curve is seeded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SingularSeed {
    /// The instability search's point at the base parameters (its fold is the nonlinear
    /// critical speed, its pitchfork the symmetry-breaking speed, its period doubling the
    /// instability speed).
    Instability,
    /// The seed by hand: the first such point on the period-1 family through the attractor at
    /// the base speed (simulated from y_w1 = 5 mm), followed in v in this direction (+1/-1).
    Family(f64),
}

/// The curve (v, axis) of a fold, pitchfork or period doubling seeded at the base parameters
/// by `seed` within `v_range` and traced in `axis` towards `to` by the minimally augmented
/// system on the map the point was found on (the half-period map for symmetric orbits).
/// Returns the seed's speed and the curve (p1 = v, p2 = axis).
pub fn bogie_singular_curve(
    base: &Params,
    axis: Param,
    to: f64,
    kind: Singular,
    seed: SingularSeed,
    v_range: (f64, f64),
) -> Result<(f64, SingularCurve), AnalysisError> {
    orbit_axis(axis)?;
    let want = kind.kind();
    let (sp, symmetric) = match seed {
        SingularSeed::Family(v_dir) => locate_on_family(
            base,
            &hunting_start(),
            (want, v_dir),
            v_range,
            &|_| true,
            &format!("no {}", want.name()),
        )?,
        SingularSeed::Instability => instability_point(base, kind)?,
    };
    let c = singular_curve_through(base, axis, to, (&sp, symmetric), want, v_range)?;
    Ok((sp.param, c))
}

/// The special point of `kind` that the instability search at `base` found, with whether it
/// lies on a symmetric orbit's branch (found on the half-period map).
fn instability_point(base: &Params, kind: Singular) -> Result<(SpecialPoint, bool), AnalysisError> {
    let r = crate::instability(base, &crate::InstabilitySettings::default())?;
    let want = kind.kind();
    let v = match kind {
        Singular::Fold => r.v_nonlinear_critical,
        Singular::Pitchfork => r.v_symmetry_breaking,
        Singular::PeriodDoubling => r.v_instability,
    };
    let v = v.ok_or_else(|| format!("the instability search found no {} speed", want.name()))?;
    let found = r
        .branches
        .iter()
        .flat_map(|(_, b)| {
            let sym = b
                .points
                .first()
                .is_some_and(|o| o.symmetric && o.h_multipliers.is_some());
            b.special.iter().map(move |s| (s, sym))
        })
        .find(|(s, _)| s.kind == want && (s.param - v).abs() < 1e-6)
        .map(|(s, sym)| (s.clone(), sym))
        .ok_or_else(|| {
            format!(
                "the {} at {v:.6} m/s is not on a followed branch",
                want.name()
            )
        })?;
    Ok(found)
}

/// The Neimark-Sacker curve (v, axis) through `seed` (a Neimark-Sacker point of a period-1
/// branch in v at the base parameters, e.g. from [`bogie_ns_seed`], found on the half-period
/// map when `symmetric`, else on the full return map), traced in `axis` from its base value
/// towards `to` by the minimally augmented system of the bialternate product, v kept in
/// `v_range`. Each point has the critical pair's kappa = cos theta and theta (of H's pair for
/// a symmetric orbit: the full orbit's is 2 theta); the curve ends where the pair turns real
/// (`end` says "neutral saddle").
pub fn bogie_ns_curve(
    base: &Params,
    axis: Param,
    to: f64,
    seed: &SpecialPoint,
    symmetric: bool,
    v_range: (f64, f64),
) -> Result<SingularCurve, AnalysisError> {
    let kind = Kind::NeimarkSacker;
    singular_curve_through(base, axis, to, (seed, symmetric), kind, v_range)
}

/// The first Neimark-Sacker point on the period-1 family followed in v from the attractor at
/// `v_start` in `v_dir` (+1/-1) within `v_range`, with whether it was found on the
/// half-period map (a symmetric orbit): the seed of [`bogie_ns_curve`].
pub fn bogie_ns_seed(
    base: &Params,
    (v_start, v_dir): (f64, f64),
    v_range: (f64, f64),
) -> Result<(SpecialPoint, bool), AnalysisError> {
    locate_on_family(
        &at_speed(base, v_start)?,
        &hunting_start(),
        (Kind::NeimarkSacker, v_dir),
        v_range,
        &|s: &SpecialPoint| !s.jump,
        "no Neimark-Sacker point",
    )
}

/// A wheelset index (0-based) is 0, 1 or 2.
fn check_wheelset(w: usize) -> Result<(), AnalysisError> {
    if w > 2 {
        return Err(format!("--wheelset {}: expected 1, 2 or 3", w + 1).into());
    }
    Ok(())
}

/// An orbit curve is traced in (v, axis): the axis must not be v.
fn orbit_axis(axis: Param) -> Result<(), AnalysisError> {
    if axis == Param::v {
        return Err("--axis: the curve is traced in (v, axis); choose an axis other than v".into());
    }
    Ok(())
}

/// The curve (v, axis) of the special point `sp` (a fold, period doubling, pitchfork or
/// Neimark-Sacker point of `kind` of a period-1 branch in v at the base parameters, found on
/// the half-period map when `symmetric`, else on the full return map; the base speed is
/// replaced by the point's), traced in `axis` from its base value towards `to` by the
/// minimally augmented system on that map, v kept in `v_range`.
pub fn singular_curve_through(
    base: &Params,
    axis: Param,
    to: f64,
    (sp, symmetric): (&SpecialPoint, bool),
    kind: Kind,
    v_range: (f64, f64),
) -> Result<SingularCurve, AnalysisError> {
    let singularity = match kind {
        Kind::Fold => Singularity::Multiplier(0.0),
        Kind::PeriodDoubling | Kind::Pitchfork => Singularity::Multiplier(2.0),
        Kind::NeimarkSacker => Singularity::NeimarkSacker,
        other => return Err(format!("no curve of {} points", other.name()).into()),
    };
    if sp.kind != kind {
        return Err(format!(
            "the seed is a {} point, not a {} point",
            sp.kind.name(),
            kind.name()
        )
        .into());
    }
    use huntmap_continuation::{HalfPeriodProblem, PeriodicProblem, Plane};
    use huntmap_model::state::Y_T;
    use huntmap_shooting::PoincareSection;
    orbit_axis(axis)?;
    let at = at_speed(base, sp.param)?;
    let a0 = base.get(axis);
    // v is the inner problem's parameter, the axis the plane's second (the orbit problem's
    // cache is keyed on both).
    let set = Plane {
        first: Param::v,
        second: axis,
        p2: a0,
    };
    let u_scale: Vec<f64> = sp.u.iter().map(|x| x.abs().max(1e-3)).collect();
    let s = orbit_curve_settings(a0, to, 500);
    let ss = ShootingSettings::default();
    let seed = (sp.u.as_slice(), sp.param, a0);
    let scales = (u_scale.as_slice(), sp.param.abs().max(1.0));
    if symmetric {
        let map = ReturnMap::new(Bogie::new(at), PoincareSection::falling(Y_T, 0.0), &ss)?;
        let set2 =
            |pr: &mut HalfPeriodProblem<Bogie, Plane<Param, Param>>, a: f64| pr.lens_mut().p2 = a;
        singular_curve_of(
            HalfPeriodProblem::new(map, set, sigma_t()),
            set2,
            singularity,
            seed,
            v_range,
            scales,
            s,
        )
    } else {
        let map = ReturnMap::new(Bogie::new(at), sigma_t(), &ss)?;
        let set2 =
            |pr: &mut PeriodicProblem<Bogie, Plane<Param, Param>>, a: f64| pr.lens_mut().p2 = a;
        singular_curve_of(
            PeriodicProblem::new(map, set, 1),
            set2,
            singularity,
            seed,
            v_range,
            scales,
            s,
        )
    }
    .map_err(AnalysisError::from)
}
