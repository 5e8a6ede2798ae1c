//! Region maps: a grid of cells, each labelled with a hunting class, drawn as
//! coloured rectangles (plain, striped for a coexistence set, hatched for
//! unresolved cells) with boundary polylines, labelled curves and a legend.
//!
//! # Layout
//!
//! A map is drawn at a fixed picture size ([`REGION_MAP_WIDTH`] ×
//! [`REGION_MAP_HEIGHT`] for [`save_region_map`]), whatever the number of
//! classes: the title spans the picture, the plot area is close to square
//! (its width between 0.75 and 1.15 times its height) and the legend takes
//! the rest on the right. Each legend entry shows its class's cell count
//! ("1-2-2 (57)", [`RegionMap::show_counts`]); when the entries do not fit
//! in one column at the largest font, the legend uses a smaller font and up
//! to three columns, and when they still do not fit, the rarest classes are
//! grouped into one hatched entry "other (k classes, m cells)" (their cells
//! keep their own colours). Legend text is never cut and entries never
//! overlap.
//!
//! # Colours
//!
//! [`ClassStyle::auto`] takes the project-wide palette of
//! [`crate::palette`]: one fixed colour per class label, never by order of
//! appearance. A coexistence set "A + B" is drawn in diagonal stripes of its
//! members' colours, in the cells and in its legend swatch.
//!
//! # Curves
//!
//! [`MapCurve`]s (traced bifurcation curves) are drawn over everything on a
//! white halo, so that they stay visible over any class colour; a dashed
//! curve shows its colour and the halo's white in turn. [`MapCurve::hopf`]
//! and [`MapCurve::fold`] give the two critical-speed curves their standard
//! look (black solid and black dashed).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{draw_map_axes, draw_title, map_chart, polyline_pixels, rgb, scale_for};
use crate::font::FONT_FAMILY;
use crate::palette::{class_color, class_fill, ClassFill, Rgb};
use crate::{check_grid_len, de, save_both, Area, MapAxes, Painter, PlotError, Target};

/// Width in pixels of a region map drawn by [`save_region_map`].
pub const REGION_MAP_WIDTH: u32 = 1200;
/// Height in pixels of a region map drawn by [`save_region_map`].
pub const REGION_MAP_HEIGHT: u32 = 800;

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

/// Writes `base.png` and `base.svg` ([`REGION_MAP_WIDTH`] ×
/// [`REGION_MAP_HEIGHT`] px, whatever the number of classes) for `map`.
///
/// Errors: [`PlotError::Empty`] when `x` or `y` is empty,
/// [`PlotError::Invalid`] when `cells.len() != x.len() * y.len()` or the
/// centres are non-finite or repeated.
pub fn save_region_map(map: &RegionMap, base: &Path) -> Result<Vec<PathBuf>, PlotError> {
    save_region_map_sized(map, REGION_MAP_WIDTH, REGION_MAP_HEIGHT, base)
}

/// [`save_region_map`] with an explicit picture size.
pub fn save_region_map_sized(
    map: &RegionMap,
    width: u32,
    height: u32,
    base: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let grid = Grid::new(map)?;
    save_both(&Prepared { map, grid }, (width, height), base)
}

/// Cell geometry in sorted order.
struct Grid {
    x_order: Vec<usize>,
    x_edges: Vec<f64>,
    y_order: Vec<usize>,
    y_edges: Vec<f64>,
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
    fn new(map: &RegionMap) -> Result<Grid, PlotError> {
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

/// What a legend entry stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EntryKind {
    /// A class (index into `RegionMap::classes`).
    Class(usize),
    /// The rarest classes, grouped.
    Other,
    /// A curve (index into `RegionMap::curves`).
    Curve(usize),
}

/// One placed legend entry: its swatch at `(x, y)` (size `Legend::swatch`),
/// its text right of it; `w` is the whole entry's width.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub kind: EntryKind,
    pub text: String,
    pub x: i32,
    pub y: i32,
    pub w: i32,
}

/// A legend laid out in a box (origin top left).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Legend {
    /// Font size in pixels.
    pub font: f64,
    /// Swatch side (class entries) and height (curve entries: twice as wide).
    pub swatch: i32,
    /// Space between a swatch and its text.
    pub gap: i32,
    /// Height of one row.
    pub row: i32,
    pub cols: usize,
    pub entries: Vec<Entry>,
    /// Width and height used.
    pub width: i32,
    pub height: i32,
    /// Classes grouped into the "other" entry.
    pub grouped: Vec<usize>,
}

