//! Contour levels and the texts of values: the nice steps (1, 2, 2.5, 5 × 10^k), the levels
//! inside a colour range, and the labels of levels and single values.

use crate::figure::chrome::strip_minus_zero;

/// The nice step (1, 2, 2.5 or 5 × 10^k) closest above `|hi - lo| /
/// target_levels`: the smallest such step with at most `target_levels`
/// steps across the span (so between `target_levels / 2` and
/// `target_levels`). `0` when the span is zero or not finite.
pub fn nice_step(lo: f64, hi: f64, target_levels: usize) -> f64 {
    let span = (hi - lo).abs();
    if !span.is_finite() || span == 0.0 {
        return 0.0;
    }
    let raw = span / target_levels.max(1) as f64;
    let k = raw.log10().floor() as i32;
    for kk in [k - 1, k, k + 1] {
        for m in [1.0, 2.0, 2.5, 5.0] {
            let s = step_of(m, kk);
            if s >= raw * (1.0 - 1e-9) {
                return s;
            }
        }
    }
    step_of(1.0, k + 2)
}

/// `m × 10^k`, correctly rounded for the usual decimal steps.
fn step_of(m: f64, k: i32) -> f64 {
    if k >= 0 {
        m * 10f64.powi(k)
    } else {
        m / 10f64.powi(-k)
    }
}

/// The multiples of `step` strictly inside `(lo, hi)` (those within
/// `1e-9 · step` of an end left out).
pub(super) fn levels_inside(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let eps = 1e-9 * step;
    let (k0, k1) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (k0..=k1)
        .map(|k| k as f64 * step)
        .filter(|&v| v > lo + eps && v < hi - eps)
        .collect()
}

/// The levels and step of the coarsest nice step giving 5 to 10 levels
/// inside `(lo, hi)`; [`nice_step`] for 10 levels when none does.
pub(super) fn auto_levels(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    let k0 = (hi - lo).log10().floor() as i32;
    for k in (k0 - 2..=k0).rev() {
        for m in [5.0, 2.5, 2.0, 1.0] {
            let s = step_of(m, k);
            let l = levels_inside(lo, hi, s);
            if (5..=10).contains(&l.len()) {
                return (l, s);
            }
        }
    }
    let s = nice_step(lo, hi, 10);
    (levels_inside(lo, hi, s), s)
}

/// Text of a contour level `v` for contours every `step`: just enough
/// decimals for the step, scientific notation for very large or small
/// magnitudes.
pub(super) fn level_label(v: f64, step: f64) -> String {
    if v == 0.0 || !step.is_finite() || step <= 0.0 {
        return value_label(v);
    }
    // Decimals that `u` needs, if at most 6.
    let decimals = |u: f64| {
        (0..=6).find(|&d| {
            let u = u * 10f64.powi(d);
            (u - u.round()).abs() < 1e-9 * u.max(1.0)
        })
    };
    let mag = v.abs().max(step);
    let s = if !(1e-3..1e5).contains(&mag) {
        let (ev, es) = (mag.log10().floor() as i32, step.log10().floor() as i32);
        let m = decimals(step / 10f64.powi(es)).unwrap_or(2);
        let digits = (ev - es + m).clamp(0, 6) as usize;
        format!("{v:.digits$e}")
    } else {
        let d = decimals(step).unwrap_or(((-step.log10()).ceil() as i32 + 1).clamp(0, 6)) as usize;
        format!("{v:.d$}")
    };
    strip_minus_zero(s)
}

/// Text of a single value (a constant map's): up to 4 significant decimals.
pub(super) fn value_label(v: f64) -> String {
    let a = v.abs();
    let s = if v == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let d = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    strip_minus_zero(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.0, 10.0, 5), 2.0);
        assert_eq!(nice_step(0.0, 1.0, 10), 0.1);
        assert_eq!(nice_step(0.0, 1.0, 4), 0.25);
        assert_eq!(nice_step(0.0, 7.3, 5), 2.0);
        assert_eq!(nice_step(52.0, 61.0, 10), 1.0);
        assert_eq!(nice_step(0.0, 3.3, 10), 0.5);
        assert_eq!(nice_step(0.0, 2.2, 10), 0.25);
        assert_eq!(nice_step(0.0, 4.5e-4, 9), 5e-5);
        assert_eq!(nice_step(0.0, 3.0e6, 6), 5e5);
        assert_eq!(nice_step(10.0, 0.0, 5), 2.0);
        assert_eq!(nice_step(-1.0, 1.0, 0), 2.0);
        assert_eq!(nice_step(1.0, 1.0, 5), 0.0);
        assert_eq!(nice_step(0.0, f64::INFINITY, 5), 0.0);
    }

    #[test]
    fn labels() {
        assert_eq!(level_label(0.25, 0.25), "0.25");
        assert_eq!(level_label(0.1 * 3.0, 0.1), "0.3");
        assert_eq!(level_label(60.0, 2.0), "60");
        assert_eq!(level_label(62.5, 2.5), "62.5");
        assert_eq!(level_label(-0.0, 0.5), "0");
        assert_eq!(level_label(2.5e5, 5e4), "2.5e5");
        assert_eq!(level_label(3e-4, 1e-4), "3e-4");
        assert_eq!(level_label(1.0 / 3.0 * 2.0, 1.0 / 3.0), "0.67");
        assert_eq!(value_label(57.3), "57.3");
        assert_eq!(value_label(0.001234), "0.001234");
        assert_eq!(value_label(-2.0), "-2");
    }
}
