//! What the curves of the codim2 parts share: the walk along a curve and the box test. A
//! leaf: the parts import it, it imports none of them.

use huntmap_continuation::{End, Palc, Problem, Step};

/// Steps `palc` until its branch ends, appending `make(palc, point)` for each point; returns
/// why it ended (the step's end, a failure, or `make`'s refusal, e.g. leaving the box).
pub(super) fn walk_curve<P: Problem, T>(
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
pub(super) fn in_box(p1: f64, (lo, hi): (f64, f64)) -> Result<f64, End> {
    if p1 < lo || p1 > hi {
        Err(End::left_box("p1", p1))
    } else {
        Ok(p1)
    }
}
