//! The colour bar right of the plot: the colormap over the plot's height, ticks at the contour
//! levels (or the single value), every k-th labelled, and the unit caption along it.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use crate::figure::chrome::rgb;
use crate::font::FONT_FAMILY;
use crate::regions::fill::Pattern;
use crate::save::{de, Area};

use super::cells::paint_no_value;
use super::colormap::colormap_rgb;
use super::contour_paint::Rect;
use super::layout::Layout;
use super::levels::{level_label, value_label};
use super::prepared::Prepared;

/// The colour bar's pixel rectangle: left, top, right, bottom.
type Bar = ((i32, i32), (i32, i32));

impl Prepared<'_> {
    /// The colour bar's ticks: the contour levels, else the single value (or the range's ends).
    pub(super) fn bar_ticks(&self) -> Vec<(f64, String)> {
        match self.range {
            None => Vec::new(),
            Some((lo, hi)) if lo == hi => vec![(lo, value_label(lo))],
            Some((lo, hi)) if self.levels.is_empty() => {
                vec![(lo, value_label(lo)), (hi, value_label(hi))]
            }
            Some(_) => self
                .levels
                .iter()
                .map(|&l| (l, level_label(l, self.step)))
                .collect(),
        }
    }

    /// Draws the colour bar at `lay.bar_x` over the height of `plot`, its `bar_ticks` and the
    /// caption, at drawing scale `s`; `hatch` fills a bar without values.
    pub(super) fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        lay: &Layout,
        plot: Rect,
        bar_ticks: &[(f64, String)],
        (hatch, s): (Pattern, f64),
    ) -> Result<(), String> {
        let map = self.map;
        let (bx0, bx1) = (lay.bar_x, lay.bar_x + lay.bar_w);
        let (by0, by1) = (plot.1, plot.3 - 1);
        let bar = ((bx0, by0), (bx1, by1));
        self.paint_bar(area, bar, hatch)?;
        self.draw_bar_ticks(area, lay, bar, bar_ticks, s)?;
        if !map.unit.is_empty() {
            let style = TextStyle::from((FONT_FAMILY, lay.caption_font))
                .transform(FontTransform::Rotate270)
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            area.draw(&Text::new(
                map.unit.as_str(),
                (lay.caption_x, (by0 + by1) / 2),
                style,
            ))
            .map_err(de)?;
        }
        Ok(())
    }

    /// Paints the colormap (one colour for a constant map, the no-value hatch `hatch` for a
    /// map without values) into `bar`, framed black.
    fn paint_bar<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        ((bx0, by0), (bx1, by1)): Bar,
        hatch: Pattern,
    ) -> Result<(), String> {
        let map = self.map;
        let bar_h = (by1 - by0).max(1);
        match self.range {
            None => {
                paint_no_value(area, (bx0, by0), (bx1, by1), hatch)?;
            }
            Some((lo, hi)) if lo == hi => {
                let c = colormap_rgb(map.colormap, 0.5);
                area.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], rgb(c).filled()))
                    .map_err(de)?;
            }
            Some(_) => {
                for py in by0..by1 {
                    let t = f64::from(by1 - py) / f64::from(bar_h);
                    let c = colormap_rgb(map.colormap, t);
                    area.draw(&Rectangle::new([(bx0, py), (bx1, py + 1)], rgb(c).filled()))
                        .map_err(de)?;
                }
            }
        }
        area.draw(&Rectangle::new(
            [(bx0, by0), (bx1, by1)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)?;
        Ok(())
    }

    /// Draws the ticks of `bar_ticks` on `bar` (across it at contour levels) and labels every
    /// k-th so that the labels do not collide.
    fn draw_bar_ticks<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        lay: &Layout,
        ((bx0, by0), (bx1, by1)): Bar,
        bar_ticks: &[(f64, String)],
        s: f64,
    ) -> Result<(), String> {
        let px = |v: f64| (v * s).round() as i32;
        let bar_h = (by1 - by0).max(1);
        let bar_y = |v: f64| match self.range {
            Some((lo, hi)) if hi > lo => {
                by1 - ((v - lo) / (hi - lo) * f64::from(bar_h)).round() as i32
            }
            _ => (by0 + by1) / 2,
        };
        // Label every k-th tick so that labels do not collide.
        let tick_font: TextStyle = (FONT_FAMILY, lay.tick_font).into();
        let row = (lay.tick_font * 1.3).ceil() as i32;
        let spacing = if bar_ticks.len() >= 2 {
            (bar_y(bar_ticks[0].0) - bar_y(bar_ticks[1].0)).abs().max(1)
        } else {
            row
        };
        let every = (row + spacing - 1) / spacing;
        for (k, (v, text)) in bar_ticks.iter().enumerate() {
            let ty = bar_y(*v);
            let is_level = !self.levels.is_empty();
            if is_level {
                area.draw(&PathElement::new(
                    vec![(bx0, ty), (bx1, ty)],
                    BLACK.stroke_width(1),
                ))
                .map_err(de)?;
            }
            area.draw(&PathElement::new(
                vec![(bx1, ty), (bx1 + lay.tick, ty)],
                BLACK.stroke_width(1),
            ))
            .map_err(de)?;
            if k as i32 % every.max(1) == 0 {
                area.draw(&Text::new(
                    text.as_str(),
                    (bx1 + lay.tick + px(4.0), ty),
                    tick_font
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(de)?;
            }
        }
        Ok(())
    }
}
