//! A region map's cell geometry: the centres in sorted order and the cell edges between them.

use crate::error::PlotError;
use crate::map_axes::check_grid_len;

use super::map::RegionMap;

/// Cell geometry in sorted order.
pub(super) struct Grid {
    pub(super) x_order: Vec<usize>,
    pub(super) x_edges: Vec<f64>,
    pub(super) y_order: Vec<usize>,
    pub(super) y_edges: Vec<f64>,
}

fn edges(v: &[f64], what: &str) -> Result<(Vec<usize>, Vec<f64>), PlotError> {
    if v.is_empty() {
        return Err(PlotError::Empty {
            what: format!("region map without {what} cell centres"),
        });
    }
    if let Some(bad) = v.iter().find(|a| !a.is_finite()) {
        return Err(PlotError::Invalid {
            what: format!("region map {what} centres"),
            reason: format!("non-finite value {bad}"),
        });
    }
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let s: Vec<f64> = order.iter().map(|&i| v[i]).collect();
    if let Some(w) = s.windows(2).find(|w| w[0] >= w[1]) {
        return Err(PlotError::Invalid {
            what: format!("region map {what} centres"),
            reason: format!("repeated value {}", w[0]),
        });
    }
    let n = s.len();
    let mut e = Vec::with_capacity(n + 1);
    if n == 1 {
        let d = if s[0] != 0.0 { s[0].abs() * 0.05 } else { 0.5 };
        e.push(s[0] - d);
        e.push(s[0] + d);
    } else {
        e.push(s[0] - 0.5 * (s[1] - s[0]));
        for w in s.windows(2) {
            e.push(0.5 * (w[0] + w[1]));
        }
        e.push(s[n - 1] + 0.5 * (s[n - 1] - s[n - 2]));
    }
    if e.iter().any(|a| !a.is_finite()) {
        return Err(PlotError::Invalid {
            what: format!("region map {what} centres"),
            reason: "values too large".into(),
        });
    }
    Ok((order, e))
}

impl Grid {
    pub(super) fn new(map: &RegionMap) -> Result<Grid, PlotError> {
        let (x_order, x_edges) = edges(&map.axes.x, "x")?;
        let (y_order, y_edges) = edges(&map.axes.y, "y")?;
        let grid = map.axes.grid();
        check_grid_len("region map", "cells", map.cells.len(), grid)?;
        Ok(Grid {
            x_order,
            x_edges,
            y_order,
            y_edges,
        })
    }
}
