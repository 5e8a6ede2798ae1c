//! Small helpers the tests' assertions share.

use std::any::Any;

/// The largest |a_i − b_i| over the pairs of `a` and `b` (0 where there are none).
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// The [`max_abs_diff`] distance from `x` to the nearest of `points` (infinite for none): how
/// far a simulated section point is from a periodic orbit's points on the section.
pub fn distance_to_nearest(x: &[f64], points: &[&[f64]]) -> f64 {
    points
        .iter()
        .map(|p| max_abs_diff(x, p))
        .fold(f64::INFINITY, f64::min)
}

/// What a panic caught by `catch_unwind` said: its payload's `String` or `&str` (empty for any
/// other payload). Pass the payload itself (`&*p`), not the box.
pub fn panic_message(p: &(dyn Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::panic::{catch_unwind, panic_any};

    #[test]
    fn distances_are_the_largest_component_difference() {
        assert_eq!(max_abs_diff(&[1.0, 2.0], &[1.5, -1.0]), 3.0);
        assert_eq!(max_abs_diff(&[], &[]), 0.0);
        assert_eq!(
            distance_to_nearest(&[0.0, 1.0], &[&[2.0, 1.0], &[-0.5, 1.25]]),
            0.5
        );
    }

    #[test]
    fn panic_message_reads_string_and_str_payloads() {
        let p = catch_unwind(|| panic!("case {}", 7)).unwrap_err();
        assert_eq!(panic_message(&*p), "case 7");
        let p = catch_unwind(|| panic!("plain")).unwrap_err();
        assert_eq!(panic_message(&*p), "plain");
        let p = catch_unwind(|| panic_any(3_u8)).unwrap_err();
        assert_eq!(panic_message(&*p), "");
    }
}
