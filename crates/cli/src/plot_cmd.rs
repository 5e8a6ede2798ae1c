//! `huntmap plot results/<name>`: redraws a scan's region maps from its stored map (`map.bin`),
//! one picture per mapped wheelset: cells coloured by class, the refined boundaries as lines.

use clap::Args;
use huntmap_plot::{save_region_map_sized, ClassStyle, RegionMap, DEFAULT_HEIGHT, DEFAULT_WIDTH};
use huntmap_scan::scanfile::{parse, Which};
use huntmap_scan::{region_label, store, LineResult, ScanSpec};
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
    let files = draw(&a.dir, &spec, &map.lines)?;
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

/// Legend order (the plot crate's, the same on every map): single classes before coexistence
/// sets "A + B"; no contact first, then periodic classes by (n, p, q, S before AS), then
/// quasi-periodic, chaotic, unstable equilibrium, unresolved, diverged; a set by its members.
fn label_order(l: &str) -> (bool, Vec<(u8, Vec<u64>, String)>) {
    huntmap_plot::class_order(l)
}

/// Region-map pictures `regions_w<k>.png/.svg` for every mapped wheelset.
pub fn draw(
    dir: &Path,
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for &w in &spec.wheelsets {
        let (map, height) = region_map(spec, lines, w);
        files.extend(
            save_region_map_sized(
                &map,
                DEFAULT_WIDTH,
                height,
                &dir.join(format!("regions_w{}", w + 1)),
            )
            .map_err(|e| e.to_string())?,
        );
    }
    Ok(files)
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

/// The region map of wheelset `w` (cells coloured by class, refined boundaries as lines) and
/// the picture height its legend needs.
pub fn region_map(spec: &ScanSpec, lines: &[Option<LineResult>], w: usize) -> (RegionMap, u32) {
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
        .flat_map(|l| l.cells.iter().map(|c| region_label(&c.attractor, w)))
        .collect();
    labels.sort_by_key(|l| label_order(l));
    labels.dedup();
    let mut cells = vec![usize::MAX; nx * ys.len()];
    for l in lines.iter().flatten() {
        for (i, c) in l.cells.iter().enumerate() {
            let (ix, iy) = at(l.index, i);
            let label = region_label(&c.attractor, w);
            cells[iy * nx + ix] = labels
                .iter()
                .position(|k| *k == label)
                .unwrap_or(usize::MAX);
        }
    }
    // Tall enough for the legend: about 28 px a class.
    let height = DEFAULT_HEIGHT.max(140 + 28 * labels.len() as u32);
    let classes = labels
        .iter()
        .map(|l| ClassStyle::auto(l.as_str()))
        .collect();
    let mut map = RegionMap::new(
        format!("{}: {} wheelset (w{})", spec.name, WHEELSET[w], w + 1),
        format!("{} [{ux}]", spec.x.param.name()),
        format!("{} [{uy}]", spec.y.param.name()),
        xs,
        ys,
        cells,
        classes,
    );
    for line in boundary_lines(lines, w, ramp_axis.spacing(), line_axis.spacing()) {
        map = map.with_boundary(
            line.into_iter()
                .map(|(r, l)| plot_point(spec, r, l))
                .collect(),
        );
    }
    (map, height)
}

/// Chains the boundary points of neighbouring lines into polylines (ramp value, line value):
/// a point continues the polyline of the previous line that ends nearest to it with the same
/// pair of classes, within three cells; a point left alone is drawn as a tick across its line.
pub fn boundary_lines(
    lines: &[Option<LineResult>],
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
        for b in l.boundaries.iter().filter(|b| b.wheelset == wheelset) {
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
