//! Location of a special point between two consecutive branch points: the test function
//! changes sign between them; the arclength step from the first point is bisected (Illinois
//! regula falsi on the test value), each trial point corrected onto the branch (Newton from
//! the interpolation between the bracket's ends), until the bracket is narrower than `tol` in
//! the parameter (and in the arclength, scaled like p).

use huntmap_continuation::{ContError, Palc, Point, Problem};

/// A test function evaluated at a converged point.
pub type TestFn<'a, P> = dyn FnMut(&mut P, &Point) -> Result<f64, ContError> + 'a;

/// Locates the zero of `test` between `from` (value `t_from`) and `to`, the point reached from
/// it by a step of `to.ds` (value `t_to`, of the other sign). Returns the point and the bracket
/// width in p. The points tried are corrected without their tangent unless `needs_tangent`
/// (a test that reads it, such as a fold's), which saves a Jacobian per trial.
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
    let ds = to.ds;
    let (mut a, mut b) = (0.0_f64, ds);
    let (mut fa, mut fb) = (t_from, t_to);
    let mut pa = from.p;
    let mut best = to.clone();
    let mut pb = best.p;
    // The branch points at the bracket's ends (arclengths a and b from `from`).
    let (mut at_a, mut at_b) = (from.clone(), to.clone());
    let mut side = 0i8;
    // The bracket must be narrow in the arclength too, not only in p: near a fold p hardly
    // changes along the branch while the orbit (and a grazing distance) still does.
    let s_tol = tol / palc.settings().p_scale;
    for _ in 0..60 {
        if (pb - pa).abs() <= tol && (b - a).abs() <= s_tol {
            break;
        }
        // Illinois: a secant step on the test value, halving a stale end's weight.
        let mut s = if fa.is_finite() && fb.is_finite() && fa != fb {
            b - fb * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        if !(s > a.min(b) && s < a.max(b)) {
            s = 0.5 * (a + b);
        }
        let pt = palc.correct_between(from, s, (&at_a, a), (&at_b, b), needs_tangent)?;
        let fs = test(&mut palc.problem, &pt)?;
        if fs == 0.0 {
            return Ok((pt, 0.0));
        }
        if fs.signum() == fb.signum() {
            b = s;
            fb = fs;
            pb = pt.p;
            at_b = pt.clone();
            best = pt;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = s;
            fa = fs;
            pa = pt.p;
            at_a = pt.clone();
            best = pt;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    Ok((best, (pb - pa).abs()))
}
