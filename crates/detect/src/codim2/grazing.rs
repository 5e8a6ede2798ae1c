//! Grazing curves of periodic orbits: unknowns the orbit's section point and the first
//! parameter, equations the closed orbit and a local extremum of a switching coordinate at its
//! level (derivatives of the extremum by central differences of plain flows).

use super::walk::{in_box, walk_curve};
use crate::orbits::GrazingSurface;
use huntmap_continuation::{
    Bordered, ContError, ContSettings, End, Palc, PeriodicProblem, TestFunction,
};
use huntmap_ode::{Direction, Dop853, Section, Settings, StopReason};
use huntmap_shooting::ReturnMap;
use huntmap_system::{Lens, Linearize, Plane};
use serde::Serialize;

/// A point of a grazing curve: the parameters and the orbit's section point there.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GrazingCurvePoint {
    pub p1: f64,
    pub p2: f64,
    pub x: Vec<f64>,
}

/// A traced grazing curve and why it ended.
#[derive(Clone, Debug, Serialize)]
pub struct GrazingCurve {
    pub points: Vec<GrazingCurvePoint>,
    pub end: End,
}

/// Signed distances beyond the level of the extrema of `surface`'s coordinate on the orbit
/// from x0 (n_returns returns to `section`), in time order (> 0: beyond the level).
fn extrema_on_orbit<F: Linearize + Clone>(
    field: &F,
    x0: &[f64],
    section: &huntmap_shooting::PoincareSection,
    n_returns: usize,
    surface: &GrazingSurface,
    p: f64,
) -> Result<Vec<f64>, ContError> {
    let err = |reason: String| ContError::Evaluation { p, reason };
    let ode = |source| ContError::Integration { p, source };
    let mut st = Dop853::new(
        field.clone(),
        0.0,
        x0,
        1e4,
        Settings::with_tol(1e-11, 1e-13),
    )
    .and_then(|st| {
        st.with_sections(vec![
            Section::new(surface.rate, 0.0, Direction::Both),
            Section::new(section.index, section.value, section.direction),
        ])
    })
    .map_err(ode)?;
    let (mut out, mut returns) = (vec![], 0);
    loop {
        match st.step().map_err(ode)? {
            StopReason::Event {
                section: 0, rising, ..
            } => {
                if rising == (surface.level < 0.0) {
                    let x = st.event_state();
                    out.push(surface.level.signum() * x[surface.coord] - surface.level.abs());
                }
            }
            StopReason::Event { section: 1, .. } => {
                returns += 1;
                if returns == n_returns {
                    return Ok(out);
                }
            }
            StopReason::Done => return Err(err("no return to the section".into())),
            _ => {}
        }
    }
}

/// The grazing test of an orbit problem: the distance beyond the level of one local extremum
/// (number `track` in time order) of the surface's coordinate on the orbit, computed on a copy
/// of the field with both parameters of the orbit problem's [`Plane`] lens. Bordered with the
/// orbit problem ([`Bordered`]) it makes the grazing curve's system: the orbit closes
/// (P^n(u) - u = 0) and its tracked extremum touches the level, in the unknowns (u, p1) with
/// parameter p2; the orbit problem's cache is keyed on the state and both parameters.
struct Grazing<F> {
    field: F,
    surface: GrazingSurface,
    track: usize,
}

type Orbit<F, S1, S2> = PeriodicProblem<F, Plane<S1, S2>>;

impl<F: Linearize + Clone> Grazing<F> {
    /// The signed distances beyond the level of the surface coordinate's extrema on the orbit
    /// from u at p1 and the orbit problem's p2.
    fn extrema<S1: Lens<F>, S2: Lens<F>>(
        &mut self,
        orbit: &mut Orbit<F, S1, S2>,
        u: &[f64],
        p1: f64,
    ) -> Result<Vec<f64>, ContError> {
        let lens = orbit.lens_mut();
        let p2 = lens.p2;
        lens.first
            .set(&mut self.field, p1)
            .map_err(|reason| ContError::Evaluation { p: p1, reason })?;
        lens.second
            .set(&mut self.field, p2)
            .map_err(|reason| ContError::Evaluation { p: p1, reason })?;
        let x0 = orbit.embed(u);
        let sec = *orbit.section();
        extrema_on_orbit(&self.field, &x0, &sec, orbit.n_returns(), &self.surface, p1)
    }
}

