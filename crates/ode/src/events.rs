//! Event location: the Poincaré sections `x[index]` = value watched during an integration, the
//! sign tests that detect their crossings (and the crossings of switching surfaces) at the
//! ends and three interior points of a step, the bracketing root finder (Illinois) that
//! locates a crossing on the dense output, the bracketed minimiser (Brent) that looks for a
//! grazing excursion across a switching surface between the sample points, and the queue
//! through which the stepper reports the events of one step in time order.

/// Which crossings of a section are reported. "Rising" means the section function
/// g = `x[index]` − value goes from negative to positive along the direction of integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g from negative to non-negative.
    Rising,
    /// g from positive to non-positive.
    Falling,
    /// Both.
    Both,
}

impl Direction {
    /// Whether a crossing with the given orientation is reported.
    pub fn accepts(self, rising: bool) -> bool {
        match self {
            Direction::Rising => rising,
            Direction::Falling => !rising,
            Direction::Both => true,
        }
    }
}

/// A Poincaré section: the coordinate plane `x[index]` = value, i.e. the zero set of the event
/// function g(x) = `x[index]` − value.
///
/// A `terminal` section stops the integration on itself: the step that crosses it is cut
/// there (redone with the shortened step size, refined to `event_tol` in t), so that after the
/// `Event` is returned the stepper's state *is* the event state. This is what shooting to a
/// Poincaré section needs. Non-terminal sections are only reported, located on the dense
/// output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// State component whose value defines the plane.
    pub index: usize,
    /// The plane's coordinate.
    pub value: f64,
    /// Which crossings count.
    pub direction: Direction,
    /// Stop the step on the section (see the type's docs).
    pub terminal: bool,
}

impl Section {
    /// A non-terminal section `x[index]` = value.
    pub fn new(index: usize, value: f64, direction: Direction) -> Self {
        Section {
            index,
            value,
            direction,
            terminal: false,
        }
    }

    /// A terminal section `x[index]` = value: the integration stops on it.
    pub fn terminal(index: usize, value: f64, direction: Direction) -> Self {
        Section {
            terminal: true,
            ..Section::new(index, value, direction)
        }
    }

    /// Checks that the section fits a field of dimension n: its index below n, its value
    /// finite.
    pub fn check(&self, n: usize) -> Result<(), crate::OdeError> {
        if self.index >= n {
            return Err(crate::InvalidSetting::new(
                "section.index",
                self.index as f64,
                "must be below the field's dimension",
            )
            .into());
        }
        if !self.value.is_finite() {
            return Err(
                crate::InvalidSetting::new("section.value", self.value, "must be finite").into(),
            );
        }
        Ok(())
    }

    /// The event function g(x) = `x[index]` − value.
    #[inline]
    pub fn g(&self, x: &[f64]) -> f64 {
        x[self.index] - self.value
    }
}

/// The fractions of a step at which signs are tested: its start, three interior points and
/// its end. A crossing of a section in and back out within one step is caught when it spans
/// one of the interior points; for switching surfaces the stepper also minimises the sampled
/// function between the samples where it comes close to zero (see [`brent_min`]).
pub(crate) const GRID: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// A sampled local minimum of s·g (s·g > 0: the side the mode says) is searched for a hidden
/// crossing when it lies within this fraction of the range of s·g over the step's samples...
pub(crate) const GRAZE_REL: f64 = 0.1;

/// ... (or below `atol`); the search stops after this many evaluations.
const BRENT_MAX_EVAL: usize = 64;

/// The orientation of a sign change of g between two samples, if any: rising when g goes from
/// negative to non-negative, falling when from positive to non-positive. A zero at the left
/// sample is no crossing (it was reported with the previous interval).
#[inline]
pub(crate) fn crossing(g_left: f64, g_right: f64) -> Option<bool> {
    if g_left < 0.0 && g_right >= 0.0 {
        Some(true)
    } else if g_left > 0.0 && g_right <= 0.0 {
        Some(false)
    } else {
        None
    }
}

