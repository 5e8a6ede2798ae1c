//! `huntmap plot results/<name>`: redraws a scan's region maps from its stored map (`map.bin`),
//! one picture per mapped wheelset: cells coloured by class, the refined boundaries as lines,
//! the critical curves the scan stored beside its map (`critical.bin`).

use clap::Args;
use huntmap_model::Param;
use huntmap_plot::{save_region_map, ClassStyle, MapAxes, MapCurve, RegionMap};
use huntmap_scan::critical::StoredCurves;
use huntmap_scan::scanfile::{parse, Which};
use huntmap_scan::{region_label, set_label, store, Boundary, LineResult, ScanSpec};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct PlotArgs {
    /// A scan's result directory (holds map.bin).
    pub dir: PathBuf,
}

pub fn run(a: &PlotArgs) -> Result<(), String> {
    let path = a.dir.join("map.bin");
    let map = store::load(&path)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| format!("{} not found (run huntmap scan first)", path.display()))?;
    let spec = parse(&map.spec_text).map_err(|e| format!("{}: scan file: {e}", path.display()))?;
    let files = if spec.objective.is_classes() {
        let curves = crate::curves_out::stored_or_computed(&a.dir, &spec, &map);
        draw(&a.dir, &spec, &map.lines, Some(&curves))?
    } else {
        crate::scalar_out::draw(&a.dir, &spec, &map.lines)?
    };
    let done = map.lines.iter().filter(|l| l.is_some()).count();
    crate::say!(
        "plot: {} pictures from {done} of {} lines, written to {}",
        files.len(),
        map.lines.len(),
        a.dir.display()
    );
    Ok(())
}

const WHEELSET: [&str; 3] = ["leading", "middle", "trailing"];

/// Which map of a scan: the primary ramp's attractor (the paper's convention: up), the down
/// ramp's, or the set of coexisting attractors every start reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    Primary,
    Down,
    Coexist,
}

impl MapKind {
    fn suffix(self) -> &'static str {
        match self {
            MapKind::Primary => "",
            MapKind::Down => "_down",
            MapKind::Coexist => "_coexist",
        }
    }
    /// The maps a scan has.
    pub fn of(spec: &ScanSpec) -> Vec<MapKind> {
        let mut v = vec![MapKind::Primary];
        if spec.both {
            v.push(MapKind::Down);
        }
        if spec.both || !spec.starts.is_empty() {
            v.push(MapKind::Coexist);
        }
        v
    }
}

/// Region-map pictures `regions_w<k>.png/.svg` (primary ramp), `regions_w<k>_down` and
/// `regions_w<k>_coexist` for every mapped wheelset, with the Hopf curve (v_L) where v is an
/// axis and the fold curve (nonlinear critical speed) where `curves` has them.
pub fn draw(
    dir: &Path,
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
    curves: Option<&StoredCurves>,
) -> Result<Vec<PathBuf>, String> {
    let over = curves_of(spec, curves);
    let mut files = Vec::new();
    for &w in &spec.wheelsets {
        for kind in MapKind::of(spec) {
            let mut map = region_map(spec, lines, w, kind);
            for c in &over {
                map = map.with_map_curve(c.clone());
            }
            files.extend(
                save_region_map(
                    &map,
                    &dir.join(format!("regions_w{}{}", w + 1, kind.suffix())),
                )
                .map_err(|e| e.to_string())?,
            );
        }
    }
    Ok(files)
}

/// The Hopf curve v_L (41 values of the other axis) and, where the scan has a down ramp in v,
/// the fold of the period-1 family per line, in picture coordinates.
fn curves_of(spec: &ScanSpec, curves: Option<&StoredCurves>) -> Vec<MapCurve> {
    let (sx, _) = spec.x.param.display();
    let (sy, _) = spec.y.param.display();
    let v_is_x = spec.x.param == Param::v;
    let point = |v: f64, o: f64| {
        if v_is_x {
            (v * sx, o * sy)
        } else {
            (o * sx, v * sy)
        }
    };
    let mut out = Vec::new();
    let Some(c) = curves else {
        return out;
    };
    if let Some(h) = &c.hopf {
        out.push(MapCurve::hopf(
            h.iter().map(|&(o, v)| point(v, o)).collect(),
        ));
    }
    if let Some(rows) = c.per_line() {
        if rows.iter().any(|r| r.v_fold.is_some()) {
            let pts = rows
                .iter()
                .map(|r| point(r.v_fold.unwrap_or(f64::NAN), r.line_value))
                .collect();
            out.push(MapCurve::fold(pts));
        }
    }
    out
}

/// A point (ramp value, line value) of the scan in the picture's coordinates (x, y, scaled to
/// the display units).
pub fn plot_point(spec: &ScanSpec, ramp: f64, line: f64) -> (f64, f64) {
    let (sx, _) = spec.x.param.display();
    let (sy, _) = spec.y.param.display();
    match spec.ramp {
        Which::X => (ramp * sx, line * sy),
        Which::Y => (line * sx, ramp * sy),
    }
}

