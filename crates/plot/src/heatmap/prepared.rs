//! A scalar map checked and ready to paint (cell edges, colour range, contour levels and
//! lines), and the `save_scalar_map` entry points.

use std::path::{Path, PathBuf};

use crate::error::PlotError;
use crate::map_axes::check_grid_len;
use crate::regions::{REGION_MAP_HEIGHT, REGION_MAP_WIDTH};
use crate::save::save_both;

use super::contour::contour_lines;
use super::map::ScalarMap;

/// Width in pixels of a scalar map drawn by [`save_scalar_map`] (that of a
/// region map).
pub const SCALAR_MAP_WIDTH: u32 = REGION_MAP_WIDTH;
/// Height in pixels of a scalar map drawn by [`save_scalar_map`].
pub const SCALAR_MAP_HEIGHT: u32 = REGION_MAP_HEIGHT;

/// Writes `base.png` and `base.svg` ([`SCALAR_MAP_WIDTH`] ×
/// [`SCALAR_MAP_HEIGHT`] px) for `map`.
///
/// All-`None` and constant maps draw (a constant map in one colour, without
/// contours, its colour bar showing the single value).
///
/// Errors: [`PlotError::Empty`] when `x` or `y` is empty;
/// [`PlotError::Invalid`] (naming the field) when `x` or `y` is not finite
/// and strictly ascending, `values.len() != x.len() * y.len()`, or `range` /
/// `contour_step` is invalid (see [`ScalarMap::contour_levels`]).
pub fn save_scalar_map(map: &ScalarMap, base: &Path) -> Result<Vec<PathBuf>, PlotError> {
    save_scalar_map_sized(map, SCALAR_MAP_WIDTH, SCALAR_MAP_HEIGHT, base)
}

/// [`save_scalar_map`] with an explicit picture size.
pub fn save_scalar_map_sized(
    map: &ScalarMap,
    width: u32,
    height: u32,
    base: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let prepared = Prepared::new(map)?;
    save_both(&prepared, (width, height), base)
}

/// Cell edges of strictly ascending, finite centres `v` (field `what`).
fn edges(v: &[f64], what: &str) -> Result<Vec<f64>, PlotError> {
    if v.is_empty() {
        return Err(PlotError::Empty {
            what: format!("scalar map without {what} cell centres"),
        });
    }
    let invalid = |reason: String| PlotError::Invalid {
        what: format!("scalar map {what}"),
        reason,
    };
    if let Some(k) = v.iter().position(|a| !a.is_finite()) {
        return Err(invalid(format!("{what}[{k}] = {} is not finite", v[k])));
    }
    if let Some(k) = v.windows(2).position(|w| w[0] >= w[1]) {
        return Err(invalid(format!(
            "not strictly ascending: {what}[{}] = {} after {what}[{k}] = {}",
            k + 1,
            v[k + 1],
            v[k]
        )));
    }
    let n = v.len();
    let mut e = Vec::with_capacity(n + 1);
    if n == 1 {
        let d = if v[0] != 0.0 { v[0].abs() * 0.05 } else { 0.5 };
        e.extend([v[0] - d, v[0] + d]);
    } else {
        e.push(v[0] - 0.5 * (v[1] - v[0]));
        e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    }
    if e.iter().any(|a| !a.is_finite()) || e.windows(2).any(|w| w[0] >= w[1]) {
        return Err(invalid("values too large".into()));
    }
    Ok(e)
}

/// A map checked and ready to paint.
pub(super) struct Prepared<'a> {
    pub(super) map: &'a ScalarMap,
    pub(super) x_edges: Vec<f64>,
    pub(super) y_edges: Vec<f64>,
    pub(super) range: Option<(f64, f64)>,
    pub(super) levels: Vec<f64>,
    pub(super) step: f64,
    pub(super) lines: Vec<Vec<Vec<(f64, f64)>>>,
}

impl<'a> Prepared<'a> {
    fn new(map: &'a ScalarMap) -> Result<Self, PlotError> {
        let x_edges = edges(&map.axes.x, "x")?;
        let y_edges = edges(&map.axes.y, "y")?;
        check_grid_len("scalar map", "values", map.values.len(), map.axes.grid())?;
        let range = map.color_range()?;
        let (levels, step) = map.contour_levels()?;
        let lines = levels
            .iter()
            .map(|&l| contour_lines(&map.axes.x, &map.axes.y, &map.values, l))
            .collect();
        Ok(Prepared {
            map,
            x_edges,
            y_edges,
            range,
            levels,
            step,
            lines,
        })
    }

    /// Position of `v` in the colour range (0.5 for a constant map).
    pub(super) fn t(&self, v: f64) -> f64 {
        match self.range {
            Some((lo, hi)) if hi > lo => (v - lo) / (hi - lo),
            _ => 0.5,
        }
    }

    /// The plot's data ranges `(x, y)`: from the first to the last cell edge.
    pub(super) fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        (
            (self.x_edges[0], self.x_edges[self.x_edges.len() - 1]),
            (self.y_edges[0], self.y_edges[self.y_edges.len() - 1]),
        )
    }
}
