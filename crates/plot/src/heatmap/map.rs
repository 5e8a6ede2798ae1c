//! The scalar map itself: its cells' values, colour range, contour levels and overlays.

use crate::error::PlotError;
use crate::map_axes::MapAxes;
use crate::palette::Rgb;
use crate::regions::map::MapCurve;

use super::colormap::Colormap;
use super::levels::{auto_levels, levels_inside};

/// Default legend text for cells without a value.
pub const NO_VALUE_LABEL: &str = "no value";
/// Legend text for the markers when [`ScalarMap::marker_label`] is `None`.
pub const MARKER_LABEL: &str = "marked cells";
/// Most contour levels an explicit [`ScalarMap::contour_step`] may give.
pub const MAX_CONTOUR_LEVELS: usize = 100;

/// A marked cell (drawn as an "x" on a white halo).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    pub x: f64,
    pub y: f64,
}

impl Marker {
    pub fn new(x: f64, y: f64) -> Self {
        Marker { x, y }
    }
}

/// A labelled rectangle of a [`ScalarMap`]: `(label, (x_lo, x_hi), (y_lo, y_hi))`.
pub type LabelledBox = (String, (f64, f64), (f64, f64));

/// A map of a scalar over a 2-D parameter grid, see the [module](crate::heatmap) docs.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarMap {
    /// Title, axis labels and cell centres (`x` and `y` strictly ascending, finite).
    pub axes: MapAxes,
    /// Row-major: `values[j * x.len() + i]` is the value at `(x[i], y[j])`;
    /// `None` (or a non-finite value) = no value.
    pub values: Vec<Option<f64>>,
    /// Colour bar caption, e.g. "A_min [mm]".
    pub unit: String,
    pub colormap: Colormap,
    /// Colour range `(lo, hi)`, `lo <= hi`; `None` = min..max of the values.
    pub range: Option<(f64, f64)>,
    /// Contour lines at the multiples of this step inside the colour range;
    /// `None` = the nice step giving 5 to 10 levels.
    pub contour_step: Option<f64>,
    /// Marked cells (non-finite ones and those outside the grid are skipped).
    pub markers: Vec<Marker>,
    /// Legend text for the markers ([`MARKER_LABEL`] when `None`).
    pub marker_label: Option<String>,
    /// Curves drawn on a white halo over everything but the markers and
    /// points (e.g. [`MapCurve::hopf`], [`MapCurve::fold`]).
    pub curves: Vec<MapCurve>,
    /// Labelled rectangles outlined: `(label, (x_lo, x_hi), (y_lo, y_hi))`.
    pub boxes: Vec<LabelledBox>,
    /// Labelled closed outlines (dashed): `(label, vertices)`.
    pub polygons: Vec<(String, Vec<(f64, f64)>)>,
    /// Labelled points (filled circles): `(label, (x, y))`.
    pub points: Vec<(String, (f64, f64))>,
    /// Legend text for the cells without a value ([`NO_VALUE_LABEL`] from
    /// [`ScalarMap::new`]).
    pub no_value_label: String,
}

impl ScalarMap {
    /// A map with viridis, the automatic colour range and contour step, no
    /// overlays and the no-value label [`NO_VALUE_LABEL`].
    pub fn new(axes: MapAxes, values: Vec<Option<f64>>, unit: impl Into<String>) -> Self {
        ScalarMap {
            axes,
            values,
            unit: unit.into(),
            colormap: Colormap::Viridis,
            range: None,
            contour_step: None,
            markers: Vec::new(),
            marker_label: None,
            curves: Vec::new(),
            boxes: Vec::new(),
            polygons: Vec::new(),
            points: Vec::new(),
            no_value_label: NO_VALUE_LABEL.to_string(),
        }
    }
    /// Sets the colormap.
    pub fn with_colormap(mut self, colormap: Colormap) -> Self {
        self.colormap = colormap;
        self
    }
    /// Fixes the colour range.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    /// Contour lines every `step`.
    pub fn with_contour_step(mut self, step: f64) -> Self {
        self.contour_step = Some(step);
        self
    }
    /// Marks the cell at `(x, y)`.
    pub fn with_marker(mut self, x: f64, y: f64) -> Self {
        self.markers.push(Marker::new(x, y));
        self
    }
    /// Adds marked cells.
    pub fn with_markers(mut self, markers: impl IntoIterator<Item = Marker>) -> Self {
        self.markers.extend(markers);
        self
    }
    /// Sets the markers' legend text.
    pub fn with_marker_label(mut self, label: impl Into<String>) -> Self {
        self.marker_label = Some(label.into());
        self
    }
    /// Adds a labelled solid curve.
    pub fn with_curve(self, label: impl Into<String>, color: Rgb, points: Vec<(f64, f64)>) -> Self {
        self.with_map_curve(MapCurve::new(label, color, points))
    }
    /// Adds a curve (e.g. [`MapCurve::hopf`], [`MapCurve::fold`]).
    pub fn with_map_curve(mut self, curve: MapCurve) -> Self {
        self.curves.push(curve);
        self
    }
    /// Adds a labelled rectangle `x_range` × `y_range`.
    pub fn with_box(
        mut self,
        label: impl Into<String>,
        x_range: (f64, f64),
        y_range: (f64, f64),
    ) -> Self {
        self.boxes.push((label.into(), x_range, y_range));
        self
    }
    /// Adds a labelled closed outline.
    pub fn with_polygon(mut self, label: impl Into<String>, vertices: Vec<(f64, f64)>) -> Self {
        self.polygons.push((label.into(), vertices));
        self
    }
    /// Adds a labelled point.
    pub fn with_point(mut self, label: impl Into<String>, at: (f64, f64)) -> Self {
        self.points.push((label.into(), at));
        self
    }
    /// Sets the legend text for cells without a value.
    pub fn with_no_value_label(mut self, label: impl Into<String>) -> Self {
        self.no_value_label = label.into();
        self
    }

