//! End-to-end tests: every picture is written as PNG + SVG and checked.
//!
//! Files go to a unique folder under the system temp dir, removed at the end
//! of each test unless `HUNTMAP_PLOT_KEEP` is set (to look at them).

mod common;

use std::path::{Path, PathBuf};

use common::{check_outputs, decode_png, lab, TempDir};
use huntmap_plot::*;

/// The folders of these tests' pictures: `huntmap-plot-test-<pid>-<name>-<n>`.
const TEMP_PREFIX: &str = "huntmap-plot-test";

fn count_color(img: &(u32, u32, usize, Vec<u8>), c: (u8, u8, u8), tol: u8) -> usize {
    let (_, _, bpp, data) = img;
    data.chunks_exact(*bpp)
        .filter(|p| {
            p[0].abs_diff(c.0) <= tol && p[1].abs_diff(c.1) <= tol && p[2].abs_diff(c.2) <= tol
        })
        .count()
}

fn sine(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let x = i as f64 / n as f64 * 10.0;
            (x, x.sin())
        })
        .collect()
}

#[test]
fn figure_with_all_styles() {
    let dir = TempDir::new("styles");
    let base = dir.path("all_styles");
    let fig = Figure::new("Bifurcation diagram", "speed v [m/s]", "lateral y [mm]")
        .with_series(Series::line(sine(200)).with_label("stable branch"))
        .with_series(
            Series::dashed((0..50).map(|i| (i as f64 * 0.2, 0.5)).collect())
                .with_label("unstable branch"),
        )
        .with_series(Series::points(
            (0..2000)
                .map(|i| (i as f64 * 0.005, ((i * 7919) % 1000) as f64 / 1000.0 - 0.5))
                .collect(),
            2,
        ))
        .with_series(
            Series::markers(vec![(3.0, 0.0), (7.0, 0.5)], 7)
                .with_label("Hopf point")
                .with_color((200, 0, 0)),
        )
        .with_annotation(Annotation::new(3.0, 0.0, "v_lin"));
    let paths = save_figure(&fig, &base).unwrap();
    let svg = check_outputs(
        &paths,
        &base,
        (DEFAULT_WIDTH, DEFAULT_HEIGHT),
        &[
            "Bifurcation diagram",
            "speed v [m/s]",
            "lateral y [mm]",
            "stable branch",
            "Hopf point",
            "v_lin",
        ],
    );
    assert!(svg.contains("<polyline"), "line drawn as a polyline");
    // The marker colour appears in the PNG.
    let img = decode_png(&paths[0]);
    assert!(count_color(&img, (200, 0, 0), 30) > 20);
}

#[test]
fn custom_size_and_explicit_ranges() {
    let dir = TempDir::new("size");
    let base = dir.path("small");
    let fig = Figure::new("Zoom", "x", "y")
        .with_series(Series::line(sine(500)))
        .with_x_range(2.0, 4.0)
        .with_y_range(0.5, -0.5) // swapped on purpose
        .with_size(640, 480);
    let paths = save_figure(&fig, &base).unwrap();
    check_outputs(&paths, &base, (640, 480), &["Zoom"]);
    assert_eq!(fig.ranges(), ((2.0, 4.0), (-0.5, 0.5)));
}

#[test]
fn non_finite_points_are_skipped() {
    let dir = TempDir::new("nan");
    let base = dir.path("nan");
    let mut pts = sine(100);
    pts[10] = (f64::NAN, 0.0);
    pts[20] = (1.0, f64::INFINITY);
    pts[30] = (f64::NEG_INFINITY, f64::NAN);
    let fig = Figure::new("NaN test", "x", "y")
        .with_series(Series::line(pts.clone()).with_label("line"))
        .with_series(Series::dashed(pts.clone()))
        .with_series(Series::points(pts.clone(), 1))
        .with_series(Series::markers(pts, 4))
        .with_annotation(Annotation::new(f64::NAN, 1.0, "hidden"));
    let paths = save_figure(&fig, &base).unwrap();
    let svg = check_outputs(&paths, &base, (1000, 700), &["NaN test"]);
    assert!(!svg.contains("hidden"));
    assert!(!svg.contains("NaN") || svg.contains("NaN test"));
    let ((x0, x1), (y0, y1)) = fig.ranges();
    assert!(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite());
    assert!(x0 < 0.0 && x1 > 9.9, "x range {x0}..{x1}");
}

