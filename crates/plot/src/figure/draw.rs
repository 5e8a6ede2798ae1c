//! Drawing a figure, step by step: the chart and its axes, the series (lines, point clouds,
//! markers), the frame, the annotations, the notes ("no data", "SVG thinned") and the legend.

use std::path::{Path, PathBuf};

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::PlotError;
use crate::font::FONT_FAMILY;
use crate::save::{de, save_both, Area, Painter, Target};

use super::chrome::{draw_axes, draw_frame, rgb, scale_for, Chart};
use super::clip::{clip_polyline, to_pixels};
use super::cloud::{Cloud, Clouds};
use super::legend::{add_legend_entry, draw_series_labels};
use super::range::finite;
use super::series::{Figure, Series, Style};

/// Writes `base.png` and `base.svg` for `fig` and returns both paths.
///
/// A figure without any finite data is drawn with its axes and a "no data"
/// note (not an error).
pub fn save_figure(fig: &Figure, base: &Path) -> Result<Vec<PathBuf>, PlotError> {
    save_both(fig, (fig.width, fig.height), base)
}

impl Painter for Figure {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, target: Target) -> Result<(), String> {
        draw_figure(area, self, &self.title, target)
    }
}

/// Fixed series palette (matplotlib "tab10").
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Draws `fig` (without background fill) into `area`, using `title` as the
/// caption (panels prefix "(a) " etc.).
pub(crate) fn draw_figure<DB: DrawingBackend>(
    area: &Area<DB>,
    fig: &Figure,
    title: &str,
    target: Target,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let s = scale_for(w, h);
    let (xr, yr) = fig.ranges();

    let mut builder = ChartBuilder::on(area);
    builder
        .margin((14.0 * s) as u32)
        .margin_right((24.0 * s) as u32)
        .x_label_area_size((60.0 * s) as u32)
        .y_label_area_size((90.0 * s) as u32);
    if !title.is_empty() {
        builder.caption(title, (FONT_FAMILY, 26.0 * s));
    }
    let mut chart = builder
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)?;

    draw_axes(&mut chart, (&fig.x_label, &fig.y_label), (xr, yr), s, true)?;

    let screen = chart.plotting_area().use_screen_coord();
    let clouds = Clouds::build(&chart, fig, (xr, yr), target);
    let drew_something = draw_all_series(&mut chart, &screen, fig, &clouds, (xr, yr), s)?;

    draw_frame(&chart)?;
    draw_annotations(&chart, &screen, fig, (xr, yr), s)?;
    draw_notes(&chart, &screen, drew_something, &clouds, s)?;

    if fig.series.iter().any(|s| s.label.is_some()) {
        draw_series_labels(&mut chart, s)?;
    }
    Ok(())
}

/// Draws every series of `fig` onto `screen` (the plot in pixels of `chart`) and registers
/// the labelled ones for the legend; whether anything was drawn.
fn draw_all_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    screen: &Area<DB>,
    fig: &Figure,
    clouds: &Clouds,
    ranges: ((f64, f64), (f64, f64)),
    s: f64,
) -> Result<bool, String> {
    let line_w = ((2.0 * s).round() as u32).max(1);
    let mut drew_something = false;
    for (idx, (ser, cloud)) in fig.series.iter().zip(&clouds.clouds).enumerate() {
        let c = rgb(ser.color.unwrap_or(PALETTE[idx % PALETTE.len()]));
        match ser.style {
            Style::Line | Style::Dashed => {
                drew_something |= draw_line(chart, screen, ser, c, ranges, (line_w, s))?;
            }
            Style::Points { size } => {
                let cloud = cloud.as_ref().expect("cloud built for points");
                drew_something |= !cloud.runs.is_empty();
                draw_points(chart, screen, (cloud, clouds.stride), (size, c))?;
            }
            Style::Markers { size } => {
                let cloud = cloud.as_ref().expect("cloud built for markers");
                drew_something |= !cloud.runs.is_empty();
                draw_markers(screen, cloud, size, c, s)?;
            }
        }
        if let Some(label) = &ser.label {
            add_legend_entry(chart, label, ser.style, c, line_w, s)?;
        }
    }
    Ok(drew_something)
}

/// Draws the (solid or dashed) polyline of `ser` in colour `c`, `line_w` pixels wide at
/// drawing scale `s`, clipped to `xr` x `yr`; whether any piece was drawn.
fn draw_line<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    screen: &Area<DB>,
    ser: &Series,
    c: RGBColor,
    (xr, yr): ((f64, f64), (f64, f64)),
    (line_w, s): (u32, f64),
) -> Result<bool, String> {
    let mut drew_something = false;
    for piece in clip_polyline(&ser.points, xr, yr) {
        let px = to_pixels(chart, &piece);
        if px.len() < 2 {
            continue;
        }
        drew_something = true;
        if ser.style == Style::Line {
            screen
                .draw(&PathElement::new(px, c.stroke_width(line_w)))
                .map_err(de)?;
        } else {
            let dash = (9.0 * s).max(3.0) as i32;
            let gap = (6.0 * s).max(2.0) as i32;
            screen
                .draw(&DashedPathElement::new(
                    px,
                    dash,
                    gap,
                    c.stroke_width(line_w),
                ))
                .map_err(de)?;
        }
    }
    Ok(drew_something)
}