impl<F: Linearize + Clone, S1: Lens<F>, S2: Lens<F>> TestFunction<Orbit<F, S1, S2>> for Grazing<F> {
    /// The tracked extremum's distance beyond the level.
    fn g(&mut self, orbit: &mut Orbit<F, S1, S2>, w: &[f64]) -> Result<f64, ContError> {
        let (m, p1) = (w.len() - 1, w[w.len() - 1]);
        let e = self.extrema(orbit, &w[..m], p1)?;
        e.get(self.track).copied().ok_or(ContError::Evaluation {
            p: p1,
            reason: format!(
                "the tracked extremum (number {} of {}) is gone: the grazing curve ends",
                self.track,
                e.len()
            ),
        })
    }
}

/// Traces the grazing curve in (p1, p2) of `surface` on the periodic orbit with `n_returns`
/// returns to `map`'s section: the orbit closes and one local extremum of the surface's
/// coordinate touches its level. Seed: the section coordinates u0 of an orbit at (p1, p2)
/// near grazing (e.g. a located grazing point of a one-parameter branch in p1); the tracked
/// extremum is the one nearest the level there. p2 runs in `settings`' [p_min, p_max] and
/// direction, p1 must stay in `p1_range`. The lenses `set1`/`set2` set the parameters on the
/// field.
#[allow(clippy::too_many_arguments)]
pub fn grazing_curve<F, S1, S2>(
    map: ReturnMap<F>,
    n_returns: usize,
    set1: S1,
    set2: S2,
    surface: GrazingSurface,
    (u0, p1, p2): (&[f64], f64, f64),
    p1_range: (f64, f64),
    (u_scale, p1_scale): (&[f64], f64),
    settings: ContSettings,
) -> Result<GrazingCurve, ContError>
where
    F: Linearize + Clone,
    S1: Lens<F>,
    S2: Lens<F>,
{
    let field = map.flow().field().clone();
    let plane = Plane {
        first: set1,
        second: set2,
        p2,
    };
    let mut orbit = PeriodicProblem::new(map, plane, n_returns);
    let mut test = Grazing {
        field,
        surface,
        track: 0,
    };
    // The tracked extremum: the one nearest the level at the seed.
    let e = test.extrema(&mut orbit, u0, p1)?;
    test.track = (0..e.len())
        .min_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs()))
        .ok_or(ContError::Evaluation {
            p: p1,
            reason: "the orbit has no extremum on the surface's side".into(),
        })?;
    let set2 = |orbit: &mut Orbit<F, S1, S2>, p2: f64| orbit.lens_mut().p2 = p2;
    let pr = Bordered::new(orbit, test, set2, 1e-6);
    let mut w0 = u0.to_vec();
    w0.push(p1);
    let mut scale = u_scale.to_vec();
    if scale.is_empty() {
        scale = vec![1.0; u0.len()];
    }
    scale.push(p1_scale);
    let m = u0.len();
    let mut palc = Palc::new(pr, &w0, p2, &scale, settings)?;
    let pt0 = palc.current().clone();
    let embed = |orbit: &Orbit<F, S1, S2>, w: &[f64]| orbit.embed(&w[..m]);
    let mut curve = GrazingCurve {
        points: vec![GrazingCurvePoint {
            p1: pt0.u[m],
            p2: pt0.p,
            x: embed(&palc.problem.inner, &pt0.u),
        }],
        end: End::Open,
    };
    curve.end = walk_curve(&mut palc, &mut curve.points, |palc, pt| {
        let q1 = in_box(pt.u[m], p1_range)?;
        Ok(GrazingCurvePoint {
            p1: q1,
            p2: pt.p,
            x: embed(&palc.problem.inner, &pt.u),
        })
    });
    Ok(curve)
}
