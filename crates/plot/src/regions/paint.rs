//! Painting a region map, step by step: the title, the legend's layout, the cells, the
//! boundaries and curves, the axes and the legend; and the `save_region_map` entry points.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::PlotError;
use crate::figure::chrome::{draw_map_axes, draw_title, map_chart, scale_for, Chart};
use crate::figure::clip::polyline_pixels;
use crate::font::FONT_FAMILY;
use crate::palette::{ClassFill, Rgb};
use crate::save::{de, save_both, Area, Painter, Target};

use super::curves::{draw_curve_sample, draw_curves};
use super::fill::{paint_fill, Pattern};
use super::grid::Grid;
use super::legend::{layout_legend, EntryKind, Legend};
use super::map::RegionMap;

/// Width in pixels of a region map drawn by [`save_region_map`].
pub const REGION_MAP_WIDTH: u32 = 1200;
/// Height in pixels of a region map drawn by [`save_region_map`].
pub const REGION_MAP_HEIGHT: u32 = 800;

/// Writes `base.png` and `base.svg` ([`REGION_MAP_WIDTH`] ×
/// [`REGION_MAP_HEIGHT`] px, whatever the number of classes) for `map`.
///
/// Errors: [`PlotError::Empty`] when `x` or `y` is empty,
/// [`PlotError::Invalid`] when `cells.len() != x.len() * y.len()` or the
/// centres are non-finite or repeated.
pub fn save_region_map(map: &RegionMap, base: &Path) -> Result<Vec<PathBuf>, PlotError> {
    save_region_map_sized(map, REGION_MAP_WIDTH, REGION_MAP_HEIGHT, base)
}

/// [`save_region_map`] with an explicit picture size.
pub fn save_region_map_sized(
    map: &RegionMap,
    width: u32,
    height: u32,
    base: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let grid = Grid::new(map)?;
    save_both(&Prepared { map, grid }, (width, height), base)
}

/// The "other" legend entry's look: a neutral hatch.
const OTHER_BASE: Rgb = (238, 238, 238);
const OTHER_HATCH: Rgb = (130, 130, 130);

struct Prepared<'a> {
    map: &'a RegionMap,
    grid: Grid,
}

impl Painter for Prepared<'_> {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, _target: Target) -> Result<(), String> {
        let map = self.map;
        let g = &self.grid;
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let s = scale_for(w as u32, h as u32);
        let px = |v: f64| (v * s).round() as i32;
        let margin = px(14.0);
        let (x_area, y_area) = (px(60.0), px(90.0));

        // Title over the whole picture (smaller when it would not fit).
        let title_h = draw_title(area, &map.axes.title, w, margin, s)?;
        let body = area.split_vertically(title_h).1;
        let bh = h - title_h;
        let plot_h = (bh - 2 * margin - x_area).max(10);

        let chrome_x = 2 * margin + y_area;
        let legend_gap = px(12.0);
        let legend = self.lay_out_legend(area, (w, bh, plot_h), (chrome_x, legend_gap, margin), s);
        let legend_w = if legend.entries.is_empty() {
            0
        } else {
            legend.width + legend_gap + margin
        };
        let plot_w = (w - chrome_x - legend_w)
            .min((1.15 * plot_h as f64) as i32)
            .max(10);
        let chart_w = chrome_x + plot_w;
        let plot_area = body.split_horizontally(chart_w).0;

        let (xr, yr) = (
            (g.x_edges[0], *g.x_edges.last().unwrap_or(&1.0)),
            (g.y_edges[0], *g.y_edges.last().unwrap_or(&1.0)),
        );
        let mut chart = map_chart(&plot_area, margin, (x_area, y_area), (xr, yr))?;
        let screen = chart.plotting_area().use_screen_coord();

        let cell_pat = self.cell_pattern((xr, yr), (plot_w, plot_h), s);
        self.paint_cells(&screen, &chart, cell_pat)?;

        let pixels =
            |line: &[(f64, f64)]| polyline_pixels(line, xr, yr, |q| chart.backend_coord(q));
        self.draw_boundaries(&screen, s, pixels)?;
        draw_curves(&screen, &map.curves, s, pixels)?;

        draw_map_axes(&mut chart, &map.axes, (xr, yr), s)?;

        // Legend right of the plot, top-aligned with it.
        let origin = (chart_w + legend_gap, title_h + margin);
        self.draw_legend(area, (&legend, origin), (cell_pat, s))
    }
}

