//! Line and scatter figures: bifurcation diagrams, phase portraits, time
//! series.

use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::font::FONT_FAMILY;
use crate::{de, save_both, Area, MapAxes, Painter, PlotError, Target, SVG_MAX_POINT_ELEMENTS};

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

/// Writes `base.png` and `base.svg` for `fig` and returns both paths.
///
/// A figure without any finite data is drawn with its axes and a "no data"
/// note (not an error).
pub fn save_figure(fig: &Figure, base: &Path) -> Result<Vec<PathBuf>, PlotError> {
    save_both(fig, (fig.width, fig.height), base)
}

impl Painter for Figure {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, target: Target) -> Result<(), String> {
        draw_figure(area, self, &self.title, target)
    }
}

/// Fixed series palette (matplotlib "tab10").
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Largest magnitude allowed for an axis limit (keeps spans finite).
const MAX_ABS: f64 = 1e300;

pub(crate) fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

pub(crate) fn finite(p: (f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Font/size scale for an area of `w` × `h` pixels (1.0 at 1000 × 700).
pub(crate) fn scale_for(w: u32, h: u32) -> f64 {
    (f64::from(w) / 1000.0)
        .min(f64::from(h) / 700.0)
        .clamp(0.6, 3.0)
}

/// Draws `title` centred at the top of `area` (`w` pixels wide, drawing scale `s`), shrunk by
/// steps of 10 % (down to 8 px) until it fits within `margin` on both sides; returns the height
/// it takes, 0 for an empty title.
pub(crate) fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    w: i32,
    margin: i32,
    s: f64,
) -> Result<i32, String> {
    if title.is_empty() {
        return Ok(0);
    }
    let mut size = 26.0 * s;
    let mut font: TextStyle = (FONT_FAMILY, size).into();
    let (mut tw, mut th) = area.estimate_text_size(title, &font).map_err(de)?;
    while tw as i32 > w - 2 * margin && size > 8.0 {
        size *= 0.9;
        font = (FONT_FAMILY, size).into();
        (tw, th) = area.estimate_text_size(title, &font).map_err(de)?;
    }
    let pad = (6.0 * s).round() as i32;
    area.draw(&Text::new(
        title,
        (w / 2, pad),
        font.color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(de)?;
    Ok(th as i32 + 2 * pad)
}

/// A chart with data coordinates in both axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart over `xr` x `yr` in `area`, `margin` pixels inside its edges, with label areas of
/// `x_area` pixels below and `y_area` pixels left of the plot (the maps' layout: no caption).
pub(crate) fn map_chart<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    margin: i32,
    (x_area, y_area): (i32, i32),
    (xr, yr): ((f64, f64), (f64, f64)),
) -> Result<Chart<'a, DB>, String> {
    ChartBuilder::on(area)
        .margin(margin as u32)
        .x_label_area_size(x_area as u32)
        .y_label_area_size(y_area as u32)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)
}

/// The axes of `chart` over `xr` x `yr` at drawing scale `s`: about 8 tick labels a side
/// ([`tick_label`]), the axis descriptions `labels` (x, y) and, where `grid`, a light grid
/// (the maps have none).
pub(crate) fn draw_axes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    labels: (&str, &str),
    (xr, yr): ((f64, f64), (f64, f64)),
    s: f64,
    grid: bool,
) -> Result<(), String> {
    let x_fmt = move |v: &f64| tick_label(*v, xr);
    let y_fmt = move |v: &f64| tick_label(*v, yr);
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(labels.0)
        .y_desc(labels.1)
        .axis_desc_style((FONT_FAMILY, 20.0 * s))
        .label_style((FONT_FAMILY, 15.0 * s))
        .x_labels(8)
        .y_labels(8);
    if grid {
        mesh.bold_line_style(RGBColor(220, 220, 220))
            .light_line_style(RGBColor(240, 240, 240));
    } else {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(de)
}

/// The axes of a map's `chart` over `xr` x `yr` at drawing scale `s`, described by the map's
/// axis labels, without a grid, and the frame round its plot.
pub(crate) fn draw_map_axes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    axes: &MapAxes,
    ranges: ((f64, f64), (f64, f64)),
    s: f64,
) -> Result<(), String> {
    draw_axes(chart, (&axes.x_label, &axes.y_label), ranges, s, false)?;
    draw_frame(chart)
}

