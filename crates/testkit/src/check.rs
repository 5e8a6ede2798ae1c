//! Small helpers the tests' assertions share.

use std::any::Any;

/// The largest |a_i − b_i| over the pairs of `a` and `b` (0 where there are none).
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// What a panic caught by `catch_unwind` said: its payload's `String` or `&str` (empty for any
/// other payload). Pass the payload itself (`&*p`), not the box.
pub fn panic_message(p: &(dyn Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}