#[test]
fn empty_and_degenerate_figures_render() {
    let dir = TempDir::new("empty");
    // No series at all.
    let base = dir.path("empty");
    let fig = Figure::new("Empty", "x", "y");
    let paths = save_figure(&fig, &base).unwrap();
    check_outputs(&paths, &base, (1000, 700), &["Empty", "no data"]);
    assert_eq!(fig.ranges(), ((0.0, 1.0), (0.0, 1.0)));

    // Only non-finite points.
    let base = dir.path("all_nan");
    let fig = Figure::new("All NaN", "x", "y")
        .with_series(Series::points(vec![(f64::NAN, f64::NAN); 10], 1));
    let paths = save_figure(&fig, &base).unwrap();
    check_outputs(&paths, &base, (1000, 700), &["no data"]);

    // A single point and a constant series: degenerate ranges.
    let base = dir.path("single");
    let fig = Figure::new("Single", "x", "y")
        .with_series(Series::markers(vec![(2.0, 0.0)], 5))
        .with_series(Series::line(vec![(2.0, 0.0), (2.0, 0.0)]));
    let paths = save_figure(&fig, &base).unwrap();
    check_outputs(&paths, &base, (1000, 700), &["Single"]);
    let ((x0, x1), (y0, y1)) = fig.ranges();
    assert!(x0 < 2.0 && x1 > 2.0 && y0 < 0.0 && y1 > 0.0);

    // Huge values do not break the axes.
    let base = dir.path("huge");
    let fig = Figure::new("Huge", "x", "y").with_series(Series::line(vec![
        (-1e308, 1e308),
        (1e308, -1e308),
        (0.0, 0.0),
    ]));
    save_figure(&fig, &base).unwrap();
}

#[test]
fn output_path_rules() {
    let [p, s] = output_paths(Path::new("out/fig"));
    assert_eq!(p, PathBuf::from("out/fig.png"));
    assert_eq!(s, PathBuf::from("out/fig.svg"));
    let [p, s] = output_paths(Path::new("out/fig.PNG"));
    assert_eq!(p, PathBuf::from("out/fig.png"));
    assert_eq!(s, PathBuf::from("out/fig.svg"));
    let [p, _] = output_paths(Path::new("run.v2"));
    assert_eq!(p, PathBuf::from("run.v2.png"));
}

#[test]
fn creates_parent_dirs_and_reports_write_errors() {
    let dir = TempDir::new("dirs");
    let base = dir.path("a/b/c/fig");
    let fig = Figure::new("Nested", "x", "y").with_series(Series::line(sine(10)));
    let paths = save_figure(&fig, &base).unwrap();
    assert!(paths.iter().all(|p| p.exists()));

    // A regular file where a directory should be.
    std::fs::write(dir.path("blocker"), b"x").unwrap();
    let err = save_figure(&fig, &dir.path("blocker/fig")).unwrap_err();
    assert!(matches!(err, PlotError::Write { .. }), "{err:?}");
    assert!(err.to_string().contains("blocker"), "{err}");
}

#[test]
fn dense_point_cloud_is_bounded() {
    // 200k points, all distinct in data space, in debug mode: must stay fast
    // and the SVG must stay bounded.
    let dir = TempDir::new("dense");
    let base = dir.path("dense");
    let n = 200_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            (t, (t * 977.0).sin() * (1.0 - t))
        })
        .collect();
    let fig = Figure::new("Dense", "v", "y").with_series(Series::points(pts, 1));
    let t0 = std::time::Instant::now();
    let paths = save_figure(&fig, &base).unwrap();
    let dt = t0.elapsed();
    check_outputs(&paths, &base, (1000, 700), &["Dense"]);
    let svg_len = std::fs::metadata(&paths[1]).unwrap().len();
    assert!(svg_len < 15_000_000, "SVG is {svg_len} bytes");
    assert!(dt.as_secs_f64() < 20.0, "took {dt:?}");
}

