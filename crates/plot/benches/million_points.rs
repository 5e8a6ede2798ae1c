//! A full-size bifurcation diagram: 10^6 points of the logistic map (2000 values of r, 500
//! iterates each after 200 transient ones: a realistic overlap structure), saved as PNG and
//! SVG with dots of 1 and of 2 pixels. Run with `cargo bench -p huntmap-plot`.

use criterion::{criterion_group, criterion_main, Criterion};
use huntmap_plot::{save_figure, Figure, Series};

/// `n` points `(r, x)` of the logistic map `x -> r x (1 - x)`, r from 2.8 to 4.
fn logistic_points(n: usize) -> Vec<(f64, f64)> {
    let mut pts = Vec::with_capacity(n);
    let steps = 2000;
    for k in 0..steps {
        let r = 2.8 + 1.2 * k as f64 / steps as f64;
        let mut x = 0.5;
        for _ in 0..200 {
            x = r * x * (1.0 - x);
        }
        for _ in 0..n / steps {
            x = r * x * (1.0 - x);
            pts.push((r, x));
        }
    }
    pts
}

fn million_points(c: &mut Criterion) {
    let pts = logistic_points(1_000_000);
    let dir = std::env::temp_dir().join(format!("huntmap-plot-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let base = dir.join("million");
    let mut group = c.benchmark_group("million_points");
    group.sample_size(10);
    for size in [1, 2] {
        let fig =
            Figure::new("Logistic map", "r", "x").with_series(Series::points(pts.clone(), size));
        group.bench_function(format!("size {size}"), |b| {
            b.iter(|| save_figure(&fig, &base).expect("the figure is saved"))
        });
        let paths = save_figure(&fig, &base).expect("the figure is saved");
        let svg = std::fs::metadata(&paths[1]).map_or(0, |m| m.len());
        eprintln!("1e6 points (size {size}): SVG {svg} bytes");
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, million_points);
criterion_main!(benches);