impl Prepared<'_> {
    /// The legend's entries (the classes present, all if none is, and the curves) laid out
    /// right of the plot: `w` is the picture's width, `bh` and `plot_h` the heights of its
    /// body and plot, `chrome_x` the width left of the plot, at drawing scale `s`.
    fn lay_out_legend<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        (w, bh, plot_h): (i32, i32, i32),
        (chrome_x, legend_gap, margin): (i32, i32, i32),
        s: f64,
    ) -> Legend {
        let map = self.map;
        let px = |v: f64| (v * s).round() as i32;
        // Legend entries: the classes present (all if none is), the curves.
        let counts = map.class_counts();
        let cells = map.cell_counts();
        let any = cells.iter().any(|&n| n > 0);
        let classes: Vec<(usize, String, usize)> = map
            .classes
            .iter()
            .enumerate()
            .filter(|(k, _)| !any || cells[*k] > 0)
            .map(|(k, c)| (k, c.label.clone(), counts[k]))
            .collect();
        let curve_labels: Vec<String> = map.curves.iter().map(|c| c.label.clone()).collect();
        let legend_room = |plot_w: f64| w - chrome_x - legend_gap - margin - plot_w as i32;
        let (square_w, max_legend_w) = (
            legend_room(plot_h as f64),
            legend_room(0.75 * plot_h as f64),
        );
        let max_legend_h = bh - 2 * margin;
        let mut measure = |t: &str, font: f64| {
            area.estimate_text_size(t, &TextStyle::from((FONT_FAMILY, font)))
                .map(|(tw, _)| tw as i32)
                .unwrap_or((t.len() as f64 * font) as i32)
        };
        layout_legend(
            &classes,
            map.show_counts && any,
            &curve_labels,
            square_w,
            max_legend_w.max(px(60.0)),
            max_legend_h,
            s,
            &mut measure,
        )
    }

    /// The sizes of the cells' patterns, the plot being `plot_w` x `plot_h` pixels over
    /// `xr` x `yr`: stripes narrow enough that a cell shows them.
    fn cell_pattern(
        &self,
        (xr, yr): ((f64, f64), (f64, f64)),
        (plot_w, plot_h): (i32, i32),
        s: f64,
    ) -> Pattern {
        let map = self.map;
        let g = &self.grid;
        let px = |v: f64| (v * s).round() as i32;
        let min_cell = |e: &[f64], span: f64, pixels: i32| {
            e.windows(2)
                .map(|w| (w[1] - w[0]) / span * f64::from(pixels))
                .fold(f64::INFINITY, f64::min)
        };
        let cell_px = min_cell(&g.x_edges, xr.1 - xr.0, plot_w).min(min_cell(
            &g.y_edges,
            yr.1 - yr.0,
            plot_h,
        ));
        let max_members = map
            .classes
            .iter()
            .map(|c| match &c.fill {
                ClassFill::Stripes(v) => v.len().max(1),
                _ => 1,
            })
            .max()
            .unwrap_or(1);
        Pattern {
            stripe: ((cell_px / max_members as f64).floor() as i32).clamp(2, px(6.0).max(2)),
            hatch_gap: px(7.0).max(4),
            hatch_w: px(1.5).max(1),
        }
    }

    /// Paints the cells onto `screen` (the plot in pixels of `chart`), merged into horizontal
    /// runs of equal class.
    fn paint_cells<DB: DrawingBackend>(
        &self,
        screen: &Area<DB>,
        chart: &Chart<'_, DB>,
        cell_pat: Pattern,
    ) -> Result<(), String> {
        let map = self.map;
        let g = &self.grid;
        let nx = map.axes.x.len();
        for (jj, &j) in g.y_order.iter().enumerate() {
            let (y_lo, y_hi) = (g.y_edges[jj], g.y_edges[jj + 1]);
            let mut ii = 0;
            while ii < nx {
                let k = map.cells[j * nx + g.x_order[ii]];
                let start = ii;
                ii += 1;
                while ii < nx && map.cells[j * nx + g.x_order[ii]] == k {
                    ii += 1;
                }
                let Some(cls) = map.classes.get(k) else {
                    continue;
                };
                let a = chart.backend_coord(&(g.x_edges[start], y_hi));
                let b = chart.backend_coord(&(g.x_edges[ii], y_lo));
                paint_fill(screen, a, b, cls.color, &cls.fill, cell_pat)?;
            }
        }
        Ok(())
    }

    /// Draws the boundaries in black onto `screen`, mapped to pixel polylines by `pixels`, at
    /// drawing scale `s`.
    fn draw_boundaries<DB: DrawingBackend>(
        &self,
        screen: &Area<DB>,
        s: f64,
        pixels: impl Fn(&[(f64, f64)]) -> Vec<Vec<(i32, i32)>>,
    ) -> Result<(), String> {
        let px = |v: f64| (v * s).round() as i32;
        let line_w = px(2.0).max(1) as u32;
        for line in &self.map.boundaries {
            for p in pixels(line) {
                screen
                    .draw(&PathElement::new(p, BLACK.stroke_width(line_w)))
                    .map_err(de)?;
            }
        }
        Ok(())
    }

    /// Draws `legend` with its top left corner at `(x0, y0)`: the swatches (the cells'
    /// patterns `cell_pat`, resized) and texts, at drawing scale `s`.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &Area<DB>,
        (legend, (x0, y0)): (&Legend, (i32, i32)),
        (cell_pat, s): (Pattern, f64),
    ) -> Result<(), String> {
        let map = self.map;
        let font: TextStyle = (FONT_FAMILY, legend.font).into();
        let text_style = font.color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
        let sw = legend.swatch;
        for e in &legend.entries {
            let (ex, ey) = (x0 + e.x, y0 + e.y);
            let mid = ey + sw / 2;
            let sample_w = match e.kind {
                EntryKind::Curve(_) => 2 * sw,
                _ => sw,
            };
            match e.kind {
                EntryKind::Class(k) => {
                    let c = &map.classes[k];
                    let members = match &c.fill {
                        ClassFill::Stripes(v) => v.len().max(1) as i32,
                        _ => 1,
                    };
                    let pat = Pattern {
                        stripe: (sw / (2 * members)).max(2),
                        ..cell_pat
                    };
                    paint_fill(area, (ex, ey), (ex + sw, ey + sw), c.color, &c.fill, pat)?;
                }
                EntryKind::Other => {
                    paint_fill(
                        area,
                        (ex, ey),
                        (ex + sw, ey + sw),
                        OTHER_BASE,
                        &ClassFill::Hatch(OTHER_HATCH),
                        Pattern {
                            hatch_gap: (sw / 3).max(3),
                            ..cell_pat
                        },
                    )?;
                }
                EntryKind::Curve(k) => draw_curve_sample(area, &map.curves[k], (ex, mid), sw, s)?,
            }
            if !matches!(e.kind, EntryKind::Curve(_)) {
                area.draw(&Rectangle::new(
                    [(ex, ey), (ex + sw, ey + sw)],
                    BLACK.stroke_width(1),
                ))
                .map_err(de)?;
            }
            area.draw(&Text::new(
                e.text.as_str(),
                (ex + sample_w + legend.gap, mid),
                text_style.clone(),
            ))
            .map_err(de)?;
        }
        Ok(())
    }
}