#[test]
fn svg_is_thinned_beyond_cap() {
    // A checkerboard-like cloud that cannot be merged into runs.
    let dir = TempDir::new("thin");
    let base = dir.path("thin");
    let mut pts = Vec::new();
    for i in 0..1000 {
        for j in 0..600 {
            if (i + j) % 2 == 0 {
                pts.push((i as f64, j as f64));
            }
        }
    }
    let fig = Figure::new("Thin", "x", "y")
        .with_series(Series::points(pts, 1))
        .with_size(1400, 800);
    let paths = save_figure(&fig, &base).unwrap();
    let svg = check_outputs(&paths, &base, (1400, 800), &["Thin"]);
    let rects = svg.matches("<rect").count();
    assert!(rects <= SVG_MAX_POINT_ELEMENTS + 100, "{rects} rects");
    assert!(svg.contains("SVG thinned"));
}

#[test]
fn panels_grid() {
    let dir = TempDir::new("panels");
    let base = dir.path("panels");
    let figs: Vec<Figure> = (0..4)
        .map(|k| {
            Figure::new(format!("panel {k}"), format!("x{k}"), format!("y{k}"))
                .with_series(Series::line(sine(50 + k * 10)))
                .with_size(500, 350)
        })
        .collect();
    let paths = save_panels(&figs, 2, "Four panels", &base).unwrap();
    // 2 x 2 cells of 500 x 350 plus a title band.
    let (w, h, _, _) = decode_png(&paths[0]);
    assert!(w == 1000 && (710..=800).contains(&h), "{w} x {h}");
    let svg = check_outputs(&paths, &base, (w, h), &["Four panels"]);
    for t in [
        "(a) panel 0",
        "(b) panel 1",
        "(c) panel 2",
        "(d) panel 3",
        "x3",
        "y2",
    ] {
        assert!(svg.contains(t), "SVG lacks {t:?}");
    }

    // Three panels in two columns leave one cell empty; no title.
    let base = dir.path("three");
    let paths = save_panels(&figs[..3], 2, "", &base).unwrap();
    check_outputs(&paths, &base, (1000, 700), &["(c) panel 2"]);

    assert!(matches!(
        save_panels(&[], 2, "t", &base),
        Err(PlotError::Empty { .. })
    ));
    assert!(matches!(
        save_panels(&figs, 0, "t", &base),
        Err(PlotError::Invalid { .. })
    ));
}

fn three_class_map() -> RegionMap {
    let x: Vec<f64> = (0..30).map(|i| 40.0 + i as f64 * 2.0).collect();
    let y: Vec<f64> = (0..20).map(|j| 0.1 + j as f64 * 0.05).collect();
    let mut cells = Vec::new();
    for j in 0..y.len() {
        for i in 0..x.len() {
            cells.push(if i < 15 {
                0
            } else if j < 10 {
                1
            } else {
                2
            });
        }
    }
    let classes = vec![
        ClassStyle::auto("SHM and 1-0-0"),
        ClassStyle::auto("1-1-1"),
        ClassStyle::auto("chaotic"),
    ];
    RegionMap::new(
        MapAxes::new(
            "Hunting regions",
            "speed v [m/s]",
            "wheel-rail friction",
            x,
            y,
        ),
        cells,
        classes,
    )
    .with_boundary(vec![(60.0, 0.0), (60.0, 2.0)])
    .with_boundary(vec![
        (59.0, 0.575),
        (f64::NAN, 0.5),
        (200.0, 0.575),
        (100.0, 0.575),
    ])
}

