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
    // No trial nearer the best point than NUDGE of the tolerance: a trial next to the root is
    // followed by one just past it, which closes the bracket to a fraction of the tolerance (a
    // point located to 1e-6 lies within about 1e-8 of the zero).
    let step_tol = NUDGE * s_tol;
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
    use huntmap_continuation::{ContSettings, Equilibrium, Step};
    use huntmap_testkit::SaddleNode;

    type Branch = Palc<Equilibrium<SaddleNode, fn(&mut SaddleNode, f64) -> Result<(), String>>>;

    /// The upper branch x = sqrt(mu) of the fold normal form from x = x0, one step of `ds` in
    /// the direction of decreasing mu: (branch, the step's two ends).
    fn one_step(x0: f64, ds: f64) -> (Branch, Point, Point) {
        let set: fn(&mut SaddleNode, f64) -> Result<(), String> = |f, mu| {
            f.mu = mu;
            Ok(())
        };
        let s = ContSettings {
            ds0: ds,
            ds_max: ds,
            direction: -1.0,
            ..ContSettings::default()
        };
        let problem = Equilibrium::new(SaddleNode { mu: x0 * x0 }, set);
        let mut palc = Palc::new(problem, &[x0], x0 * x0, &[], s).unwrap();
        let from = palc.current().clone();
        let Step::Point(to) = palc.step().unwrap() else {
            panic!("no step")
        };
        (palc, from, to)
    }

    /// Locates the zero of `test` in the step of [`one_step`] to tolerance 1e-6: (point,
    /// bracket width, trials).
    fn located(
        x0: f64,
        ds: f64,
        test: fn(&Point) -> f64,
        needs_tangent: bool,
    ) -> (Point, f64, usize) {
        let (mut palc, from, to) = one_step(x0, ds);
        let (t_from, t_to) = (test(&from), test(&to));
        assert!(t_from * t_to < 0.0, "no sign change: {t_from} {t_to}");
        let mut trials = 0;
        let mut f = |_: &mut _, pt: &Point| {
            trials += 1;
            Ok(test(pt))
        };
        let (at, width) = locate(
            &mut palc,
            &from,
            &to,
            t_from,
            t_to,
            &mut f,
            1e-6,
            needs_tangent,
        )
        .unwrap();
        (at, width, trials)
    }

    /// x = 0.5 (mu = 0.25) on the branch, curved along the step: located well inside the
    /// tolerance, in a quarter of the trials bisection needs (4 measured).
    #[test]
    fn locates_a_smooth_zero_within_a_fraction_of_the_tolerance_in_few_trials() {
        let (at, width, trials) = located(0.7, 0.4, |pt| pt.u[0] - 0.5, false);
        assert!(width <= 1e-6, "{width}");
        assert!((at.p - 0.25).abs() < 1e-8, "{}", at.p);
        assert!((at.u[0] - 0.5).abs() < 1e-8, "{}", at.u[0]);
        // Bisection from a bracket of about 0.3 in mu to 1e-6 takes 19 halvings.
        assert!(trials <= 5, "{trials} trials");
    }

    /// The fold mu = 0 (the tangent's mu component changes sign), located on the tangents
    /// of the trial points.
    #[test]
    fn locates_the_fold_of_the_normal_form() {
        let (at, width, trials) = located(0.2, 0.4, |pt| pt.tangent[1], true);
        assert!(width <= 1e-6, "{width}");
        assert!(
            at.p.abs() < 1e-8 && at.u[0].abs() < 1e-4,
            "{} {}",
            at.p,
            at.u[0]
        );
        assert!(trials <= 6, "{trials} trials (5 measured)");
    }

    /// A test with a jump (a sign function, as a multiplier jumping across the circle at a
    /// grazing): still bracketed to the tolerance, by bisection steps, within the trial bound.
    #[test]
    fn brackets_a_jump_to_the_tolerance() {
        let (at, width, trials) = located(0.7, 0.4, |pt| (pt.u[0] - 0.55).signum(), false);
        assert!(width <= 1e-6, "{width}");
        assert!((at.u[0] - 0.55).abs() <= 2e-6, "{}", at.u[0]);
        // Bisection's 25 halvings at the most (24 measured), well inside the bound.
        assert!(trials <= 25, "{trials}");
    }
}
