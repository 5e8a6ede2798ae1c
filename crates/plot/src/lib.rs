//! `huntmap-plot`: pure drawing for huntmap — bifurcation diagrams, phase
//! portraits, multi-panel figures and hunting-class region maps.
//!
//! The crate does no numerics: callers hand over finished data and every
//! `save_*` function writes **both** a PNG and an SVG next to each other
//! (`base.png` and `base.svg`, see [`output_paths`]).
//!
//! Text is rendered with the DejaVu Sans font embedded in the crate
//! (registered once with plotters' `ab_glyph` support, see [`font`]), so no
//! system font libraries are needed.
//!
//! # Robustness
//!
//! * Non-finite points (`NaN`, `±inf`) are skipped silently; a line series is
//!   broken into separate pieces at such points.
//! * Data outside an explicit axis range is clipped (lines are clipped
//!   geometrically, points and markers are dropped).
//! * A [`Figure`] with no finite data still renders its axes (range `0..1`
//!   unless given) with a "no data" note in the middle; it is *not* an error.
//!   [`save_panels`] with no figures, and a [`RegionMap`] with no cells, return
//!   [`PlotError::Empty`].
//! * Nothing here panics on user data; failures are reported as
//!   [`PlotError`].
//! * Every picture is written to a temporary file in its target directory,
//!   flushed and renamed into place, so a failure (a full disk, a kill, a
//!   drawing error) never leaves a half-written picture in place of a good
//!   one; the temporaries are removed on failure.
//!
//! # Large point clouds
//!
//! [`Style::Points`] series (bifurcation diagrams with up to ~10^6 points) are
//! rasterised onto the plot's pixel grid first: duplicate pixels are dropped,
//! so the cost of drawing is bounded by the plot area, not the number of
//! points. In the SVG, horizontally adjacent pixels of a series are merged
//! into one `<rect>`; if a figure still needs more than
//! [`SVG_MAX_POINT_ELEMENTS`] such rectangles, the SVG (only) is thinned
//! deterministically by keeping every k-th rectangle and a small
//! "SVG thinned" note is written in the plot corner. The PNG is never thinned.
//!
//! # Region maps
//!
//! Both kinds of map below are drawn over a 2-D parameter grid framed by a
//! [`MapAxes`]: the title, the axis labels and the cell centres.
//!
//! [`save_region_map`] draws a [`RegionMap`] at a fixed size
//! ([`REGION_MAP_WIDTH`] × [`REGION_MAP_HEIGHT`]) with a close-to-square plot
//! area and a legend that adapts (cell counts, columns, a smaller font, the
//! rarest classes grouped) instead of the picture growing, see [`regions`].
//! [`ClassStyle::auto`] colours every class by the project-wide palette of
//! [`palette`] (one fixed colour per label on every map; a coexistence set
//! "A + B" in stripes of its members' colours); [`class_order`] is the legend
//! order. [`MapCurve::hopf`] and [`MapCurve::fold`] draw the critical-speed
//! curves on a white halo.
//!
//! # Scalar maps
//!
//! [`save_scalar_map`] draws a [`ScalarMap`] (a continuous value per cell,
//! e.g. the instability speed over two stiffnesses) at the same fixed size
//! ([`SCALAR_MAP_WIDTH`] × [`SCALAR_MAP_HEIGHT`]): cells coloured by
//! [`Colormap::Viridis`] or [`Colormap::Cividis`] ([`colormap_rgb`]), cells
//! without a value hatched gray, labelled contour lines ([`contour_lines`],
//! steps by [`nice_step`]), a colour bar and a legend for the overlays
//! (boxes, outlines, points, markers, [`MapCurve`]s), see [`heatmap`].
//!
//! # Example
//!
//! ```no_run
//! use huntmap_plot::*;
//! use std::path::Path;
//!
//! let fig = Figure::new("Bifurcation diagram", "v [m/s]", "y [mm]")
//!     .with_series(Series::points(vec![(60.0, 1.2), (61.0, 1.3)], 1).with_label("limit cycle"))
//!     .with_series(Series::markers(vec![(58.0, 0.0)], 6).with_label("Hopf"))
//!     .with_annotation(Annotation::new(58.0, 0.0, "v_lin"));
//! let files = save_figure(&fig, Path::new("out/bifurcation"))?; // out/bifurcation.{png,svg}
//!
//! let classes = vec![ClassStyle::auto("SHM and 1-0-0"), ClassStyle::auto("1-1-1")];
//! let axes = MapAxes::new("Regions", "v [m/s]", "mu", vec![50.0, 60.0], vec![0.1]);
//! let map = RegionMap::new(axes, vec![0, 1], classes);
//! save_region_map(&map, Path::new("out/regions"))?;
//! # Ok::<(), PlotError>(())
//! ```

mod error;
pub mod figure;
pub mod font;
pub mod heatmap;
mod map_axes;
pub mod palette;
pub mod panels;
pub mod regions;
mod save;