#[test]
fn region_map_renders_class_colors() {
    let dir = TempDir::new("regions");
    let base = dir.path("regions");
    let map = three_class_map();
    let paths = save_region_map(&map, &base).unwrap();
    check_outputs(
        &paths,
        &base,
        (REGION_MAP_WIDTH, REGION_MAP_HEIGHT),
        &[
            "Hunting regions",
            "speed v [m/s]",
            "wheel-rail friction",
            "SHM and 1-0-0",
            "1-1-1",
            "chaotic",
        ],
    );
    let img = decode_png(&paths[0]);
    let total = (img.0 * img.1) as usize;
    let mut counts = Vec::new();
    for cls in &map.classes {
        let n = count_color(&img, cls.color, 2);
        counts.push(n);
        // Each class covers a sizeable part of the plot.
        assert!(n > total / 20, "{}: only {n} pixels", cls.label);
    }
    // Class 0 covers half of the grid, classes 1 and 2 a quarter each.
    assert!(counts[0] > counts[1] && counts[0] > counts[2], "{counts:?}");
}

#[test]
fn region_map_draws_labelled_curves_with_legend() {
    let dir = TempDir::new("regions-curves");
    let base = dir.path("curves");
    let red = (220, 20, 60);
    let plain = save_region_map(&three_class_map(), &dir.path("plain")).unwrap();
    let map = three_class_map().with_curve(
        "grazing w2",
        red,
        vec![
            (45.0, 0.2),
            (80.0, 0.9),
            (f64::NAN, 0.0),
            (90.0, 0.3),
            (200.0, 0.3),
        ],
    );
    let paths = save_region_map(&map, &base).unwrap();
    let svg = check_outputs(
        &paths,
        &base,
        (REGION_MAP_WIDTH, REGION_MAP_HEIGHT),
        &["grazing w2", "1-1-1"],
    );
    assert!(svg.contains("grazing w2"));
    let (with, without) = (
        count_color(&decode_png(&paths[0]), red, 2),
        count_color(&decode_png(&plain[0]), red, 2),
    );
    // The curve (two pieces, one clipped at the grid's edge) and its legend swatch: a few
    // hundred pixels of its colour, none without it.
    assert_eq!(without, 0);
    assert!(with > 300, "{with} curve pixels");
}

#[test]
fn region_map_unsorted_axes_blank_cells_and_errors() {
    let dir = TempDir::new("regions2");
    let base = dir.path("unsorted");
    // Descending x, a single y row, an unknown class index.
    let map = RegionMap::new(
        MapAxes::new("Unsorted", "x", "y", vec![3.0, 2.0, 1.0], vec![5.0]),
        vec![0, usize::MAX, 1],
        vec![
            ClassStyle::new("a", (10, 200, 10)),
            ClassStyle::new("b", (10, 10, 200)),
        ],
    );
    let paths = save_region_map_sized(&map, 600, 400, &base).unwrap();
    let img = decode_png(&paths[0]);
    assert_eq!((img.0, img.1), (600, 400));
    assert!(count_color(&img, (10, 200, 10), 0) > 1000);
    assert!(count_color(&img, (10, 10, 200), 0) > 1000);

    let mut bad = map.clone();
    bad.cells.pop();
    assert!(matches!(
        save_region_map(&bad, &base),
        Err(PlotError::Invalid { .. })
    ));
    let mut bad = map.clone();
    bad.axes.x = vec![1.0, 1.0, 2.0];
    assert!(matches!(
        save_region_map(&bad, &base),
        Err(PlotError::Invalid { .. })
    ));
    let mut bad = map.clone();
    bad.axes.x = vec![1.0, f64::NAN, 2.0];
    assert!(matches!(
        save_region_map(&bad, &base),
        Err(PlotError::Invalid { .. })
    ));
    let mut bad = map;
    bad.axes.x.clear();
    bad.cells.clear();
    assert!(matches!(
        save_region_map(&bad, &base),
        Err(PlotError::Empty { .. })
    ));
}

/// CIE76 colour difference.
fn delta_e(a: (u8, u8, u8), b: (u8, u8, u8)) -> f64 {
    let (p, q) = (lab(a), lab(b));
    ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2) + (p.2 - q.2).powi(2)).sqrt()
}

/// The ~40 most common labels of the project's maps: the crate's documented set.
const COMMON: [&str; 40] = palette::DOCUMENTED_LABELS;

