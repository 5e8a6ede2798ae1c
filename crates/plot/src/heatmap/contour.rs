//! Contour lines by marching squares on the cell centres.

use std::collections::HashMap;

/// The contour lines of `values` at `level`, by marching squares on the
/// cell centres (`values[j * x.len() + i]` at `(x[i], y[j])`).
///
/// Squares with a corner without a (finite) value are skipped. A corner
/// counts as above the level when its value is `> level`; crossings are
/// interpolated linearly along the square's sides, and a saddle (corners
/// above and below in turn) is resolved by the average of the four corners.
/// Segments are joined into polylines: a closed line repeats its first point
/// at the end. Empty when the grid is smaller than 2 × 2, `values` does not
/// have `x.len() * y.len()` entries or `level` is not finite.
pub fn contour_lines(
    x: &[f64],
    y: &[f64],
    values: &[Option<f64>],
    level: f64,
) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (x.len(), y.len());
    if nx < 2 || ny < 2 || values.len() != nx * ny || !level.is_finite() {
        return Vec::new();
    }
    let v = |i: usize, j: usize| values[j * nx + i].filter(|v| v.is_finite());
    // Edge ids: the horizontal side (i, j)-(i+1, j) is `j (nx-1) + i`, the
    // vertical side (i, j)-(i, j+1) is `nh + j nx + i`.
    let nh = (nx - 1) * ny;
    let point = |e: usize| -> (f64, f64) {
        let (p, q) = if e < nh {
            let (j, i) = (e / (nx - 1), e % (nx - 1));
            ((i, j), (i + 1, j))
        } else {
            let (j, i) = ((e - nh) / nx, (e - nh) % nx);
            ((i, j), (i, j + 1))
        };
        let (a, b) = (v(p.0, p.1).unwrap_or(0.0), v(q.0, q.1).unwrap_or(0.0));
        let t = (level - a) / (b - a);
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.5
        };
        let lerp = |u: f64, w: f64| {
            if t == 0.0 {
                u
            } else if t == 1.0 {
                w
            } else {
                u + t * (w - u)
            }
        };
        (lerp(x[p.0], x[q.0]), lerp(y[p.1], y[q.1]))
    };

    let mut segs: Vec<[usize; 2]> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let (Some(a0), Some(a1), Some(a2), Some(a3)) =
                (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1))
            else {
                continue;
            };
            // Corners counter-clockwise from the bottom left; side k joins
            // corners k and k+1 (bottom, right, top, left).
            let up = [a0 > level, a1 > level, a2 > level, a3 > level];
            let side = [
                j * (nx - 1) + i,
                nh + j * nx + i + 1,
                (j + 1) * (nx - 1) + i,
                nh + j * nx + i,
            ];
            let crossed: Vec<usize> = (0..4).filter(|&k| up[k] != up[(k + 1) % 4]).collect();
            match crossed.len() {
                2 => segs.push([side[crossed[0]], side[crossed[1]]]),
                4 => {
                    // Saddle: cut off the corners on the other side than
                    // the centre; corner k lies between sides k-1 and k.
                    let centre_up = a0 / 4.0 + a1 / 4.0 + a2 / 4.0 + a3 / 4.0 > level;
                    for k in 0..4 {
                        if up[k] != centre_up {
                            segs.push([side[(k + 3) % 4], side[k]]);
                        }
                    }
                }
                _ => {}
            }
        }
    }

    // Join segments sharing a side (each side has at most two).
    let mut at: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, s) in segs.iter().enumerate() {
        at.entry(s[0]).or_default().push(k);
        at.entry(s[1]).or_default().push(k);
    }
    let mut used = vec![false; segs.len()];
    let mut lines = Vec::new();
    let mut walk = |start_edge: usize, first: usize, used: &mut Vec<bool>| {
        let mut chain = vec![start_edge];
        let (mut edge, mut seg) = (start_edge, first);
        loop {
            used[seg] = true;
            let s = segs[seg];
            let other = if s[0] == edge { s[1] } else { s[0] };
            chain.push(other);
            match at[&other].iter().find(|&&k| !used[k]) {
                Some(&next) => (edge, seg) = (other, next),
                None => break,
            }
        }
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(chain.len());
        for e in chain {
            let p = point(e);
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        if pts.len() >= 2 {
            lines.push(pts);
        }
    };
    // Open lines start at a side used once, then the closed ones.
    for k in 0..segs.len() {
        for e in segs[k] {
            if !used[k] && at[&e].len() == 1 {
                walk(e, k, &mut used);
            }
        }
    }
    for k in 0..segs.len() {
        if !used[k] {
            walk(segs[k][0], k, &mut used);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(f: impl Fn(f64, f64) -> f64, x: &[f64], y: &[f64]) -> Vec<Option<f64>> {
        let mut v = Vec::new();
        for &yj in y {
            for &xi in x {
                v.push(Some(f(xi, yj)));
            }
        }
        v
    }

    #[test]
    fn contour_of_a_linear_field_is_one_straight_line() {
        let x = [0.0, 0.5, 1.3, 2.0, 3.1, 4.0];
        let y = [0.0, 1.0, 2.5, 3.0];
        let v = grid(|x, _| x, &x, &y);
        for level in [1.7, 2.0, 0.1, 3.99] {
            let lines = contour_lines(&x, &y, &v, level);
            assert_eq!(lines.len(), 1, "level {level}: {lines:?}");
            let l = &lines[0];
            assert_eq!(l.len(), y.len(), "level {level}: one point per row");
            for p in l {
                assert!((p.0 - level).abs() < 1e-12, "level {level}: point {p:?}");
            }
            let mut ys: Vec<f64> = l.iter().map(|p| p.1).collect();
            ys.sort_by(f64::total_cmp);
            assert_eq!(ys, y);
        }
        // Outside the values: nothing.
        assert!(contour_lines(&x, &y, &v, 4.5).is_empty());
        assert!(contour_lines(&x, &y, &v, -1.0).is_empty());
        assert!(contour_lines(&x, &y, &v, f64::NAN).is_empty());
        // Inconsistent input: nothing.
        assert!(contour_lines(&x, &y, &v[1..], 1.7).is_empty());
        assert!(contour_lines(&x[..1], &y, &v[..4], 1.7).is_empty());
    }

    #[test]
    fn contour_of_a_paraboloid_is_one_closed_circle() {
        let h = 0.1;
        let x: Vec<f64> = (0..41).map(|k| -2.0 + h * k as f64).collect();
        let v = grid(|x, y| x * x + y * y, &x, &x);
        for r in [1.23, 0.57, 1.9] {
            let lines = contour_lines(&x, &x, &v, r * r);
            assert_eq!(lines.len(), 1, "r = {r}");
            let l = &lines[0];
            assert_eq!(l.first(), l.last(), "r = {r}: not closed");
            assert!(l.len() > 20, "r = {r}: only {} points", l.len());
            for p in l {
                let d = p.0.hypot(p.1);
                assert!((d - r).abs() < h, "r = {r}: point {p:?} at radius {d}");
            }
            // Goes once around: the enclosed area is that of the circle.
            let area: f64 = l
                .windows(2)
                .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
                .sum::<f64>()
                / 2.0;
            let want = std::f64::consts::PI * r * r;
            assert!(
                (area.abs() - want).abs() < 0.03 * want,
                "r = {r}: area {area} vs {want}"
            );
        }
    }

    #[test]
    fn contour_skips_squares_with_a_missing_corner() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = x;
        for missing in [None, Some(f64::NAN)] {
            let mut v = grid(|x, _| x, &x, &y);
            v[2 * 5 + 2] = missing; // (x, y) = (2, 2)
            let lines = contour_lines(&x, &y, &v, 2.5);
            // The squares [2, 3] x [1, 2] and [2, 3] x [2, 3] are skipped:
            // the line is cut into the parts below y = 1 and above y = 3.
            assert_eq!(lines.len(), 2, "{lines:?}");
            for l in &lines {
                for w in l.windows(2) {
                    let mid = 0.5 * (w[0].1 + w[1].1);
                    assert!(
                        !(1.0..=3.0).contains(&mid),
                        "segment {w:?} crosses a skipped square"
                    );
                }
                for p in l {
                    assert!((p.0 - 2.5).abs() < 1e-12);
                }
            }
        }
        // Every value missing: nothing.
        assert!(contour_lines(&x, &y, &[None; 25], 2.5).is_empty());
    }

    #[test]
    fn saddles_follow_the_centre_average() {
        let (x, y) = ([0.0, 1.0], [0.0, 1.0]);
        // Corners: (0,0) = 1, (1,0) = 0, (0,1) = 0, (1,1) = 1.
        let v = [Some(1.0), Some(0.0), Some(0.0), Some(1.0)];
        let norm = |mut l: Vec<Vec<(f64, f64)>>| {
            for s in &mut l {
                s.sort_by(|a, b| a.partial_cmp(b).unwrap());
            }
            l.sort_by(|a, b| a.partial_cmp(b).unwrap());
            l
        };
        // Centre 0.5 above 0.4: the high corners are joined, the low ones cut off.
        let lines = norm(contour_lines(&x, &y, &v, 0.4));
        assert_eq!(
            lines,
            vec![vec![(0.0, 0.6), (0.4, 1.0)], vec![(0.6, 0.0), (1.0, 0.4)]]
        );
        // Centre 0.5 below 0.6: the high corners are cut off.
        let lines = norm(contour_lines(&x, &y, &v, 0.6));
        assert_eq!(
            lines,
            vec![vec![(0.0, 0.4), (0.4, 0.0)], vec![(0.6, 1.0), (1.0, 0.6)]]
        );
    }
}
