//! Scalar maps: a grid of cells, each coloured by a continuous value through
//! a perceptually uniform colormap ([`Colormap::Viridis`],
//! [`Colormap::Cividis`]), with labelled contour lines, a colour bar and
//! overlays (marked cells, [`MapCurve`]s, labelled boxes, outlines and
//! points). For maps such as "the instability speed over (K_px, K_py)" or
//! "the smallest disturbance amplitude that starts hunting over (v, K_py)".
//!
//! # Layout
//!
//! Like a [region map](crate::regions), a scalar map is drawn at a fixed
//! size ([`SCALAR_MAP_WIDTH`] × [`SCALAR_MAP_HEIGHT`] for
//! [`save_scalar_map`]): the title spans the picture, the plot area is close
//! to square (its width between 0.75 and 1.15 times its height), the colour
//! bar stands right of it (ticks at the contour levels, the unit caption
//! along it) and the legend takes the rest on the right. The legend lists
//! the boxes, outlines, points, the markers, the no-value swatch (only when
//! a cell has no value) and the curves; it uses a smaller font, shortens
//! texts ("…") and finally lists "… k more" rather than overlap the plot.
//!
//! # Cells
//!
//! `x` and `y` are cell centres, strictly ascending (not necessarily
//! uniform); each cell spans halfway to its neighbours (the outer cells
//! extend by half their neighbour spacing). A cell without a value (`None`,
//! or a non-finite value) is drawn light gray and hatched. Values outside an
//! explicit colour range get the colour of the nearer end.
//!
//! # Contours
//!
//! [`contour_lines`] runs marching squares on the cell centres. The levels
//! are the multiples of the step strictly inside the colour range: an
//! explicit [`ScalarMap::contour_step`], or the "nice" step
//! (1, 2, 2.5, 5 × 10^k, see [`nice_step`]) giving 5 to 10 levels. Every
//! level is written on one of its lines at least (more on long lines, where
//! the labels do not collide).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use crate::figure::{
    draw_axes, draw_frame, draw_title, map_chart, polyline_pixels, rgb, scale_for,
};
use crate::font::FONT_FAMILY;
use crate::palette::{ClassFill, Rgb};
use crate::regions::{
    draw_curve_sample, draw_curves, paint_fill, MapCurve, Pattern, REGION_MAP_HEIGHT,
    REGION_MAP_WIDTH,
};
use crate::{de, save_both, Area, Painter, PlotError, Target};

/// Width in pixels of a scalar map drawn by [`save_scalar_map`] (that of a
/// region map).
pub const SCALAR_MAP_WIDTH: u32 = REGION_MAP_WIDTH;
/// Height in pixels of a scalar map drawn by [`save_scalar_map`].
pub const SCALAR_MAP_HEIGHT: u32 = REGION_MAP_HEIGHT;
/// Default legend text for cells without a value.
pub const NO_VALUE_LABEL: &str = "no value";
/// Legend text for the markers when [`ScalarMap::marker_label`] is `None`.
pub const MARKER_LABEL: &str = "marked cells";
/// Most contour levels an explicit [`ScalarMap::contour_step`] may give.
pub const MAX_CONTOUR_LEVELS: usize = 100;

/// Look of the cells without a value: light gray, hatched.
const NO_VALUE_BASE: Rgb = (236, 236, 236);
const NO_VALUE_HATCH: Rgb = (160, 160, 160);
/// Colours of the boxes, outlines and points, in that order (none of them
/// occurs in viridis or cividis).
const FEATURE_COLORS: [Rgb; 5] = [
    (220, 20, 60),
    (255, 127, 14),
    (255, 255, 255),
    (227, 119, 194),
    (0, 0, 0),
];

/// A perceptually uniform colormap, tabulated from matplotlib (256 entries,
/// linearly interpolated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Dark purple (#440154) through teal to yellow (#fde725).
    #[default]
    Viridis,
    /// Dark blue (#00224e) through gray to yellow (#fee838); also readable
    /// with red–green colour blindness.
    Cividis,
}

/// The colour of `t` (clamped to `[0, 1]`; `NaN` gives the low end) in `map`:
/// matplotlib's 256-entry table, linearly interpolated between entries
/// (`t = k / 255` is entry `k`).
pub fn colormap_rgb(map: Colormap, t: f64) -> Rgb {
    let table: &[[f64; 3]; 256] = match map {
        Colormap::Viridis => &VIRIDIS,
        Colormap::Cividis => &CIVIDIS,
    };
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let pos = t * 255.0;
    let i = (pos.floor() as usize).min(254);
    let f = pos - i as f64;
    let c = |k: usize| {
        let v = table[i][k] + f * (table[i + 1][k] - table[i][k]);
        (v * 255.0).round().clamp(0.0, 255.0) as u8
    };
    (c(0), c(1), c(2))
}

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

/// A map of a scalar over a 2-D parameter grid, see the [module](self) docs.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Cell centres, strictly ascending, finite.
    pub x: Vec<f64>,
    /// Cell centres, strictly ascending, finite.
    pub y: Vec<f64>,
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
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        values: Vec<Option<f64>>,
        unit: impl Into<String>,
    ) -> Self {
        ScalarMap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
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
    fn value(&self, i: usize, j: usize) -> Option<f64> {
        self.values
            .get(j * self.x.len() + i)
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

/// The nice step (1, 2, 2.5 or 5 × 10^k) closest above `|hi - lo| /
/// target_levels`: the smallest such step with at most `target_levels`
/// steps across the span (so between `target_levels / 2` and
/// `target_levels`). `0` when the span is zero or not finite.
pub fn nice_step(lo: f64, hi: f64, target_levels: usize) -> f64 {
    let span = (hi - lo).abs();
    if !span.is_finite() || span == 0.0 {
        return 0.0;
    }
    let raw = span / target_levels.max(1) as f64;
    let k = raw.log10().floor() as i32;
    for kk in [k - 1, k, k + 1] {
        for m in [1.0, 2.0, 2.5, 5.0] {
            let s = step_of(m, kk);
            if s >= raw * (1.0 - 1e-9) {
                return s;
            }
        }
    }
    step_of(1.0, k + 2)
}

/// `m × 10^k`, correctly rounded for the usual decimal steps.
fn step_of(m: f64, k: i32) -> f64 {
    if k >= 0 {
        m * 10f64.powi(k)
    } else {
        m / 10f64.powi(-k)
    }
}

/// The multiples of `step` strictly inside `(lo, hi)` (those within
/// `1e-9 · step` of an end left out).
fn levels_inside(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let eps = 1e-9 * step;
    let (k0, k1) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (k0..=k1)
        .map(|k| k as f64 * step)
        .filter(|&v| v > lo + eps && v < hi - eps)
        .collect()
}

/// The levels and step of the coarsest nice step giving 5 to 10 levels
/// inside `(lo, hi)`; [`nice_step`] for 10 levels when none does.
fn auto_levels(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    let k0 = (hi - lo).log10().floor() as i32;
    for k in (k0 - 2..=k0).rev() {
        for m in [5.0, 2.5, 2.0, 1.0] {
            let s = step_of(m, k);
            let l = levels_inside(lo, hi, s);
            if (5..=10).contains(&l.len()) {
                return (l, s);
            }
        }
    }
    let s = nice_step(lo, hi, 10);
    (levels_inside(lo, hi, s), s)
}

/// The contour lines of `values` at `level`, by marching squares on the
/// cell centres (`values[j * x.len() + i]` at `(x[i], y[j])`).
///
/// Squares with a corner without a (finite) value are skipped. A corner
/// counts as above the level when its value is `> level`; crossings are
/// interpolated linearly along the square's sides, and a saddle (corners
/// above and below in turn) is resolved by the average of the four corners.
/// Segments are joined into polylines: a closed line repeats its first point
/// at the end. Empty when the grid is smaller than 2 × 2, `values` does not
/// have `x.len() * y.len()` entries or `level` is not finite.
pub fn contour_lines(
    x: &[f64],
    y: &[f64],
    values: &[Option<f64>],
    level: f64,
) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (x.len(), y.len());
    if nx < 2 || ny < 2 || values.len() != nx * ny || !level.is_finite() {
        return Vec::new();
    }
    let v = |i: usize, j: usize| values[j * nx + i].filter(|v| v.is_finite());
    // Edge ids: the horizontal side (i, j)-(i+1, j) is `j (nx-1) + i`, the
    // vertical side (i, j)-(i, j+1) is `nh + j nx + i`.
    let nh = (nx - 1) * ny;
    let point = |e: usize| -> (f64, f64) {
        let (p, q) = if e < nh {
            let (j, i) = (e / (nx - 1), e % (nx - 1));
            ((i, j), (i + 1, j))
        } else {
            let (j, i) = ((e - nh) / nx, (e - nh) % nx);
            ((i, j), (i, j + 1))
        };
        let (a, b) = (v(p.0, p.1).unwrap_or(0.0), v(q.0, q.1).unwrap_or(0.0));
        let t = (level - a) / (b - a);
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.5
        };
        let lerp = |u: f64, w: f64| {
            if t == 0.0 {
                u
            } else if t == 1.0 {
                w
            } else {
                u + t * (w - u)
            }
        };
        (lerp(x[p.0], x[q.0]), lerp(y[p.1], y[q.1]))
    };

    let mut segs: Vec<[usize; 2]> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let (Some(a0), Some(a1), Some(a2), Some(a3)) =
                (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1))
            else {
                continue;
            };
            // Corners counter-clockwise from the bottom left; side k joins
            // corners k and k+1 (bottom, right, top, left).
            let up = [a0 > level, a1 > level, a2 > level, a3 > level];
            let side = [
                j * (nx - 1) + i,
                nh + j * nx + i + 1,
                (j + 1) * (nx - 1) + i,
                nh + j * nx + i,
            ];
            let crossed: Vec<usize> = (0..4).filter(|&k| up[k] != up[(k + 1) % 4]).collect();
            match crossed.len() {
                2 => segs.push([side[crossed[0]], side[crossed[1]]]),
                4 => {
                    // Saddle: cut off the corners on the other side than
                    // the centre; corner k lies between sides k-1 and k.
                    let centre_up = a0 / 4.0 + a1 / 4.0 + a2 / 4.0 + a3 / 4.0 > level;
                    for k in 0..4 {
                        if up[k] != centre_up {
                            segs.push([side[(k + 3) % 4], side[k]]);
                        }
                    }
                }
                _ => {}
            }
        }
    }

    // Join segments sharing a side (each side has at most two).
    let mut at: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, s) in segs.iter().enumerate() {
        at.entry(s[0]).or_default().push(k);
        at.entry(s[1]).or_default().push(k);
    }
    let mut used = vec![false; segs.len()];
    let mut lines = Vec::new();
    let mut walk = |start_edge: usize, first: usize, used: &mut Vec<bool>| {
        let mut chain = vec![start_edge];
        let (mut edge, mut seg) = (start_edge, first);
        loop {
            used[seg] = true;
            let s = segs[seg];
            let other = if s[0] == edge { s[1] } else { s[0] };
            chain.push(other);
            match at[&other].iter().find(|&&k| !used[k]) {
                Some(&next) => (edge, seg) = (other, next),
                None => break,
            }
        }
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(chain.len());
        for e in chain {
            let p = point(e);
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        if pts.len() >= 2 {
            lines.push(pts);
        }
    };
    // Open lines start at a side used once, then the closed ones.
    for k in 0..segs.len() {
        for e in segs[k] {
            if !used[k] && at[&e].len() == 1 {
                walk(e, k, &mut used);
            }
        }
    }
    for k in 0..segs.len() {
        if !used[k] {
            walk(segs[k][0], k, &mut used);
        }
    }
    lines
}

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
struct Prepared<'a> {
    map: &'a ScalarMap,
    x_edges: Vec<f64>,
    y_edges: Vec<f64>,
    range: Option<(f64, f64)>,
    levels: Vec<f64>,
    step: f64,
    lines: Vec<Vec<Vec<(f64, f64)>>>,
}