/// Lays out the legend of `classes` (class index, label, count) and `curves`
/// (labels) in at most `max_h` pixels of height: preferably within
/// `square_w` pixels of width (what a square plot leaves), else within
/// `max_w`. Within a width, the largest font (from 15·s px down to 11·s px)
/// and then the fewest columns (up to 3) at which all classes fit are taken;
/// failing that at `max_w`, the layout that shows most classes, with the
/// rarest grouped into "other (k classes, m cells)". Classes fill the columns
/// top to bottom; curves follow in full-width rows. `measure(text, font_px)`
/// is a text's width. Fonts below 11·s px are used only when even one column
/// does not fit `max_w`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn layout_legend(
    classes: &[(usize, String, usize)],
    show_counts: bool,
    curves: &[String],
    square_w: i32,
    max_w: i32,
    max_h: i32,
    s: f64,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Legend {
    if square_w < max_w {
        let l = layout_within(classes, show_counts, curves, square_w, max_h, s, measure);
        if l.grouped.is_empty() && l.width <= square_w && l.font >= 11.0 * s - 1e-9 {
            return l;
        }
    }
    layout_within(classes, show_counts, curves, max_w, max_h, s, measure)
}

/// [`layout_legend`] within one width.
fn layout_within(
    classes: &[(usize, String, usize)],
    show_counts: bool,
    curves: &[String],
    max_w: i32,
    max_h: i32,
    s: f64,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Legend {
    let text_of = |label: &str, n: usize| {
        if show_counts {
            format!("{label} ({n})")
        } else {
            label.to_string()
        }
    };
    let texts: Vec<String> = classes.iter().map(|(_, l, n)| text_of(l, *n)).collect();
    let mut fonts: Vec<f64> = [15.0, 14.0, 13.0, 12.0, 11.0]
        .iter()
        .map(|f| (f * s).max(7.0))
        .collect();
    for f in [10.0, 9.0, 8.0, 7.0, 6.0] {
        if f < fonts[fonts.len() - 1] {
            fonts.push(f);
        }
    }
    let readable = 5;
    let n = classes.len();
    // (font index, cols, capacity) of the best grouped layout so far.
    let mut best: Option<(usize, usize, usize)> = None;
    for (fi, &font) in fonts.iter().enumerate() {
        let m = Metrics::new(font);
        let widest = texts.iter().map(|t| measure(t, font)).max().unwrap_or(0);
        let curve_w = curves
            .iter()
            .map(|t| 2 * m.swatch + m.gap + measure(t, font))
            .max()
            .unwrap_or(0);
        let curve_h = if curves.is_empty() {
            0
        } else {
            m.row * curves.len() as i32 + if n > 0 { m.row / 2 } else { 0 }
        };
        let rows = ((max_h - curve_h) / m.row).max(0) as usize;
        if curve_w > max_w || (rows == 0 && n > 0) {
            continue;
        }
        let other_w = measure(&other_text(n, usize::MAX / 2), font);
        for cols in 1..=3usize {
            let col_w = m.swatch + m.gap + widest;
            let width = cols as i32 * col_w + (cols as i32 - 1) * m.pad;
            if width.max(curve_w) > max_w {
                break;
            }
            if n.div_ceil(cols) <= rows {
                return place(classes, &texts, curves, &fonts, fi, cols, n, measure);
            }
            let grouped_w =
                cols as i32 * (m.swatch + m.gap + widest.max(other_w)) + (cols as i32 - 1) * m.pad;
            let cap = cols * rows;
            if grouped_w.max(curve_w) <= max_w
                && cap >= 2
                && (fi < readable || best.is_none())
                && best.is_none_or(|(_, _, c)| cap > c)
            {
                best = Some((fi, cols, cap));
            }
        }
        if fi + 1 >= readable && best.is_some() {
            break;
        }
    }
    let (fi, cols, keep) = match best {
        Some((fi, cols, cap)) => (fi, cols, cap - 1),
        None => {
            // Nothing fits the width: the smallest font, one column.
            let fi = fonts.len() - 1;
            let m = Metrics::new(fonts[fi]);
            let curve_h = m.row * (curves.len() as i32 + 1);
            let rows = ((max_h - curve_h) / m.row).max(2) as usize;
            (fi, 1, if n <= rows { n } else { rows - 1 })
        }
    };
    place(classes, &texts, curves, &fonts, fi, cols, keep, measure)
}

fn other_text(k: usize, cells: usize) -> String {
    format!("other ({k} classes, {cells} cells)")
}

/// Sizes derived from a font size.
struct Metrics {
    swatch: i32,
    gap: i32,
    row: i32,
    pad: i32,
}

impl Metrics {
    fn new(font: f64) -> Metrics {
        let swatch = (font * 1.1).round() as i32;
        Metrics {
            swatch,
            gap: (font * 0.5).round() as i32,
            row: ((font * 1.5).round() as i32).max(swatch + 3),
            pad: (font * 1.0).round() as i32,
        }
    }
}

/// Places the `keep` most common classes (all when `keep >= classes.len()`)
/// and an "other" entry for the rest, in `cols` columns, then the curves.
#[allow(clippy::too_many_arguments)]
fn place(
    classes: &[(usize, String, usize)],
    texts: &[String],
    curves: &[String],
    fonts: &[f64],
    fi: usize,
    cols: usize,
    keep: usize,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Legend {
    let font = fonts[fi];
    let m = Metrics::new(font);
    let mut shown: Vec<usize> = (0..classes.len()).collect();
    let mut grouped = Vec::new();
    if keep < classes.len() {
        // Most cells first; the earlier class first among equal counts.
        let mut by_count = shown.clone();
        by_count.sort_by(|&a, &b| classes[b].2.cmp(&classes[a].2).then(a.cmp(&b)));
        grouped = by_count.split_off(keep);
        grouped.sort_unstable();
        shown = by_count;
        shown.sort_unstable();
    }
    let mut items: Vec<(EntryKind, String)> = shown
        .iter()
        .map(|&i| (EntryKind::Class(classes[i].0), texts[i].clone()))
        .collect();
    if !grouped.is_empty() {
        let cells = grouped.iter().map(|&i| classes[i].2).sum();
        items.push((EntryKind::Other, other_text(grouped.len(), cells)));
    }
    let widths: Vec<i32> = items
        .iter()
        .map(|(_, t)| m.swatch + m.gap + measure(t, font))
        .collect();
    let col_w = widths.iter().copied().max().unwrap_or(0);
    let rows = items.len().div_ceil(cols.max(1)).max(1);
    let mut entries = Vec::new();
    let mut width = 0;
    for (i, ((kind, text), w)) in items.into_iter().zip(widths).enumerate() {
        let (c, r) = ((i / rows) as i32, (i % rows) as i32);
        let x = c * (col_w + m.pad);
        width = width.max(x + w);
        entries.push(Entry {
            kind,
            text,
            x,
            y: r * m.row,
            w,
        });
    }
    let mut height = if entries.is_empty() {
        0
    } else {
        rows as i32 * m.row
    };
    if !curves.is_empty() && height > 0 {
        height += m.row / 2;
    }
    for (k, t) in curves.iter().enumerate() {
        let w = 2 * m.swatch + m.gap + measure(t, font);
        width = width.max(w);
        entries.push(Entry {
            kind: EntryKind::Curve(k),
            text: t.clone(),
            x: 0,
            y: height,
            w,
        });
        height += m.row;
    }
    Legend {
        font,
        swatch: m.swatch,
        gap: m.gap,
        row: m.row,
        cols,
        entries,
        width,
        height,
        grouped: grouped.iter().map(|&i| classes[i].0).collect(),
    }
}

/// The part of the convex polygon `poly` where `k·u >= k·c` for
/// `u = x + dir·y` (Sutherland–Hodgman against one line).
fn clip_half(poly: &[(f64, f64)], dir: f64, c: f64, keep_above: bool) -> Vec<(f64, f64)> {
    let side = |p: (f64, f64)| {
        let u = p.0 + dir * p.1 - c;
        if keep_above {
            u
        } else {
            -u
        }
    };
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            let t = sp / (sp - sq);
            out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
        }
    }
    out
}

