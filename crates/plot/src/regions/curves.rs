//! Curves over a map (region or scalar): drawn on a white halo, dashed where asked, and their
//! legend samples.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::figure::chrome::rgb;
use crate::save::{de, Area};

use super::map::MapCurve;

/// The line width of curves on maps and in their legends, at drawing scale `s`.
pub(crate) fn curve_width(s: f64) -> u32 {
    ((3.5 * s).round() as i32).max(2) as u32
}

/// Draws `curves` on a white halo (dashed where asked), each mapped to pixel polylines by
/// `pixels`, at drawing scale `s`: the Hopf and fold curves on region maps, any curve on a
/// scalar map.
pub(crate) fn draw_curves<DB: DrawingBackend>(
    screen: &Area<DB>,
    curves: &[MapCurve],
    s: f64,
    pixels: impl Fn(&[(f64, f64)]) -> Vec<Vec<(i32, i32)>>,
) -> Result<(), String> {
    let px = |v: f64| (v * s).round() as i32;
    let curve_w = curve_width(s);
    let halo_w = curve_w + 2 * px(2.5).max(1) as u32;
    let (dash, dash_gap) = (px(14.0).max(4), px(8.0).max(3));
    for c in curves {
        for p in pixels(&c.points) {
            screen
                .draw(&PathElement::new(p.clone(), WHITE.stroke_width(halo_w)))
                .map_err(de)?;
            let style = rgb(c.color).stroke_width(curve_w);
            if c.dashed {
                screen
                    .draw(&DashedPathElement::new(p, dash, dash_gap, style))
                    .map_err(de)?;
            } else {
                screen.draw(&PathElement::new(p, style)).map_err(de)?;
            }
        }
    }
    Ok(())
}

/// The legend sample of curve `c`: a line two swatches (`sw` pixels) wide from `(x, y)`, in
/// the curve's colour and width at drawing scale `s`, dashed where the curve is.
pub(crate) fn draw_curve_sample<DB: DrawingBackend>(
    area: &Area<DB>,
    c: &MapCurve,
    (x, y): (i32, i32),
    sw: i32,
    s: f64,
) -> Result<(), String> {
    let p = vec![(x, y), (x + 2 * sw, y)];
    let style = rgb(c.color).stroke_width(curve_width(s));
    if c.dashed {
        area.draw(&DashedPathElement::new(p, sw * 2 / 5, sw / 4, style))
            .map_err(de)
    } else {
        area.draw(&PathElement::new(p, style)).map_err(de)
    }
}
