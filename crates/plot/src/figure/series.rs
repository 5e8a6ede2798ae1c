//! What a figure is: its series (lines, dashed lines, point clouds, markers), annotations, axis
//! ranges and size.

use super::range::{axis_range, finite, valid_range, within};

/// Default picture width in pixels.
pub const DEFAULT_WIDTH: u32 = 1000;
/// Default picture height in pixels.
pub const DEFAULT_HEIGHT: u32 = 700;

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// Solid polyline through the points (broken at non-finite points).
    #[default]
    Line,
    /// Dashed polyline (e.g. unstable branches).
    Dashed,
    /// Small filled dots, for dense clouds such as bifurcation diagrams.
    /// `size` is the dot diameter in pixels: 1 = one pixel, 2–3 = squares,
    /// ≥ 4 = filled circles. Duplicate pixels are merged (see the crate docs).
    Points { size: u32 },
    /// Hollow circles with a centre cross, for a few special points
    /// (bifurcation points, critical speeds). `size` is the radius in pixels.
    Markers { size: u32 },
}

/// One data series of a [`Figure`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; the legend is drawn when any series has a label.
    pub label: Option<String>,
    /// Data points `(x, y)`; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// RGB colour; `None` picks from a fixed palette by series index.
    pub color: Option<(u8, u8, u8)>,
}

impl Series {
    /// A series with the given points and style, no label, palette colour.
    pub fn new(points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: None,
            points,
            style,
            color: None,
        }
    }
    /// A solid line.
    pub fn line(points: Vec<(f64, f64)>) -> Self {
        Self::new(points, Style::Line)
    }
    /// A dashed line.
    pub fn dashed(points: Vec<(f64, f64)>) -> Self {
        Self::new(points, Style::Dashed)
    }
    /// A cloud of dots of `size` pixels.
    pub fn points(points: Vec<(f64, f64)>, size: u32) -> Self {
        Self::new(points, Style::Points { size })
    }
    /// Hollow markers of radius `size` pixels.
    pub fn markers(points: Vec<(f64, f64)>, size: u32) -> Self {
        Self::new(points, Style::Markers { size })
    }
    /// Sets the legend label.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
    /// Sets the colour.
    pub fn with_color(mut self, color: (u8, u8, u8)) -> Self {
        self.color = Some(color);
        self
    }
}

/// A text note placed at data coordinates `(x, y)` (drawn just right of and
/// above the point; skipped when non-finite or outside the axis ranges).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    pub x: f64,
    pub y: f64,
    pub text: String,
}

impl Annotation {
    pub fn new(x: f64, y: f64, text: impl Into<String>) -> Self {
        Annotation {
            x,
            y,
            text: text.into(),
        }
    }
}

/// A single x–y figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub annotations: Vec<Annotation>,
    /// Explicit x range; `None` = finite data range plus 5% margin.
    pub x_range: Option<(f64, f64)>,
    /// Explicit y range; `None` = finite data range plus 5% margin (only
    /// points inside an explicit `x_range` count).
    pub y_range: Option<(f64, f64)>,
    /// Picture width in pixels (default [`DEFAULT_WIDTH`]).
    pub width: u32,
    /// Picture height in pixels (default [`DEFAULT_HEIGHT`]).
    pub height: u32,
}

impl Figure {
    /// An empty figure of the default size.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            annotations: Vec::new(),
            x_range: None,
            y_range: None,
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
        }
    }
    /// Adds a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
    /// Adds an annotation.
    pub fn with_annotation(mut self, annotation: Annotation) -> Self {
        self.annotations.push(annotation);
        self
    }
    /// Fixes the x range.
    pub fn with_x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }
    /// Fixes the y range.
    pub fn with_y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
    /// Sets the picture size in pixels.
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    /// The axis ranges that will be used: `(x_range, y_range)`.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        figure_ranges(self)
    }
}

fn figure_ranges(fig: &Figure) -> ((f64, f64), (f64, f64)) {
    let xr = valid_range(fig.x_range);
    let yr = valid_range(fig.y_range);
    let pts = || {
        fig.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|&p| finite(p))
    };
    let x = axis_range(xr, pts().filter(|p| within(p.1, yr)).map(|p| p.0));
    let y = axis_range(yr, pts().filter(|p| within(p.0, xr)).map(|p| p.1));
    (x, y)
}