/// Draws every `stride`-th run of a point `cloud` with dots of `size` pixels in colour `c`:
/// squares (clamped to the plot) up to 3 pixels, filled circles above.
fn draw_points<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    screen: &Area<DB>,
    (cloud, stride): (&Cloud, usize),
    (size, c): (u32, RGBColor),
) -> Result<(), String> {
    let (pxr, pyr) = chart.plotting_area().get_pixel_range();
    let clamp_rect = |a: (i32, i32), b: (i32, i32)| {
        (
            (a.0.max(pxr.start), a.1.max(pyr.start)),
            (b.0.min(pxr.end), b.1.min(pyr.end)),
        )
    };
    let size = size.max(1) as i32;
    for &(x, y, len) in cloud.runs.iter().step_by(stride) {
        if size <= 3 {
            let off = size / 2;
            let (a, b) = clamp_rect(
                (x - off, y - off),
                (x - off + len - 1 + size, y - off + size),
            );
            screen
                .draw(&Rectangle::new([a, b], c.filled()))
                .map_err(de)?;
        } else {
            screen
                .draw(&Circle::new((x, y), size / 2, c.filled()))
                .map_err(de)?;
        }
    }
    Ok(())
}

/// Draws a marker (a circle of radius `size` with an "x" in it) in colour `c` at every pixel
/// of `cloud`, at drawing scale `s`.
fn draw_markers<DB: DrawingBackend>(
    screen: &Area<DB>,
    cloud: &Cloud,
    size: u32,
    c: RGBColor,
    s: f64,
) -> Result<(), String> {
    let r = size.max(2) as i32;
    let st = c.stroke_width(((1.5 * s).round() as u32).max(1));
    for &(x, y, _) in &cloud.runs {
        screen.draw(&Circle::new((x, y), r, st)).map_err(de)?;
        let d = (r * 7) / 10;
        screen
            .draw(&PathElement::new(vec![(x - d, y - d), (x + d, y + d)], st))
            .map_err(de)?;
        screen
            .draw(&PathElement::new(vec![(x - d, y + d), (x + d, y - d)], st))
            .map_err(de)?;
    }
    Ok(())
}

/// Writes the annotations of `fig` that lie inside the plot just right of and above their
/// points.
fn draw_annotations<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    screen: &Area<DB>,
    fig: &Figure,
    (xr, yr): ((f64, f64), (f64, f64)),
    s: f64,
) -> Result<(), String> {
    let note_font = (FONT_FAMILY, 15.0 * s).into_font();
    for a in &fig.annotations {
        if !finite((a.x, a.y)) || a.x < xr.0 || a.x > xr.1 || a.y < yr.0 || a.y > yr.1 {
            continue;
        }
        let (bx, by) = chart.backend_coord(&(a.x, a.y));
        let style = note_font
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        screen
            .draw(&Text::new(a.text.as_str(), (bx + 5, by - 4), style))
            .map_err(de)?;
    }
    Ok(())
}

/// The notes in the plot: "no data" in the middle when nothing was drawn, and in the corner
/// how the SVG's point clouds were thinned.
fn draw_notes<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    screen: &Area<DB>,
    drew_something: bool,
    clouds: &Clouds,
    s: f64,
) -> Result<(), String> {
    let (pxr, pyr) = chart.plotting_area().get_pixel_range();
    if !drew_something {
        let style = (FONT_FAMILY, 24.0 * s)
            .into_font()
            .color(&RGBColor(130, 130, 130))
            .pos(Pos::new(HPos::Center, VPos::Center));
        let centre = ((pxr.start + pxr.end) / 2, (pyr.start + pyr.end) / 2);
        screen
            .draw(&Text::new("no data", centre, style))
            .map_err(de)?;
    }

    let (stride, cloud_elems) = (clouds.stride, clouds.elems);
    if stride > 1 {
        let style = (FONT_FAMILY, 12.0 * s)
            .into_font()
            .color(&RGBColor(110, 110, 110))
            .pos(Pos::new(HPos::Right, VPos::Bottom));
        let text = format!("SVG thinned: 1 in {stride} of {cloud_elems} point elements");
        screen
            .draw(&Text::new(text, (pxr.end - 4, pyr.end - 4), style))
            .map_err(de)?;
    }
    Ok(())
}
