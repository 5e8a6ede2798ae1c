//! Region maps: a grid of cells, each labelled with a hunting class, drawn
//! as coloured rectangles with a legend and optional boundary polylines.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{clip_polyline, rgb, scale_for, tick_label, DEFAULT_HEIGHT, DEFAULT_WIDTH};
use crate::font::FONT_FAMILY;
use crate::{de, save_both, Painter, PlotError, Target};

/// Name and colour of one class of a [`RegionMap`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClassStyle {
    pub label: String,
    pub color: (u8, u8, u8),
}

impl ClassStyle {
    pub fn new(label: impl Into<String>, color: (u8, u8, u8)) -> Self {
        ClassStyle {
            label: label.into(),
            color,
        }
    }
    /// A class coloured with [`class_color`] of its label.
    pub fn auto(label: impl Into<String>) -> Self {
        let label = label.into();
        let color = class_color(&label);
        ClassStyle { label, color }
    }
}

/// A map of classes over a 2-D parameter grid.
///
/// `x` and `y` are cell centres (any order, finite, no duplicates; cell edges
/// are the midpoints between neighbours, the outer cells extend by half their
/// neighbour spacing). `cells[j * x.len() + i]` is the index into `classes`
/// of the cell at `(x[i], y[j])`; an index `>= classes.len()` (e.g.
/// `usize::MAX` for "not computed") leaves the cell blank (white).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub cells: Vec<usize>,
    pub classes: Vec<ClassStyle>,
    /// Polylines drawn on top of the cells (black); non-finite points break
    /// a line, parts outside the grid are clipped.
    pub boundaries: Vec<Vec<(f64, f64)>>,
    /// Labelled, coloured curves drawn over the cells and boundaries (e.g. traced
    /// bifurcation curves), each with a legend entry below the classes.
    pub curves: Vec<MapCurve>,
}

/// A labelled polyline of a [`RegionMap`] (clipped like the boundaries).
#[derive(Debug, Clone, PartialEq)]
pub struct MapCurve {
    pub label: String,
    pub color: (u8, u8, u8),
    pub points: Vec<(f64, f64)>,
}

impl RegionMap {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        cells: Vec<usize>,
        classes: Vec<ClassStyle>,
    ) -> Self {
        RegionMap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
            cells,
            classes,
            boundaries: Vec::new(),
            curves: Vec::new(),
        }
    }
    /// Adds a labelled curve.
    pub fn with_curve(
        mut self,
        label: impl Into<String>,
        color: (u8, u8, u8),
        points: Vec<(f64, f64)>,
    ) -> Self {
        self.curves.push(MapCurve {
            label: label.into(),
            color,
            points,
        });
        self
    }
    /// Adds a boundary polyline.
    pub fn with_boundary(mut self, line: Vec<(f64, f64)>) -> Self {
        self.boundaries.push(line);
        self
    }
}

/// Writes `base.png` and `base.svg` (1000 × 700 px) for `map`.
///
/// Errors: [`PlotError::Empty`] when `x` or `y` is empty,
/// [`PlotError::Invalid`] when `cells.len() != x.len() * y.len()` or the
/// centres are non-finite or repeated.
pub fn save_region_map(map: &RegionMap, base: &Path) -> Result<Vec<PathBuf>, PlotError> {
    save_region_map_sized(map, DEFAULT_WIDTH, DEFAULT_HEIGHT, base)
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
        let (x_order, x_edges) = edges(&map.x, "x")?;
        let (y_order, y_edges) = edges(&map.y, "y")?;
        let want = map.x.len() * map.y.len();
        if map.cells.len() != want {
            return Err(PlotError::Invalid {
                what: "region map cells".into(),
                reason: format!(
                    "{} cells for a {} x {} grid (expected {want})",
                    map.cells.len(),
                    map.x.len(),
                    map.y.len()
                ),
            });
        }
        Ok(Grid {
            x_order,
            x_edges,
            y_order,
            y_edges,
        })
    }
}

struct Prepared<'a> {
    map: &'a RegionMap,
    grid: Grid,
}

