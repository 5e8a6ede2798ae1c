//! End-to-end tests of scalar maps: both pictures are written and checked.
//!
//! Files go to a unique folder under the system temp dir, removed at the end
//! of each test unless `HUNTMAP_PLOT_KEEP` is set (to look at them).

mod common;

use std::path::Path;

use common::{check_outputs, decode_png, lab, TempDir};
use huntmap_plot::*;

/// The folders of these tests' pictures: `huntmap-plot-heatmap-<pid>-<name>-<n>`.
const TEMP_PREFIX: &str = "huntmap-plot-heatmap";

/// Width and height from a PNG's signature and IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert!(b.len() > 24, "{} is too short", path.display());
    assert_eq!(&b[..8], &[0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A]);
    assert_eq!(&b[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
    (be(16), be(20))
}

/// Decoded pixels as RGB triples.
fn pixels(path: &Path) -> Vec<(u8, u8, u8)> {
    let (_, _, bpp, buf) = decode_png(path);
    buf.chunks_exact(bpp).map(|p| (p[0], p[1], p[2])).collect()
}

/// The contents of the SVG's `<text>` elements, unescaped.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..t.find("</text>")?];
            Some(
                body.trim()
                    .replace("&apos;", "'")
                    .replace("&quot;", "\"")
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&amp;", "&"),
            )
        })
        .collect()
}

fn count(px: &[(u8, u8, u8)], c: (u8, u8, u8)) -> usize {
    px.iter().filter(|&&p| p == c).count()
}

fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

fn close(a: Rgb, b: Rgb, tol: u8) -> bool {
    a.0.abs_diff(b.0) <= tol && a.1.abs_diff(b.1) <= tol && a.2.abs_diff(b.2) <= tol
}

/// CIE L* (D65) of an sRGB colour.
fn lightness(c: Rgb) -> f64 {
    lab(c).0
}

#[test]
fn colormaps_match_matplotlib() {
    let cases = [
        (Colormap::Viridis, 0.0, (0x44, 0x01, 0x54)),
        (Colormap::Viridis, 1.0, (0xfd, 0xe7, 0x25)),
        (Colormap::Viridis, 0.5, (0x21, 0x91, 0x8c)),
        (Colormap::Cividis, 0.0, (0x00, 0x22, 0x4e)),
        (Colormap::Cividis, 1.0, (0xfe, 0xe8, 0x38)),
        // matplotlib's cividis(0.5), entry 128 of its table.
        (Colormap::Cividis, 0.5, (0x7d, 0x7c, 0x78)),
    ];
    for (map, t, want) in cases {
        let got = colormap_rgb(map, t);
        assert!(
            close(got, want, 2),
            "{map:?}({t}) = {} instead of {}",
            hex(got),
            hex(want)
        );
    }
    // Clamped outside [0, 1]; NaN is the low end.
    for map in [Colormap::Viridis, Colormap::Cividis] {
        assert_eq!(colormap_rgb(map, -3.0), colormap_rgb(map, 0.0));
        assert_eq!(colormap_rgb(map, 7.0), colormap_rgb(map, 1.0));
        assert_eq!(colormap_rgb(map, f64::NAN), colormap_rgb(map, 0.0));
    }
    // Exact table entries at t = k / 255.
    assert_eq!(
        colormap_rgb(Colormap::Viridis, 128.0 / 255.0),
        (33, 145, 140)
    );
}

#[test]
fn colormap_lightness_increases() {
    // The L* formula agrees with palette's Lab conversion on grays.
    for l in [10.0, 35.0, 50.0, 72.0, 95.0] {
        let g = huntmap_plot::palette::lab_to_rgb(l, 0.0, 0.0);
        assert!((lightness(g) - l).abs() < 0.5, "L*({g:?}) vs {l}");
    }
    for map in [Colormap::Viridis, Colormap::Cividis] {
        let l: Vec<f64> = (0..50)
            .map(|k| lightness(colormap_rgb(map, k as f64 / 49.0)))
            .collect();
        for (k, w) in l.windows(2).enumerate() {
            assert!(
                w[1] > w[0],
                "{map:?}: L* falls from {} to {} at sample {k}",
                w[0],
                w[1]
            );
        }
        // From dark to light, over most of the range.
        assert!(
            l[0] < 20.0 && l[49] > 88.0,
            "{map:?}: L* {} .. {}",
            l[0],
            l[49]
        );
    }
}