/// The polygons of the diagonal bands `u0 + k·period <= u < u0 + k·period +
/// width` (`u = x + dir·y` in pixels, `u0 = phase`) inside the rectangle from
/// `a` to `b` (pixel edges); the bands line up across neighbouring rectangles.
fn bands(
    a: (i32, i32),
    b: (i32, i32),
    dir: i32,
    period: i32,
    width: i32,
    phase: i32,
) -> Vec<Vec<(i32, i32)>> {
    let rect = [
        (f64::from(a.0), f64::from(a.1)),
        (f64::from(b.0), f64::from(a.1)),
        (f64::from(b.0), f64::from(b.1)),
        (f64::from(a.0), f64::from(b.1)),
    ];
    let us = rect.map(|p| p.0 as i32 + dir * p.1 as i32);
    let (lo, hi) = (
        *us.iter().min().unwrap_or(&0),
        *us.iter().max().unwrap_or(&0),
    );
    let period = period.max(1);
    let mut out = Vec::new();
    let mut u = (lo - phase).div_euclid(period) * period + phase;
    while u < hi {
        let piece = clip_half(&rect, f64::from(dir), f64::from(u), true);
        let piece = clip_half(&piece, f64::from(dir), f64::from(u + width), false);
        if piece.len() >= 3 {
            let mut px: Vec<(i32, i32)> = piece
                .iter()
                .map(|p| (p.0.round() as i32, p.1.round() as i32))
                .collect();
            px.dedup();
            if px.len() >= 3 {
                out.push(px);
            }
        }
        u += period;
    }
    out
}