pub use error::PlotError;
pub use figure::cloud::SVG_MAX_POINT_ELEMENTS;
pub use figure::{save_figure, Annotation, Figure, Series, Style, DEFAULT_HEIGHT, DEFAULT_WIDTH};
pub use heatmap::{
    colormap_rgb, contour_lines, nice_step, save_scalar_map, save_scalar_map_sized, Colormap,
    Marker, ScalarMap, MARKER_LABEL, MAX_CONTOUR_LEVELS, NO_VALUE_LABEL, SCALAR_MAP_HEIGHT,
    SCALAR_MAP_WIDTH,
};
pub use map_axes::MapAxes;
pub use palette::{class_color, class_fill, class_members, class_order, ClassFill, Rgb};
pub use panels::save_panels;
pub use regions::{
    save_region_map, save_region_map_sized, ClassStyle, MapCurve, RegionMap, FOLD_LABEL,
    HOPF_LABEL, REGION_MAP_HEIGHT, REGION_MAP_WIDTH,
};
pub use save::output_paths;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::save::{de, save_both, Painter, Target};
    use std::path::{Path, PathBuf};

    /// A fresh directory under the system temp dir, removed on drop.
    struct Dir(PathBuf);
    impl Dir {
        fn new(name: &str) -> Dir {
            let d = std::env::temp_dir()
                .join(format!("huntmap-plot-unit-{}-{name}", std::process::id()));
            let _ = std::fs::remove_dir_all(&d);
            std::fs::create_dir_all(&d).unwrap();
            Dir(d)
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = set_mode(&self.0, 0o755);
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn set_mode(p: &Path, mode: u32) -> std::io::Result<()> {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode))
    }

    /// A figure whose PNG and SVG are each far bigger than a few KiB.
    fn big_figure() -> Figure {
        let pts: Vec<(f64, f64)> = (0..4000)
            .map(|i| {
                let x = i as f64 * 0.01;
                (x, (x * 7.3).sin() * x.cos())
            })
            .collect();
        Figure::new("big", "x", "y")
            .with_series(Series::points(pts.clone(), 2).with_label("cloud"))
            .with_series(Series::line(pts).with_label("line"))
    }

    fn small_figure() -> Figure {
        Figure::new("good", "x", "y").with_series(Series::line(vec![(0.0, 0.0), (1.0, 1.0)]))
    }

    /// Writes the good pictures at `dir/pic` and returns their contents.
    fn good_pictures(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
        let files = save_figure(&small_figure(), &dir.join("pic")).unwrap();
        files
            .into_iter()
            .map(|f| {
                let bytes = std::fs::read(&f).unwrap();
                (f, bytes)
            })
            .collect()
    }

    fn assert_untouched(dir: &Path, good: &[(PathBuf, Vec<u8>)]) {
        for (f, bytes) in good {
            let now = std::fs::read(f).unwrap();
            assert!(
                now == *bytes,
                "{} was changed by a failed save",
                f.display()
            );
        }
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["pic.png", "pic.svg"], "temporary files left behind");
    }

    struct Failing;
    impl Painter for Failing {
        fn paint<DB: plotters::prelude::DrawingBackend>(
            &self,
            area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
            _target: Target,
        ) -> Result<(), String> {
            area.fill(&plotters::style::RED).map_err(de)?;
            Err("deliberate failure".into())
        }
    }

    #[test]
    fn failed_drawing_keeps_existing_pictures() {
        let dir = Dir::new("draw");
        let good = good_pictures(&dir.0);
        let err = save_both(&Failing, (200, 100), &dir.0.join("pic")).unwrap_err();
        assert!(matches!(err, PlotError::Draw { .. }), "{err}");
        assert_untouched(&dir.0, &good);
    }

    const CHILD_ENV: &str = "HUNTMAP_PLOT_FAIL_DIR";

    /// The child side of [`failed_write_keeps_existing_pictures`]: run in a
    /// process whose file size limit is a few KiB, it tries to overwrite the
    /// good pictures with big ones and must get an error. Without the
    /// environment variable it does nothing.
    #[test]
    fn failed_write_child() {
        let Some(dir) = std::env::var_os(CHILD_ENV) else {
            return;
        };
        let r = save_figure(&big_figure(), &Path::new(&dir).join("pic"));
        match r {
            Err(e) => println!("CHILD-GOT-ERROR: {e}"),
            Ok(_) => panic!("the save succeeded despite the file size limit"),
        }
    }

    /// A write that fails on the file system (a read-only directory, or, where
    /// we are privileged and permissions do not stop us, a file size limit
    /// that makes writes fail with EFBIG like a full disk) leaves the existing
    /// good pictures byte for byte as they were, and no temporary file.
    #[test]
    fn failed_write_keeps_existing_pictures() {
        if std::env::var_os(CHILD_ENV).is_some() {
            return;
        }
        let dir = Dir::new("write");
        let good = good_pictures(&dir.0);

        // 1. A read-only directory (only stops an unprivileged user).
        set_mode(&dir.0, 0o555).unwrap();
        let probe = dir.0.join(".probe");
        let privileged = std::fs::write(&probe, b"x").is_ok();
        let _ = std::fs::remove_file(&probe);
        if !privileged {
            let r = save_figure(&big_figure(), &dir.0.join("pic"));
            set_mode(&dir.0, 0o755).unwrap();
            assert!(
                matches!(r, Err(PlotError::Write { .. })),
                "save into a read-only directory: {r:?}"
            );
            assert_untouched(&dir.0, &good);
        }
        set_mode(&dir.0, 0o755).unwrap();

        // 2. A file size limit (ulimit -f) in a child process, with SIGXFSZ
        //    ignored so that the write fails with EFBIG instead of killing it.
        let exe = std::env::current_exe().unwrap();
        let out = std::process::Command::new("sh")
            .arg("-c")
            .arg(r#"trap '' XFSZ && ulimit -f 4 || exit 99; exec "$@""#)
            .arg("sh")
            .arg(&exe)
            .args(["tests::failed_write_child", "--exact", "--nocapture"])
            .env(CHILD_ENV, &dir.0)
            .output();
        let out = match out {
            Ok(o) => o,
            Err(e) => {
                println!("SKIPPED the file-size-limit case: cannot run sh: {e}");
                return;
            }
        };
        if out.status.code() == Some(99) {
            println!("SKIPPED the file-size-limit case: ulimit -f is not available");
            return;
        }
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains("CHILD-GOT-ERROR"),
            "child: {:?}\n{stdout}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        assert_untouched(&dir.0, &good);
    }
}