impl Painter for Prepared<'_> {
    fn paint<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        _target: Target,
    ) -> Result<(), String> {
        let map = self.map;
        let g = &self.grid;
        area.fill(&WHITE).map_err(de)?;
        let (w, h) = area.dim_in_pixel();
        let s = scale_for(w, h);

        // Classes shown in the legend: those present (all if none is).
        let mut present = vec![false; map.classes.len()];
        for &c in &map.cells {
            if let Some(p) = present.get_mut(c) {
                *p = true;
            }
        }
        if !present.iter().any(|&p| p) {
            present.iter_mut().for_each(|p| *p = true);
        }
        let legend_font: TextStyle = (FONT_FAMILY, 16.0 * s).into();
        let swatch = (18.0 * s).max(8.0) as i32;
        let mut text_w = 0i32;
        let shown = map
            .classes
            .iter()
            .enumerate()
            .filter(|(k, _)| present[*k])
            .map(|(_, c)| &c.label)
            .chain(map.curves.iter().map(|c| &c.label));
        for label in shown {
            let (tw, _) = area.estimate_text_size(label, &legend_font).map_err(de)?;
            text_w = text_w.max(tw as i32);
        }
        let legend_w = if present.iter().any(|&p| p) || !map.curves.is_empty() {
            (swatch + text_w + (40.0 * s) as i32).min(w as i32 / 3)
        } else {
            0
        };
        let (plot_area, legend_area) = area.split_horizontally(w as i32 - legend_w);

        let (xr, yr) = (
            (g.x_edges[0], *g.x_edges.last().unwrap_or(&1.0)),
            (g.y_edges[0], *g.y_edges.last().unwrap_or(&1.0)),
        );
        let mut builder = ChartBuilder::on(&plot_area);
        builder
            .margin((14.0 * s) as u32)
            .x_label_area_size((60.0 * s) as u32)
            .y_label_area_size((90.0 * s) as u32);
        if !map.title.is_empty() {
            builder.caption(&map.title, (FONT_FAMILY, 26.0 * s));
        }
        let mut chart = builder
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(de)?;
        let screen = chart.plotting_area().use_screen_coord();

        // Cells, merged into horizontal runs of equal class.
        let nx = map.x.len();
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
                if b.0 > a.0 && b.1 > a.1 {
                    screen
                        .draw(&Rectangle::new([a, b], rgb(cls.color).filled()))
                        .map_err(de)?;
                }
            }
        }

        let line_w = ((2.0 * s).round() as u32).max(1);
        let curve_w = ((4.0 * s).round() as u32).max(2);
        let lines = map.boundaries.iter().map(|l| (l, BLACK, line_w));
        let curves = map
            .curves
            .iter()
            .map(|c| (&c.points, rgb(c.color), curve_w));
        for (line, color, width) in lines.chain(curves) {
            for piece in clip_polyline(line, xr, yr) {
                let mut px: Vec<(i32, i32)> = Vec::with_capacity(piece.len());
                for p in &piece {
                    let b = chart.backend_coord(p);
                    if px.last() != Some(&b) {
                        px.push(b);
                    }
                }
                if px.len() >= 2 {
                    screen
                        .draw(&PathElement::new(px, color.stroke_width(width)))
                        .map_err(de)?;
                }
            }
        }

        let x_fmt = move |v: &f64| tick_label(*v, xr);
        let y_fmt = move |v: &f64| tick_label(*v, yr);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .x_desc(map.x_label.as_str())
            .y_desc(map.y_label.as_str())
            .axis_desc_style((FONT_FAMILY, 20.0 * s))
            .label_style((FONT_FAMILY, 15.0 * s))
            .x_labels(8)
            .y_labels(8)
            .draw()
            .map_err(de)?;
        let (pxr, pyr) = chart.plotting_area().get_pixel_range();
        screen
            .draw(&Rectangle::new(
                [(pxr.start, pyr.start), (pxr.end - 1, pyr.end - 1)],
                BLACK.stroke_width(1),
            ))
            .map_err(de)?;

        // Legend column to the right of the plot, top-aligned with it.
        if legend_w > 0 {
            let legend = legend_area.use_screen_coord();
            let (lx, _) = legend_area.get_base_pixel();
            let x0 = lx + (10.0 * s) as i32;
            let mut y = pyr.start;
            let step = swatch + (10.0 * s) as i32;
            // A legend entry's text, right of its swatch, centred on y_mid.
            let label = |text: &str, y_mid: i32| {
                let style = legend_font
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center));
                legend
                    .draw(&Text::new(
                        text,
                        (x0 + swatch + (8.0 * s) as i32, y_mid),
                        style,
                    ))
                    .map_err(de)
            };
            for (k, cls) in map.classes.iter().enumerate() {
                if !present[k] {
                    continue;
                }
                legend
                    .draw(&Rectangle::new(
                        [(x0, y), (x0 + swatch, y + swatch)],
                        rgb(cls.color).filled(),
                    ))
                    .map_err(de)?;
                legend
                    .draw(&Rectangle::new(
                        [(x0, y), (x0 + swatch, y + swatch)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(de)?;
                label(cls.label.as_str(), y + swatch / 2)?;
                y += step;
            }
            // Curves: a short line in the curve's colour, then its label.
            for c in &map.curves {
                let mid = y + swatch / 2;
                legend
                    .draw(&PathElement::new(
                        vec![(x0, mid), (x0 + swatch, mid)],
                        rgb(c.color).stroke_width(curve_w),
                    ))
                    .map_err(de)?;
                label(c.label.as_str(), mid)?;
                y += step;
            }
        }
        Ok(())
    }
}