/// Sizes of the patterns drawn inside cells and swatches.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pattern {
    /// Width of one stripe of a coexistence set.
    pub(crate) stripe: i32,
    /// Spacing and width of hatch lines.
    pub(crate) hatch_gap: i32,
    pub(crate) hatch_w: i32,
}

/// Fills the rectangle `a`–`b` (pixel edges, `a` top left) with `color` and
/// the pattern of `fill`.
pub(crate) fn paint_fill<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    color: Rgb,
    fill: &ClassFill,
    pat: Pattern,
) -> Result<(), String> {
    if b.0 <= a.0 || b.1 <= a.1 {
        return Ok(());
    }
    let base = match fill {
        ClassFill::Stripes(c) if !c.is_empty() => c[0],
        _ => color,
    };
    area.draw(&Rectangle::new([a, b], rgb(base).filled()))
        .map_err(de)?;
    match fill {
        ClassFill::Solid => {}
        ClassFill::Stripes(colors) => {
            let k = colors.len() as i32;
            for (j, &c) in colors.iter().enumerate().skip(1) {
                let style = rgb(c).filled();
                for poly in bands(a, b, 1, k * pat.stripe, pat.stripe, j as i32 * pat.stripe) {
                    area.draw(&Polygon::new(poly, style)).map_err(de)?;
                }
            }
        }
        ClassFill::Hatch(c) => {
            let style = rgb(*c).filled();
            for poly in bands(a, b, -1, pat.hatch_gap, pat.hatch_w, 0) {
                area.draw(&Polygon::new(poly, style)).map_err(de)?;
            }
        }
    }
    Ok(())
}

/// The "other" legend entry's look: a neutral hatch.
const OTHER_BASE: Rgb = (238, 238, 238);
const OTHER_HATCH: Rgb = (130, 130, 130);

struct Prepared<'a> {
    map: &'a RegionMap,
    grid: Grid,
}

/// The line width of curves on maps and in their legends, at drawing scale `s`.
pub(crate) fn curve_width(s: f64) -> u32 {
    ((3.5 * s).round() as i32).max(2) as u32
}

/// Draws `curves` on a white halo (dashed where asked), each mapped to pixel polylines by
/// `pixels`, at drawing scale `s`: the Hopf and fold curves on region maps, any curve on a
/// scalar map.
pub(crate) fn draw_curves<DB: DrawingBackend>(
    screen: &DrawingArea<DB, Shift>,
    curves: &[MapCurve],
    s: f64,
    pixels: impl Fn(&[(f64, f64)]) -> Vec<Vec<(i32, i32)>>,
) -> Result<(), String> {
    let px = |v: f64| (v * s).round() as i32;
    let curve_w = curve_width(s);
    let halo_w = curve_w + 2 * px(2.5).max(1) as u32;
    let (dash, dash_gap) = (px(14.0).max(4), px(8.0).max(3));
    for c in curves {
        for p in pixels(&c.points) {
            screen
                .draw(&PathElement::new(p.clone(), WHITE.stroke_width(halo_w)))
                .map_err(de)?;
            let style = rgb(c.color).stroke_width(curve_w);
            if c.dashed {
                screen
                    .draw(&DashedPathElement::new(p, dash, dash_gap, style))
                    .map_err(de)?;
            } else {
                screen.draw(&PathElement::new(p, style)).map_err(de)?;
            }
        }
    }
    Ok(())
}

