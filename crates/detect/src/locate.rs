//! Location of a special point between two consecutive branch points: the test function
//! changes sign between them; the arclength step from the first point is searched by Brent's
//! method on the test value (inverse quadratic or secant interpolation, bisection where they
//! would not shrink the bracket fast enough, and no trial closer than the tolerance to the
//! best point), each trial point corrected onto the branch (Newton from the interpolation
//! between the bracket's ends), until the bracket is narrower than `tol` in the parameter (and
//! in the arclength, scaled like p).

use huntmap_continuation::{ContError, Palc, Point, Problem};

/// A test function evaluated at a converged point.
pub type TestFn<'a, P> = dyn FnMut(&mut P, &Point) -> Result<f64, ContError> + 'a;

/// Trials of one location at the most (Brent's method needs about 10 where bisection alone
/// would need 30 to narrow a step of 0.03 to 1e-8).
const MAX_TRIALS: usize = 60;

/// Locates the zero of `test` between `from` (value `t_from`) and `to`, the point reached from
/// it by a step of `to.ds` (value `t_to`, of the other sign). Returns the bracket's end with
/// the smaller test value and the bracket's width in p. The points tried are corrected
/// without their tangent unless `needs_tangent` (a test that reads it, such as a fold's),
/// which saves a Jacobian per trial.
#[allow(clippy::too_many_arguments)]
pub fn locate<P: Problem>(
    palc: &mut Palc<P>,
    from: &Point,
    to: &Point,
    t_from: f64,
    t_to: f64,
    test: &mut TestFn<'_, P>,
    tol: f64,
    needs_tangent: bool,
) -> Result<(Point, f64), ContError> {
    // The bracket must be narrow in the arclength too, not only in p: near a fold p hardly
    // changes along the branch while the orbit (and a grazing distance) still does.
    let s_tol = tol / palc.settings().p_scale;
    // Brent's notation: b the best end (smallest |test|), c the other end of the bracket
    // [b, c], a the previous b; each with its arclength from `from`, test value and point.
    let mut b = End::new(to.ds, t_to, to.clone());
    let mut a = End::new(0.0, t_from, from.clone());
    let mut c = a.clone();
    let (mut d, mut e) = (b.s - a.s, b.s - a.s);
    for _ in 0..MAX_TRIALS {
        if b.f.signum() == c.f.signum() {
            c = a.clone();
            d = b.s - a.s;
            e = d;
        }
        if c.f.abs() < b.f.abs() {
            a = b.clone();
            std::mem::swap(&mut b, &mut c);
            c = a.clone();
        }
        let m = 0.5 * (c.s - b.s);
        // No trial nearer the best point than NUDGE of the tolerance: a trial next to the root
        // is followed by one just past it, which closes the bracket to a fraction of the
        // tolerance (a point located to 1e-6 lies within about 1e-8 of the zero).
        let step_tol = NUDGE * s_tol;
        if b.f == 0.0 || (m.abs() <= step_tol && (b.pt.p - c.pt.p).abs() <= tol) {
            break;
        }
        // An interpolation step where the previous steps shrank the bracket well enough and
        // it lands well inside the bracket; else bisection.
        if e.abs() >= step_tol && a.f.abs() > b.f.abs() && b.f.is_finite() && a.f.is_finite() {
            let r3 = b.f / a.f;
            let (mut p, mut q) = if a.s == c.s {
                // Secant.
                (2.0 * m * r3, 1.0 - r3)
            } else {
                // Inverse quadratic interpolation.
                let (q0, r) = (a.f / c.f, b.f / c.f);
                (
                    r3 * (2.0 * m * q0 * (q0 - r) - (b.s - a.s) * (r - 1.0)),
                    (q0 - 1.0) * (r - 1.0) * (r3 - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * m * q - (step_tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        let s = if d.abs() > step_tol {
            b.s + d
        } else {
            b.s + step_tol.min(m.abs()).copysign(m)
        };
        let (lo, hi) = if b.s < c.s { (&b, &c) } else { (&c, &b) };
        let pt = palc.correct_between(from, s, (&lo.pt, lo.s), (&hi.pt, hi.s), needs_tangent)?;
        let fs = test(&mut palc.problem, &pt)?;
        if !fs.is_finite() {
            return Err(ContError::Evaluation {
                p: pt.p,
                reason: format!("the test function is {fs} at the trial point"),
            });
        }
        a = std::mem::replace(&mut b, End::new(s, fs, pt));
    }
    let width = (b.pt.p - c.pt.p).abs();
    Ok((b.pt, width))
}

/// The least distance of a trial from the best point, relative to the tolerance in the
/// arclength (Brent's method takes half; 1/50 costs about one trial more per location at the
/// criterion bogie, and gives brackets 25 times narrower).
const NUDGE: f64 = 0.02;

/// An end of the bracket: arclength from the step's start, test value, point.
#[derive(Clone)]
struct End {
    s: f64,
    f: f64,
    pt: Point,
}

impl End {
    fn new(s: f64, f: f64, pt: Point) -> Self {
        End { s, f, pt }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use huntmap_continuation::{ContSettings, Linearization, Step};

    /// F(u, p) = u - sin(p): the branch u = sin p.
    struct Sine;
    impl Problem for Sine {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
            f[0] = u[0] - p.sin();
            Ok(())
        }
        fn jacobian(
            &mut self,
            u: &[f64],
            p: f64,
            out: &mut Linearization,
        ) -> Result<(), ContError> {
            self.residual(u, p, &mut out.f)?;
            out.ju[0] = 1.0;
            out.jp[0] = -p.cos();
            Ok(())
        }
    }

    /// One step of 0.3 along u = sin p from p = 0.4; the zero of `test` is located in it with
    /// tolerance `tol`: (point, bracket width, trials).
    fn locate_on_sine(test: fn(&Point) -> f64, tol: f64) -> (Point, f64, usize, (f64, f64)) {
        let s = ContSettings {
            ds0: 0.3,
            ds_max: 0.3,
            ..ContSettings::default()
        };
        let mut palc = Palc::new(Sine, &[0.4_f64.sin()], 0.4, &[], s).unwrap();
        let from = palc.current().clone();
        let Step::Point(to) = palc.step().unwrap() else {
            panic!("no step")
        };
        let mut trials = 0;
        let mut f = |_: &mut Sine, pt: &Point| {
            trials += 1;
            Ok(test(pt))
        };
        let (at, width) = locate(
            &mut palc,
            &from,
            &to,
            test(&from),
            test(&to),
            &mut f,
            tol,
            false,
        )
        .unwrap();
        (at, width, trials, (from.p, to.p))
    }

    /// The zero of u - 0.5 on u = sin p (p = pi/6), curved along the step: located well
    /// inside the tolerance, in a quarter of the trials bisection needs (4 measured).
    #[test]
    fn locates_a_smooth_zero_within_a_fraction_of_the_tolerance_in_few_trials() {
        let root = std::f64::consts::FRAC_PI_6;
        let (at, width, trials, (p0, p1)) = locate_on_sine(|pt| pt.u[0] - 0.5, 1e-6);
        assert!(p0 < root && root < p1, "bracket {p0} .. {p1}");
        assert!(width <= 1e-6, "{width}");
        assert!((at.p - root).abs() < 1e-8, "{} vs {root}", at.p);
        assert!((at.u[0] - 0.5).abs() < 1e-8);
        // Bisection from a bracket of about 0.3 in p to 1e-6 takes 19 halvings.
        assert!(trials <= 5, "{trials} trials");
    }

    /// A test with a jump (a sign function, as a multiplier jumping across the circle at a
    /// grazing): still bracketed to the tolerance, by bisection steps, within the trial bound.
    #[test]
    fn brackets_a_jump_to_the_tolerance() {
        let (at, width, trials, _) = locate_on_sine(|pt| (pt.p - 0.55).signum(), 1e-6);
        assert!(width <= 1e-6, "{width}");
        assert!((at.p - 0.55).abs() <= 1e-6, "{}", at.p);
        assert!(trials < MAX_TRIALS, "{trials}");
    }
}
