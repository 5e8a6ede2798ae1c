//! Axis ranges: from an explicit range (sanitised) or the finite data plus a 5 % margin.

/// Largest magnitude allowed for an axis limit (keeps spans finite).
const MAX_ABS: f64 = 1e300;

pub(crate) fn finite(p: (f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Range for a single value `v`: `v ± 5% |v|`, or `±0.5` around 0.
fn degenerate(v: f64) -> (f64, f64) {
    let d = if v != 0.0 { v.abs() * 0.05 } else { 0.5 };
    (v - d, v + d)
}

/// Sanitises an explicit range (swapped, degenerate or huge limits).
fn sanitize(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = (lo.clamp(-MAX_ABS, MAX_ABS), hi.clamp(-MAX_ABS, MAX_ABS));
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if lo == hi {
        degenerate(lo)
    } else {
        (lo, hi)
    }
}

/// Axis range from an optional explicit range and the data values.
pub(crate) fn axis_range(
    explicit: Option<(f64, f64)>,
    data: impl Iterator<Item = f64>,
) -> (f64, f64) {
    if let Some((lo, hi)) = explicit {
        if lo.is_finite() && hi.is_finite() {
            return sanitize(lo, hi);
        }
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in data.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.clamp(-MAX_ABS, MAX_ABS), hi.clamp(-MAX_ABS, MAX_ABS));
    if lo == hi {
        return degenerate(lo);
    }
    let m = 0.05 * (hi - lo);
    (lo - m, hi + m)
}

pub(super) fn valid_range(r: Option<(f64, f64)>) -> Option<(f64, f64)> {
    r.filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| sanitize(a, b))
}

pub(super) fn within(v: f64, r: Option<(f64, f64)>) -> bool {
    r.is_none_or(|(lo, hi)| v >= lo && v <= hi)
}
