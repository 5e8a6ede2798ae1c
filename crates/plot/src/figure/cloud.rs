//! Point clouds: the points and markers of a series rasterised onto the plot's pixel grid
//! (duplicates dropped, runs merged), and the SVG's thinning of dense clouds.

use plotters::prelude::*;

use crate::save::Target;

use super::chrome::Chart;
use super::clip::Pt;
use super::range::finite;
use super::series::{Figure, Style};

/// Upper bound on the number of SVG elements used to draw the
/// [`Style::Points`] series of one figure (or panel). Beyond it the SVG is
/// thinned (the PNG never is; [`Style::Markers`] are never thinned).
pub const SVG_MAX_POINT_ELEMENTS: usize = 100_000;

/// Pixels of a point/marker series, deduplicated on the plot's pixel grid
/// and grouped into horizontal runs `(x0, y, len)`, row by row.
pub(super) struct Cloud {
    pub(super) runs: Vec<(i32, i32, i32)>,
}

impl Cloud {
    pub(super) fn build<DB: DrawingBackend>(
        chart: &Chart<'_, DB>,
        points: &[Pt],
        xr: (f64, f64),
        yr: (f64, f64),
        merge_runs: bool,
    ) -> Cloud {
        let (pxr, pyr) = chart.plotting_area().get_pixel_range();
        let (x0, y0) = (pxr.start, pyr.start);
        let w = (pxr.end - pxr.start).max(1) as usize;
        let h = (pyr.end - pyr.start).max(1) as usize;
        let mut bits = vec![0u64; (w * h).div_ceil(64)];
        let mut any = false;
        for &p in points {
            if !finite(p) || p.0 < xr.0 || p.0 > xr.1 || p.1 < yr.0 || p.1 > yr.1 {
                continue;
            }
            let (bx, by) = chart.backend_coord(&p);
            let i = (bx - x0).clamp(0, w as i32 - 1) as usize;
            let j = (by - y0).clamp(0, h as i32 - 1) as usize;
            let k = j * w + i;
            bits[k / 64] |= 1 << (k % 64);
            any = true;
        }
        let mut runs = Vec::new();
        if any {
            for j in 0..h {
                let mut i = 0;
                while i < w {
                    let k = j * w + i;
                    if bits[k / 64] >> (k % 64) & 1 == 0 {
                        i += 1;
                        continue;
                    }
                    let start = i;
                    i += 1;
                    if merge_runs {
                        while i < w && {
                            let k = j * w + i;
                            bits[k / 64] >> (k % 64) & 1 == 1
                        } {
                            i += 1;
                        }
                    }
                    runs.push((x0 + start as i32, y0 + j as i32, (i - start) as i32));
                }
            }
        }
        Cloud { runs }
    }
}

/// The clouds of a figure's series (`None` for a line), and the SVG's thinning of them.
pub(super) struct Clouds {
    pub(super) clouds: Vec<Option<Cloud>>,
    /// Elements of the `Points` clouds, and the stride (1: none left out) at which they are
    /// drawn.
    pub(super) elems: usize,
    pub(super) stride: usize,
}

impl Clouds {
    /// The clouds of `fig`'s series in `chart` over `xr` x `yr`, computed up front so that the
    /// SVG thinning stride (for `target`) is shared fairly.
    pub(super) fn build<DB: DrawingBackend>(
        chart: &Chart<'_, DB>,
        fig: &Figure,
        (xr, yr): ((f64, f64), (f64, f64)),
        target: Target,
    ) -> Clouds {
        let clouds: Vec<Option<Cloud>> = fig
            .series
            .iter()
            .map(|ser| match ser.style {
                Style::Points { size } => {
                    Some(Cloud::build(chart, &ser.points, xr, yr, size.max(1) <= 3))
                }
                Style::Markers { .. } => Some(Cloud::build(chart, &ser.points, xr, yr, false)),
                _ => None,
            })
            .collect();
        // Only dense `Points` clouds are thinned; markers are always complete.
        let cloud_elems: usize = fig
            .series
            .iter()
            .zip(&clouds)
            .filter(|(ser, _)| matches!(ser.style, Style::Points { .. }))
            .filter_map(|(_, c)| c.as_ref())
            .map(|c| c.runs.len())
            .sum();
        let stride = if target == Target::Svg && cloud_elems > SVG_MAX_POINT_ELEMENTS {
            cloud_elems.div_ceil(SVG_MAX_POINT_ELEMENTS)
        } else {
            1
        };

        Clouds {
            clouds,
            elems: cloud_elems,
            stride,
        }
    }
}
