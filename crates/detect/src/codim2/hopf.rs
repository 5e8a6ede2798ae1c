//! Hopf curves of an equilibrium that stays put in the parameter plane (the bogie's centred
//! equilibrium x = 0, an equilibrium for every parameter by the symmetry): the zero set of the
//! real part of the critical eigenvalue pair, g(p1, p2) = max Re lambda over the complex pairs
//! of the Jacobian at x_eq, followed by pseudo-arclength continuation in the plane (u = p2,
//! p = p1; dg by central differences).

use super::walk::walk_curve;
use crate::spectrum::{eigenvalues, hopf_test};
use huntmap_continuation::{
    central_difference, ContError, ContSettings, End, Linearization, Palc, Problem,
};
use huntmap_system::{mode_of, Lens, Linearize, Plane};
use serde::Serialize;

/// A point of a Hopf curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HopfCurvePoint {
    pub p1: f64,
    pub p2: f64,
    /// Angular frequency of the critical pair [rad/s].
    pub omega: f64,
}

/// A traced Hopf curve and why it ended.
#[derive(Clone, Debug, Serialize)]
pub struct HopfCurve {
    pub points: Vec<HopfCurvePoint>,
    pub end: End,
}

struct HopfProblem<F, L1, L2> {
    field: F,
    /// p1 and p2.
    lens: Plane<L1, L2>,
    x_eq: Vec<f64>,
    /// Relative steps of the central differences in p1 and p2.
    h: f64,
}

impl<F: Linearize, L1: Lens<F>, L2: Lens<F>> HopfProblem<F, L1, L2> {
    /// The critical pair's real part and frequency at (p1, p2).
    fn critical(&mut self, p1: f64, p2: f64) -> Result<(f64, f64), ContError> {
        self.lens.p2 = p2;
        self.lens
            .set(&mut self.field, p1)
            .map_err(|reason| ContError::Evaluation { p: p1, reason })?;
        let n = self.field.dim();
        let mut j = vec![0.0; n * n];
        self.field
            .jacobian(0.0, &self.x_eq, mode_of(&self.field, &self.x_eq), &mut j);
        let ev = eigenvalues(&j, n).ok_or(ContError::Evaluation {
            p: p1,
            reason: "eigenvalues failed".into(),
        })?;
        let g = hopf_test(&ev);
        if !g.is_finite() {
            return Err(ContError::Evaluation {
                p: p1,
                reason: "no complex eigenvalue pair: the Hopf curve ends".into(),
            });
        }
        let omega = ev
            .iter()
            .filter(|z| z.1 > 0.0 && (z.0 - g).abs() <= 1e-12 * (1.0 + g.abs()))
            .map(|z| z.1)
            .next()
            .unwrap_or(f64::NAN);
        Ok((g, omega))
    }
}

impl<F: Linearize, L1: Lens<F>, L2: Lens<F>> Problem for HopfProblem<F, L1, L2> {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
        f[0] = self.critical(p, u[0])?.0;
        Ok(())
    }
    fn jacobian(&mut self, u: &[f64], p: f64, out: &mut Linearization) -> Result<(), ContError> {
        out.f[0] = self.critical(p, u[0])?.0;
        let h = self.h;
        central_difference(u[0], h, &mut out.ju[..1], |q2, g| {
            g[0] = self.critical(p, q2)?.0;
            Ok(())
        })?;
        central_difference(p, h, &mut out.jp[..1], |q1, g| {
            g[0] = self.critical(q1, u[0])?.0;
            Ok(())
        })
    }
}

/// Traces the Hopf curve of the equilibrium `x_eq` through the seed (p1, p2 near the curve:
/// p2 is corrected at fixed p1) in the box p1 in [settings.p_min, settings.p_max], p2 in
/// `p2_range`, in `settings.direction` of p1. The lenses `(set1, set2)` set p1 and p2 (in that
/// order); `p2_scale` scales p2 in the arclength (p1 by `settings.p_scale`).
pub fn hopf_curve<F: Linearize, L1: Lens<F>, L2: Lens<F>>(
    field: F,
    (set1, set2): (L1, L2),
    x_eq: &[f64],
    (p1, p2): (f64, f64),
    p2_range: (f64, f64),
    p2_scale: f64,
    settings: ContSettings,
) -> Result<HopfCurve, ContError> {
    let problem = HopfProblem {
        field,
        lens: Plane {
            first: set1,
            second: set2,
            p2,
        },
        x_eq: x_eq.to_vec(),
        h: 1e-6,
    };
    let mut palc = Palc::new(problem, &[p2], p1, &[p2_scale], settings)?;
    let point = |palc: &mut Palc<HopfProblem<F, L1, L2>>, p1: f64, p2: f64| {
        palc.problem
            .critical(p1, p2)
            .map(|(_, omega)| HopfCurvePoint { p1, p2, omega })
    };
    let first = palc.current().clone();
    let mut curve = HopfCurve {
        points: vec![point(&mut palc, first.p, first.u[0])?],
        end: End::Open,
    };
    curve.end = walk_curve(&mut palc, &mut curve.points, |palc, pt| {
        let q2 = pt.u[0];
        if q2 < p2_range.0 || q2 > p2_range.1 {
            return Err(End::left_box("p2", q2));
        }
        point(palc, pt.p, q2).map_err(End::from)
    });
    Ok(curve)
}

#[cfg(test)]
mod tests {
    use super::*;
    use huntmap_testkit::Focus;

    #[test]
    fn hopf_curve_of_a_focus_is_the_parabola() {
        let set_b = |f: &mut Focus, b: f64| -> Result<(), String> {
            f.b = b;
            Ok(())
        };
        let set_a = |f: &mut Focus, a: f64| -> Result<(), String> {
            f.a = a;
            Ok(())
        };
        let s = ContSettings {
            ds0: 0.01,
            ds_max: 0.1,
            p_min: -1.5,
            p_max: 1.5,
            p_scale: 1.0,
            direction: 1.0,
            ..ContSettings::default()
        };
        // p1 = b, p2 = a; seed off the curve in a.
        let c = hopf_curve(
            Focus { a: 0.0, b: 0.0 },
            (set_b, set_a),
            &[0.0, 0.0],
            (-1.2, 1.0),
            (-1.0, 3.0),
            1.0,
            s,
        )
        .unwrap();
        assert!(c.points.len() > 10, "{c:?}");
        for q in &c.points {
            assert!((q.p2 - q.p1 * q.p1).abs() < 1e-8, "{q:?}");
            assert!((q.omega - 1.0).abs() < 1e-12);
        }
        // From b = -1.2 across b = 0 to the end of the box at b = 1.5.
        assert!((c.points[0].p1 + 1.2).abs() < 1e-12);
        let last = c.points.last().unwrap();
        assert!((last.p1 - 1.5).abs() < 1e-9, "{} at {last:?}", c.end);
    }
}
