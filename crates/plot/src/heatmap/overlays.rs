//! The overlays of a scalar map: labelled boxes (solid) and outlines (dashed) on a dark halo,
//! marked cells ("x" on a white halo) and labelled points (filled circles).

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::figure::chrome::{rgb, Chart};
use crate::palette::Rgb;
use crate::save::{de, Area};

use super::prepared::Prepared;

/// Colours of the boxes, outlines and points, in that order (none of them
/// occurs in viridis or cividis).
const FEATURE_COLORS: [Rgb; 5] = [
    (220, 20, 60),
    (255, 127, 14),
    (255, 255, 255),
    (227, 119, 194),
    (0, 0, 0),
];

/// The colour of the `k`-th overlay (boxes, outlines and points counted in that order).
pub(super) fn feature(k: usize) -> RGBColor {
    rgb(FEATURE_COLORS[k % FEATURE_COLORS.len()])
}

/// The two strokes of an "x" of half-width `arm` centred at `c`.
pub(super) fn cross(c: (i32, i32), arm: i32, style: ShapeStyle) -> [PathElement<(i32, i32)>; 2] {
    [
        PathElement::new(vec![(c.0 - arm, c.1 - arm), (c.0 + arm, c.1 + arm)], style),
        PathElement::new(vec![(c.0 - arm, c.1 + arm), (c.0 + arm, c.1 - arm)], style),
    ]
}

/// Sizes of the overlays in the plot at a drawing scale (the legend caps them).
#[derive(Debug, Clone, Copy)]
pub(super) struct Sizes {
    /// Line width of the boxes and outlines.
    pub(super) outline_w: u32,
    /// Half-width and line width of a marker's "x".
    pub(super) arm: i32,
    pub(super) marker_w: u32,
    /// Radius of a point.
    pub(super) radius: i32,
}

impl Sizes {
    pub(super) fn new(s: f64) -> Sizes {
        let px = |v: f64| (v * s).round() as i32;
        Sizes {
            outline_w: px(2.5).max(1) as u32,
            arm: px(6.0).max(3),
            marker_w: px(2.0).max(1) as u32,
            radius: px(6.0).max(3),
        }
    }
}

impl Prepared<'_> {
    /// Draws the boxes (solid) and outlines (dashed) on a dark halo onto `screen`, mapped to
    /// pixel polylines by `pixels`, at drawing scale `s`.
    pub(super) fn draw_outlines<DB: DrawingBackend>(
        &self,
        screen: &Area<DB>,
        s: f64,
        pixels: impl Fn(&[(f64, f64)]) -> Vec<Vec<(i32, i32)>>,
    ) -> Result<(), String> {
        let map = self.map;
        let px = |v: f64| (v * s).round() as i32;
        let outline_w = Sizes::new(s).outline_w;
        let outline_halo = RGBColor(30, 30, 30).stroke_width(outline_w + 2 * px(1.0).max(1) as u32);
        let closed = |v: &[(f64, f64)]| {
            let mut v = v.to_vec();
            if let Some(&first) = v.first() {
                v.push(first);
            }
            v
        };
        for (k, (_, (x0, x1), (y0, y1))) in map.boxes.iter().enumerate() {
            let corners = [(*x0, *y0), (*x1, *y0), (*x1, *y1), (*x0, *y1)];
            for p in pixels(&closed(&corners)) {
                screen
                    .draw(&PathElement::new(p.clone(), outline_halo))
                    .map_err(de)?;
                screen
                    .draw(&PathElement::new(p, feature(k).stroke_width(outline_w)))
                    .map_err(de)?;
            }
        }
        let (odash, ogap) = (px(10.0).max(3), px(6.0).max(2));
        for (k, (_, vertices)) in map.polygons.iter().enumerate() {
            let c = feature(map.boxes.len() + k);
            for p in pixels(&closed(vertices)) {
                screen
                    .draw(&PathElement::new(p.clone(), outline_halo))
                    .map_err(de)?;
                screen
                    .draw(&DashedPathElement::new(
                        p,
                        odash,
                        ogap,
                        c.stroke_width(outline_w),
                    ))
                    .map_err(de)?;
            }
        }
        Ok(())
    }

    /// Draws the markers and points (those inside the plot's ranges `xr` x `yr`) onto
    /// `screen` at their pixels in `chart`, at drawing scale `s`.
    pub(super) fn draw_marks<DB: DrawingBackend>(
        &self,
        screen: &Area<DB>,
        chart: &Chart<'_, DB>,
        (xr, yr): ((f64, f64), (f64, f64)),
        s: f64,
    ) -> Result<(), String> {
        let map = self.map;
        let px = |v: f64| (v * s).round() as i32;
        let Sizes {
            arm,
            marker_w,
            radius,
            ..
        } = Sizes::new(s);
        let inside = |p: (f64, f64)| {
            p.0.is_finite()
                && p.1.is_finite()
                && p.0 >= xr.0
                && p.0 <= xr.1
                && p.1 >= yr.0
                && p.1 <= yr.1
        };
        for m in &map.markers {
            if !inside((m.x, m.y)) {
                continue;
            }
            let c = chart.backend_coord(&(m.x, m.y));
            for st in [
                WHITE.stroke_width(marker_w + 2 * px(1.5).max(1) as u32),
                BLACK.stroke_width(marker_w),
            ] {
                for e in cross(c, arm, st) {
                    screen.draw(&e).map_err(de)?;
                }
            }
        }
        let point_first = map.boxes.len() + map.polygons.len();
        for (k, (_, at)) in map.points.iter().enumerate() {
            if !inside(*at) {
                continue;
            }
            let c = chart.backend_coord(at);
            screen
                .draw(&Circle::new(c, radius + px(1.5).max(1), BLACK.filled()))
                .map_err(de)?;
            screen
                .draw(&Circle::new(c, radius, feature(point_first + k).filled()))
                .map_err(de)?;
        }
        Ok(())
    }
}
