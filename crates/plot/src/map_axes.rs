//! The frame of a map over a 2-D parameter grid, and the check of a map's cell count.

use crate::error::PlotError;

/// The frame of a map over a 2-D parameter grid, shared by [`RegionMap`](crate::RegionMap) and
/// [`ScalarMap`](crate::ScalarMap): the title, the axis labels and the cell centres `x` and `y`
/// (in the order each map accepts, see there).
#[derive(Debug, Clone, PartialEq)]
pub struct MapAxes {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl MapAxes {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Self {
        MapAxes {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
        }
    }

    /// The grid's size, `(x.len(), y.len())`.
    pub(crate) fn grid(&self) -> (usize, usize) {
        (self.x.len(), self.y.len())
    }
}

/// Refuses `n` entries (`noun`, e.g. "cells") of a `what` (e.g. "region map") over an `nx` x
/// `ny` grid, unless `n` is `nx * ny`.
pub(crate) fn check_grid_len(
    what: &str,
    noun: &str,
    n: usize,
    (nx, ny): (usize, usize),
) -> Result<(), PlotError> {
    let want = nx * ny;
    if n != want {
        return Err(PlotError::Invalid {
            what: format!("{what} {noun}"),
            reason: format!("{n} {noun} for a {nx} x {ny} grid (expected {want})"),
        });
    }
    Ok(())
}
