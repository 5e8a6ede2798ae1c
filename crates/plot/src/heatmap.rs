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
//! The cell centres, `x` and `y` of the map's [`MapAxes`], are strictly
//! ascending (not necessarily uniform); each cell spans halfway to its
//! neighbours (the outer cells extend by half their neighbour spacing). A cell without a value (`None`,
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
use std::sync::OnceLock;

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use crate::figure::{draw_map_axes, draw_title, map_chart, polyline_pixels, rgb, scale_for};
use crate::font::FONT_FAMILY;
use crate::palette::{ClassFill, Rgb};
use crate::regions::{
    draw_curve_sample, draw_curves, paint_fill, MapCurve, Pattern, REGION_MAP_HEIGHT,
    REGION_MAP_WIDTH,
};
use crate::{check_grid_len, de, save_both, Area, MapAxes, Painter, PlotError, Target};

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

impl Colormap {
    /// The map's 256 entries (r, g, b in 0..1), read once from its table in `colormaps/`:
    /// matplotlib's `_viridis_data` and `_cividis_data` (lib/matplotlib/_cm_listed.py), one
    /// entry a line.
    fn table(self) -> &'static [[f64; 3]; 256] {
        static VIRIDIS: OnceLock<[[f64; 3]; 256]> = OnceLock::new();
        static CIVIDIS: OnceLock<[[f64; 3]; 256]> = OnceLock::new();
        match self {
            Colormap::Viridis => {
                VIRIDIS.get_or_init(|| parse_table(include_str!("colormaps/viridis.csv")))
            }
            Colormap::Cividis => {
                CIVIDIS.get_or_init(|| parse_table(include_str!("colormaps/cividis.csv")))
            }
        }
    }
}

/// A colormap table of 256 lines "r,g,b" (the crate's own files, checked by its tests).
fn parse_table(csv: &str) -> [[f64; 3]; 256] {
    let mut table = [[f64::NAN; 3]; 256];
    let mut lines = csv.lines();
    for row in &mut table {
        let line = lines.next().expect("a colormap table has 256 lines");
        let mut values = line.split(',').map(|v| v.parse::<f64>());
        for v in row.iter_mut() {
            *v = values
                .next()
                .and_then(Result::ok)
                .expect("a colormap entry is three numbers");
        }
    }
    table
}

/// The colour of `t` (clamped to `[0, 1]`; `NaN` gives the low end) in `map`:
/// matplotlib's 256-entry table, linearly interpolated between entries
/// (`t = k / 255` is entry `k`).
pub fn colormap_rgb(map: Colormap, t: f64) -> Rgb {
    let table = map.table();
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
    fn value(&self, i: usize, j: usize) -> Option<f64> {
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
        let title_h = draw_title(area, &map.axes.title, w, margin, s)?;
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
        let nx = map.axes.x.len();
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
        draw_map_axes(&mut chart, &map.axes, (xr, yr), s)?;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::font::measure;

    #[test]
    fn colormap_tables_are_complete() {
        for (map, csv) in [
            (Colormap::Viridis, include_str!("colormaps/viridis.csv")),
            (Colormap::Cividis, include_str!("colormaps/cividis.csv")),
        ] {
            assert_eq!(csv.lines().count(), 256, "{map:?}");
            assert!(csv.lines().all(|l| l.split(',').count() == 3), "{map:?}");
            let t = map.table();
            assert!(
                t.iter().flatten().all(|v| (0.0..=1.0).contains(v)),
                "{map:?}"
            );
        }
        assert_eq!(Colormap::Viridis.table()[0], [0.267004, 0.004874, 0.329415]);
        assert_eq!(
            Colormap::Cividis.table()[255],
            [0.995737, 0.909344, 0.217772]
        );
    }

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
