//! Two-parameter curves of special points, by pseudo-arclength continuation in the plane,
//! one kind of curve per file (the layout of BifurcationKit's codim2 folder):
//!
//! * [`hopf`] — Hopf curves of an equilibrium that stays put in the parameter plane: the zero
//!   set of the real part of the critical eigenvalue pair;
//! * [`grazing`] — grazing curves of periodic orbits: the closed orbit and a local extremum of
//!   a switching coordinate at its level;
//! * [`minaug`] — curves of singular fixed points of a map (folds, period doublings,
//!   pitchforks, Neimark-Sacker points): minimally augmented systems, the fixed-point
//!   equations plus one bordered test function of a [`Singularity`]'s test matrix (F_u + sigma
//!   I for a real multiplier 1 - sigma, the bialternate product DM ⊙ DM - I for a pair with
//!   product 1).
//!
//! This file holds what they share: the walk along a curve and the box test.

pub mod grazing;
pub mod hopf;
pub mod minaug;

pub use grazing::{grazing_curve, GrazingCurve, GrazingCurvePoint};
pub use hopf::{hopf_curve, HopfCurve, HopfCurvePoint};
pub use minaug::{
    singular_curve, singular_curve_of, SingularCurve, SingularCurvePoint, Singularity,
};

use huntmap_continuation::{End, Palc, Problem, Step};

/// Steps `palc` until its branch ends, appending `make(palc, point)` for each point; returns
/// why it ended (the step's end, a failure, or `make`'s refusal, e.g. leaving the box).
fn walk_curve<P: Problem, T>(
    palc: &mut Palc<P>,
    points: &mut Vec<T>,
    mut make: impl FnMut(&mut Palc<P>, &huntmap_continuation::Point) -> Result<T, End>,
) -> End {
    loop {
        match palc.step() {
            Ok(Step::Point(pt)) => match make(palc, &pt) {
                Ok(q) => points.push(q),
                Err(why) => return why,
            },
            Ok(Step::Done(r)) => return r.into(),
            Err(e) => return e.into(),
        }
    }
}

/// p1 if it lies in the box, else why the curve ends.
fn in_box(p1: f64, (lo, hi): (f64, f64)) -> Result<f64, End> {
    if p1 < lo || p1 > hi {
        Err(End::left_box("p1", p1))
    } else {
        Ok(p1)
    }
}
