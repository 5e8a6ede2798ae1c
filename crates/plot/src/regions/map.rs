//! The region map itself: its classes and their looks, its cells, boundaries and curves.

use crate::map_axes::MapAxes;
use crate::palette::{class_color, class_fill, ClassFill, Rgb};

/// Label of the Hopf curve ([`MapCurve::hopf`]).
pub const HOPF_LABEL: &str = "Hopf (v_L)";
/// Label of the fold curve ([`MapCurve::fold`]).
pub const FOLD_LABEL: &str = "fold (nonlinear critical speed)";

/// Name, colour and fill of one class of a [`RegionMap`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClassStyle {
    pub label: String,
    /// The cell colour (for [`ClassFill::Stripes`], the first stripe's).
    pub color: Rgb,
    /// How cells are filled over `color`.
    pub fill: ClassFill,
    /// The count shown in the legend ("1-2-2 (57)"); `None` counts the
    /// map's cells of this class.
    pub count: Option<usize>,
}

impl ClassStyle {
    /// A plain class of the given colour.
    pub fn new(label: impl Into<String>, color: Rgb) -> Self {
        ClassStyle {
            label: label.into(),
            color,
            fill: ClassFill::Solid,
            count: None,
        }
    }
    /// A class coloured and filled by the project palette:
    /// [`class_color`] and [`class_fill`] of its label (stripes of the
    /// members' colours for a coexistence set "A + B").
    pub fn auto(label: impl Into<String>) -> Self {
        let label = label.into();
        ClassStyle {
            color: class_color(&label),
            fill: class_fill(&label),
            label,
            count: None,
        }
    }
    /// Sets the fill.
    pub fn with_fill(mut self, fill: ClassFill) -> Self {
        self.fill = fill;
        self
    }
    /// Sets the count shown in the legend (instead of the map's cell count).
    pub fn with_count(mut self, count: usize) -> Self {
        self.count = Some(count);
        self
    }
}

/// A map of classes over a 2-D parameter grid.
///
/// `x` and `y`, the map's [`MapAxes`], are cell centres (any order, finite,
/// no duplicates; cell edges are the midpoints between neighbours, the outer
/// cells extend by half their neighbour spacing). `cells[j * x.len() + i]` is
/// the index into `classes` of the cell at `(x[i], y[j])`; an index
/// `>= classes.len()` (e.g. `usize::MAX` for "not computed") leaves the cell
/// blank (white).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionMap {
    /// Title, axis labels and cell centres.
    pub axes: MapAxes,
    pub cells: Vec<usize>,
    /// The classes, in legend order (the legend lists those with cells).
    pub classes: Vec<ClassStyle>,
    /// Polylines drawn on top of the cells (black); non-finite points break
    /// a line, parts outside the grid are clipped.
    pub boundaries: Vec<Vec<(f64, f64)>>,
    /// Labelled curves drawn over the cells and boundaries (e.g. traced
    /// bifurcation curves), each with a legend entry below the classes.
    pub curves: Vec<MapCurve>,
    /// Whether legend entries show their cell counts ("1-2-2 (57)");
    /// `true` from [`RegionMap::new`].
    pub show_counts: bool,
}

/// A labelled polyline of a [`RegionMap`] (clipped like the boundaries),
/// drawn on a white halo.
#[derive(Debug, Clone, PartialEq)]
pub struct MapCurve {
    pub label: String,
    pub color: Rgb,
    pub points: Vec<(f64, f64)>,
    /// Dashed (the colour and the halo's white in turn) instead of solid.
    pub dashed: bool,
}

impl MapCurve {
    /// A solid curve.
    pub fn new(label: impl Into<String>, color: Rgb, points: Vec<(f64, f64)>) -> Self {
        MapCurve {
            label: label.into(),
            color,
            points,
            dashed: false,
        }
    }
    /// The same curve, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    /// The Hopf curve (linear critical speed v_L): black, solid, labelled
    /// [`HOPF_LABEL`].
    pub fn hopf(points: Vec<(f64, f64)>) -> Self {
        MapCurve::new(HOPF_LABEL, (0, 0, 0), points)
    }
    /// The fold curve of the period-1 family (nonlinear critical speed):
    /// black, dashed, labelled [`FOLD_LABEL`].
    pub fn fold(points: Vec<(f64, f64)>) -> Self {
        MapCurve::new(FOLD_LABEL, (0, 0, 0), points).dashed()
    }
}

impl RegionMap {
    pub fn new(axes: MapAxes, cells: Vec<usize>, classes: Vec<ClassStyle>) -> Self {
        RegionMap {
            axes,
            cells,
            classes,
            boundaries: Vec::new(),
            curves: Vec::new(),
            show_counts: true,
        }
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
    /// Adds a boundary polyline.
    pub fn with_boundary(mut self, line: Vec<(f64, f64)>) -> Self {
        self.boundaries.push(line);
        self
    }
    /// Legend entries without cell counts.
    pub fn without_counts(mut self) -> Self {
        self.show_counts = false;
        self
    }
    /// The number of cells of each class (`classes` order; blank cells are
    /// not counted).
    pub fn cell_counts(&self) -> Vec<usize> {
        let mut n = vec![0; self.classes.len()];
        for &c in &self.cells {
            if let Some(k) = n.get_mut(c) {
                *k += 1;
            }
        }
        n
    }
    /// The count each class's legend entry shows: [`ClassStyle::count`] where
    /// set, else its number of cells.
    pub fn class_counts(&self) -> Vec<usize> {
        self.cell_counts()
            .into_iter()
            .zip(&self.classes)
            .map(|(n, c)| c.count.unwrap_or(n))
            .collect()
    }
}
