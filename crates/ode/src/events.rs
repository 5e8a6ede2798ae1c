//! Event location: the Poincaré sections `x[index]` = value watched during an integration, the
//! sign tests that detect their crossings (and the crossings of switching surfaces) at the
//! ends and three interior points of a step, the bracketing root finder (Illinois) that
//! locates a crossing on the dense output, and the queue through which the stepper reports
//! the events of one step in time order.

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

    /// The event function g(x) = `x[index]` − value.
    #[inline]
    pub fn g(&self, x: &[f64]) -> f64 {
        x[self.index] - self.value
    }
}

/// The fractions of a step at which signs are tested: its start, three interior points and
/// its end. A crossing in and back out of a surface within one step is caught when it spans
/// one of the interior points.
pub(crate) const GRID: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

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
