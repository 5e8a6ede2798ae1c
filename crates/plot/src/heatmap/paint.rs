//! Painting a scalar map, step by step: the title, the layout, the cells, the contours, the
//! curves, the overlays, the axes, the colour bar and the legend.

use plotters::prelude::*;

use crate::figure::chrome::{draw_map_axes, draw_title, map_chart, scale_for};
use crate::figure::clip::polyline_pixels;
use crate::font::FONT_FAMILY;
use crate::regions::curves::draw_curves;
use crate::save::{Area, Painter, Target};

use super::cells::no_value_pattern;
use super::contour_paint::Rect;
use super::layout::layout;
use super::overlays::Sizes;
use super::prepared::Prepared;

impl Painter for Prepared<'_> {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, _target: Target) -> Result<(), String> {
        let map = self.map;
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let s = scale_for(w as u32, h as u32);
        let px = |v: f64| (v * s).round() as i32;
        let margin = px(14.0);

        // Title over the whole picture (smaller when it would not fit).
        let title_h = draw_title(area, &map.axes.title, w, margin, s)?;
        let body = area.split_vertically(title_h).1;

        // Colour bar ticks and legend items, then the layout around them.
        let bar_ticks = self.bar_ticks();
        let items = self.legend_items();
        let mut measure = |t: &str, font: f64| {
            area.estimate_text_size(t, &TextStyle::from((FONT_FAMILY, font)))
                .map(|(tw, _)| tw as i32)
                .unwrap_or((t.chars().count() as f64 * font) as i32)
        };
        let labels: Vec<String> = bar_ticks.iter().map(|(_, t)| t.clone()).collect();
        let lay = layout(w, h, title_h, s, &labels, &map.unit, &items, &mut measure);

        let plot_area = body.split_horizontally(lay.chart_w).0;
        let (xr, yr) = self.ranges();
        let mut chart = map_chart(&plot_area, lay.margin, (lay.x_area, lay.y_area), (xr, yr))?;
        let screen = chart.plotting_area().use_screen_coord();
        let (pxr, pyr) = chart.plotting_area().get_pixel_range();
        let plot: Rect = (pxr.start, pyr.start, pxr.end, pyr.end);

        let hatch = no_value_pattern(s);
        self.paint_cells((&screen, &chart), hatch)?;

        let pixels =
            |line: &[(f64, f64)]| polyline_pixels(line, xr, yr, |q| chart.backend_coord(q));
        self.draw_contours(area, &screen, plot, s, pixels)?;
        // Curves on a white halo, as on region maps.
        draw_curves(&screen, &map.curves, s, pixels)?;
        self.draw_outlines(&screen, s, pixels)?;
        // Markers and points on top.
        self.draw_marks(&screen, &chart, (xr, yr), s)?;

        draw_map_axes(&mut chart, &map.axes, (xr, yr), s)?;
        self.draw_colour_bar(area, &lay, plot, &bar_ticks, (hatch, s))?;
        self.draw_legend(area, &lay, plot.1, (Sizes::new(s), hatch, s))
    }
}