    /// The value of cell `(i, j)`, if it has a finite one.
    pub(super) fn value(&self, i: usize, j: usize) -> Option<f64> {
        self.values
            .get(j * self.axes.x.len() + i)
            .copied()
            .flatten()
            .filter(|v| v.is_finite())
    }

    /// The colour range used: [`ScalarMap::range`], else min..max of the
    /// finite values (`None` when there is none).
    ///
    /// Errors: [`PlotError::Invalid`] for a non-finite or reversed `range`.
    pub fn color_range(&self) -> Result<Option<(f64, f64)>, PlotError> {
        if let Some((lo, hi)) = self.range {
            if !lo.is_finite() || !hi.is_finite() || lo > hi {
                return Err(PlotError::Invalid {
                    what: "scalar map range".into(),
                    reason: format!("({lo}, {hi}) is not a finite range with lo <= hi"),
                });
            }
            return Ok(Some((lo, hi)));
        }
        let mut r: Option<(f64, f64)> = None;
        for v in self.values.iter().flatten().filter(|v| v.is_finite()) {
            r = Some(r.map_or((*v, *v), |(lo, hi)| (lo.min(*v), hi.max(*v))));
        }
        Ok(r)
    }

    /// The contour levels drawn (ascending, strictly inside the colour
    /// range; none for a constant map or one without values) and the step.
    ///
    /// Errors: those of [`ScalarMap::color_range`]; [`PlotError::Invalid`]
    /// for a `contour_step` that is not finite and positive or gives more
    /// than [`MAX_CONTOUR_LEVELS`] levels.
    pub fn contour_levels(&self) -> Result<(Vec<f64>, f64), PlotError> {
        let range = self.color_range()?;
        if let Some(step) = self.contour_step {
            if !step.is_finite() || step <= 0.0 {
                return Err(PlotError::Invalid {
                    what: "scalar map contour_step".into(),
                    reason: format!("{step} is not a finite positive step"),
                });
            }
            let Some((lo, hi)) = range else {
                return Ok((Vec::new(), step));
            };
            let n = (hi - lo) / step;
            if !n.is_finite() || n > MAX_CONTOUR_LEVELS as f64 + 1.0 {
                return Err(PlotError::Invalid {
                    what: "scalar map contour_step".into(),
                    reason: format!(
                        "{step} gives more than {MAX_CONTOUR_LEVELS} levels over {lo}..{hi}"
                    ),
                });
            }
            return Ok((levels_inside(lo, hi, step), step));
        }
        match range {
            Some((lo, hi)) if lo < hi => Ok(auto_levels(lo, hi)),
            _ => Ok((Vec::new(), 0.0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map of two cells side by side, without labels.
    fn two_cells(a: Option<f64>, b: Option<f64>) -> ScalarMap {
        ScalarMap::new(
            MapAxes::new("", "", "", vec![0.0, 1.0], vec![0.0]),
            vec![a, b],
            "",
        )
    }

    #[test]
    fn automatic_levels_are_nice_and_five_to_ten() {
        for (lo, hi) in [
            (0.0, 1.0),
            (0.0, 7.3),
            (52.3, 61.8),
            (-3.0, 0.37),
            (1.0e-4, 4.2e-4),
            (12.0, 12.0 + 99.0),
            (0.0, 5.0e6),
        ] {
            let map = two_cells(Some(lo), Some(hi));
            let (levels, step) = map.contour_levels().unwrap();
            assert!((5..=10).contains(&levels.len()), "{lo}..{hi}: {levels:?}");
            let m = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 2.5, 5.0].iter().any(|n| (m - n).abs() < 1e-9),
                "{lo}..{hi}: step {step}"
            );
            for l in &levels {
                assert!(*l > lo && *l < hi);
                assert!(((l / step) - (l / step).round()).abs() < 1e-9);
            }
        }
        // An explicit step; a constant map and an empty one have no levels.
        let map = two_cells(Some(0.0), Some(1.0)).with_contour_step(0.3);
        assert_eq!(map.contour_levels().unwrap().0.len(), 3);
        let constant = two_cells(Some(2.0), Some(2.0));
        assert_eq!(constant.color_range().unwrap(), Some((2.0, 2.0)));
        assert!(constant.contour_levels().unwrap().0.is_empty());
        let none = two_cells(None, None);
        assert_eq!(none.color_range().unwrap(), None);
        assert!(none.contour_levels().unwrap().0.is_empty());
        // Bad steps and ranges are refused, naming the field.
        for bad in [0.0, -1.0, f64::NAN, 1e-5] {
            let err = map
                .clone()
                .with_contour_step(bad)
                .contour_levels()
                .unwrap_err();
            assert!(
                matches!(&err, PlotError::Invalid { what, .. } if what.ends_with("contour_step")),
                "{err}"
            );
        }
        let err = map
            .clone()
            .with_range(2.0, 1.0)
            .contour_levels()
            .unwrap_err();
        assert!(
            matches!(&err, PlotError::Invalid { what, .. } if what.ends_with("range")),
            "{err}"
        );
    }
}