/// A 21 x 15 map of `v = 50 + 0.4 x + 0.3 y` on a non-uniform x grid, a
/// corner of cells without a value and every kind of overlay.
fn full_map() -> ScalarMap {
    let x: Vec<f64> = (0..21).map(|i| (i as f64).powf(1.2)).collect();
    let y: Vec<f64> = (0..15).map(|j| j as f64 * 2.0).collect();
    let mut values = Vec::new();
    for (j, &yj) in y.iter().enumerate() {
        for (i, &xi) in x.iter().enumerate() {
            values.push((i + j >= 3).then_some(50.0 + 0.4 * xi + 0.3 * yj));
        }
    }
    ScalarMap::new(
        MapAxes::new("Instability speed", "K_px [MN/m]", "K_py [MN/m]", x, y),
        values,
        "v_crit [m/s]",
    )
    .with_box("paper's matched box", (5.0, 12.0), (6.0, 14.0))
    .with_polygon(
        "within 1 m/s of the optimum",
        vec![(20.0, 20.0), (30.0, 22.0), (28.0, 27.0), (19.0, 26.0)],
    )
    .with_point("optimum", (24.0, 24.0))
    .with_marker(3.0, 20.0)
    .with_marker(10.0, 4.0)
    .with_marker_label("hunting starts at 0.5 mm")
    .with_map_curve(MapCurve::hopf(vec![(0.0, 10.0), (36.0, 18.0)]))
    .with_map_curve(MapCurve::fold(vec![(0.0, 14.0), (36.0, 22.0)]))
}

#[test]
fn scalar_map_writes_png_and_svg_of_the_fixed_size() {
    let dir = TempDir::new("full");
    let base = dir.path("vcrit");
    let map = full_map();
    let files = save_scalar_map(&map, &base).unwrap();
    let svg = check_outputs(&files, &base, (1200, 800), &[]);
    assert_eq!((SCALAR_MAP_WIDTH, SCALAR_MAP_HEIGHT), (1200, 800));
    assert!(svg.contains("width=\"1200\"") && svg.contains("height=\"800\""));
    // Title, caption and every legend entry are written.
    let texts = svg_texts(&svg);
    for text in [
        "Instability speed",
        "v_crit [m/s]",
        "paper's matched box",
        "within 1 m/s of the optimum",
        "optimum",
        "hunting starts at 0.5 mm",
        NO_VALUE_LABEL,
        HOPF_LABEL,
        FOLD_LABEL,
    ] {
        assert!(
            texts.iter().any(|t| t == text),
            "SVG lacks {text:?}: {texts:?}"
        );
    }
    // Each contour level (every 2.5 m/s) is written on the plot and at the
    // colour bar.
    let (levels, step) = map.contour_levels().unwrap();
    assert_eq!(step, 2.5);
    assert!((5..=10).contains(&levels.len()), "{levels:?}");
    for l in &levels {
        let text = format!("{l:.1}");
        let n = texts.iter().filter(|t| **t == text).count();
        assert!(n >= 2, "level {text} written {n} times: {texts:?}");
    }

    // The lowest and highest cells have the ends of viridis exactly; the
    // cells without a value are hatched gray.
    let px = pixels(&files[0]);
    let (lo, hi) = map.color_range().unwrap().unwrap();
    assert!(lo > 50.0 && hi > lo);
    let low_cell = count(&px, colormap_rgb(Colormap::Viridis, 0.0));
    let high_cell = count(&px, colormap_rgb(Colormap::Viridis, 1.0));
    assert!(low_cell > 100, "{low_cell} pixels of viridis(0)");
    assert!(high_cell > 300, "{high_cell} pixels of viridis(1)");
    assert!(
        count(&px, (236, 236, 236)) > 1000,
        "no light gray no-value cells"
    );
    assert!(
        count(&px, (160, 160, 160)) > 200,
        "no hatch in the no-value cells"
    );
}

#[test]
fn cividis_and_explicit_range_and_step() {
    let dir = TempDir::new("cividis");
    let x: Vec<f64> = (0..10).map(f64::from).collect();
    let y = x.clone();
    let values: Vec<Option<f64>> = (0..100).map(|k| Some(f64::from(k % 10))).collect();
    let map = ScalarMap::new(MapAxes::new("", "x", "y", x, y), values, "A_min [mm]")
        .with_colormap(Colormap::Cividis)
        .with_range(2.0, 6.0)
        .with_contour_step(1.0);
    assert_eq!(map.contour_levels().unwrap().0, vec![3.0, 4.0, 5.0]);
    let files = save_scalar_map(&map, &dir.path("amin")).unwrap();
    let px = pixels(&files[0]);
    // Values outside the range take the colour of its nearer end: the
    // columns 0..=2 and 6..=9 fill large areas.
    let low = count(&px, colormap_rgb(Colormap::Cividis, 0.0));
    let high = count(&px, colormap_rgb(Colormap::Cividis, 1.0));
    let ratio = low as f64 / high as f64;
    assert!(
        high > 100_000 && (0.7..0.8).contains(&ratio),
        "{low} low, {high} high pixels"
    );
    assert_eq!(count(&px, colormap_rgb(Colormap::Viridis, 0.0)), 0);
}

