//! A figure's legend: an entry per labelled series (its glyph and label) in a box at the
//! upper right.

use plotters::prelude::*;

use crate::font::FONT_FAMILY;
use crate::save::de;

use super::chrome::Chart;
use super::series::Style;

/// Registers a legend entry (an empty series carrying the label and glyph).
pub(super) fn add_legend_entry<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    label: &str,
    style: Style,
    c: RGBColor,
    line_w: u32,
    s: f64,
) -> Result<(), String> {
    let len = (22.0 * s).max(10.0) as i32;
    let anno = chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(de)?;
    anno.label(label);
    match style {
        Style::Line => {
            anno.legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + len, y)], c.stroke_width(line_w))
            });
        }
        Style::Dashed => {
            anno.legend(move |(x, y)| {
                let st = c.stroke_width(line_w);
                let third = len / 3;
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (third, 0)], st)
                    + PathElement::new(vec![(2 * third, 0), (len, 0)], st)
            });
        }
        Style::Points { .. } => {
            let r = (3.0 * s).max(2.0) as i32;
            anno.legend(move |(x, y)| Circle::new((x + len / 2, y), r, c.filled()));
        }
        Style::Markers { size } => {
            let r = (size.max(2) as i32).min(len / 2);
            let st = c.stroke_width(((1.5 * s).round() as u32).max(1));
            anno.legend(move |(x, y)| {
                let d = (r * 7) / 10;
                EmptyElement::at((x + len / 2, y))
                    + Circle::new((0, 0), r, st)
                    + PathElement::new(vec![(-d, -d), (d, d)], st)
                    + PathElement::new(vec![(-d, d), (d, -d)], st)
            });
        }
    }
    Ok(())
}

/// Draws the legend box of the registered entries at the upper right of `chart`'s plot, at
/// drawing scale `s`.
pub(super) fn draw_series_labels<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    s: f64,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .margin((10.0 * s) as u32)
        .legend_area_size((28.0 * s) as u32)
        .label_font((FONT_FAMILY, 15.0 * s))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(de)
}