/// Illinois (modified regula falsi) on [a, b] where g(a) = `ga` and g(b) = `gb` have opposite
/// signs (or one is zero). Returns a point within `tol` of a root. Each new point is kept at
/// least tol/4 from the bracket ends, so the bracket collapses in a few iterations once the
/// secant is accurate; bisection takes over when the secant leaves the bracket.
pub(crate) fn illinois(
    mut g: impl FnMut(f64) -> f64,
    mut a: f64,
    mut ga: f64,
    mut b: f64,
    mut gb: f64,
    tol: f64,
) -> f64 {
    if ga == 0.0 {
        return a;
    }
    if gb == 0.0 {
        return b;
    }
    // Which end was kept last time: +1 = b kept, -1 = a kept.
    let mut kept = 0i8;
    for _ in 0..200 {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if hi - lo <= tol {
            break;
        }
        let mut c = b - gb * (b - a) / (gb - ga);
        if !(c > lo && c < hi) {
            c = 0.5 * (a + b);
        }
        let margin = 0.25 * tol;
        c = c.clamp(lo + margin, hi - margin);
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if (gc > 0.0) == (gb > 0.0) {
            // c replaces b; a is kept.
            b = c;
            gb = gc;
            if kept == -1 {
                ga *= 0.5;
            }
            kept = -1;
        } else {
            a = c;
            ga = gc;
            if kept == 1 {
                gb *= 0.5;
            }
            kept = 1;
        }
    }
    0.5 * (a + b)
}

/// Brent's minimiser (golden section with parabolic steps) of g on `[lo.0, hi.0]`, started
/// from the interior point `mid.0`; each argument pairs a point with its value of g. Stops as
/// soon as a value below `below` is found (returning that point), when the minimiser is
/// pinned to about `tol` (plus 1e-9 relative), or after a few dozen evaluations. Returns the
/// lowest point seen and its value.
///
/// The endpoints seed the parabolic model, so that a quadratic dip is located by the first
/// evaluation.
pub(crate) fn brent_min(
    mut g: impl FnMut(f64) -> f64,
    lo: (f64, f64),
    mid: (f64, f64),
    hi: (f64, f64),
    tol: f64,
    below: f64,
) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (lo.0, hi.0);
    let (mut x, mut fx) = mid;
    // w: the second-best point, v: the previous w.
    let ((mut w, mut fw), (mut v, mut fv)) = if lo.1 <= hi.1 { (lo, hi) } else { (hi, lo) };
    // The step before last: a full bracket allows a parabolic first step.
    let mut e = b - a;
    let mut d = 0.0f64;
    for _ in 0..BRENT_MAX_EVAL {
        if fx < below {
            break;
        }
        let xm = 0.5 * (a + b);
        let tol1 = 1e-9 * x.abs() + tol;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // The parabola through (x, w, v).
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                golden = false;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = g(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

/// What a queued report is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PendingKind {
    /// A section crossing; `at_state`: the event state is the stepper's state (terminal
    /// section), otherwise it is interpolated on the dense output.
    Event {
        section: usize,
        rising: bool,
        at_state: bool,
    },
    /// A switching-surface crossing; the stepper's state is on the surface.
    Switch { index: usize, rising: bool },
    /// t reached t_end.
    Done,
}

/// A report waiting to be returned by `step()`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pending {
    pub t: f64,
    pub kind: PendingKind,
}

/// A queue of reports ordered by time along the direction of integration; the storage is
/// reserved up front so that pushing within the capacity never allocates.
#[derive(Debug, Clone, Default)]
pub(crate) struct Queue {
    items: Vec<Pending>,
    head: usize,
}

impl Queue {
    /// An empty queue able to hold `cap` reports without allocating.
    pub fn with_capacity(cap: usize) -> Self {
        Queue {
            items: Vec::with_capacity(cap),
            head: 0,
        }
    }

    /// Makes room for `cap` reports (allocates only when growing).
    pub fn reserve_total(&mut self, cap: usize) {
        self.clear();
        if self.items.capacity() < cap {
            self.items.reserve_exact(cap);
        }
    }

    pub fn clear(&mut self) {
        self.items.clear();
        self.head = 0;
    }

    pub fn is_empty(&self) -> bool {
        self.head >= self.items.len()
    }

    /// Inserts keeping the order by `dir * t`; reports at equal times keep their push order.
    pub fn push(&mut self, p: Pending, dir: f64) {
        let key = dir * p.t;
        let mut pos = self.items.len();
        while pos > self.head && dir * self.items[pos - 1].t > key {
            pos -= 1;
        }
        self.items.insert(pos, p);
    }

