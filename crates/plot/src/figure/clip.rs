//! Clipping polylines to the plot's box and mapping them to pixels.

use plotters::prelude::*;

use super::chrome::Chart;
use super::range::finite;

pub(super) type Pt = (f64, f64);

/// Liang–Barsky clipping of segment `p`–`q` to the box; returns the clipped
/// segment and whether its start / end were moved.
fn clip_segment(p: Pt, q: Pt, xr: (f64, f64), yr: (f64, f64)) -> Option<(Pt, Pt, bool, bool)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    if !dx.is_finite() || !dy.is_finite() {
        return None; // overflowing span (|coordinates| near f64::MAX)
    }
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - xr.0),
        (dx, xr.1 - p.0),
        (-dy, p.1 - yr.0),
        (dy, yr.1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if !r.is_finite() {
                return None;
            }
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| {
        if t == 0.0 {
            p
        } else if t == 1.0 {
            q
        } else {
            (p.0 + t * dx, p.1 + t * dy)
        }
    };
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

/// Splits a polyline at non-finite points and clips it to the box.
pub(crate) fn clip_polyline(points: &[Pt], xr: (f64, f64), yr: (f64, f64)) -> Vec<Vec<Pt>> {
    let mut out = Vec::new();
    let mut cur: Vec<Pt> = Vec::new();
    let flush = |cur: &mut Vec<Pt>, out: &mut Vec<Vec<Pt>>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    let mut prev: Option<Pt> = None;
    for &p in points {
        if !finite(p) {
            flush(&mut cur, &mut out);
            prev = None;
            continue;
        }
        if let Some(a) = prev {
            match clip_segment(a, p, xr, yr) {
                None => flush(&mut cur, &mut out),
                Some((s, e, s_moved, e_moved)) => {
                    if cur.is_empty() || s_moved {
                        flush(&mut cur, &mut out);
                        cur.push(s);
                    }
                    cur.push(e);
                    if e_moved {
                        flush(&mut cur, &mut out);
                    }
                }
            }
        }
        prev = Some(p);
    }
    flush(&mut cur, &mut out);
    out
}

/// `line` clipped to the box `xr` x `yr` and mapped to pixels by `to_px`: one pixel polyline
/// per piece inside the box, repeated pixels dropped, pieces shorter than two pixels left out.
pub(crate) fn polyline_pixels(
    line: &[Pt],
    xr: (f64, f64),
    yr: (f64, f64),
    to_px: impl Fn(&Pt) -> (i32, i32),
) -> Vec<Vec<(i32, i32)>> {
    clip_polyline(line, xr, yr)
        .into_iter()
        .map(|piece| {
            let mut p: Vec<(i32, i32)> = Vec::with_capacity(piece.len());
            for q in &piece {
                let b = to_px(q);
                if p.last() != Some(&b) {
                    p.push(b);
                }
            }
            p
        })
        .filter(|p| p.len() >= 2)
        .collect()
}

/// Maps data points to pixels and drops consecutive duplicates.
pub(super) fn to_pixels<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    piece: &[Pt],
) -> Vec<(i32, i32)> {
    let mut px: Vec<(i32, i32)> = Vec::with_capacity(piece.len());
    for p in piece {
        let b = chart.backend_coord(p);
        if px.last() != Some(&b) {
            px.push(b);
        }
    }
    px
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::range::axis_range;

    #[test]
    fn ranges_and_clipping() {
        assert_eq!(axis_range(None, [1.0, 3.0].into_iter()), (0.9, 3.1));
        assert_eq!(axis_range(None, std::iter::empty()), (0.0, 1.0));
        assert_eq!(axis_range(None, [2.0].into_iter()), (1.9, 2.1));
        assert_eq!(axis_range(None, [0.0, f64::NAN].into_iter()), (-0.5, 0.5));
        assert_eq!(axis_range(Some((3.0, 1.0)), std::iter::empty()), (1.0, 3.0));
        let pieces = clip_polyline(
            &[
                (-1.0, 0.5),
                (0.5, 0.5),
                (2.0, 0.5),
                (f64::NAN, 0.0),
                (0.2, 0.2),
                (0.4, 0.4),
            ],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(0.2, 0.2), (0.4, 0.4)]
            ]
        );
    }
}
