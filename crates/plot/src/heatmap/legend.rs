//! The legend of a scalar map: its items in the documented order and their swatches (boxes,
//! outlines, points, markers, the no-value hatch, curves).

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::font::FONT_FAMILY;
use crate::regions::curves::draw_curve_sample;
use crate::regions::fill::Pattern;
use crate::save::{de, Area};

use super::cells::paint_no_value;
use super::layout::{Item, Layout};
use super::map::MARKER_LABEL;
use super::overlays::{cross, feature, Sizes};
use super::prepared::Prepared;

/// Sizes of the swatches of one legend: strokes and glyphs no bigger than its font allows.
#[derive(Clone, Copy)]
struct Swatch {
    /// Swatch height (swatches are twice as wide).
    sw: i32,
    /// Line width of the box and outline swatches, and their halo.
    lw: u32,
    halo: ShapeStyle,
    /// Radius of a point and half-width and line width of a marker.
    radius: i32,
    arm: i32,
    marker_w: u32,
    /// The no-value hatch and the drawing scale (for the curves).
    hatch: Pattern,
    s: f64,
}

impl Prepared<'_> {
    /// The legend's items, in the documented order: boxes, outlines, points, markers, the cells
    /// without a value (only when there are some) and curves.
    pub(super) fn legend_items(&self) -> Vec<(Item, String)> {
        let map = self.map;
        let nx = map.axes.x.len();
        let any_missing = (0..map.values.len()).any(|k| self.map.value(k % nx, k / nx).is_none());
        let mut items: Vec<(Item, String)> = Vec::new();
        items.extend(
            map.boxes
                .iter()
                .enumerate()
                .map(|(k, b)| (Item::Box(k), b.0.clone())),
        );
        items.extend(
            map.polygons
                .iter()
                .enumerate()
                .map(|(k, p)| (Item::Polygon(k), p.0.clone())),
        );
        items.extend(
            map.points
                .iter()
                .enumerate()
                .map(|(k, p)| (Item::Point(k), p.0.clone())),
        );
        if !map.markers.is_empty() {
            let label = map.marker_label.as_deref().unwrap_or(MARKER_LABEL);
            items.push((Item::Markers, label.to_string()));
        }
        if any_missing {
            items.push((Item::NoValue, map.no_value_label.clone()));
        }
        items.extend(
            map.curves
                .iter()
                .enumerate()
                .map(|(k, c)| (Item::Curve(k), c.label.clone())),
        );
        items
    }

    /// Draws the legend of `lay` right of the colour bar, top-aligned with the plot (whose
    /// top is `plot_top`), with the overlays' `sizes` capped to its font, at drawing scale `s`;
    /// `hatch` is the no-value hatch.
    pub(super) fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        lay: &Layout,
        plot_top: i32,
        (sizes, hatch, s): (Sizes, Pattern, f64),
    ) -> Result<(), String> {
        let (x0, y0) = (lay.legend_x, plot_top);
        let l = &lay.legend;
        let text_style = TextStyle::from((FONT_FAMILY, l.font))
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        let sw = l.swatch;
        // Swatch strokes and glyphs no bigger than a small font allows.
        let lw = sizes.outline_w.min((sw / 6).max(1) as u32);
        let swatch = Swatch {
            sw,
            lw,
            halo: RGBColor(30, 30, 30).stroke_width(lw + 2),
            radius: sizes.radius.min(sw / 2 - 1).max(2),
            arm: sizes.arm.min(sw / 2).max(2),
            marker_w: sizes.marker_w,
            hatch,
            s,
        };
        for (r, (item, text)) in l.entries.iter().enumerate() {
            let ey = y0 + r as i32 * l.row;
            let mid = ey + sw / 2;
            self.draw_swatch(area, *item, (x0, ey), &swatch)?;
            let tx = if *item == Item::More {
                x0
            } else {
                x0 + 2 * sw + l.gap
            };
            area.draw(&Text::new(text.as_str(), (tx, mid), text_style.clone()))
                .map_err(de)?;
        }
        Ok(())
    }

    /// Draws the swatch of `item` with its top left corner at `(x0, ey)`.
    fn draw_swatch<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        item: Item,
        (x0, ey): (i32, i32),
        swatch: &Swatch,
    ) -> Result<(), String> {
        let map = self.map;
        let Swatch {
            sw,
            lw,
            halo: legend_halo,
            radius: l_radius,
            arm: l_arm,
            marker_w,
            hatch,
            s,
        } = *swatch;
        let point_first = map.boxes.len() + map.polygons.len();
        let mid = ey + sw / 2;
        let (a, b) = ((x0, ey), (x0 + 2 * sw, ey + sw));
        match item {
            Item::Box(k) => {
                area.draw(&Rectangle::new([a, b], legend_halo))
                    .map_err(de)?;
                area.draw(&Rectangle::new([a, b], feature(k).stroke_width(lw)))
                    .map_err(de)?;
            }
            Item::Polygon(k) => {
                let c = feature(map.boxes.len() + k);
                let ring = vec![a, (b.0, a.1), b, (a.0, b.1), a];
                area.draw(&PathElement::new(ring.clone(), legend_halo))
                    .map_err(de)?;
                area.draw(&DashedPathElement::new(
                    ring,
                    (sw / 2).max(2),
                    (sw / 4).max(1),
                    c.stroke_width(lw),
                ))
                .map_err(de)?;
            }
            Item::Point(k) => {
                let c = (x0 + sw, mid);
                area.draw(&Circle::new(c, l_radius + 1, BLACK.filled()))
                    .map_err(de)?;
                area.draw(&Circle::new(c, l_radius, feature(point_first + k).filled()))
                    .map_err(de)?;
            }
            Item::Markers => {
                let style = BLACK.stroke_width(marker_w.min(lw + 1));
                for e in cross((x0 + sw, mid), l_arm, style) {
                    area.draw(&e).map_err(de)?;
                }
            }
            Item::NoValue => {
                paint_no_value(area, a, b, hatch)?;
                area.draw(&Rectangle::new([a, b], BLACK.stroke_width(1)))
                    .map_err(de)?;
            }
            Item::Curve(k) => draw_curve_sample(area, &map.curves[k], (x0, mid), sw, s)?,
            Item::More => {}
        }
        Ok(())
    }
}