#[test]
fn common_class_colors_are_pairwise_distinct() {
    let mut min = (f64::INFINITY, "", "");
    for (i, a) in COMMON.iter().enumerate() {
        assert_eq!(class_color(a), class_color(a), "deterministic");
        for b in &COMMON[i + 1..] {
            let d = delta_e(class_color(a), class_color(b));
            if d < min.0 {
                min = (d, a, b);
            }
        }
    }
    println!(
        "minimum CIE76 delta-E over {} labels: {:.1} ({} vs {})",
        COMMON.len(),
        min.0,
        min.1,
        min.2
    );
    assert!(
        min.0 > 10.0,
        "{} and {}: delta-E {:.1}",
        min.1,
        min.2,
        min.0
    );
    // The documented set holds distinct labels.
    let mut doc = COMMON.to_vec();
    doc.sort_unstable();
    doc.dedup();
    assert_eq!(doc.len(), COMMON.len());

    // Families: n = 2 lighter than period 1 on average, n >= 3 darker;
    // quasi-periodic and chaotic neutral (no chroma), chaotic the darker.
    let l = |s: &str| lab(class_color(s)).0;
    let chroma = |s: &str| {
        let (_, a, b) = lab(class_color(s));
        a.hypot(b)
    };
    let mean = |ls: &[&str]| ls.iter().map(|s| l(s)).sum::<f64>() / ls.len() as f64;
    let p1 = mean(&[
        "1-1-1", "1-2-2", "1-3-3", "1-4-4", "1-5-5", "1-1-2", "1-2-1",
    ]);
    let n2 = mean(&[
        "2-2-2", "2-2-4", "2-4-2", "2-0-4", "2-4-0", "2-4-4", "2-4-1",
    ]);
    let n3 = mean(&["3-3-3", "3-4-4", "3-6-6", "4-8-8", "5-10-10", "7-16-16"]);
    assert!(n2 > p1 && p1 > n3, "lightness {p1} {n2} {n3}");
    assert!(chroma("quasi-periodic") < 1.0 && chroma("chaotic") < 1.0);
    assert!(l("chaotic") < l("quasi-periodic") && l("quasi-periodic") < l("unresolved"));
    // An AS class: the same hue as its symmetric class, lighter.
    for c in ["1-1-1", "1-2-2", "1-3-3", "2-4-4"] {
        let (s, a) = (lab(class_color(c)), lab(class_color(&format!("{c} AS"))));
        assert!(a.0 > s.0 + 5.0, "{c} AS lighter");
        let hue = |p: (f64, f64, f64)| p.2.atan2(p.1);
        let dh = (hue(s) - hue(a)).abs();
        // (A tint towards white in sRGB turns the CIELAB hue a little.)
        assert!(dh.min(std::f64::consts::TAU - dh) < 0.4, "{c} AS hue");
    }
    // Case and whitespace do not matter; any k-0-0 is stationary.
    assert_eq!(class_color(" Chaotic "), class_color("chaotic"));
    assert_eq!(class_color("1-0-0"), class_color("SHM and 1-0-0"));
    assert_eq!(class_color("something else"), class_color("something else"));
}

/// The RGB of pixel (x, y).
fn pixel(img: &(u32, u32, usize, Vec<u8>), x: u32, y: u32) -> (u8, u8, u8) {
    let (w, _, bpp, data) = img;
    let k = (y * w + x) as usize * bpp;
    (data[k], data[k + 1], data[k + 2])
}

#[test]
fn same_label_same_colour_in_maps_with_different_class_sets() {
    let dir = TempDir::new("same-colour");
    // Two maps: "1-2-2" is the 2nd class of one and the 5th of the other.
    let a = RegionMap::new(
        MapAxes::new("a", "x", "y", vec![1.0, 2.0], vec![1.0]),
        vec![0, 1],
        vec![ClassStyle::auto("SHM and 1-0-0"), ClassStyle::auto("1-2-2")],
    );
    let b = RegionMap::new(
        MapAxes::new("b", "x", "y", vec![1.0, 2.0, 3.0, 4.0, 5.0], vec![1.0]),
        vec![0, 1, 2, 3, 4],
        ["chaotic", "2-4-4", "1-1-1 AS", "3-3-3", "1-2-2"]
            .iter()
            .map(|l| ClassStyle::auto(*l))
            .collect(),
    );
    assert_eq!(a.classes[1], b.classes[4]);
    let want = class_color("1-2-2");
    for (map, name) in [(a, "a"), (b, "b")] {
        let paths = save_region_map(&map, &dir.path(name)).unwrap();
        let img = decode_png(&paths[0]);
        assert!(count_color(&img, want, 0) > 5000, "map {name}");
    }
}

