//! The fills of cells and swatches: plain, diagonal stripes of a coexistence set's members,
//! or hatched.

use plotters::prelude::*;

use crate::figure::chrome::rgb;
use crate::palette::{ClassFill, Rgb};
use crate::save::{de, Area};

/// `u = x + dir·y` (Sutherland–Hodgman against one line).
fn clip_half(poly: &[(f64, f64)], dir: f64, c: f64, keep_above: bool) -> Vec<(f64, f64)> {
    let side = |p: (f64, f64)| {
        let u = p.0 + dir * p.1 - c;
        if keep_above {
            u
        } else {
            -u
        }
    };
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            let t = sp / (sp - sq);
            out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
        }
    }
    out
}

/// The polygons of the diagonal bands `u0 + k·period <= u < u0 + k·period +
/// width` (`u = x + dir·y` in pixels, `u0 = phase`) inside the rectangle from
/// `a` to `b` (pixel edges); the bands line up across neighbouring rectangles.
fn bands(
    a: (i32, i32),
    b: (i32, i32),
    dir: i32,
    period: i32,
    width: i32,
    phase: i32,
) -> Vec<Vec<(i32, i32)>> {
    let rect = [
        (f64::from(a.0), f64::from(a.1)),
        (f64::from(b.0), f64::from(a.1)),
        (f64::from(b.0), f64::from(b.1)),
        (f64::from(a.0), f64::from(b.1)),
    ];
    let us = rect.map(|p| p.0 as i32 + dir * p.1 as i32);
    let (lo, hi) = (
        *us.iter().min().unwrap_or(&0),
        *us.iter().max().unwrap_or(&0),
    );
    let period = period.max(1);
    let mut out = Vec::new();
    let mut u = (lo - phase).div_euclid(period) * period + phase;
    while u < hi {
        let piece = clip_half(&rect, f64::from(dir), f64::from(u), true);
        let piece = clip_half(&piece, f64::from(dir), f64::from(u + width), false);
        if piece.len() >= 3 {
            let mut px: Vec<(i32, i32)> = piece
                .iter()
                .map(|p| (p.0.round() as i32, p.1.round() as i32))
                .collect();
            px.dedup();
            if px.len() >= 3 {
                out.push(px);
            }
        }
        u += period;
    }
    out
}

/// Sizes of the patterns drawn inside cells and swatches.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pattern {
    /// Width of one stripe of a coexistence set.
    pub(crate) stripe: i32,
    /// Spacing and width of hatch lines.
    pub(crate) hatch_gap: i32,
    pub(crate) hatch_w: i32,
}

/// Fills the rectangle `a`–`b` (pixel edges, `a` top left) with `color` and
/// the pattern of `fill`.
pub(crate) fn paint_fill<DB: DrawingBackend>(
    area: &Area<DB>,
    a: (i32, i32),
    b: (i32, i32),
    color: Rgb,
    fill: &ClassFill,
    pat: Pattern,
) -> Result<(), String> {
    if b.0 <= a.0 || b.1 <= a.1 {
        return Ok(());
    }
    let base = match fill {
        ClassFill::Stripes(c) if !c.is_empty() => c[0],
        _ => color,
    };
    area.draw(&Rectangle::new([a, b], rgb(base).filled()))
        .map_err(de)?;
    match fill {
        ClassFill::Solid => {}
        ClassFill::Stripes(colors) => {
            let k = colors.len() as i32;
            for (j, &c) in colors.iter().enumerate().skip(1) {
                let style = rgb(c).filled();
                for poly in bands(a, b, 1, k * pat.stripe, pat.stripe, j as i32 * pat.stripe) {
                    area.draw(&Polygon::new(poly, style)).map_err(de)?;
                }
            }
        }
        ClassFill::Hatch(c) => {
            let style = rgb(*c).filled();
            for poly in bands(a, b, -1, pat.hatch_gap, pat.hatch_w, 0) {
                area.draw(&Polygon::new(poly, style)).map_err(de)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_tile_a_rectangle() {
        // Two interleaved band sets cover each pixel of the rectangle about once.
        let (a, b) = ((3, 5), (40, 30));
        let area = |p: &Vec<(i32, i32)>| {
            let n = p.len();
            (0..n)
                .map(|i| {
                    let (x0, y0) = p[i];
                    let (x1, y1) = p[(i + 1) % n];
                    f64::from(x0 * y1 - x1 * y0)
                })
                .sum::<f64>()
                .abs()
                / 2.0
        };
        let even: f64 = bands(a, b, 1, 8, 4, 0).iter().map(area).sum();
        let odd: f64 = bands(a, b, 1, 8, 4, 4).iter().map(area).sum();
        let total = f64::from((b.0 - a.0) * (b.1 - a.1));
        assert!(
            (even + odd - total).abs() < 0.02 * total,
            "{even} + {odd} vs {total}"
        );
        assert!((even - odd).abs() < 0.1 * total);
        assert!(bands(a, b, -1, 7, 2, 0).len() > 5);
    }
}
