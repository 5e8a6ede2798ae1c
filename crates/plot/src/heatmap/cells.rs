//! The cells of a scalar map: coloured by value through the colormap, runs of cells without a
//! value hatched gray.

use plotters::prelude::*;

use crate::figure::chrome::{rgb, Chart};
use crate::palette::{ClassFill, Rgb};
use crate::regions::fill::{paint_fill, Pattern};
use crate::save::{de, Area};

use super::colormap::colormap_rgb;
use super::prepared::Prepared;

/// Look of the cells without a value: light gray, hatched.
const NO_VALUE_BASE: Rgb = (236, 236, 236);
const NO_VALUE_HATCH: Rgb = (160, 160, 160);

/// The hatch of the cells without a value (in the plot, the colour bar and the legend) at
/// drawing scale `s`.
pub(super) fn no_value_pattern(s: f64) -> Pattern {
    let px = |v: f64| (v * s).round() as i32;
    Pattern {
        stripe: 2,
        hatch_gap: px(7.0).max(4),
        hatch_w: px(1.5).max(1),
    }
}

/// Fills the rectangle `a`–`b` (pixel edges, `a` top left) with the look of the cells without
/// a value.
pub(super) fn paint_no_value<DB: DrawingBackend>(
    area: &Area<DB>,
    a: (i32, i32),
    b: (i32, i32),
    hatch: Pattern,
) -> Result<(), String> {
    paint_fill(
        area,
        a,
        b,
        NO_VALUE_BASE,
        &ClassFill::Hatch(NO_VALUE_HATCH),
        hatch,
    )
}

impl Prepared<'_> {
    /// Paints the cells onto `screen` (the plot in pixels of `chart`); runs of cells without a
    /// value are hatched as one.
    pub(super) fn paint_cells<DB: DrawingBackend>(
        &self,
        (screen, chart): (&Area<DB>, &Chart<'_, DB>),
        hatch: Pattern,
    ) -> Result<(), String> {
        let map = self.map;
        let nx = map.axes.x.len();
        for j in 0..map.axes.y.len() {
            let (y_lo, y_hi) = (self.y_edges[j], self.y_edges[j + 1]);
            let mut i = 0;
            while i < nx {
                let start = i;
                match map.value(i, j) {
                    Some(v) => {
                        i += 1;
                        let a = chart.backend_coord(&(self.x_edges[start], y_hi));
                        let b = chart.backend_coord(&(self.x_edges[i], y_lo));
                        let c = colormap_rgb(map.colormap, self.t(v));
                        screen
                            .draw(&Rectangle::new([a, b], rgb(c).filled()))
                            .map_err(de)?;
                    }
                    None => {
                        while i < nx && map.value(i, j).is_none() {
                            i += 1;
                        }
                        let a = chart.backend_coord(&(self.x_edges[start], y_hi));
                        let b = chart.backend_coord(&(self.x_edges[i], y_lo));
                        paint_no_value(screen, a, b, hatch)?;
                    }
                }
            }
        }
        Ok(())
    }
}