    /// Drops queued `Done` reports (t_end moved).
    pub fn remove_done(&mut self) {
        let head = self.head;
        let mut i = head;
        while i < self.items.len() {
            if self.items[i].kind == PendingKind::Done {
                self.items.remove(i);
            } else {
                i += 1;
            }
        }
        if self.is_empty() {
            self.clear();
        }
    }

    pub fn pop(&mut self) -> Option<Pending> {
        if self.is_empty() {
            self.clear();
            return None;
        }
        let p = self.items[self.head];
        self.head += 1;
        if self.is_empty() {
            self.clear();
        }
        Some(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_roots_to_tolerance() {
        let tol = 1e-13;
        // A smooth root, a root near the bracket end, a flat (cubic) root.
        type Case = (fn(f64) -> f64, f64);
        let cases: [Case; 3] = [
            (|x| x.cos() - 0.5, std::f64::consts::FRAC_PI_3),
            (|x| x - 0.999_999_999, 0.999_999_999),
            (|x| (x - 0.3).powi(3), 0.3),
        ];
        for (f, root) in cases {
            let mut evals = 0;
            let r = illinois(
                |x| {
                    evals += 1;
                    f(x)
                },
                0.0,
                f(0.0),
                1.1,
                f(1.1),
                tol,
            );
            assert!((r - root).abs() <= tol, "{r} vs {root}");
            assert!(evals < 100, "{evals} evaluations");
        }
    }

    #[test]
    fn brent_finds_minima_and_stops_below() {
        let tol = 1e-12;
        // A quadratic: pinned by the first parabolic step.
        let q = |x: f64| 0.4 * (x - 0.37).powi(2) + 1e-9;
        let mut evals = 0;
        let (x, fx) = brent_min(
            |x| {
                evals += 1;
                q(x)
            },
            (0.0, q(0.0)),
            (0.25, q(0.25)),
            (0.5, q(0.5)),
            tol,
            0.0,
        );
        assert!(
            (x - 0.37).abs() < 1e-8 && (fx - 1e-9).abs() < 1e-18,
            "{x} {fx}"
        );
        assert!(evals < 20, "{evals} evaluations");
        // Not quadratic, minimum near an end.
        let f = |x: f64| (3.0 * x).cos() + 0.1 * x;
        let xmin = (std::f64::consts::PI - (0.1f64 / 3.0).asin()) / 3.0;
        let (x, _) = brent_min(f, (0.5, f(0.5)), (1.2, f(1.2)), (1.3, f(1.3)), tol, -10.0);
        assert!((x - xmin).abs() < 1e-8, "{x} vs {xmin}");
        // Early stop on the first value below the threshold.
        let q = |x: f64| 0.4 * (x - 0.37).powi(2) - 1e-9;
        let (x, fx) = brent_min(q, (0.0, q(0.0)), (0.25, q(0.25)), (0.5, q(0.5)), tol, 0.0);
        assert!(fx < 0.0 && (x - 0.37).abs() < 5e-5, "{x} {fx}");
    }

    #[test]
    fn crossing_orientation() {
        assert_eq!(crossing(-1.0, 1.0), Some(true));
        assert_eq!(crossing(-1.0, 0.0), Some(true));
        assert_eq!(crossing(0.0, 1.0), None);
        assert_eq!(crossing(1.0, -1.0), Some(false));
        assert_eq!(crossing(1.0, 2.0), None);
    }

    #[test]
    fn queue_orders_by_time() {
        let mut q = Queue::with_capacity(4);
        let ev = |t| Pending {
            t,
            kind: PendingKind::Done,
        };
        q.push(ev(3.0), 1.0);
        q.push(ev(1.0), 1.0);
        q.push(ev(2.0), 1.0);
        let ts: Vec<f64> = std::iter::from_fn(|| q.pop()).map(|p| p.t).collect();
        assert_eq!(ts, [1.0, 2.0, 3.0]);
        q.push(ev(-1.0), -1.0);
        q.push(ev(-3.0), -1.0);
        assert_eq!(q.pop().unwrap().t, -1.0);
        assert_eq!(q.pop().unwrap().t, -3.0);
        assert!(q.pop().is_none());
    }
}