/// The black frame around `chart`'s plot area.
pub(crate) fn draw_frame<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> Result<(), String> {
    let (pxr, pyr) = chart.plotting_area().get_pixel_range();
    chart
        .plotting_area()
        .use_screen_coord()
        .draw(&Rectangle::new(
            [(pxr.start, pyr.start), (pxr.end - 1, pyr.end - 1)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)
}

/// Tick label for `v` on an axis spanning `range` (about 8 labels):
/// fixed-point with just enough decimals for the tick step, or scientific
/// notation for very large or very small magnitudes.
pub(crate) fn tick_label(v: f64, range: (f64, f64)) -> String {
    let span = (range.1 - range.0).abs();
    let mag = range.0.abs().max(range.1.abs());
    if !v.is_finite() || !span.is_finite() || span == 0.0 {
        return format!("{v}");
    }
    let step = span / 8.0;
    let s = if v == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&mag) {
        let digits = ((mag / step).log10().ceil() as i64).clamp(1, 6) as usize;
        format!("{v:.digits$e}")
    } else {
        let decimals = ((-step.log10()).ceil() as i64).clamp(0, 8) as usize;
        format!("{v:.decimals$}")
    };
    // Avoid "-0", "-0.00".
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Range for a single value `v`: `v ± 5% |v|`, or `±0.5` around 0.
fn degenerate(v: f64) -> (f64, f64) {
    let d = if v != 0.0 { v.abs() * 0.05 } else { 0.5 };
    (v - d, v + d)
}

/// Sanitises an explicit range (swapped, degenerate or huge limits).
fn sanitize(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = (lo.clamp(-MAX_ABS, MAX_ABS), hi.clamp(-MAX_ABS, MAX_ABS));
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if lo == hi {
        degenerate(lo)
    } else {
        (lo, hi)
    }
}

/// Axis range from an optional explicit range and the data values.
pub(crate) fn axis_range(
    explicit: Option<(f64, f64)>,
    data: impl Iterator<Item = f64>,
) -> (f64, f64) {
    if let Some((lo, hi)) = explicit {
        if lo.is_finite() && hi.is_finite() {
            return sanitize(lo, hi);
        }
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in data.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.clamp(-MAX_ABS, MAX_ABS), hi.clamp(-MAX_ABS, MAX_ABS));
    if lo == hi {
        return degenerate(lo);
    }
    let m = 0.05 * (hi - lo);
    (lo - m, hi + m)
}

fn valid_range(r: Option<(f64, f64)>) -> Option<(f64, f64)> {
    r.filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| sanitize(a, b))
}

fn within(v: f64, r: Option<(f64, f64)>) -> bool {
    r.is_none_or(|(lo, hi)| v >= lo && v <= hi)
}

pub(crate) fn figure_ranges(fig: &Figure) -> ((f64, f64), (f64, f64)) {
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

type Pt = (f64, f64);

/// Liang–Barsky clipping of segment `p`–`q` to the box; returns the clipped
/// segment and whether its start / end were moved.
fn clip_segment(p: Pt, q: Pt, xr: (f64, f64), yr: (f64, f64)) -> Option<(Pt, Pt, bool, bool)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    if !dx.is_finite() || !dy.is_finite() {
        return None; // overflowing span (|coordinates| near f64::MAX)
    }
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - xr.0),
        (dx, xr.1 - p.0),
        (-dy, p.1 - yr.0),
        (dy, yr.1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if !r.is_finite() {
                return None;
            }
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| {
        if t == 0.0 {
            p
        } else if t == 1.0 {
            q
        } else {
            (p.0 + t * dx, p.1 + t * dy)
        }
    };
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

/// Splits a polyline at non-finite points and clips it to the box.
pub(crate) fn clip_polyline(points: &[Pt], xr: (f64, f64), yr: (f64, f64)) -> Vec<Vec<Pt>> {
    let mut out = Vec::new();
    let mut cur: Vec<Pt> = Vec::new();
    let flush = |cur: &mut Vec<Pt>, out: &mut Vec<Vec<Pt>>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    let mut prev: Option<Pt> = None;
    for &p in points {
        if !finite(p) {
            flush(&mut cur, &mut out);
            prev = None;
            continue;
        }
        if let Some(a) = prev {
            match clip_segment(a, p, xr, yr) {
                None => flush(&mut cur, &mut out),
                Some((s, e, s_moved, e_moved)) => {
                    if cur.is_empty() || s_moved {
                        flush(&mut cur, &mut out);
                        cur.push(s);
                    }
                    cur.push(e);
                    if e_moved {
                        flush(&mut cur, &mut out);
                    }
                }
            }
        }
        prev = Some(p);
    }
    flush(&mut cur, &mut out);
    out
}

/// `line` clipped to the box `xr` x `yr` and mapped to pixels by `to_px`: one pixel polyline
/// per piece inside the box, repeated pixels dropped, pieces shorter than two pixels left out.
pub(crate) fn polyline_pixels(
    line: &[Pt],
    xr: (f64, f64),
    yr: (f64, f64),
    to_px: impl Fn(&Pt) -> (i32, i32),
) -> Vec<Vec<(i32, i32)>> {
    clip_polyline(line, xr, yr)
        .into_iter()
        .map(|piece| {
            let mut p: Vec<(i32, i32)> = Vec::with_capacity(piece.len());
            for q in &piece {
                let b = to_px(q);
                if p.last() != Some(&b) {
                    p.push(b);
                }
            }
            p
        })
        .filter(|p| p.len() >= 2)
        .collect()
}

/// Maps data points to pixels and drops consecutive duplicates.
fn to_pixels<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    piece: &[Pt],
) -> Vec<(i32, i32)> {
    let mut px: Vec<(i32, i32)> = Vec::with_capacity(piece.len());
    for p in piece {
        let b = chart.backend_coord(p);
        if px.last() != Some(&b) {
            px.push(b);
        }
    }
    px
}

/// Pixels of a point/marker series, deduplicated on the plot's pixel grid
/// and grouped into horizontal runs `(x0, y, len)`, row by row.
struct Cloud {
    runs: Vec<(i32, i32, i32)>,
}

impl Cloud {
    fn build<DB: DrawingBackend>(
        chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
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

/// Draws `fig` (without background fill) into `area`, using `title` as the
/// caption (panels prefix "(a) " etc.).
pub(crate) fn draw_figure<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    title: &str,
    target: Target,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let s = scale_for(w, h);
    let (xr, yr) = figure_ranges(fig);

    let mut builder = ChartBuilder::on(area);
    builder
        .margin((14.0 * s) as u32)
        .margin_right((24.0 * s) as u32)
        .x_label_area_size((60.0 * s) as u32)
        .y_label_area_size((90.0 * s) as u32);
    if !title.is_empty() {
        builder.caption(title, (FONT_FAMILY, 26.0 * s));
    }
    let mut chart = builder
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)?;

    draw_axes(&mut chart, (&fig.x_label, &fig.y_label), (xr, yr), s, true)?;

    let screen = chart.plotting_area().use_screen_coord();
    let (pxr, pyr) = chart.plotting_area().get_pixel_range();
    let clamp_rect = |a: (i32, i32), b: (i32, i32)| {
        (
            (a.0.max(pxr.start), a.1.max(pyr.start)),
            (b.0.min(pxr.end), b.1.min(pyr.end)),
        )
    };

    // Pre-compute clouds so the SVG thinning stride is shared fairly.
    let clouds: Vec<Option<Cloud>> = fig
        .series
        .iter()
        .map(|ser| match ser.style {
            Style::Points { size } => {
                Some(Cloud::build(&chart, &ser.points, xr, yr, size.max(1) <= 3))
            }
            Style::Markers { .. } => Some(Cloud::build(&chart, &ser.points, xr, yr, false)),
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

    let line_w = ((2.0 * s).round() as u32).max(1);
    let mut drew_something = false;
    for (idx, (ser, cloud)) in fig.series.iter().zip(&clouds).enumerate() {
        let c = rgb(ser.color.unwrap_or(PALETTE[idx % PALETTE.len()]));
        match ser.style {
            Style::Line | Style::Dashed => {
                for piece in clip_polyline(&ser.points, xr, yr) {
                    let px = to_pixels(&chart, &piece);
                    if px.len() < 2 {
                        continue;
                    }
                    drew_something = true;
                    if ser.style == Style::Line {
                        screen
                            .draw(&PathElement::new(px, c.stroke_width(line_w)))
                            .map_err(de)?;
                    } else {
                        let dash = (9.0 * s).max(3.0) as i32;
                        let gap = (6.0 * s).max(2.0) as i32;
                        screen
                            .draw(&DashedPathElement::new(
                                px,
                                dash,
                                gap,
                                c.stroke_width(line_w),
                            ))
                            .map_err(de)?;
                    }
                }
            }
            Style::Points { size } => {
                let cloud = cloud.as_ref().expect("cloud built for points");
                let size = size.max(1) as i32;
                drew_something |= !cloud.runs.is_empty();
                for &(x, y, len) in cloud.runs.iter().step_by(stride) {
                    if size <= 3 {
                        let off = size / 2;
                        let (a, b) = clamp_rect(
                            (x - off, y - off),
                            (x - off + len - 1 + size, y - off + size),
                        );
                        screen
                            .draw(&Rectangle::new([a, b], c.filled()))
                            .map_err(de)?;
                    } else {
                        screen
                            .draw(&Circle::new((x, y), size / 2, c.filled()))
                            .map_err(de)?;
                    }
                }
            }
            Style::Markers { size } => {
                let cloud = cloud.as_ref().expect("cloud built for markers");
                let r = size.max(2) as i32;
                let st = c.stroke_width(((1.5 * s).round() as u32).max(1));
                drew_something |= !cloud.runs.is_empty();
                for &(x, y, _) in &cloud.runs {
                    screen.draw(&Circle::new((x, y), r, st)).map_err(de)?;
                    let d = (r * 7) / 10;
                    screen
                        .draw(&PathElement::new(vec![(x - d, y - d), (x + d, y + d)], st))
                        .map_err(de)?;
                    screen
                        .draw(&PathElement::new(vec![(x - d, y + d), (x + d, y - d)], st))
                        .map_err(de)?;
                }
            }
        }
        if let Some(label) = &ser.label {
            add_legend_entry(&mut chart, label, ser.style, c, line_w, s)?;
        }
    }

    draw_frame(&chart)?;

    let note_font = (FONT_FAMILY, 15.0 * s).into_font();
    for a in &fig.annotations {
        if !finite((a.x, a.y)) || a.x < xr.0 || a.x > xr.1 || a.y < yr.0 || a.y > yr.1 {
            continue;
        }
        let (bx, by) = chart.backend_coord(&(a.x, a.y));
        let style = note_font
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        screen
            .draw(&Text::new(a.text.as_str(), (bx + 5, by - 4), style))
            .map_err(de)?;
    }

    if !drew_something {
        let style = (FONT_FAMILY, 24.0 * s)
            .into_font()
            .color(&RGBColor(130, 130, 130))
            .pos(Pos::new(HPos::Center, VPos::Center));
        let centre = ((pxr.start + pxr.end) / 2, (pyr.start + pyr.end) / 2);
        screen
            .draw(&Text::new("no data", centre, style))
            .map_err(de)?;
    }

    if stride > 1 {
        let style = (FONT_FAMILY, 12.0 * s)
            .into_font()
            .color(&RGBColor(110, 110, 110))
            .pos(Pos::new(HPos::Right, VPos::Bottom));
        let text = format!("SVG thinned: 1 in {stride} of {cloud_elems} point elements");
        screen
            .draw(&Text::new(text, (pxr.end - 4, pyr.end - 4), style))
            .map_err(de)?;
    }

    if fig.series.iter().any(|s| s.label.is_some()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin((10.0 * s) as u32)
            .legend_area_size((28.0 * s) as u32)
            .label_font((FONT_FAMILY, 15.0 * s))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(de)?;
    }
    Ok(())
}

/// Registers a legend entry (an empty series carrying the label and glyph).
fn add_legend_entry<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    label: &str,
    style: Style,
    c: RGBColor,
    line_w: u32,
    s: f64,
) -> Result<(), String> {
    let len = (22.0 * s).max(10.0) as i32;
    let anno = chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(de)?;
    anno.label(label);
    match style {
        Style::Line => {
            anno.legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + len, y)], c.stroke_width(line_w))
            });
        }
        Style::Dashed => {
            anno.legend(move |(x, y)| {
                let st = c.stroke_width(line_w);
                let third = len / 3;
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (third, 0)], st)
                    + PathElement::new(vec![(2 * third, 0), (len, 0)], st)
            });
        }
        Style::Points { .. } => {
            let r = (3.0 * s).max(2.0) as i32;
            anno.legend(move |(x, y)| Circle::new((x + len / 2, y), r, c.filled()));
        }
        Style::Markers { size } => {
            let r = (size.max(2) as i32).min(len / 2);
            let st = c.stroke_width(((1.5 * s).round() as u32).max(1));
            anno.legend(move |(x, y)| {
                let d = (r * 7) / 10;
                EmptyElement::at((x + len / 2, y))
                    + Circle::new((0, 0), r, st)
                    + PathElement::new(vec![(-d, -d), (d, d)], st)
                    + PathElement::new(vec![(-d, d), (d, -d)], st)
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(0.5, (-1.0, 1.0)), "0.5");
        assert_eq!(tick_label(-0.0, (-1.0, 1.0)), "0");
        assert_eq!(tick_label(-1e-17, (-1.0, 1.0)), "0.0");
        assert_eq!(tick_label(4.0, (0.0, 10.0)), "4");
        assert_eq!(tick_label(0.0012, (0.0, 0.002)), "0.0012");
        assert_eq!(tick_label(1.2e-4, (0.0, 2e-4)), "1.2e-4");
        assert_eq!(tick_label(2.5e5, (0.0, 1e6)), "2.5e5");
        assert_eq!(tick_label(42.5, (40.0, 45.0)), "42.5");
    }

    #[test]
    fn ranges_and_clipping() {
        assert_eq!(axis_range(None, [1.0, 3.0].into_iter()), (0.9, 3.1));
        assert_eq!(axis_range(None, std::iter::empty()), (0.0, 1.0));
        assert_eq!(axis_range(None, [2.0].into_iter()), (1.9, 2.1));
        assert_eq!(axis_range(None, [0.0, f64::NAN].into_iter()), (-0.5, 0.5));
        assert_eq!(axis_range(Some((3.0, 1.0)), std::iter::empty()), (1.0, 3.0));
        let pieces = clip_polyline(
            &[
                (-1.0, 0.5),
                (0.5, 0.5),
                (2.0, 0.5),
                (f64::NAN, 0.0),
                (0.2, 0.2),
                (0.4, 0.4),
            ],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(0.2, 0.2), (0.4, 0.4)]
            ]
        );
    }
}