impl<'a> Prepared<'a> {
    fn new(map: &'a ScalarMap) -> Result<Self, PlotError> {
        let x_edges = edges(&map.x, "x")?;
        let y_edges = edges(&map.y, "y")?;
        let want = map.x.len() * map.y.len();
        if map.values.len() != want {
            return Err(PlotError::Invalid {
                what: "scalar map values".into(),
                reason: format!(
                    "{} values for a {} x {} grid (expected {want})",
                    map.values.len(),
                    map.x.len(),
                    map.y.len()
                ),
            });
        }
        let range = map.color_range()?;
        let (levels, step) = map.contour_levels()?;
        let lines = levels
            .iter()
            .map(|&l| contour_lines(&map.x, &map.y, &map.values, l))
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
    fn t(&self, v: f64) -> f64 {
        match self.range {
            Some((lo, hi)) if hi > lo => (v - lo) / (hi - lo),
            _ => 0.5,
        }
    }
}

/// Text of a contour level `v` for contours every `step`: just enough
/// decimals for the step, scientific notation for very large or small
/// magnitudes.
fn level_label(v: f64, step: f64) -> String {
    if v == 0.0 || !step.is_finite() || step <= 0.0 {
        return value_label(v);
    }
    // Decimals that `u` needs, if at most 6.
    let decimals = |u: f64| {
        (0..=6).find(|&d| {
            let u = u * 10f64.powi(d);
            (u - u.round()).abs() < 1e-9 * u.max(1.0)
        })
    };
    let mag = v.abs().max(step);
    let s = if !(1e-3..1e5).contains(&mag) {
        let (ev, es) = (mag.log10().floor() as i32, step.log10().floor() as i32);
        let m = decimals(step / 10f64.powi(es)).unwrap_or(2);
        let digits = (ev - es + m).clamp(0, 6) as usize;
        format!("{v:.digits$e}")
    } else {
        let d = decimals(step).unwrap_or(((-step.log10()).ceil() as i32 + 1).clamp(0, 6)) as usize;
        format!("{v:.d$}")
    };
    strip_minus_zero(s)
}

/// Text of a single value (a constant map's): up to 4 significant decimals.
fn value_label(v: f64) -> String {
    let a = v.abs();
    let s = if v == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let d = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    strip_minus_zero(s)
}

fn strip_minus_zero(s: String) -> String {
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// What a legend entry stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Item {
    Box(usize),
    Polygon(usize),
    Point(usize),
    Markers,
    NoValue,
    Curve(usize),
    /// "… k more" (entries that did not fit).
    More,
}

/// A one-column legend laid out in a box (origin top left).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ColumnLegend {
    pub font: f64,
    /// Swatch height; swatches are twice as wide.
    pub swatch: i32,
    pub gap: i32,
    pub row: i32,
    /// The entries shown, with their (possibly shortened) texts, one a row.
    pub entries: Vec<(Item, String)>,
    pub width: i32,
    pub height: i32,
}