/// The label of cell `i` of line `l` in map `kind` for wheelset `w`.
fn cell_label(
    spec: &ScanSpec,
    l: &LineResult,
    i: usize,
    w: usize,
    kind: MapKind,
) -> Option<String> {
    match kind {
        MapKind::Primary => l.cells.get(i).map(|c| region_label(&c.attractor, w)),
        MapKind::Down => l.down.get(i).map(|c| region_label(&c.attractor, w)),
        MapKind::Coexist => Some(set_label(&l.distinct(i, spec.up), w)),
    }
}

/// The region map `kind` of wheelset `w` (cells coloured by class, refined boundaries as
/// lines).
pub fn region_map(
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
    w: usize,
    kind: MapKind,
) -> RegionMap {
    let (sx, ux) = spec.x.param.display();
    let (sy, uy) = spec.y.param.display();
    let xs: Vec<f64> = spec.x.values().iter().map(|v| v * sx).collect();
    let ys: Vec<f64> = spec.y.values().iter().map(|v| v * sy).collect();
    let nx = xs.len();
    // (x index, y index) of cell i on line j.
    let at = |j: usize, i: usize| match spec.ramp {
        Which::X => (i, j),
        Which::Y => (j, i),
    };
    let (ramp_axis, line_axis) = spec.axes();
    let mut labels: Vec<String> = lines
        .iter()
        .flatten()
        .flat_map(|l| (0..l.cells.len()).filter_map(move |i| cell_label(spec, l, i, w, kind)))
        .collect();
    labels.sort_by_key(|l| huntmap_plot::class_order(l));
    labels.dedup();
    let mut cells = vec![usize::MAX; nx * ys.len()];
    for l in lines.iter().flatten() {
        for i in 0..l.cells.len() {
            let (ix, iy) = at(l.index, i);
            let Some(label) = cell_label(spec, l, i, w, kind) else {
                continue;
            };
            cells[iy * nx + ix] = labels
                .iter()
                .position(|k| *k == label)
                .unwrap_or(usize::MAX);
        }
    }
    let classes = labels
        .iter()
        .map(|l| ClassStyle::auto(l.as_str()))
        .collect();
    let what = match kind {
        MapKind::Primary if spec.up => "ramped up",
        MapKind::Primary => "ramped down",
        MapKind::Down => "ramped down",
        MapKind::Coexist => "coexisting attractors",
    };
    let mut map = RegionMap::new(
        MapAxes::new(
            format!(
                "{}: {} wheelset (w{}), {what}",
                spec.name,
                WHEELSET[w],
                w + 1
            ),
            format!("{} [{ux}]", spec.x.param.name()),
            format!("{} [{uy}]", spec.y.param.name()),
            xs,
            ys,
        ),
        cells,
        classes,
    );
    let picked = |l: &LineResult| -> Vec<Boundary> {
        match kind {
            MapKind::Primary => l.boundaries.clone(),
            MapKind::Down => l.down_boundaries.clone(),
            MapKind::Coexist => vec![],
        }
    };
    for line in boundary_lines(lines, &picked, w, ramp_axis.spacing(), line_axis.spacing()) {
        map = map.with_boundary(
            line.into_iter()
                .map(|(r, l)| plot_point(spec, r, l))
                .collect(),
        );
    }
    map
}

/// Chains the boundary points of neighbouring lines into polylines (ramp value, line value):
/// a point continues the polyline of the previous line that ends nearest to it with the same
/// pair of classes, within three cells; a point left alone is drawn as a tick across its line.
pub fn boundary_lines(
    lines: &[Option<LineResult>],
    boundaries: &dyn Fn(&LineResult) -> Vec<Boundary>,
    wheelset: usize,
    ramp_spacing: f64,
    line_spacing: f64,
) -> Vec<Vec<(f64, f64)>> {
    struct Chain {
        pts: Vec<(f64, f64)>,
        key: (String, String),
        last_line: usize,
    }
    let mut chains: Vec<Chain> = Vec::new();
    let mut prev_line: Option<usize> = None;
    for l in lines.iter().flatten() {
        let mut open: Vec<usize> = match prev_line {
            Some(p) if p + 1 == l.index => (0..chains.len())
                .filter(|&c| chains[c].last_line == p)
                .collect(),
            _ => vec![],
        };
        for b in boundaries(l).iter().filter(|b| b.wheelset == wheelset) {
            let key = (b.before.clone(), b.after.clone());
            let here = b.at();
            let best = open
                .iter()
                .enumerate()
                .filter(|(_, &c)| chains[c].key == key)
                .map(|(k, &c)| {
                    (
                        k,
                        (chains[c].pts.last().map_or(f64::MAX, |p| p.0) - here).abs(),
                    )
                })
                .filter(|&(_, d)| d <= 3.0 * ramp_spacing)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((k, _)) => {
                    let c = open.swap_remove(k);
                    chains[c].pts.push((here, b.line_value));
                    chains[c].last_line = l.index;
                }
                None => chains.push(Chain {
                    pts: vec![(here, b.line_value)],
                    key,
                    last_line: l.index,
                }),
            }
        }
        prev_line = Some(l.index);
    }
    chains
        .into_iter()
        .map(|c| {
            if c.pts.len() == 1 {
                let (r, l) = c.pts[0];
                vec![(r, l - 0.5 * line_spacing), (r, l + 0.5 * line_spacing)]
            } else {
                c.pts
            }
        })
        .collect()
}