#[test]
fn coexistence_cells_are_striped_in_member_colours() {
    let dir = TempDir::new("coexist");
    let set = "SHM and 1-0-0 + 1-2-2";
    let classes = vec![
        ClassStyle::auto("1-1-1"),
        ClassStyle::auto(set),
        ClassStyle::auto("1-2-2 + 1-1-1 AS"),
    ];
    assert_eq!(
        classes[1].fill,
        ClassFill::Stripes(vec![class_color("SHM and 1-0-0"), class_color("1-2-2")])
    );
    // Three cells side by side; the set's cell in the middle.
    let map = RegionMap::new(
        MapAxes::new("coexistence", "v", "k", vec![1.0, 2.0, 3.0], vec![1.0]),
        vec![0, 1, 2],
        classes,
    );
    let paths = save_region_map(&map, &dir.path("c")).unwrap();
    let svg = std::fs::read_to_string(&paths[1]).unwrap();
    assert!(svg.contains(set) && svg.contains("<polygon"), "SVG stripes");
    let img = decode_png(&paths[0]);
    // Find the middle cell: the columns where the 1-1-1 cell ends and the
    // third cell begins, on the row through the picture's middle.
    let y = img.1 / 2;
    let blue = class_color("1-1-1");
    let xs: Vec<u32> = (0..img.0).filter(|&x| pixel(&img, x, y) == blue).collect();
    let left_end = *xs.iter().max().unwrap();
    let (shm, p122, as111) = (
        class_color("SHM and 1-0-0"),
        class_color("1-2-2"),
        class_color("1-1-1 AS"),
    );
    // Inside the middle cell (a band one cell wide right of the blue one).
    let width = xs.len() as u32;
    let mut seen = std::collections::HashMap::new();
    for yy in (y - 40)..(y + 40) {
        for x in (left_end + 10)..(left_end + width - 10) {
            *seen.entry(pixel(&img, x, yy)).or_insert(0usize) += 1;
        }
    }
    let n = |c| seen.get(&c).copied().unwrap_or(0);
    let total: usize = seen.values().sum();
    assert!(n(shm) > total / 4 && n(p122) > total / 4, "{seen:?}");
    assert!(
        n(shm) + n(p122) > total * 95 / 100,
        "only the members: {seen:?}"
    );
    // The third cell shows both of its members, and its colours are not
    // in the middle one.
    assert_eq!(n(as111), 0);
    assert!(count_color(&img, as111, 0) > 5000);
}