#[test]
fn constant_and_empty_maps_still_draw() {
    let dir = TempDir::new("degenerate");
    let x = vec![1.0, 2.0, 3.0];
    let y = vec![10.0, 20.0];
    let constant = ScalarMap::new(
        MapAxes::new("flat", "x", "y", x.clone(), y.clone()),
        vec![Some(57.3); 6],
        "v [m/s]",
    );
    let files = save_scalar_map(&constant, &dir.path("constant")).unwrap();
    assert_eq!(png_size(&files[0]), (1200, 800));
    let mid = colormap_rgb(Colormap::Viridis, 0.5);
    assert!(
        count(&pixels(&files[0]), mid) > 200_000,
        "one colour over the plot"
    );
    let texts = svg_texts(&std::fs::read_to_string(&files[1]).unwrap());
    let numbers: Vec<&String> = texts.iter().filter(|t| t.parse::<f64>().is_ok()).collect();
    // The colour bar shows the single value; no contour is labelled (the
    // other numbers are the axis ticks: 3 x labels at most, 2 y labels).
    assert_eq!(
        texts.iter().filter(|t| *t == "57.3").count(),
        1,
        "{texts:?}"
    );
    assert!(numbers.len() <= 16, "{numbers:?}");
    assert!(!texts.iter().any(|t| t == NO_VALUE_LABEL));

    let empty = ScalarMap::new(
        MapAxes::new("nothing", "x", "y", x.clone(), y.clone()),
        vec![None; 6],
        "v [m/s]",
    )
    .with_no_value_label("not computed");
    let files = save_scalar_map(&empty, &dir.path("empty")).unwrap();
    assert_eq!(png_size(&files[0]), (1200, 800));
    let texts = svg_texts(&std::fs::read_to_string(&files[1]).unwrap());
    assert!(texts.iter().any(|t| t == "not computed"), "{texts:?}");
    assert_eq!(count(&pixels(&files[0]), mid), 0);

    // One cell.
    let one = ScalarMap::new(
        MapAxes::new("", "", "", vec![0.0], vec![5.0]),
        vec![Some(-1.0)],
        "",
    );
    save_scalar_map(&one, &dir.path("one")).unwrap();
}

#[test]
fn scalar_map_refuses_bad_input_naming_the_field() {
    let dir = TempDir::new("bad");
    let ok = || {
        ScalarMap::new(
            MapAxes::new("", "", "", vec![0.0, 1.0, 2.0], vec![0.0, 1.0]),
            vec![Some(1.0); 6],
            "",
        )
    };
    let cases: Vec<(ScalarMap, &str)> = vec![
        (
            ScalarMap {
                values: vec![Some(1.0); 5],
                ..ok()
            },
            "values",
        ),
        (
            ScalarMap {
                axes: MapAxes {
                    x: vec![0.0, 2.0, 1.0],
                    ..ok().axes
                },
                ..ok()
            },
            "x",
        ),
        (
            ScalarMap {
                axes: MapAxes {
                    y: vec![0.0, f64::NAN],
                    ..ok().axes
                },
                ..ok()
            },
            "y",
        ),
        (
            ScalarMap {
                axes: MapAxes {
                    y: vec![1.0, 1.0],
                    ..ok().axes
                },
                ..ok()
            },
            "y",
        ),
        (ok().with_range(1.0, f64::INFINITY), "range"),
        (ok().with_contour_step(-0.5), "contour_step"),
    ];
    for (map, field) in cases {
        let base = dir.path(field);
        let err = save_scalar_map(&map, &base).unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(&err, PlotError::Invalid { what, .. } if what == &format!("scalar map {field}")),
            "{msg}"
        );
        assert!(!msg.contains('\n') && msg.contains(field), "{msg}");
        assert!(!base.with_extension("png").exists());
    }
    let err = save_scalar_map(&ok().with_contour_step(1.0), &dir.path("fine"));
    assert!(err.is_ok());
    let msg = save_scalar_map(
        &ScalarMap {
            values: vec![Some(1.0); 5],
            ..ok()
        },
        &dir.path("v"),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        msg,
        "invalid scalar map values: 5 values for a 3 x 2 grid (expected 6)"
    );
    let empty = ScalarMap {
        axes: MapAxes {
            x: Vec::new(),
            ..ok().axes
        },
        values: Vec::new(),
        ..ok()
    };
    assert!(matches!(
        save_scalar_map(&empty, &dir.path("e")),
        Err(PlotError::Empty { .. })
    ));
}