/// Lays out `items` in one column within `max_w` × `max_h` pixels: the
/// largest font (15·s px down to 9·s px) at which all fit; at the smallest
/// font, texts too wide are shortened with "…" and entries that do not fit
/// are replaced by a last "… k more".
pub(crate) fn layout_column(
    items: &[(Item, String)],
    max_w: i32,
    max_h: i32,
    s: f64,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> ColumnLegend {
    let sizes: Vec<f64> = [15.0, 14.0, 13.0, 12.0, 11.0, 10.0, 9.0]
        .iter()
        .map(|f| (f * s).max(6.0))
        .collect();
    let metrics = |font: f64| {
        let swatch = (font * 1.1).round() as i32;
        let gap = (font * 0.5).round() as i32;
        let row = ((font * 1.5).round() as i32).max(swatch + 3);
        (swatch, gap, row)
    };
    let last = sizes.len() - 1;
    for (fi, &font) in sizes.iter().enumerate() {
        let (swatch, gap, row) = metrics(font);
        let widths: Vec<i32> = items
            .iter()
            .map(|(_, t)| 2 * swatch + gap + measure(t, font))
            .collect();
        let width = widths.iter().copied().max().unwrap_or(0);
        let height = row * items.len() as i32;
        if (width <= max_w && height <= max_h) || fi == last {
            let rows = (max_h / row).max(1) as usize;
            let mut entries: Vec<(Item, String)> = Vec::new();
            let keep = if items.len() <= rows {
                items.len()
            } else {
                rows - 1
            };
            let text_w = (max_w - 2 * swatch - gap).max(1);
            for (item, text) in &items[..keep] {
                entries.push((*item, shorten(text, text_w, font, measure)));
            }
            if keep < items.len() {
                let more = format!("… {} more", items.len() - keep);
                entries.push((Item::More, shorten(&more, max_w, font, measure)));
            }
            let width = entries
                .iter()
                .map(|(item, t)| {
                    let sw = if *item == Item::More {
                        0
                    } else {
                        2 * swatch + gap
                    };
                    sw + measure(t, font)
                })
                .max()
                .unwrap_or(0);
            return ColumnLegend {
                font,
                swatch,
                gap,
                row,
                height: row * entries.len() as i32,
                entries,
                width,
            };
        }
    }
    unreachable!("the smallest font always returns")
}

/// `text`, shortened with "…" to at most `max_w` pixels.
fn shorten(text: &str, max_w: i32, font: f64, measure: &mut dyn FnMut(&str, f64) -> i32) -> String {
    if measure(text, font) <= max_w {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    for n in (0..chars.len()).rev() {
        let t: String = chars[..n].iter().collect::<String>() + "…";
        if measure(&t, font) <= max_w || n == 0 {
            return t;
        }
    }
    "…".to_string()
}

/// Horizontal layout of a scalar map picture (pixels).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    pub margin: i32,
    pub x_area: i32,
    pub y_area: i32,
    /// Width of the chart (axes and plot) from the left edge; the plot area
    /// lies inside it.
    pub chart_w: i32,
    /// Left edge and width of the colour bar.
    pub bar_x: i32,
    pub bar_w: i32,
    /// Tick length and the tick labels' font.
    pub tick: i32,
    pub tick_font: f64,
    /// Left edge and font of the rotated caption.
    pub caption_x: i32,
    pub caption_font: f64,
    /// Left edge of the legend.
    pub legend_x: i32,
    pub legend: ColumnLegend,
}

/// Lays out a `w` × `h` picture whose body (below a title of `title_h`
/// pixels) holds the chart, the colour bar (`bar_labels` at its ticks,
/// `caption` along it) and the legend of `items`. The legend never reaches
/// into the chart: the plot shrinks to 0.75 times its height at most, then
/// the legend gets smaller.
#[allow(clippy::too_many_arguments)]
pub(crate) fn layout(
    w: i32,
    h: i32,
    title_h: i32,
    s: f64,
    bar_labels: &[String],
    caption: &str,
    items: &[(Item, String)],
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Layout {
    let px = |v: f64| (v * s).round() as i32;
    let margin = px(14.0);
    let (x_area, y_area) = (px(60.0), px(90.0));
    let bh = h - title_h;
    let plot_h = (bh - 2 * margin - x_area).max(10);
    let chrome_x = 2 * margin + y_area;

    let tick_font = 14.0 * s;
    let label_w = bar_labels
        .iter()
        .map(|t| measure(t, tick_font))
        .max()
        .unwrap_or(0);
    let (bar_gap, bar_w, tick) = (px(10.0), px(22.0), px(6.0));
    // The caption runs along the bar: shrink it to the plot height.
    let mut caption_font = 18.0 * s;
    while !caption.is_empty() && measure(caption, caption_font) > plot_h && caption_font > 8.0 {
        caption_font *= 0.9;
    }
    let caption_h = if caption.is_empty() {
        0
    } else {
        (caption_font * 1.25).round() as i32
    };
    let bar_col = bar_gap + bar_w + tick + px(4.0) + label_w + px(8.0) + caption_h;

    let legend_gap = px(16.0);
    let room = |plot_w: f64| w - chrome_x - bar_col - legend_gap - margin - plot_w as i32;
    let max_legend_h = bh - 2 * margin;
    let legend = if items.is_empty() {
        ColumnLegend {
            font: 15.0 * s,
            swatch: 0,
            gap: 0,
            row: 0,
            entries: Vec::new(),
            width: 0,
            height: 0,
        }
    } else {
        let roomy = layout_column(items, room(plot_h as f64), max_legend_h, s, measure);
        if roomy.font >= 13.0 * s - 1e-9 && roomy.entries.len() == items.len() {
            roomy
        } else {
            layout_column(
                items,
                room(0.75 * plot_h as f64).max(px(60.0)),
                max_legend_h,
                s,
                measure,
            )
        }
    };
    let legend_w = if legend.entries.is_empty() {
        0
    } else {
        legend.width + legend_gap
    };
    let plot_w = (w - chrome_x - bar_col - legend_w - margin)
        .min((1.15 * plot_h as f64) as i32)
        .max(10);
    let chart_w = chrome_x + plot_w;
    let bar_x = chart_w + bar_gap;
    Layout {
        margin,
        x_area,
        y_area,
        chart_w,
        bar_x,
        bar_w,
        tick,
        tick_font,
        caption_x: bar_x + bar_w + tick + px(4.0) + label_w + px(8.0),
        caption_font,
        legend_x: chart_w + bar_col + legend_gap,
        legend,
    }
}

/// Pixel rectangle (left, top, right, bottom).
type Rect = (i32, i32, i32, i32);

fn overlaps(a: Rect, b: Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// The point at `frac` of the arc length along a pixel polyline, and its
/// total length.
fn along(p: &[(i32, i32)], frac: f64) -> ((i32, i32), f64) {
    let seg = |k: usize| {
        let (a, b) = (p[k], p[k + 1]);
        f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1))
    };
    let total: f64 = (0..p.len() - 1).map(seg).sum();
    let mut want = frac * total;
    for k in 0..p.len() - 1 {
        let l = seg(k);
        if want <= l && l > 0.0 {
            let t = want / l;
            let (a, b) = (p[k], p[k + 1]);
            let q = (
                a.0 + (t * f64::from(b.0 - a.0)).round() as i32,
                a.1 + (t * f64::from(b.1 - a.1)).round() as i32,
            );
            return (q, total);
        }
        want -= l;
    }
    (p[p.len() - 1], total)
}

impl Painter for Prepared<'_> {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, _target: Target) -> Result<(), String> {
        let map = self.map;
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let s = scale_for(w as u32, h as u32);
        let px = |v: f64| (v * s).round() as i32;
        let margin = px(14.0);

        // Title over the whole picture (smaller when it would not fit).
        let title_h = draw_title(area, &map.title, w, margin, s)?;
        let body = area.split_vertically(title_h).1;

        // Colour bar ticks: the contour levels, else the single value.
        let bar_ticks: Vec<(f64, String)> = match self.range {
            None => Vec::new(),
            Some((lo, hi)) if lo == hi => vec![(lo, value_label(lo))],
            Some((lo, hi)) if self.levels.is_empty() => {
                vec![(lo, value_label(lo)), (hi, value_label(hi))]
            }
            Some(_) => self
                .levels
                .iter()
                .map(|&l| (l, level_label(l, self.step)))
                .collect(),
        };

        // Legend items, in the documented order.
        let nx = map.x.len();
        let any_missing = (0..map.values.len()).any(|k| self.map.value(k % nx, k / nx).is_none());
        let mut items: Vec<(Item, String)> = Vec::new();
        items.extend(
            map.boxes
                .iter()
                .enumerate()
                .map(|(k, b)| (Item::Box(k), b.0.clone())),
        );
        items.extend(
            map.polygons
                .iter()
                .enumerate()
                .map(|(k, p)| (Item::Polygon(k), p.0.clone())),
        );
        items.extend(
            map.points
                .iter()
                .enumerate()
                .map(|(k, p)| (Item::Point(k), p.0.clone())),
        );
        if !map.markers.is_empty() {
            let label = map.marker_label.as_deref().unwrap_or(MARKER_LABEL);
            items.push((Item::Markers, label.to_string()));
        }
        if any_missing {
            items.push((Item::NoValue, map.no_value_label.clone()));
        }
        items.extend(
            map.curves
                .iter()
                .enumerate()
                .map(|(k, c)| (Item::Curve(k), c.label.clone())),
        );

        let mut measure = |t: &str, font: f64| {
            area.estimate_text_size(t, &TextStyle::from((FONT_FAMILY, font)))
                .map(|(tw, _)| tw as i32)
                .unwrap_or((t.chars().count() as f64 * font) as i32)
        };
        let labels: Vec<String> = bar_ticks.iter().map(|(_, t)| t.clone()).collect();
        let lay = layout(w, h, title_h, s, &labels, &map.unit, &items, &mut measure);

        let plot_area = body.split_horizontally(lay.chart_w).0;
        let (xr, yr) = (
            (self.x_edges[0], self.x_edges[self.x_edges.len() - 1]),
            (self.y_edges[0], self.y_edges[self.y_edges.len() - 1]),
        );
        let mut chart = map_chart(&plot_area, lay.margin, (lay.x_area, lay.y_area), (xr, yr))?;
        let screen = chart.plotting_area().use_screen_coord();
        let (pxr, pyr) = chart.plotting_area().get_pixel_range();
        let plot: Rect = (pxr.start, pyr.start, pxr.end, pyr.end);

        // Cells; runs of cells without a value are hatched as one.
        let hatch = Pattern {
            stripe: 2,
            hatch_gap: px(7.0).max(4),
            hatch_w: px(1.5).max(1),
        };
        for j in 0..map.y.len() {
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
                        paint_fill(
                            &screen,
                            a,
                            b,
                            NO_VALUE_BASE,
                            &ClassFill::Hatch(NO_VALUE_HATCH),
                            hatch,
                        )?;
                    }
                }
            }
        }

        let pixels =
            |line: &[(f64, f64)]| polyline_pixels(line, xr, yr, |q| chart.backend_coord(q));

        // Contours: black on a thin white halo, labelled.
        let contour_w = px(1.2).max(1) as u32;
        let contour_halo = WHITE
            .mix(0.6)
            .stroke_width(contour_w + 2 * px(1.0).max(1) as u32);
        let mut contour_px: Vec<Vec<Vec<(i32, i32)>>> = Vec::new();
        for lines in &self.lines {
            let mut all = Vec::new();
            for line in lines {
                for p in pixels(line) {
                    screen
                        .draw(&PathElement::new(p.clone(), contour_halo))
                        .map_err(de)?;
                    screen
                        .draw(&PathElement::new(p.clone(), BLACK.stroke_width(contour_w)))
                        .map_err(de)?;
                    all.push(p);
                }
            }
            contour_px.push(all);
        }
        let label_font: TextStyle = (FONT_FAMILY, 12.0 * s).into();
        let pad = px(2.0).max(1);
        let mut placed: Vec<Rect> = Vec::new();
        for (k, lines) in contour_px.iter().enumerate() {
            let text = level_label(self.levels[k], self.step);
            let (tw, th) = area.estimate_text_size(&text, &label_font).map_err(de)?;
            let (tw, th) = (tw as i32 + 2 * pad, th as i32 + 2 * pad);
            let rect_at = |c: (i32, i32)| {
                let r = (
                    c.0 - tw / 2,
                    c.1 - th / 2,
                    c.0 - tw / 2 + tw,
                    c.1 - th / 2 + th,
                );
                // Keep the label inside the plot.
                let dx = (plot.0 - r.0).max(0) - (r.2 - plot.2).max(0);
                let dy = (plot.1 - r.1).max(0) - (r.3 - plot.3).max(0);
                (r.0 + dx, r.1 + dy, r.2 + dx, r.3 + dy)
            };
            let mut order: Vec<(usize, f64)> = lines
                .iter()
                .enumerate()
                .map(|(i, p)| (i, along(p, 0.0).1))
                .collect();
            order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            let mut mine: Vec<Rect> = Vec::new();
            for &(i, len) in &order {
                // One label on the longest line at least; more on lines long
                // enough for it, where they fit.
                if !mine.is_empty() && (len < 4.0 * f64::from(tw) || mine.len() >= 3) {
                    continue;
                }
                for frac in [0.5, 0.3, 0.7, 0.15, 0.85] {
                    let r = rect_at(along(&lines[i], frac).0);
                    if !placed.iter().chain(&mine).any(|q| overlaps(*q, r)) {
                        mine.push(r);
                        break;
                    }
                }
            }
            if mine.is_empty() {
                if let Some(&(i, _)) = order.first() {
                    mine.push(rect_at(along(&lines[i], 0.5).0));
                }
            }
            for r in &mine {
                screen
                    .draw(&Rectangle::new(
                        [(r.0, r.1), (r.2, r.3)],
                        WHITE.mix(0.8).filled(),
                    ))
                    .map_err(de)?;
                screen
                    .draw(&Text::new(
                        text.clone(),
                        ((r.0 + r.2) / 2, (r.1 + r.3) / 2),
                        label_font
                            .color(&RGBColor(20, 20, 20))
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(de)?;
            }
            placed.extend(mine);
        }

        // Curves on a white halo, as on region maps.
        draw_curves(&screen, &map.curves, s, pixels)?;

        // Boxes (solid) and outlines (dashed) on a dark halo.
        let outline_w = px(2.5).max(1) as u32;
        let outline_halo = RGBColor(30, 30, 30).stroke_width(outline_w + 2 * px(1.0).max(1) as u32);
        let feature = |k: usize| rgb(FEATURE_COLORS[k % FEATURE_COLORS.len()]);
        let closed = |v: &[(f64, f64)]| {
            let mut v = v.to_vec();
            if let Some(&first) = v.first() {
                v.push(first);
            }
            v
        };
        for (k, (_, (x0, x1), (y0, y1))) in map.boxes.iter().enumerate() {
            let corners = [(*x0, *y0), (*x1, *y0), (*x1, *y1), (*x0, *y1)];
            for p in pixels(&closed(&corners)) {
                screen
                    .draw(&PathElement::new(p.clone(), outline_halo))
                    .map_err(de)?;
                screen
                    .draw(&PathElement::new(p, feature(k).stroke_width(outline_w)))
                    .map_err(de)?;
            }
        }
        let (odash, ogap) = (px(10.0).max(3), px(6.0).max(2));
        for (k, (_, vertices)) in map.polygons.iter().enumerate() {
            let c = feature(map.boxes.len() + k);
            for p in pixels(&closed(vertices)) {
                screen
                    .draw(&PathElement::new(p.clone(), outline_halo))
                    .map_err(de)?;
                screen
                    .draw(&DashedPathElement::new(
                        p,
                        odash,
                        ogap,
                        c.stroke_width(outline_w),
                    ))
                    .map_err(de)?;
            }
        }

        // Markers and points on top.
        let inside = |p: (f64, f64)| {
            p.0.is_finite()
                && p.1.is_finite()
                && p.0 >= xr.0
                && p.0 <= xr.1
                && p.1 >= yr.0
                && p.1 <= yr.1
        };
        let arm = px(6.0).max(3);
        let cross = |c: (i32, i32), style: ShapeStyle| {
            [
                PathElement::new(vec![(c.0 - arm, c.1 - arm), (c.0 + arm, c.1 + arm)], style),
                PathElement::new(vec![(c.0 - arm, c.1 + arm), (c.0 + arm, c.1 - arm)], style),
            ]
        };
        let marker_w = px(2.0).max(1) as u32;
        for m in &map.markers {
            if !inside((m.x, m.y)) {
                continue;
            }
            let c = chart.backend_coord(&(m.x, m.y));
            for st in [
                WHITE.stroke_width(marker_w + 2 * px(1.5).max(1) as u32),
                BLACK.stroke_width(marker_w),
            ] {
                for e in cross(c, st) {
                    screen.draw(&e).map_err(de)?;
                }
            }
        }
        let radius = px(6.0).max(3);
        let point_first = map.boxes.len() + map.polygons.len();
        for (k, (_, at)) in map.points.iter().enumerate() {
            if !inside(*at) {
                continue;
            }
            let c = chart.backend_coord(at);
            screen
                .draw(&Circle::new(c, radius + px(1.5).max(1), BLACK.filled()))
                .map_err(de)?;
            screen
                .draw(&Circle::new(c, radius, feature(point_first + k).filled()))
                .map_err(de)?;
        }

        // Axes and frame.
        draw_axes(&mut chart, (&map.x_label, &map.y_label), (xr, yr), s, false)?;
        draw_frame(&chart)?;

        // Colour bar over the plot's height.
        let (bx0, bx1) = (lay.bar_x, lay.bar_x + lay.bar_w);
        let (by0, by1) = (plot.1, plot.3 - 1);
        let bar_h = (by1 - by0).max(1);
        match self.range {
            None => {
                paint_fill(
                    area,
                    (bx0, by0),
                    (bx1, by1),
                    NO_VALUE_BASE,
                    &ClassFill::Hatch(NO_VALUE_HATCH),
                    hatch,
                )?;
            }
            Some((lo, hi)) if lo == hi => {
                let c = colormap_rgb(map.colormap, 0.5);
                area.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], rgb(c).filled()))
                    .map_err(de)?;
            }
            Some(_) => {
                for py in by0..by1 {
                    let t = f64::from(by1 - py) / f64::from(bar_h);
                    let c = colormap_rgb(map.colormap, t);
                    area.draw(&Rectangle::new([(bx0, py), (bx1, py + 1)], rgb(c).filled()))
                        .map_err(de)?;
                }
            }
        }
        area.draw(&Rectangle::new(
            [(bx0, by0), (bx1, by1)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)?;
        let bar_y = |v: f64| match self.range {
            Some((lo, hi)) if hi > lo => {
                by1 - ((v - lo) / (hi - lo) * f64::from(bar_h)).round() as i32
            }
            _ => (by0 + by1) / 2,
        };
        // Label every k-th tick so that labels do not collide.
        let tick_font: TextStyle = (FONT_FAMILY, lay.tick_font).into();
        let row = (lay.tick_font * 1.3).ceil() as i32;
        let spacing = if bar_ticks.len() >= 2 {
            (bar_y(bar_ticks[0].0) - bar_y(bar_ticks[1].0)).abs().max(1)
        } else {
            row
        };
        let every = (row + spacing - 1) / spacing;
        for (k, (v, text)) in bar_ticks.iter().enumerate() {
            let ty = bar_y(*v);
            let is_level = !self.levels.is_empty();
            if is_level {
                area.draw(&PathElement::new(
                    vec![(bx0, ty), (bx1, ty)],
                    BLACK.stroke_width(1),
                ))
                .map_err(de)?;
            }
            area.draw(&PathElement::new(
                vec![(bx1, ty), (bx1 + lay.tick, ty)],
                BLACK.stroke_width(1),
            ))
            .map_err(de)?;
            if k as i32 % every.max(1) == 0 {
                area.draw(&Text::new(
                    text.as_str(),
                    (bx1 + lay.tick + px(4.0), ty),
                    tick_font
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(de)?;
            }
        }
        if !map.unit.is_empty() {
            let style = TextStyle::from((FONT_FAMILY, lay.caption_font))
                .transform(FontTransform::Rotate270)
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            area.draw(&Text::new(
                map.unit.as_str(),
                (lay.caption_x, (by0 + by1) / 2),
                style,
            ))
            .map_err(de)?;
        }

        // Legend right of the colour bar, top-aligned with the plot.
        let (x0, y0) = (lay.legend_x, plot.1);
        let l = &lay.legend;
        let text_style = TextStyle::from((FONT_FAMILY, l.font))
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        let sw = l.swatch;
        // Swatch strokes and glyphs no bigger than a small font allows.
        let lw = outline_w.min((sw / 6).max(1) as u32);
        let legend_halo = RGBColor(30, 30, 30).stroke_width(lw + 2);
        let (l_radius, l_arm) = (radius.min(sw / 2 - 1).max(2), arm.min(sw / 2).max(2));
        let l_cross = |c: (i32, i32), style: ShapeStyle| {
            [
                PathElement::new(
                    vec![(c.0 - l_arm, c.1 - l_arm), (c.0 + l_arm, c.1 + l_arm)],
                    style,
                ),
                PathElement::new(
                    vec![(c.0 - l_arm, c.1 + l_arm), (c.0 + l_arm, c.1 - l_arm)],
                    style,
                ),
            ]
        };
        for (r, (item, text)) in l.entries.iter().enumerate() {
            let ey = y0 + r as i32 * l.row;
            let mid = ey + sw / 2;
            let (a, b) = ((x0, ey), (x0 + 2 * sw, ey + sw));
            match *item {
                Item::Box(k) => {
                    area.draw(&Rectangle::new([a, b], legend_halo))
                        .map_err(de)?;
                    area.draw(&Rectangle::new([a, b], feature(k).stroke_width(lw)))
                        .map_err(de)?;
                }
                Item::Polygon(k) => {
                    let c = feature(map.boxes.len() + k);
                    let ring = vec![a, (b.0, a.1), b, (a.0, b.1), a];
                    area.draw(&PathElement::new(ring.clone(), legend_halo))
                        .map_err(de)?;
                    area.draw(&DashedPathElement::new(
                        ring,
                        (sw / 2).max(2),
                        (sw / 4).max(1),
                        c.stroke_width(lw),
                    ))
                    .map_err(de)?;
                }
                Item::Point(k) => {
                    let c = (x0 + sw, mid);
                    area.draw(&Circle::new(c, l_radius + 1, BLACK.filled()))
                        .map_err(de)?;
                    area.draw(&Circle::new(c, l_radius, feature(point_first + k).filled()))
                        .map_err(de)?;
                }
                Item::Markers => {
                    for e in l_cross((x0 + sw, mid), BLACK.stroke_width(marker_w.min(lw + 1))) {
                        area.draw(&e).map_err(de)?;
                    }
                }
                Item::NoValue => {
                    paint_fill(
                        area,
                        a,
                        b,
                        NO_VALUE_BASE,
                        &ClassFill::Hatch(NO_VALUE_HATCH),
                        hatch,
                    )?;
                    area.draw(&Rectangle::new([a, b], BLACK.stroke_width(1)))
                        .map_err(de)?;
                }
                Item::Curve(k) => draw_curve_sample(area, &map.curves[k], (x0, mid), sw, s)?,
                Item::More => {}
            }
            let tx = if *item == Item::More {
                x0
            } else {
                x0 + 2 * sw + l.gap
            };
            area.draw(&Text::new(text.as_str(), (tx, mid), text_style.clone()))
                .map_err(de)?;
        }
        Ok(())
    }
}

/// matplotlib's `_viridis_data` (lib/matplotlib/_cm_listed.py).
#[rustfmt::skip]
const VIRIDIS: [[f64; 3]; 256] = [
    [0.267004, 0.004874, 0.329415],
    [0.268510, 0.009605, 0.335427],
    [0.269944, 0.014625, 0.341379],
    [0.271305, 0.019942, 0.347269],
    [0.272594, 0.025563, 0.353093],
    [0.273809, 0.031497, 0.358853],
    [0.274952, 0.037752, 0.364543],
    [0.276022, 0.044167, 0.370164],
    [0.277018, 0.050344, 0.375715],
    [0.277941, 0.056324, 0.381191],
    [0.278791, 0.062145, 0.386592],
    [0.279566, 0.067836, 0.391917],
    [0.280267, 0.073417, 0.397163],
    [0.280894, 0.078907, 0.402329],
    [0.281446, 0.084320, 0.407414],
    [0.281924, 0.089666, 0.412415],
    [0.282327, 0.094955, 0.417331],
    [0.282656, 0.100196, 0.422160],
    [0.282910, 0.105393, 0.426902],
    [0.283091, 0.110553, 0.431554],
    [0.283197, 0.115680, 0.436115],
    [0.283229, 0.120777, 0.440584],
    [0.283187, 0.125848, 0.444960],
    [0.283072, 0.130895, 0.449241],
    [0.282884, 0.135920, 0.453427],
    [0.282623, 0.140926, 0.457517],
    [0.282290, 0.145912, 0.461510],
    [0.281887, 0.150881, 0.465405],
    [0.281412, 0.155834, 0.469201],
    [0.280868, 0.160771, 0.472899],
    [0.280255, 0.165693, 0.476498],
    [0.279574, 0.170599, 0.479997],
    [0.278826, 0.175490, 0.483397],
    [0.278012, 0.180367, 0.486697],
    [0.277134, 0.185228, 0.489898],
    [0.276194, 0.190074, 0.493001],
    [0.275191, 0.194905, 0.496005],
    [0.274128, 0.199721, 0.498911],
    [0.273006, 0.204520, 0.501721],
    [0.271828, 0.209303, 0.504434],
    [0.270595, 0.214069, 0.507052],
    [0.269308, 0.218818, 0.509577],
    [0.267968, 0.223549, 0.512008],
    [0.266580, 0.228262, 0.514349],
    [0.265145, 0.232956, 0.516599],
    [0.263663, 0.237631, 0.518762],
    [0.262138, 0.242286, 0.520837],
    [0.260571, 0.246922, 0.522828],
    [0.258965, 0.251537, 0.524736],
    [0.257322, 0.256130, 0.526563],
    [0.255645, 0.260703, 0.528312],
    [0.253935, 0.265254, 0.529983],
    [0.252194, 0.269783, 0.531579],
    [0.250425, 0.274290, 0.533103],
    [0.248629, 0.278775, 0.534556],
    [0.246811, 0.283237, 0.535941],
    [0.244972, 0.287675, 0.537260],
    [0.243113, 0.292092, 0.538516],
    [0.241237, 0.296485, 0.539709],
    [0.239346, 0.300855, 0.540844],
    [0.237441, 0.305202, 0.541921],
    [0.235526, 0.309527, 0.542944],
    [0.233603, 0.313828, 0.543914],
    [0.231674, 0.318106, 0.544834],
    [0.229739, 0.322361, 0.545706],
    [0.227802, 0.326594, 0.546532],
    [0.225863, 0.330805, 0.547314],
    [0.223925, 0.334994, 0.548053],
    [0.221989, 0.339161, 0.548752],
    [0.220057, 0.343307, 0.549413],
    [0.218130, 0.347432, 0.550038],
    [0.216210, 0.351535, 0.550627],
    [0.214298, 0.355619, 0.551184],
    [0.212395, 0.359683, 0.551710],
    [0.210503, 0.363727, 0.552206],
    [0.208623, 0.367752, 0.552675],
    [0.206756, 0.371758, 0.553117],
    [0.204903, 0.375746, 0.553533],
    [0.203063, 0.379716, 0.553925],
    [0.201239, 0.383670, 0.554294],
    [0.199430, 0.387607, 0.554642],
    [0.197636, 0.391528, 0.554969],
    [0.195860, 0.395433, 0.555276],
    [0.194100, 0.399323, 0.555565],
    [0.192357, 0.403199, 0.555836],
    [0.190631, 0.407061, 0.556089],
    [0.188923, 0.410910, 0.556326],
    [0.187231, 0.414746, 0.556547],
    [0.185556, 0.418570, 0.556753],
    [0.183898, 0.422383, 0.556944],
    [0.182256, 0.426184, 0.557120],
    [0.180629, 0.429975, 0.557282],
    [0.179019, 0.433756, 0.557430],
    [0.177423, 0.437527, 0.557565],
    [0.175841, 0.441290, 0.557685],
    [0.174274, 0.445044, 0.557792],
    [0.172719, 0.448791, 0.557885],
    [0.171176, 0.452530, 0.557965],
    [0.169646, 0.456262, 0.558030],
    [0.168126, 0.459988, 0.558082],
    [0.166617, 0.463708, 0.558119],
    [0.165117, 0.467423, 0.558141],
    [0.163625, 0.471133, 0.558148],
    [0.162142, 0.474838, 0.558140],
    [0.160665, 0.478540, 0.558115],
    [0.159194, 0.482237, 0.558073],
    [0.157729, 0.485932, 0.558013],
    [0.156270, 0.489624, 0.557936],
    [0.154815, 0.493313, 0.557840],
    [0.153364, 0.497000, 0.557724],
    [0.151918, 0.500685, 0.557587],
    [0.150476, 0.504369, 0.557430],
    [0.149039, 0.508051, 0.557250],
    [0.147607, 0.511733, 0.557049],
    [0.146180, 0.515413, 0.556823],
    [0.144759, 0.519093, 0.556572],
    [0.143343, 0.522773, 0.556295],
    [0.141935, 0.526453, 0.555991],
    [0.140536, 0.530132, 0.555659],
    [0.139147, 0.533812, 0.555298],
    [0.137770, 0.537492, 0.554906],
    [0.136408, 0.541173, 0.554483],
    [0.135066, 0.544853, 0.554029],
    [0.133743, 0.548535, 0.553541],
    [0.132444, 0.552216, 0.553018],
    [0.131172, 0.555899, 0.552459],
    [0.129933, 0.559582, 0.551864],
    [0.128729, 0.563265, 0.551229],
    [0.127568, 0.566949, 0.550556],
    [0.126453, 0.570633, 0.549841],
    [0.125394, 0.574318, 0.549086],
    [0.124395, 0.578002, 0.548287],
    [0.123463, 0.581687, 0.547445],
    [0.122606, 0.585371, 0.546557],
    [0.121831, 0.589055, 0.545623],
    [0.121148, 0.592739, 0.544641],
    [0.120565, 0.596422, 0.543611],
    [0.120092, 0.600104, 0.542530],
    [0.119738, 0.603785, 0.541400],
    [0.119512, 0.607464, 0.540218],
    [0.119423, 0.611141, 0.538982],
    [0.119483, 0.614817, 0.537692],
    [0.119699, 0.618490, 0.536347],
    [0.120081, 0.622161, 0.534946],
    [0.120638, 0.625828, 0.533488],
    [0.121380, 0.629492, 0.531973],
    [0.122312, 0.633153, 0.530398],
    [0.123444, 0.636809, 0.528763],
    [0.124780, 0.640461, 0.527068],
    [0.126326, 0.644107, 0.525311],
    [0.128087, 0.647749, 0.523491],
    [0.130067, 0.651384, 0.521608],
    [0.132268, 0.655014, 0.519661],
    [0.134692, 0.658636, 0.517649],
    [0.137339, 0.662252, 0.515571],
    [0.140210, 0.665859, 0.513427],
    [0.143303, 0.669459, 0.511215],
    [0.146616, 0.673050, 0.508936],
    [0.150148, 0.676631, 0.506589],
    [0.153894, 0.680203, 0.504172],
    [0.157851, 0.683765, 0.501686],
    [0.162016, 0.687316, 0.499129],
    [0.166383, 0.690856, 0.496502],
    [0.170948, 0.694384, 0.493803],
    [0.175707, 0.697900, 0.491033],
    [0.180653, 0.701402, 0.488189],
    [0.185783, 0.704891, 0.485273],
    [0.191090, 0.708366, 0.482284],
    [0.196571, 0.711827, 0.479221],
    [0.202219, 0.715272, 0.476084],
    [0.208030, 0.718701, 0.472873],
    [0.214000, 0.722114, 0.469588],
    [0.220124, 0.725509, 0.466226],
    [0.226397, 0.728888, 0.462789],
    [0.232815, 0.732247, 0.459277],
    [0.239374, 0.735588, 0.455688],
    [0.246070, 0.738910, 0.452024],
    [0.252899, 0.742211, 0.448284],
    [0.259857, 0.745492, 0.444467],
    [0.266941, 0.748751, 0.440573],
    [0.274149, 0.751988, 0.436601],
    [0.281477, 0.755203, 0.432552],
    [0.288921, 0.758394, 0.428426],
    [0.296479, 0.761561, 0.424223],
    [0.304148, 0.764704, 0.419943],
    [0.311925, 0.767822, 0.415586],
    [0.319809, 0.770914, 0.411152],
    [0.327796, 0.773980, 0.406640],
    [0.335885, 0.777018, 0.402049],
    [0.344074, 0.780029, 0.397381],
    [0.352360, 0.783011, 0.392636],
    [0.360741, 0.785964, 0.387814],
    [0.369214, 0.788888, 0.382914],
    [0.377779, 0.791781, 0.377939],
    [0.386433, 0.794644, 0.372886],
    [0.395174, 0.797475, 0.367757],
    [0.404001, 0.800275, 0.362552],
    [0.412913, 0.803041, 0.357269],
    [0.421908, 0.805774, 0.351910],
    [0.430983, 0.808473, 0.346476],
    [0.440137, 0.811138, 0.340967],
    [0.449368, 0.813768, 0.335384],
    [0.458674, 0.816363, 0.329727],
    [0.468053, 0.818921, 0.323998],
    [0.477504, 0.821444, 0.318195],
    [0.487026, 0.823929, 0.312321],
    [0.496615, 0.826376, 0.306377],
    [0.506271, 0.828786, 0.300362],
    [0.515992, 0.831158, 0.294279],
    [0.525776, 0.833491, 0.288127],
    [0.535621, 0.835785, 0.281908],
    [0.545524, 0.838039, 0.275626],
    [0.555484, 0.840254, 0.269281],
    [0.565498, 0.842430, 0.262877],
    [0.575563, 0.844566, 0.256415],
    [0.585678, 0.846661, 0.249897],
    [0.595839, 0.848717, 0.243329],
    [0.606045, 0.850733, 0.236712],
    [0.616293, 0.852709, 0.230052],
    [0.626579, 0.854645, 0.223353],
    [0.636902, 0.856542, 0.216620],
    [0.647257, 0.858400, 0.209861],
    [0.657642, 0.860219, 0.203082],
    [0.668054, 0.861999, 0.196293],
    [0.678489, 0.863742, 0.189503],
    [0.688944, 0.865448, 0.182725],
    [0.699415, 0.867117, 0.175971],
    [0.709898, 0.868751, 0.169257],
    [0.720391, 0.870350, 0.162603],
    [0.730889, 0.871916, 0.156029],
    [0.741388, 0.873449, 0.149561],
    [0.751884, 0.874951, 0.143228],
    [0.762373, 0.876424, 0.137064],
    [0.772852, 0.877868, 0.131109],
    [0.783315, 0.879285, 0.125405],
    [0.793760, 0.880678, 0.120005],
    [0.804182, 0.882046, 0.114965],
    [0.814576, 0.883393, 0.110347],
    [0.824940, 0.884720, 0.106217],
    [0.835270, 0.886029, 0.102646],
    [0.845561, 0.887322, 0.099702],
    [0.855810, 0.888601, 0.097452],
    [0.866013, 0.889868, 0.095953],
    [0.876168, 0.891125, 0.095250],
    [0.886271, 0.892374, 0.095374],
    [0.896320, 0.893616, 0.096335],
    [0.906311, 0.894855, 0.098125],
    [0.916242, 0.896091, 0.100717],
    [0.926106, 0.897330, 0.104071],
    [0.935904, 0.898570, 0.108131],
    [0.945636, 0.899815, 0.112838],
    [0.955300, 0.901065, 0.118128],
    [0.964894, 0.902323, 0.123941],
    [0.974417, 0.903590, 0.130215],
    [0.983868, 0.904867, 0.136897],
    [0.993248, 0.906157, 0.143936],
];

/// matplotlib's `_cividis_data` (lib/matplotlib/_cm_listed.py).
#[rustfmt::skip]
const CIVIDIS: [[f64; 3]; 256] = [
    [0.000000, 0.135112, 0.304751],
    [0.000000, 0.138068, 0.311105],
    [0.000000, 0.141013, 0.317579],
    [0.000000, 0.143951, 0.323982],
    [0.000000, 0.146877, 0.330479],
    [0.000000, 0.149791, 0.337065],
    [0.000000, 0.152673, 0.343704],
    [0.000000, 0.155377, 0.350500],
    [0.000000, 0.157932, 0.357521],
    [0.000000, 0.160495, 0.364534],
    [0.000000, 0.163058, 0.371608],
    [0.000000, 0.165621, 0.378769],
    [0.000000, 0.168204, 0.385902],
    [0.000000, 0.170800, 0.393100],
    [0.000000, 0.173420, 0.400353],
    [0.000000, 0.176082, 0.407577],
    [0.000000, 0.178802, 0.414764],
    [0.000000, 0.181610, 0.421859],
    [0.000000, 0.184550, 0.428802],
    [0.000000, 0.186915, 0.435532],
    [0.000000, 0.188769, 0.439563],
    [0.000000, 0.190950, 0.441085],
    [0.000000, 0.193366, 0.441561],
    [0.003602, 0.195911, 0.441564],
    [0.017852, 0.198528, 0.441248],
    [0.032110, 0.201199, 0.440785],
    [0.046205, 0.203903, 0.440196],
    [0.058378, 0.206629, 0.439531],
    [0.068968, 0.209372, 0.438863],
    [0.078624, 0.212122, 0.438105],
    [0.087465, 0.214879, 0.437342],
    [0.095645, 0.217643, 0.436593],
    [0.103401, 0.220406, 0.435790],
    [0.110658, 0.223170, 0.435067],
    [0.117612, 0.225935, 0.434308],
    [0.124291, 0.228697, 0.433547],
    [0.130669, 0.231458, 0.432840],
    [0.136830, 0.234216, 0.432148],
    [0.142852, 0.236972, 0.431404],
    [0.148638, 0.239724, 0.430752],
    [0.154261, 0.242475, 0.430120],
    [0.159733, 0.245221, 0.429528],
    [0.165113, 0.247965, 0.428908],
    [0.170362, 0.250707, 0.428325],
    [0.175490, 0.253444, 0.427790],
    [0.180503, 0.256180, 0.427299],
    [0.185453, 0.258914, 0.426788],
    [0.190303, 0.261644, 0.426329],
    [0.195057, 0.264372, 0.425924],
    [0.199764, 0.267099, 0.425497],
    [0.204385, 0.269823, 0.425126],
    [0.208926, 0.272546, 0.424809],
    [0.213431, 0.275266, 0.424480],
    [0.217863, 0.277985, 0.424206],
    [0.222264, 0.280702, 0.423914],
    [0.226598, 0.283419, 0.423678],
    [0.230871, 0.286134, 0.423498],
    [0.235120, 0.288848, 0.423304],
    [0.239312, 0.291562, 0.423167],
    [0.243485, 0.294274, 0.423014],
    [0.247605, 0.296986, 0.422917],
    [0.251675, 0.299698, 0.422873],
    [0.255731, 0.302409, 0.422814],
    [0.259740, 0.305120, 0.422810],
    [0.263738, 0.307831, 0.422789],
    [0.267693, 0.310542, 0.422821],
    [0.271639, 0.313253, 0.422837],
    [0.275513, 0.315965, 0.422979],
    [0.279411, 0.318677, 0.423031],
    [0.283240, 0.321390, 0.423211],
    [0.287065, 0.324103, 0.423373],
    [0.290884, 0.326816, 0.423517],
    [0.294669, 0.329531, 0.423716],
    [0.298421, 0.332247, 0.423973],
    [0.302169, 0.334963, 0.424213],
    [0.305886, 0.337681, 0.424512],
    [0.309601, 0.340399, 0.424790],
    [0.313287, 0.343120, 0.425120],
    [0.316941, 0.345842, 0.425512],
    [0.320595, 0.348565, 0.425889],
    [0.324250, 0.351289, 0.426250],
    [0.327875, 0.354016, 0.426670],
    [0.331474, 0.356744, 0.427144],
    [0.335073, 0.359474, 0.427605],
    [0.338673, 0.362206, 0.428053],
    [0.342246, 0.364939, 0.428559],
    [0.345793, 0.367676, 0.429127],
    [0.349341, 0.370414, 0.429685],
    [0.352892, 0.373153, 0.430226],
    [0.356418, 0.375896, 0.430823],
    [0.359916, 0.378641, 0.431501],
    [0.363446, 0.381388, 0.432075],
    [0.366923, 0.384139, 0.432796],
    [0.370430, 0.386890, 0.433428],
    [0.373884, 0.389646, 0.434209],
    [0.377371, 0.392404, 0.434890],
    [0.380830, 0.395164, 0.435653],
    [0.384268, 0.397928, 0.436475],
    [0.387705, 0.400694, 0.437305],
    [0.391151, 0.403464, 0.438096],
    [0.394568, 0.406236, 0.438986],
    [0.397991, 0.409011, 0.439848],
    [0.401418, 0.411790, 0.440708],
    [0.404820, 0.414572, 0.441642],
    [0.408226, 0.417357, 0.442570],
    [0.411607, 0.420145, 0.443577],
    [0.414992, 0.422937, 0.444578],
    [0.418383, 0.425733, 0.445560],
    [0.421748, 0.428531, 0.446640],
    [0.425120, 0.431334, 0.447692],
    [0.428462, 0.434140, 0.448864],
    [0.431817, 0.436950, 0.449982],
    [0.435168, 0.439763, 0.451134],
    [0.438504, 0.442580, 0.452341],
    [0.441810, 0.445402, 0.453659],
    [0.445148, 0.448226, 0.454885],
    [0.448447, 0.451053, 0.456264],
    [0.451759, 0.453887, 0.457582],
    [0.455072, 0.456718, 0.458976],
    [0.458366, 0.459552, 0.460457],
    [0.461616, 0.462405, 0.461969],
    [0.464947, 0.465241, 0.463395],
    [0.468254, 0.468083, 0.464908],
    [0.471501, 0.470960, 0.466357],
    [0.474812, 0.473832, 0.467681],
    [0.478186, 0.476699, 0.468845],
    [0.481622, 0.479573, 0.469767],
    [0.485141, 0.482451, 0.470384],
    [0.488697, 0.485318, 0.471008],
    [0.492278, 0.488198, 0.471453],
    [0.495913, 0.491076, 0.471751],
    [0.499552, 0.493960, 0.472032],
    [0.503185, 0.496851, 0.472305],
    [0.506866, 0.499743, 0.472432],
    [0.510540, 0.502643, 0.472550],
    [0.514226, 0.505546, 0.472640],
    [0.517920, 0.508454, 0.472707],
    [0.521643, 0.511367, 0.472639],
    [0.525348, 0.514285, 0.472660],
    [0.529086, 0.517207, 0.472543],
    [0.532829, 0.520135, 0.472401],
    [0.536553, 0.523067, 0.472352],
    [0.540307, 0.526005, 0.472163],
    [0.544069, 0.528948, 0.471947],
    [0.547840, 0.531895, 0.471704],
    [0.551612, 0.534849, 0.471439],
    [0.555393, 0.537807, 0.471147],
    [0.559181, 0.540771, 0.470829],
    [0.562972, 0.543741, 0.470488],
    [0.566802, 0.546715, 0.469988],
    [0.570607, 0.549695, 0.469593],
    [0.574417, 0.552682, 0.469172],
    [0.578236, 0.555673, 0.468724],
    [0.582087, 0.558670, 0.468118],
    [0.585916, 0.561674, 0.467618],
    [0.589753, 0.564682, 0.467090],
    [0.593622, 0.567697, 0.466401],
    [0.597469, 0.570718, 0.465821],
    [0.601354, 0.573743, 0.465074],
    [0.605211, 0.576777, 0.464441],
    [0.609105, 0.579816, 0.463638],
    [0.612977, 0.582861, 0.462950],
    [0.616852, 0.585913, 0.462237],
    [0.620765, 0.588970, 0.461351],
    [0.624654, 0.592034, 0.460583],
    [0.628576, 0.595104, 0.459641],
    [0.632506, 0.598180, 0.458668],
    [0.636412, 0.601264, 0.457818],
    [0.640352, 0.604354, 0.456791],
    [0.644270, 0.607450, 0.455886],
    [0.648222, 0.610553, 0.454801],
    [0.652178, 0.613664, 0.453689],
    [0.656114, 0.616780, 0.452702],
    [0.660082, 0.619904, 0.451534],
    [0.664055, 0.623034, 0.450338],
    [0.668008, 0.626171, 0.449270],
    [0.671991, 0.629316, 0.448018],
    [0.675981, 0.632468, 0.446736],
    [0.679979, 0.635626, 0.445424],
    [0.683950, 0.638793, 0.444251],
    [0.687957, 0.641966, 0.442886],
    [0.691971, 0.645145, 0.441491],
    [0.695985, 0.648334, 0.440072],
    [0.700008, 0.651529, 0.438624],
    [0.704037, 0.654731, 0.437147],
    [0.708067, 0.657942, 0.435647],
    [0.712105, 0.661160, 0.434117],
    [0.716177, 0.664384, 0.432386],
    [0.720222, 0.667618, 0.430805],
    [0.724274, 0.670859, 0.429194],
    [0.728334, 0.674107, 0.427554],
    [0.732422, 0.677364, 0.425717],
    [0.736488, 0.680629, 0.424028],
    [0.740589, 0.683900, 0.422131],
    [0.744664, 0.687181, 0.420393],
    [0.748772, 0.690470, 0.418448],
    [0.752886, 0.693766, 0.416472],
    [0.756975, 0.697071, 0.414659],
    [0.761096, 0.700384, 0.412638],
    [0.765223, 0.703705, 0.410587],
    [0.769353, 0.707035, 0.408516],
    [0.773486, 0.710373, 0.406422],
    [0.777651, 0.713719, 0.404112],
    [0.781795, 0.717074, 0.401966],
    [0.785965, 0.720438, 0.399613],
    [0.790116, 0.723810, 0.397423],
    [0.794298, 0.727190, 0.395016],
    [0.798480, 0.730580, 0.392597],
    [0.802667, 0.733978, 0.390153],
    [0.806859, 0.737385, 0.387684],
    [0.811054, 0.740801, 0.385198],
    [0.815274, 0.744226, 0.382504],
    [0.819499, 0.747659, 0.379785],
    [0.823729, 0.751101, 0.377043],
    [0.827959, 0.754553, 0.374292],
    [0.832192, 0.758014, 0.371529],
    [0.836429, 0.761483, 0.368747],
    [0.840693, 0.764962, 0.365746],
    [0.844957, 0.768450, 0.362741],
    [0.849223, 0.771947, 0.359729],
    [0.853515, 0.775454, 0.356500],
    [0.857809, 0.778969, 0.353259],
    [0.862105, 0.782494, 0.350011],
    [0.866421, 0.786028, 0.346571],
    [0.870717, 0.789572, 0.343333],
    [0.875057, 0.793125, 0.339685],
    [0.879378, 0.796687, 0.336241],
    [0.883720, 0.800258, 0.332599],
    [0.888081, 0.803839, 0.328770],
    [0.892440, 0.807430, 0.324968],
    [0.896818, 0.811030, 0.320982],
    [0.901195, 0.814639, 0.317021],
    [0.905589, 0.818257, 0.312889],
    [0.910000, 0.821885, 0.308594],
    [0.914407, 0.825522, 0.304348],
    [0.918828, 0.829168, 0.299960],
    [0.923279, 0.832822, 0.295244],
    [0.927724, 0.836486, 0.290611],
    [0.932180, 0.840159, 0.285880],
    [0.936660, 0.843841, 0.280876],
    [0.941147, 0.847530, 0.275815],
    [0.945654, 0.851228, 0.270532],
    [0.950178, 0.854933, 0.265085],
    [0.954725, 0.858646, 0.259365],
    [0.959284, 0.862365, 0.253563],
    [0.963872, 0.866089, 0.247445],
    [0.968469, 0.869819, 0.241310],
    [0.973114, 0.873550, 0.234677],
    [0.977780, 0.877281, 0.227954],
    [0.982497, 0.881008, 0.220878],
    [0.987293, 0.884718, 0.213336],
    [0.992218, 0.888385, 0.205468],
    [0.994847, 0.892954, 0.203445],
    [0.995249, 0.898384, 0.207561],
    [0.995503, 0.903866, 0.212370],
    [0.995737, 0.909344, 0.217772],
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::font::measure;

    fn grid(f: impl Fn(f64, f64) -> f64, x: &[f64], y: &[f64]) -> Vec<Option<f64>> {
        let mut v = Vec::new();
        for &yj in y {
            for &xi in x {
                v.push(Some(f(xi, yj)));
            }
        }
        v
    }

    #[test]
    fn contour_of_a_linear_field_is_one_straight_line() {
        let x = [0.0, 0.5, 1.3, 2.0, 3.1, 4.0];
        let y = [0.0, 1.0, 2.5, 3.0];
        let v = grid(|x, _| x, &x, &y);
        for level in [1.7, 2.0, 0.1, 3.99] {
            let lines = contour_lines(&x, &y, &v, level);
            assert_eq!(lines.len(), 1, "level {level}: {lines:?}");
            let l = &lines[0];
            assert_eq!(l.len(), y.len(), "level {level}: one point per row");
            for p in l {
                assert!((p.0 - level).abs() < 1e-12, "level {level}: point {p:?}");
            }
            let mut ys: Vec<f64> = l.iter().map(|p| p.1).collect();
            ys.sort_by(f64::total_cmp);
            assert_eq!(ys, y);
        }
        // Outside the values: nothing.
        assert!(contour_lines(&x, &y, &v, 4.5).is_empty());
        assert!(contour_lines(&x, &y, &v, -1.0).is_empty());
        assert!(contour_lines(&x, &y, &v, f64::NAN).is_empty());
        // Inconsistent input: nothing.
        assert!(contour_lines(&x, &y, &v[1..], 1.7).is_empty());
        assert!(contour_lines(&x[..1], &y, &v[..4], 1.7).is_empty());
    }

    #[test]
    fn contour_of_a_paraboloid_is_one_closed_circle() {
        let h = 0.1;
        let x: Vec<f64> = (0..41).map(|k| -2.0 + h * k as f64).collect();
        let v = grid(|x, y| x * x + y * y, &x, &x);
        for r in [1.23, 0.57, 1.9] {
            let lines = contour_lines(&x, &x, &v, r * r);
            assert_eq!(lines.len(), 1, "r = {r}");
            let l = &lines[0];
            assert_eq!(l.first(), l.last(), "r = {r}: not closed");
            assert!(l.len() > 20, "r = {r}: only {} points", l.len());
            for p in l {
                let d = p.0.hypot(p.1);
                assert!((d - r).abs() < h, "r = {r}: point {p:?} at radius {d}");
            }
            // Goes once around: the enclosed area is that of the circle.
            let area: f64 = l
                .windows(2)
                .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
                .sum::<f64>()
                / 2.0;
            let want = std::f64::consts::PI * r * r;
            assert!(
                (area.abs() - want).abs() < 0.03 * want,
                "r = {r}: area {area} vs {want}"
            );
        }
    }

    #[test]
    fn contour_skips_squares_with_a_missing_corner() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = x;
        for missing in [None, Some(f64::NAN)] {
            let mut v = grid(|x, _| x, &x, &y);
            v[2 * 5 + 2] = missing; // (x, y) = (2, 2)
            let lines = contour_lines(&x, &y, &v, 2.5);
            // The squares [2, 3] x [1, 2] and [2, 3] x [2, 3] are skipped:
            // the line is cut into the parts below y = 1 and above y = 3.
            assert_eq!(lines.len(), 2, "{lines:?}");
            for l in &lines {
                for w in l.windows(2) {
                    let mid = 0.5 * (w[0].1 + w[1].1);
                    assert!(
                        !(1.0..=3.0).contains(&mid),
                        "segment {w:?} crosses a skipped square"
                    );
                }
                for p in l {
                    assert!((p.0 - 2.5).abs() < 1e-12);
                }
            }
        }
        // Every value missing: nothing.
        assert!(contour_lines(&x, &y, &[None; 25], 2.5).is_empty());
    }

    #[test]
    fn saddles_follow_the_centre_average() {
        let (x, y) = ([0.0, 1.0], [0.0, 1.0]);
        // Corners: (0,0) = 1, (1,0) = 0, (0,1) = 0, (1,1) = 1.
        let v = [Some(1.0), Some(0.0), Some(0.0), Some(1.0)];
        let norm = |mut l: Vec<Vec<(f64, f64)>>| {
            for s in &mut l {
                s.sort_by(|a, b| a.partial_cmp(b).unwrap());
            }
            l.sort_by(|a, b| a.partial_cmp(b).unwrap());
            l
        };
        // Centre 0.5 above 0.4: the high corners are joined, the low ones cut off.
        let lines = norm(contour_lines(&x, &y, &v, 0.4));
        assert_eq!(
            lines,
            vec![vec![(0.0, 0.6), (0.4, 1.0)], vec![(0.6, 0.0), (1.0, 0.4)]]
        );
        // Centre 0.5 below 0.6: the high corners are cut off.
        let lines = norm(contour_lines(&x, &y, &v, 0.6));
        assert_eq!(
            lines,
            vec![vec![(0.0, 0.4), (0.4, 0.0)], vec![(0.6, 1.0), (1.0, 0.6)]]
        );
    }

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.0, 10.0, 5), 2.0);
        assert_eq!(nice_step(0.0, 1.0, 10), 0.1);
        assert_eq!(nice_step(0.0, 1.0, 4), 0.25);
        assert_eq!(nice_step(0.0, 7.3, 5), 2.0);
        assert_eq!(nice_step(52.0, 61.0, 10), 1.0);
        assert_eq!(nice_step(0.0, 3.3, 10), 0.5);
        assert_eq!(nice_step(0.0, 2.2, 10), 0.25);
        assert_eq!(nice_step(0.0, 4.5e-4, 9), 5e-5);
        assert_eq!(nice_step(0.0, 3.0e6, 6), 5e5);
        assert_eq!(nice_step(10.0, 0.0, 5), 2.0);
        assert_eq!(nice_step(-1.0, 1.0, 0), 2.0);
        assert_eq!(nice_step(1.0, 1.0, 5), 0.0);
        assert_eq!(nice_step(0.0, f64::INFINITY, 5), 0.0);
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
            let map = ScalarMap::new(
                "",
                "",
                "",
                vec![0.0, 1.0],
                vec![0.0],
                vec![Some(lo), Some(hi)],
                "",
            );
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
        let map = ScalarMap::new(
            "",
            "",
            "",
            vec![0.0, 1.0],
            vec![0.0],
            vec![Some(0.0), Some(1.0)],
            "",
        )
        .with_contour_step(0.3);
        assert_eq!(map.contour_levels().unwrap().0.len(), 3);
        let constant = ScalarMap::new(
            "",
            "",
            "",
            vec![0.0, 1.0],
            vec![0.0],
            vec![Some(2.0); 2],
            "",
        );
        assert_eq!(constant.color_range().unwrap(), Some((2.0, 2.0)));
        assert!(constant.contour_levels().unwrap().0.is_empty());
        let none = ScalarMap::new("", "", "", vec![0.0, 1.0], vec![0.0], vec![None; 2], "");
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

    #[test]
    fn labels() {
        assert_eq!(level_label(0.25, 0.25), "0.25");
        assert_eq!(level_label(0.1 * 3.0, 0.1), "0.3");
        assert_eq!(level_label(60.0, 2.0), "60");
        assert_eq!(level_label(62.5, 2.5), "62.5");
        assert_eq!(level_label(-0.0, 0.5), "0");
        assert_eq!(level_label(2.5e5, 5e4), "2.5e5");
        assert_eq!(level_label(3e-4, 1e-4), "3e-4");
        assert_eq!(level_label(1.0 / 3.0 * 2.0, 1.0 / 3.0), "0.67");
        assert_eq!(value_label(57.3), "57.3");
        assert_eq!(value_label(0.001234), "0.001234");
        assert_eq!(value_label(-2.0), "-2");
    }

    #[test]
    fn legend_stays_right_of_the_plot() {
        let mut m = measure();
        let (w, h, title_h, s) = (1200, 800, 40, scale_for(1200, 800));
        let labels: Vec<String> = ["50", "52.5", "55", "57.5"].map(String::from).to_vec();
        let few = vec![
            (Item::Box(0), "paper's matched box".to_string()),
            (Item::Point(0), "optimum".to_string()),
            (Item::NoValue, "no value".to_string()),
        ];
        let long = "within 1 m/s of the optimum speed for every wheel profile and every load case";
        let many: Vec<(Item, String)> = (0..80)
            .map(|k| (Item::Polygon(k), format!("{long} {k}")))
            .collect();
        for items in [Vec::new(), few, many] {
            let l = layout(w, h, title_h, s, &labels, "v_crit [m/s]", &items, &mut m);
            let plot_h = h - title_h - 2 * l.margin - l.x_area;
            let plot_w = l.chart_w - 2 * l.margin - l.y_area;
            assert!(
                plot_w >= (0.75 * plot_h as f64) as i32 - 1,
                "plot {plot_w} x {plot_h}"
            );
            assert!(plot_w <= (1.15 * plot_h as f64) as i32);
            assert!(l.bar_x > l.chart_w && l.caption_x > l.bar_x + l.bar_w);
            assert!(l.legend_x > l.caption_x, "{l:?}");
            assert!(
                l.legend_x + l.legend.width <= w,
                "legend {} px wide at {}",
                l.legend.width,
                l.legend_x
            );
            assert!(l.legend.height <= h - title_h - 2 * l.margin);
            assert!(l.legend.entries.len() <= items.len().max(1));
            for (_, t) in &l.legend.entries {
                assert!(m(t, l.legend.font) <= l.legend.width);
            }
        }
    }
}
