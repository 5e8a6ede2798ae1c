//! Renders a demonstration region map (~20 classes, coexistence sets, the Hopf
//! and fold curves) to the path given (default `/tmp/plot-demo`):
//! `cargo run -p huntmap-plot --example demo_map -- /tmp/plot-demo`.

use huntmap_plot::*;
use std::path::PathBuf;

fn main() -> Result<(), PlotError> {
    let base = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/tmp/plot-demo"));
    let x: Vec<f64> = (0..23).map(|i| 60.0 + 5.0 * i as f64).collect();
    let y: Vec<f64> = (0..21).map(|j| 2.0 + 0.5 * j as f64).collect();
    let hopf = |k: f64| 150.0 - 5.5 * k;
    let fold = |k: f64| 130.0 - 3.9 * k;
    let bands = [
        "1-3-3", "1-3-3 AS", "1-2-2", "1-2-2 AS", "1-1-1", "1-1-1 AS", "3-3-3", "2-2-4", "1-2-1",
        "1-1-2", "2-4-0", "1-0-2", "1-2-0", "1-1-0", "1-0-1", "2-4-4", "1-5-5", "4-0-9", "1-4-4",
        "2-0-4", "3-4-4",
    ];
    let mut labels: Vec<String> = Vec::new();
    let mut cells = Vec::new();
    for &k in &y {
        for (i, &v) in x.iter().enumerate() {
            let band = bands[((k - 2.0) * 2.0) as usize % bands.len()];
            let label = if v < fold(k) {
                "SHM and 1-0-0".to_string()
            } else if v < hopf(k) {
                if k > 9.0 {
                    format!("SHM and 1-0-0 + {band}")
                } else {
                    "SHM and 1-0-0 + 1-2-2".to_string()
                }
            } else if i == 20 && k > 6.0 {
                "chaotic".into()
            } else if i == 21 {
                "quasi-periodic".into()
            } else if i == 22 && k < 5.0 {
                "unresolved".into()
            } else if i == 22 && k > 11.0 {
                "diverged".into()
            } else if k > 7.0 && k < 8.0 && i > 16 {
                "1-2-2 + 1-1-1 AS".into()
            } else {
                band.to_string()
            };
            let idx = match labels.iter().position(|l| *l == label) {
                Some(p) => p,
                None => {
                    labels.push(label);
                    labels.len() - 1
                }
            };
            cells.push(idx);
        }
    }
    // Legend order: by class_order of the labels.
    let mut order: Vec<usize> = (0..labels.len()).collect();
    order.sort_by_key(|&i| class_order(&labels[i]));
    let mut rank = vec![0; labels.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    let cells: Vec<usize> = cells.into_iter().map(|c| rank[c]).collect();
    let classes: Vec<ClassStyle> = order
        .iter()
        .map(|&i| ClassStyle::auto(&labels[i]))
        .collect();
    let ks: Vec<f64> = (0..=100).map(|i| 1.8 + 0.104 * i as f64).collect();
    let map = RegionMap::new(
        MapAxes::new(
            "demo: leading wheelset (w1), coexistence",
            "v [m/s]",
            "K_py [MN/m]",
            x,
            y,
        ),
        cells,
        classes,
    )
    .with_map_curve(MapCurve::hopf(ks.iter().map(|&k| (hopf(k), k)).collect()))
    .with_map_curve(MapCurve::fold(ks.iter().map(|&k| (fold(k), k)).collect()));
    let files = save_region_map(&map, &base)?;
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