/// The legend sample of curve `c`: a line two swatches (`sw` pixels) wide from `(x, y)`, in
/// the curve's colour and width at drawing scale `s`, dashed where the curve is.
pub(crate) fn draw_curve_sample<DB: DrawingBackend>(
    area: &Area<DB>,
    c: &MapCurve,
    (x, y): (i32, i32),
    sw: i32,
    s: f64,
) -> Result<(), String> {
    let p = vec![(x, y), (x + 2 * sw, y)];
    let style = rgb(c.color).stroke_width(curve_width(s));
    if c.dashed {
        area.draw(&DashedPathElement::new(p, sw * 2 / 5, sw / 4, style))
            .map_err(de)
    } else {
        area.draw(&PathElement::new(p, style)).map_err(de)
    }
}

impl Painter for Prepared<'_> {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, _target: Target) -> Result<(), String> {
        let map = self.map;
        let g = &self.grid;
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let s = scale_for(w as u32, h as u32);
        let px = |v: f64| (v * s).round() as i32;
        let margin = px(14.0);
        let (x_area, y_area) = (px(60.0), px(90.0));

        // Title over the whole picture (smaller when it would not fit).
        let title_h = draw_title(area, &map.axes.title, w, margin, s)?;
        let body = area.split_vertically(title_h).1;
        let bh = h - title_h;
        let plot_h = (bh - 2 * margin - x_area).max(10);

        // Legend entries: the classes present (all if none is), the curves.
        let counts = map.class_counts();
        let cells = map.cell_counts();
        let any = cells.iter().any(|&n| n > 0);
        let classes: Vec<(usize, String, usize)> = map
            .classes
            .iter()
            .enumerate()
            .filter(|(k, _)| !any || cells[*k] > 0)
            .map(|(k, c)| (k, c.label.clone(), counts[k]))
            .collect();
        let curve_labels: Vec<String> = map.curves.iter().map(|c| c.label.clone()).collect();
        let chrome_x = 2 * margin + y_area;
        let legend_gap = px(12.0);
        let legend_room = |plot_w: f64| w - chrome_x - legend_gap - margin - plot_w as i32;
        let (square_w, max_legend_w) = (
            legend_room(plot_h as f64),
            legend_room(0.75 * plot_h as f64),
        );
        let max_legend_h = bh - 2 * margin;
        let mut measure = |t: &str, font: f64| {
            area.estimate_text_size(t, &TextStyle::from((FONT_FAMILY, font)))
                .map(|(tw, _)| tw as i32)
                .unwrap_or((t.len() as f64 * font) as i32)
        };
        let legend = layout_legend(
            &classes,
            map.show_counts && any,
            &curve_labels,
            square_w,
            max_legend_w.max(px(60.0)),
            max_legend_h,
            s,
            &mut measure,
        );
        let legend_w = if legend.entries.is_empty() {
            0
        } else {
            legend.width + legend_gap + margin
        };
        let plot_w = (w - chrome_x - legend_w)
            .min((1.15 * plot_h as f64) as i32)
            .max(10);
        let chart_w = chrome_x + plot_w;
        let plot_area = body.split_horizontally(chart_w).0;

        let (xr, yr) = (
            (g.x_edges[0], *g.x_edges.last().unwrap_or(&1.0)),
            (g.y_edges[0], *g.y_edges.last().unwrap_or(&1.0)),
        );
        let mut chart = map_chart(&plot_area, margin, (x_area, y_area), (xr, yr))?;
        let screen = chart.plotting_area().use_screen_coord();

        // Pattern sizes: stripes narrow enough that a cell shows them.
        let min_cell = |e: &[f64], span: f64, pixels: i32| {
            e.windows(2)
                .map(|w| (w[1] - w[0]) / span * f64::from(pixels))
                .fold(f64::INFINITY, f64::min)
        };
        let cell_px = min_cell(&g.x_edges, xr.1 - xr.0, plot_w).min(min_cell(
            &g.y_edges,
            yr.1 - yr.0,
            plot_h,
        ));
        let max_members = map
            .classes
            .iter()
            .map(|c| match &c.fill {
                ClassFill::Stripes(v) => v.len().max(1),
                _ => 1,
            })
            .max()
            .unwrap_or(1);
        let cell_pat = Pattern {
            stripe: ((cell_px / max_members as f64).floor() as i32).clamp(2, px(6.0).max(2)),
            hatch_gap: px(7.0).max(4),
            hatch_w: px(1.5).max(1),
        };

        // Cells, merged into horizontal runs of equal class.
        let nx = map.axes.x.len();
        for (jj, &j) in g.y_order.iter().enumerate() {
            let (y_lo, y_hi) = (g.y_edges[jj], g.y_edges[jj + 1]);
            let mut ii = 0;
            while ii < nx {
                let k = map.cells[j * nx + g.x_order[ii]];
                let start = ii;
                ii += 1;
                while ii < nx && map.cells[j * nx + g.x_order[ii]] == k {
                    ii += 1;
                }
                let Some(cls) = map.classes.get(k) else {
                    continue;
                };
                let a = chart.backend_coord(&(g.x_edges[start], y_hi));
                let b = chart.backend_coord(&(g.x_edges[ii], y_lo));
                paint_fill(&screen, a, b, cls.color, &cls.fill, cell_pat)?;
            }
        }

        let pixels =
            |line: &[(f64, f64)]| polyline_pixels(line, xr, yr, |q| chart.backend_coord(q));
        let line_w = px(2.0).max(1) as u32;
        for line in &map.boundaries {
            for p in pixels(line) {
                screen
                    .draw(&PathElement::new(p, BLACK.stroke_width(line_w)))
                    .map_err(de)?;
            }
        }
        draw_curves(&screen, &map.curves, s, pixels)?;

        draw_map_axes(&mut chart, &map.axes, (xr, yr), s)?;

        // Legend right of the plot, top-aligned with it.
        let x0 = chart_w + legend_gap;
        let y0 = title_h + margin;
        let font: TextStyle = (FONT_FAMILY, legend.font).into();
        let text_style = font.color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
        let sw = legend.swatch;
        for e in &legend.entries {
            let (ex, ey) = (x0 + e.x, y0 + e.y);
            let mid = ey + sw / 2;
            let sample_w = match e.kind {
                EntryKind::Curve(_) => 2 * sw,
                _ => sw,
            };
            match e.kind {
                EntryKind::Class(k) => {
                    let c = &map.classes[k];
                    let members = match &c.fill {
                        ClassFill::Stripes(v) => v.len().max(1) as i32,
                        _ => 1,
                    };
                    let pat = Pattern {
                        stripe: (sw / (2 * members)).max(2),
                        ..cell_pat
                    };
                    paint_fill(area, (ex, ey), (ex + sw, ey + sw), c.color, &c.fill, pat)?;
                }
                EntryKind::Other => {
                    paint_fill(
                        area,
                        (ex, ey),
                        (ex + sw, ey + sw),
                        OTHER_BASE,
                        &ClassFill::Hatch(OTHER_HATCH),
                        Pattern {
                            hatch_gap: (sw / 3).max(3),
                            ..cell_pat
                        },
                    )?;
                }
                EntryKind::Curve(k) => draw_curve_sample(area, &map.curves[k], (ex, mid), sw, s)?,
            }
            if !matches!(e.kind, EntryKind::Curve(_)) {
                area.draw(&Rectangle::new(
                    [(ex, ey), (ex + sw, ey + sw)],
                    BLACK.stroke_width(1),
                ))
                .map_err(de)?;
            }
            area.draw(&Text::new(
                e.text.as_str(),
                (ex + sample_w + legend.gap, mid),
                text_style.clone(),
            ))
            .map_err(de)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::font::measure;

    fn classes(n: usize) -> Vec<(usize, String, usize)> {
        (0..n)
            .map(|k| {
                let label = if k % 7 == 3 {
                    format!("SHM and 1-0-0 + {}-{}-{} AS", k + 1, 2 * k, 2 * k)
                } else {
                    format!("{}-{}-{}", k / 5 + 1, k, k + 1)
                };
                // A few big classes, many rare ones.
                (k, label, if k < 6 { 1000 - k } else { 1 + k % 9 })
            })
            .collect()
    }

    /// Entries lie inside the box, their texts do not overlap.
    fn check_inside(l: &Legend, max_w: i32, max_h: i32) {
        assert!(
            l.width <= max_w && l.height <= max_h,
            "{} x {}",
            l.width,
            l.height
        );
        for (i, a) in l.entries.iter().enumerate() {
            assert!(a.x >= 0 && a.y >= 0 && a.x + a.w <= max_w && a.y + l.row <= max_h);
            for b in &l.entries[i + 1..] {
                let apart = a.x + a.w <= b.x
                    || b.x + b.w <= a.x
                    || a.y + l.row <= b.y
                    || b.y + l.row <= a.y;
                assert!(apart, "{:?} overlaps {:?}", a.text, b.text);
            }
        }
    }

    #[test]
    fn legend_columns_and_grouping() {
        let mut m = measure();
        let curves = vec![HOPF_LABEL.to_string(), FOLD_LABEL.to_string()];
        // Few classes: one column at the largest font, with counts.
        let l = layout_legend(&classes(8), true, &curves, 400, 600, 740, 1.0, &mut m);
        assert_eq!((l.cols, l.font), (1, 15.0));
        assert!(l.grouped.is_empty());
        assert_eq!(l.entries[0].text, "1-0-1 (1000)");
        assert_eq!(l.entries.len(), 10);
        check_inside(&l, 400, 740);
        // 45 classes: more columns or a smaller font, nothing grouped.
        let l = layout_legend(&classes(45), true, &curves, 400, 600, 740, 1.0, &mut m);
        assert!(l.grouped.is_empty() && (l.cols > 1 || l.font < 15.0));
        assert_eq!(l.entries.len(), 47);
        check_inside(&l, 600, 740);
        // 200 classes: the rarest grouped into one "other" entry that counts them.
        let cl = classes(200);
        let l = layout_legend(&cl, true, &curves, 400, 600, 740, 1.0, &mut m);
        assert!(!l.grouped.is_empty());
        check_inside(&l, 600, 740);
        let other: Vec<&Entry> = l
            .entries
            .iter()
            .filter(|e| e.kind == EntryKind::Other)
            .collect();
        assert_eq!(other.len(), 1);
        let cells: usize = l.grouped.iter().map(|&k| cl[k].2).sum();
        assert_eq!(
            other[0].text,
            format!("other ({} classes, {cells} cells)", l.grouped.len())
        );
        let shown = l
            .entries
            .iter()
            .filter(|e| matches!(e.kind, EntryKind::Class(_)))
            .count();
        assert_eq!(shown + l.grouped.len(), 200);
        // The big classes are never grouped; the curves are always shown.
        assert!(l.grouped.iter().all(|&k| k >= 6));
        assert_eq!(
            l.entries
                .iter()
                .filter(|e| matches!(e.kind, EntryKind::Curve(_)))
                .count(),
            2
        );
        // A narrow box: a smaller font rather than cut text.
        let l = layout_legend(&classes(10), true, &curves, 150, 150, 740, 1.0, &mut m);
        check_inside(&l, 150, 740);
    }

    #[test]
    fn bands_tile_a_rectangle() {
        // Two interleaved band sets cover each pixel of the rectangle about once.
        let (a, b) = ((3, 5), (40, 30));
        let area = |p: &Vec<(i32, i32)>| {
            let n = p.len();
            (0..n)
                .map(|i| {
                    let (x0, y0) = p[i];
                    let (x1, y1) = p[(i + 1) % n];
                    f64::from(x0 * y1 - x1 * y0)
                })
                .sum::<f64>()
                .abs()
                / 2.0
        };
        let even: f64 = bands(a, b, 1, 8, 4, 0).iter().map(area).sum();
        let odd: f64 = bands(a, b, 1, 8, 4, 4).iter().map(area).sum();
        let total = f64::from((b.0 - a.0) * (b.1 - a.1));
        assert!(
            (even + odd - total).abs() < 0.02 * total,
            "{even} + {odd} vs {total}"
        );
        assert!((even - odd).abs() < 0.1 * total);
        assert!(bands(a, b, -1, 7, 2, 0).len() > 5);
    }
}
