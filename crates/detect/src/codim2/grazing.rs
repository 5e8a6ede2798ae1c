//! Grazing curves of periodic orbits: unknowns the orbit's section point and the first
//! parameter, equations the closed orbit and a local extremum of a switching coordinate at its
//! level (derivatives of the extremum by central differences of plain flows).

use super::{in_box, walk_curve};
use crate::orbits::GrazingSurface;
use huntmap_continuation::{
    central_difference, ContError, ContSettings, End, Palc, PeriodicProblem, Problem,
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

/// The grazing problem in the plane: unknowns w = (u on the section, p1), parameter p2;
/// equations: the orbit closes (P^n(u) - u = 0) and its tracked extremum touches the level.
/// The orbit problem holds both lenses ([`Plane`]), so its cache is keyed on the state and
/// both parameters.
struct GrazingProblem<F: Linearize, S1, S2> {
    orbit: PeriodicProblem<F, Plane<S1, S2>>,
    field: F,
    surface: GrazingSurface,
    track: usize,
    h: f64,
}

impl<F, S1, S2> GrazingProblem<F, S1, S2>
where
    F: Linearize + Clone,
    S1: Lens<F>,
    S2: Lens<F>,
{
    fn at_p2(&mut self, p2: f64) {
        self.orbit.lens_mut().p2 = p2;
    }

    /// The signed distances beyond the level of the surface coordinate's extrema on the orbit
    /// from u at (p1, p2).
    fn extrema(&mut self, u: &[f64], p1: f64, p2: f64) -> Result<Vec<f64>, ContError> {
        let lens = self.orbit.lens_mut();
        lens.first
            .set(&mut self.field, p1)
            .map_err(|reason| ContError::Evaluation { p: p1, reason })?;
        lens.second
            .set(&mut self.field, p2)
            .map_err(|reason| ContError::Evaluation { p: p1, reason })?;
        let x0 = self.orbit.embed(u);
        let sec = *self.orbit.section();
        extrema_on_orbit(
            &self.field,
            &x0,
            &sec,
            self.orbit.n_returns(),
            &self.surface,
            p1,
        )
    }

    /// The tracked extremum's distance beyond the level at (u, p1, p2).
    fn distance(&mut self, u: &[f64], p1: f64, p2: f64) -> Result<f64, ContError> {
        let e = self.extrema(u, p1, p2)?;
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

impl<F, S1, S2> Problem for GrazingProblem<F, S1, S2>
where
    F: Linearize + Clone,
    S1: Lens<F>,
    S2: Lens<F>,
{
    fn dim(&self) -> usize {
        self.orbit.dim() + 1
    }
    fn residual(&mut self, w: &[f64], p2: f64, f: &mut [f64]) -> Result<(), ContError> {
        let m = w.len() - 1;
        self.at_p2(p2);
        self.orbit.residual(&w[..m], w[m], &mut f[..m])?;
        f[m] = self.distance(&w[..m], w[m], p2)?;
        Ok(())
    }
    fn jacobian(
        &mut self,
        w: &[f64],
        p2: f64,
        f: &mut [f64],
        ju: &mut [f64],
        jp: &mut [f64],
    ) -> Result<(), ContError> {
        let m = w.len() - 1;
        let (u, p1) = (&w[..m], w[m]);
        self.at_p2(p2);
        let (mut fu, mut fj, mut fp) = (vec![0.0; m], vec![0.0; m * m], vec![0.0; m]);
        self.orbit.jacobian(u, p1, &mut fu, &mut fj, &mut fp)?;
        // d(orbit equations)/d p2 by a central difference.
        let h = self.h;
        central_difference(p2, h, &mut jp[..m], |q2, out| {
            self.at_p2(q2);
            self.orbit.residual(u, p1, out)
        })?;
        self.at_p2(p2);
        let k = m + 1;
        for r in 0..m {
            f[r] = fu[r];
            for c in 0..m {
                ju[r * k + c] = fj[r * m + c];
            }
            ju[r * k + m] = fp[r];
        }
        // The distance row by central differences in u, p1 and p2.
        f[m] = self.distance(u, p1, p2)?;
        let mut v = w.to_vec();
        for c in 0..=m {
            let mut d = [0.0];
            central_difference(w[c], h, &mut d, |q, g| {
                v[c] = q;
                g[0] = self.distance(&v[..m], v[m], p2)?;
                Ok(())
            })?;
            v[c] = w[c];
            ju[m * k + c] = d[0];
        }
        central_difference(p2, h, &mut jp[m..=m], |q2, g| {
            g[0] = self.distance(u, p1, q2)?;
            Ok(())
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
    let mut pr = GrazingProblem {
        orbit: PeriodicProblem::new(map, plane, n_returns),
        field,
        surface,
        track: 0,
        h: 1e-6,
    };
    // The tracked extremum: the one nearest the level at the seed.
    let e = pr.extrema(u0, p1, p2)?;
    pr.track = (0..e.len())
        .min_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs()))
        .ok_or(ContError::Evaluation {
            p: p1,
            reason: "the orbit has no extremum on the surface's side".into(),
        })?;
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
    let embed =
        |palc: &Palc<GrazingProblem<F, S1, S2>>, w: &[f64]| palc.problem.orbit.embed(&w[..m]);
    let mut curve = GrazingCurve {
        points: vec![GrazingCurvePoint {
            p1: pt0.u[m],
            p2: pt0.p,
            x: embed(&palc, &pt0.u),
        }],
        end: End::Open,
    };
    curve.end = walk_curve(&mut palc, &mut curve.points, |palc, pt| {
        let q1 = in_box(pt.u[m], p1_range)?;
        Ok(GrazingCurvePoint {
            p1: q1,
            p2: pt.p,
            x: embed(palc, &pt.u),
        })
    });
    Ok(curve)
}
