//! Drawing the contour lines: black on a thin white halo, every level labelled on one of its
//! lines at least (more on long lines, where the labels do not collide).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::font::FONT_FAMILY;
use crate::save::{de, Area};

use super::levels::level_label;
use super::prepared::Prepared;

/// Pixel rectangle (left, top, right, bottom).
pub(super) type Rect = (i32, i32, i32, i32);

fn overlaps(a: Rect, b: Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// The point at `frac` of the arc length along a pixel polyline, and its
/// total length.
fn along(p: &[(i32, i32)], frac: f64) -> ((i32, i32), f64) {
    let seg = |k: usize| {
        let (a, b) = (p[k], p[k + 1]);
        f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1))
    };
    let total: f64 = (0..p.len() - 1).map(seg).sum();
    let mut want = frac * total;
    for k in 0..p.len() - 1 {
        let l = seg(k);
        if want <= l && l > 0.0 {
            let t = want / l;
            let (a, b) = (p[k], p[k + 1]);
            let q = (
                a.0 + (t * f64::from(b.0 - a.0)).round() as i32,
                a.1 + (t * f64::from(b.1 - a.1)).round() as i32,
            );
            return (q, total);
        }
        want -= l;
    }
    (p[p.len() - 1], total)
}

/// Pixel polylines, one list per contour level.
type LevelPixels = Vec<Vec<Vec<(i32, i32)>>>;

impl Prepared<'_> {
    /// Draws the contour lines onto `screen` (mapped to pixel polylines by `pixels`) and
    /// labels them inside `plot`, at drawing scale `s`; `area` (the whole picture) measures
    /// the labels.
    pub(super) fn draw_contours<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        screen: &Area<DB>,
        plot: Rect,
        s: f64,
        pixels: impl Fn(&[(f64, f64)]) -> Vec<Vec<(i32, i32)>>,
    ) -> Result<(), String> {
        let contour_px = self.draw_contour_lines(screen, s, pixels)?;
        self.label_contours(area, screen, plot, s, &contour_px)
    }

    /// Draws the contour lines, black on a thin white halo, and returns their pixels.
    fn draw_contour_lines<DB: DrawingBackend>(
        &self,
        screen: &Area<DB>,
        s: f64,
        pixels: impl Fn(&[(f64, f64)]) -> Vec<Vec<(i32, i32)>>,
    ) -> Result<LevelPixels, String> {
        let px = |v: f64| (v * s).round() as i32;
        let contour_w = px(1.2).max(1) as u32;
        let contour_halo = WHITE
            .mix(0.6)
            .stroke_width(contour_w + 2 * px(1.0).max(1) as u32);
        let mut contour_px: Vec<Vec<Vec<(i32, i32)>>> = Vec::new();
        for lines in &self.lines {
            let mut all = Vec::new();
            for line in lines {
                for p in pixels(line) {
                    screen
                        .draw(&PathElement::new(p.clone(), contour_halo))
                        .map_err(de)?;
                    screen
                        .draw(&PathElement::new(p.clone(), BLACK.stroke_width(contour_w)))
                        .map_err(de)?;
                    all.push(p);
                }
            }
            contour_px.push(all);
        }
        Ok(contour_px)
    }

    /// Writes each level's text on its lines `contour_px` (inside `plot`, on a white box).
    fn label_contours<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        screen: &Area<DB>,
        plot: Rect,
        s: f64,
        contour_px: &LevelPixels,
    ) -> Result<(), String> {
        let px = |v: f64| (v * s).round() as i32;
        let label_font: TextStyle = (FONT_FAMILY, 12.0 * s).into();
        let pad = px(2.0).max(1);
        let mut placed: Vec<Rect> = Vec::new();
        for (k, lines) in contour_px.iter().enumerate() {
            let text = level_label(self.levels[k], self.step);
            let (tw, th) = area.estimate_text_size(&text, &label_font).map_err(de)?;
            let (tw, th) = (tw as i32 + 2 * pad, th as i32 + 2 * pad);
            let rect_at = |c: (i32, i32)| {
                let r = (
                    c.0 - tw / 2,
                    c.1 - th / 2,
                    c.0 - tw / 2 + tw,
                    c.1 - th / 2 + th,
                );
                // Keep the label inside the plot.
                let dx = (plot.0 - r.0).max(0) - (r.2 - plot.2).max(0);
                let dy = (plot.1 - r.1).max(0) - (r.3 - plot.3).max(0);
                (r.0 + dx, r.1 + dy, r.2 + dx, r.3 + dy)
            };
            let mut order: Vec<(usize, f64)> = lines
                .iter()
                .enumerate()
                .map(|(i, p)| (i, along(p, 0.0).1))
                .collect();
            order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            let mut mine: Vec<Rect> = Vec::new();
            for &(i, len) in &order {
                // One label on the longest line at least; more on lines long
                // enough for it, where they fit.
                if !mine.is_empty() && (len < 4.0 * f64::from(tw) || mine.len() >= 3) {
                    continue;
                }
                for frac in [0.5, 0.3, 0.7, 0.15, 0.85] {
                    let r = rect_at(along(&lines[i], frac).0);
                    if !placed.iter().chain(&mine).any(|q| overlaps(*q, r)) {
                        mine.push(r);
                        break;
                    }
                }
            }
            if mine.is_empty() {
                if let Some(&(i, _)) = order.first() {
                    mine.push(rect_at(along(&lines[i], 0.5).0));
                }
            }
            for r in &mine {
                screen
                    .draw(&Rectangle::new(
                        [(r.0, r.1), (r.2, r.3)],
                        WHITE.mix(0.8).filled(),
                    ))
                    .map_err(de)?;
                screen
                    .draw(&Text::new(
                        text.clone(),
                        ((r.0 + r.2) / 2, (r.1 + r.3) / 2),
                        label_font
                            .color(&RGBColor(20, 20, 20))
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(de)?;
            }
            placed.extend(mine);
        }
        Ok(())
    }
}
