//! What every picture shares: colours, the drawing scale, the title, the chart with its axes,
//! ticks and frame.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::font::FONT_FAMILY;
use crate::map_axes::MapAxes;
use crate::save::{de, Area};

pub(crate) fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Font/size scale for an area of `w` × `h` pixels (1.0 at 1000 × 700).
pub(crate) fn scale_for(w: u32, h: u32) -> f64 {
    (f64::from(w) / 1000.0)
        .min(f64::from(h) / 700.0)
        .clamp(0.6, 3.0)
}

/// Draws `title` centred at the top of `area` (`w` pixels wide, drawing scale `s`), shrunk by
/// steps of 10 % (down to 8 px) until it fits within `margin` on both sides; returns the height
/// it takes, 0 for an empty title.
pub(crate) fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    w: i32,
    margin: i32,
    s: f64,
) -> Result<i32, String> {
    if title.is_empty() {
        return Ok(0);
    }
    let mut size = 26.0 * s;
    let mut font: TextStyle = (FONT_FAMILY, size).into();
    let (mut tw, mut th) = area.estimate_text_size(title, &font).map_err(de)?;
    while tw as i32 > w - 2 * margin && size > 8.0 {
        size *= 0.9;
        font = (FONT_FAMILY, size).into();
        (tw, th) = area.estimate_text_size(title, &font).map_err(de)?;
    }
    let pad = (6.0 * s).round() as i32;
    area.draw(&Text::new(
        title,
        (w / 2, pad),
        font.color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(de)?;
    Ok(th as i32 + 2 * pad)
}

/// A chart with data coordinates in both axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart over `xr` x `yr` in `area`, `margin` pixels inside its edges, with label areas of
/// `x_area` pixels below and `y_area` pixels left of the plot (the maps' layout: no caption).
pub(crate) fn map_chart<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    margin: i32,
    (x_area, y_area): (i32, i32),
    (xr, yr): ((f64, f64), (f64, f64)),
) -> Result<Chart<'a, DB>, String> {
    ChartBuilder::on(area)
        .margin(margin as u32)
        .x_label_area_size(x_area as u32)
        .y_label_area_size(y_area as u32)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)
}

/// The axes of `chart` over `xr` x `yr` at drawing scale `s`: about 8 tick labels a side
/// ([`tick_label`]), the axis descriptions `labels` (x, y) and, where `grid`, a light grid
/// (the maps have none).
pub(crate) fn draw_axes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    labels: (&str, &str),
    (xr, yr): ((f64, f64), (f64, f64)),
    s: f64,
    grid: bool,
) -> Result<(), String> {
    let x_fmt = move |v: &f64| tick_label(*v, xr);
    let y_fmt = move |v: &f64| tick_label(*v, yr);
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(labels.0)
        .y_desc(labels.1)
        .axis_desc_style((FONT_FAMILY, 20.0 * s))
        .label_style((FONT_FAMILY, 15.0 * s))
        .x_labels(8)
        .y_labels(8);
    if grid {
        mesh.bold_line_style(RGBColor(220, 220, 220))
            .light_line_style(RGBColor(240, 240, 240));
    } else {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(de)
}

/// The axes of a map's `chart` over `xr` x `yr` at drawing scale `s`, described by the map's
/// axis labels, without a grid, and the frame round its plot.
pub(crate) fn draw_map_axes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    axes: &MapAxes,
    ranges: ((f64, f64), (f64, f64)),
    s: f64,
) -> Result<(), String> {
    draw_axes(chart, (&axes.x_label, &axes.y_label), ranges, s, false)?;
    draw_frame(chart)
}

/// The black frame around `chart`'s plot area.
pub(crate) fn draw_frame<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> Result<(), String> {
    let (pxr, pyr) = chart.plotting_area().get_pixel_range();
    chart
        .plotting_area()
        .use_screen_coord()
        .draw(&Rectangle::new(
            [(pxr.start, pyr.start), (pxr.end - 1, pyr.end - 1)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)
}

/// Tick label for `v` on an axis spanning `range` (about 8 labels):
/// fixed-point with just enough decimals for the tick step, or scientific
/// notation for very large or very small magnitudes.
pub(crate) fn tick_label(v: f64, range: (f64, f64)) -> String {
    let span = (range.1 - range.0).abs();
    let mag = range.0.abs().max(range.1.abs());
    if !v.is_finite() || !span.is_finite() || span == 0.0 {
        return format!("{v}");
    }
    let step = span / 8.0;
    let s = if v == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&mag) {
        let digits = ((mag / step).log10().ceil() as i64).clamp(1, 6) as usize;
        format!("{v:.digits$e}")
    } else {
        let decimals = ((-step.log10()).ceil() as i64).clamp(0, 8) as usize;
        format!("{v:.decimals$}")
    };
    // Avoid "-0", "-0.00".
    strip_minus_zero(s)
}

/// `s` without the minus of a negative zero ("-0", "-0.00").
pub(crate) fn strip_minus_zero(s: String) -> String {
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(0.5, (-1.0, 1.0)), "0.5");
        assert_eq!(tick_label(-0.0, (-1.0, 1.0)), "0");
        assert_eq!(tick_label(-1e-17, (-1.0, 1.0)), "0.0");
        assert_eq!(tick_label(4.0, (0.0, 10.0)), "4");
        assert_eq!(tick_label(0.0012, (0.0, 0.002)), "0.0012");
        assert_eq!(tick_label(1.2e-4, (0.0, 2e-4)), "1.2e-4");
        assert_eq!(tick_label(2.5e5, (0.0, 1e6)), "2.5e5");
        assert_eq!(tick_label(42.5, (40.0, 45.0)), "42.5");
    }
}