#[test]
fn legend_with_many_classes_fits_a_fixed_picture() {
    let dir = TempDir::new("many");
    // 64 classes of very different sizes, with long coexistence labels.
    let mut labels: Vec<String> = COMMON.iter().map(|s| s.to_string()).collect();
    for (a, b) in [
        ("SHM and 1-0-0", "1-2-2"),
        ("SHM and 1-0-0", "1-1-1 AS"),
        ("1-2-2", "1-1-1 AS"),
        ("SHM and 1-0-0", "1-3-3"),
    ] {
        labels.push(format!("{a} + {b}"));
    }
    for k in 0..20 {
        labels.push(format!("{}-{}-{}", 6 + k, 2 * k + 3, 2 * k + 5));
    }
    labels.sort_by_key(|l| class_order(l));
    let n = labels.len();
    let (nx, ny) = (60, 40);
    let mut cells = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            // Class k gets about n - k cells' share: the later the rarer.
            let t = ((i * 7 + j * 13) % (nx * ny / 8)) as f64 / (nx * ny / 8) as f64;
            cells.push(((t * t * n as f64) as usize).min(n - 1));
        }
    }
    let classes: Vec<ClassStyle> = labels.iter().map(ClassStyle::auto).collect();
    let x: Vec<f64> = (0..nx).map(|i| 50.0 + i as f64 * 2.0).collect();
    let y: Vec<f64> = (0..ny).map(|j| 1.0 + j as f64 * 0.3).collect();
    let curve: Vec<(f64, f64)> = (0..50)
        .map(|i| (60.0 + i as f64, 2.0 + i as f64 * 0.2))
        .collect();
    let map = RegionMap::new(
        MapAxes::new("many classes", "v [m/s]", "K_py [MN/m]", x, y),
        cells,
        classes,
    )
    .with_map_curve(MapCurve::hopf(curve.clone()))
    .with_map_curve(MapCurve::fold(
        curve.iter().map(|p| (p.0 + 10.0, p.1)).collect(),
    ));
    let counts = map.cell_counts();
    let present = counts.iter().filter(|&&c| c > 0).count();
    assert!(present > 40, "{present} classes present");
    let paths = save_region_map(&map, &dir.path("many")).unwrap();
    let svg = check_outputs(
        &paths,
        &dir.path("many"),
        (REGION_MAP_WIDTH, REGION_MAP_HEIGHT),
        &[HOPF_LABEL, FOLD_LABEL, "many classes"],
    );
    // The classes shown carry their counts (plotters writes each SVG text on
    // a line of its own); the rest are grouped.
    let lines: std::collections::HashSet<&str> = svg.lines().map(str::trim).collect();
    let mut shown = 0;
    for (k, l) in labels.iter().enumerate() {
        if counts[k] > 0 && lines.contains(format!("{} ({})", l, counts[k]).as_str()) {
            shown += 1;
        }
    }
    let other = lines.iter().any(|l| l.starts_with("other ("));
    assert!(shown >= 30, "{shown} classes in the legend");
    assert!(
        shown == present || other,
        "grouped classes get an 'other' entry"
    );
}

#[test]
fn hopf_and_fold_curves_stay_visible_over_dark_cells() {
    let dir = TempDir::new("halo");
    let x: Vec<f64> = (0..20).map(|i| 60.0 + 5.0 * i as f64).collect();
    let y: Vec<f64> = (0..10).map(|j| 2.0 + j as f64).collect();
    // Dark cells only: chaotic and diverged.
    let cells = (0..200).map(|k| usize::from(k % 20 >= 10)).collect();
    let classes = vec![ClassStyle::auto("chaotic"), ClassStyle::auto("diverged")];
    let plain = RegionMap::new(
        MapAxes::new("halo", "v [m/s]", "K_py [MN/m]", x, y),
        cells,
        classes,
    );
    let k: Vec<f64> = (0..=40).map(|i| 1.5 + i as f64 * 0.25).collect();
    let map = plain
        .clone()
        .with_map_curve(MapCurve::hopf(
            k.iter().map(|&k| (150.0 - 5.0 * k, k)).collect(),
        ))
        .with_map_curve(MapCurve::fold(
            k.iter().map(|&k| (120.0 - 4.0 * k, k)).collect(),
        ));
    let with = save_region_map(&map, &dir.path("with")).unwrap();
    let without = save_region_map(&plain, &dir.path("without")).unwrap();
    let svg = check_outputs(
        &with,
        &dir.path("with"),
        (REGION_MAP_WIDTH, REGION_MAP_HEIGHT),
        &["Hopf (v_L)", "fold (nonlinear critical speed)"],
    );
    assert!(svg.contains("stroke=\"#FFFFFF\""), "white halo in the SVG");
    let (a, b) = (decode_png(&with[0]), decode_png(&without[0]));
    // The halo (and the fold curve's gaps) add white over the dark cells,
    // the curves add black.
    let white = count_color(&a, (255, 255, 255), 0) - count_color(&b, (255, 255, 255), 0);
    let black = count_color(&a, (0, 0, 0), 10) - count_color(&b, (0, 0, 0), 10);
    assert!(white > 3000, "{white} halo pixels");
    assert!(black > 2000, "{black} curve pixels");
}