/// Light blue: stationary motion ("SHM and 1-0-0").
const STATIONARY: (u8, u8, u8) = (166, 206, 227);
/// Olive: quasi-periodic motion.
const QUASI_PERIODIC: (u8, u8, u8) = (128, 128, 0);
/// Near-black: chaotic motion.
const CHAOTIC: (u8, u8, u8) = (30, 30, 30);
/// Gray: the classifier could not decide.
const UNRESOLVED: (u8, u8, u8) = (170, 170, 170);
/// Dark red: the integration diverged (derailment, blow-up).
const DIVERGED: (u8, u8, u8) = (165, 0, 38);

/// Strong hues for symmetric periodic classes "1-1-1", "1-2-2", …
const SYMMETRIC: [(u8, u8, u8); 8] = [
    (31, 120, 180), // 1-1-1 blue
    (51, 160, 44),  // 1-2-2 green
    (255, 127, 0),  // 1-3-3 orange
    (106, 61, 154), // 1-4-4 purple
    (177, 89, 40),  // 1-5-5 brown
    (0, 150, 150),  // 1-6-6 teal
    (231, 41, 138), // 1-7-7 magenta
    (70, 70, 190),  // 1-8-8 indigo
];

/// Pale hues for asymmetric periodic classes "1-p-q", p ≠ q.
const ASYMMETRIC: [(u8, u8, u8); 8] = [
    (178, 223, 138), // light green
    (253, 191, 111), // light orange
    (202, 178, 214), // lavender
    (240, 228, 66),  // yellow
    (251, 154, 153), // pink
    (141, 211, 199), // aqua
    (217, 187, 154), // tan
    (188, 128, 189), // orchid
];

/// The asymmetric pairs that get their own palette slot, in order.
const ASYM_ORDER: [(u64, u64); 8] = [
    (1, 2),
    (2, 1),
    (1, 3),
    (3, 1),
    (2, 3),
    (3, 2),
    (1, 4),
    (4, 1),
];

fn parse_triple(l: &str) -> Option<(u64, u64, u64)> {
    let mut it = l.split('-').map(|p| p.trim().parse::<u64>());
    let a = it.next()?.ok()?;
    let b = it.next()?.ok()?;
    let c = it.next()?.ok()?;
    if it.next().is_some() {
        return None;
    }
    Some((a, b, c))
}

fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn hsl_to_rgb(h: f64, s: f64, l: f64) -> (u8, u8, u8) {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = (h / 60.0) % 6.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    (to(r), to(g), to(b))
}

/// A deterministic, paper-like colour for a hunting-class label.
///
/// Matching is case-insensitive on the trimmed label:
/// * "SHM and 1-0-0" (anything containing "shm"), "1-0-0", any "k-0-0",
///   "stationary", "stable": light blue;
/// * symmetric periodic "a-p-p": strong hues by `p` (1-1-1 blue, 1-2-2 green,
///   1-3-3 orange, 1-4-4 purple, 1-5-5 brown, …, cycling after 8; `a > 1`
///   shifts the cycle);
/// * asymmetric "a-p-q" (p ≠ q): pale hues (1-1-2 … are assigned in the order
///   (1,2), (2,1), (1,3), (3,1), (2,3), (3,2), (1,4), (4,1), others hashed);
/// * "quasi-periodic" (also "quasiperiodic", "qp", "torus"): olive;
/// * "chaotic"/"chaos": near-black;
/// * "unresolved"/"unknown"/"undetermined": gray;
/// * "diverged"/"derailed"/"blow-up": dark red;
/// * anything else: a hue hashed from the label (FNV-1a), mid saturation.
pub fn class_color(label: &str) -> (u8, u8, u8) {
    let l = label.trim().to_ascii_lowercase();
    if l.contains("shm") || l == "stationary" || l == "stable" {
        return STATIONARY;
    }
    if l.starts_with("quasi") || l == "qp" || l == "torus" {
        return QUASI_PERIODIC;
    }
    if l.starts_with("chao") {
        return CHAOTIC;
    }
    if l.starts_with("unresolved") || l == "unknown" || l == "undetermined" {
        return UNRESOLVED;
    }
    if l.starts_with("diverg") || l.contains("derail") || l.contains("blow") {
        return DIVERGED;
    }
    if let Some((a, p, q)) = parse_triple(&l) {
        if p == 0 && q == 0 {
            return STATIONARY;
        }
        let shift = a.saturating_sub(1) as usize * 3;
        if p == q {
            let i = (p.saturating_sub(1) as usize + shift) % SYMMETRIC.len();
            return SYMMETRIC[i];
        }
        let i = ASYM_ORDER
            .iter()
            .position(|&pq| pq == (p, q))
            .unwrap_or((fnv1a(&l) % ASYMMETRIC.len() as u64) as usize);
        return ASYMMETRIC[(i + shift) % ASYMMETRIC.len()];
    }
    let h = fnv1a(&l);
    hsl_to_rgb((h % 360) as f64, 0.55, 0.5)
}
