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

pub mod figure;
pub mod font;
pub mod heatmap;
pub mod palette;
pub mod panels;
pub mod regions;

use std::path::{Path, PathBuf};

use plotters::prelude::DrawingBackend;

pub use figure::{save_figure, Annotation, Figure, Series, Style, DEFAULT_HEIGHT, DEFAULT_WIDTH};
pub use heatmap::{
    colormap_rgb, contour_lines, nice_step, save_scalar_map, save_scalar_map_sized, Colormap,
    Marker, ScalarMap, MARKER_LABEL, MAX_CONTOUR_LEVELS, NO_VALUE_LABEL, SCALAR_MAP_HEIGHT,
    SCALAR_MAP_WIDTH,
};
pub use palette::{class_color, class_fill, class_members, class_order, ClassFill, Rgb};
pub use panels::save_panels;
pub use regions::{
    save_region_map, save_region_map_sized, ClassStyle, MapCurve, RegionMap, FOLD_LABEL,
    HOPF_LABEL, REGION_MAP_HEIGHT, REGION_MAP_WIDTH,
};

/// Upper bound on the number of SVG elements used to draw the
/// [`Style::Points`] series of one figure (or panel). Beyond it the SVG is
/// thinned (the PNG never is; [`Style::Markers`] are never thinned).
pub const SVG_MAX_POINT_ELEMENTS: usize = 100_000;

/// Everything that can go wrong while saving a picture.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A file (or its parent directory) could not be created or written.
    #[error("cannot write {}: {reason}", path.display())]
    Write { path: PathBuf, reason: String },
    /// Drawing into the backend for `path` failed (e.g. a font error).
    #[error("drawing {} failed: {reason}", path.display())]
    Draw { path: PathBuf, reason: String },
    /// There is nothing at all to draw (no panels, no region-map cells).
    #[error("nothing to plot: {what}")]
    Empty { what: String },
    /// The input is inconsistent (e.g. cell count does not match the grid).
    #[error("invalid {what}: {reason}")]
    Invalid { what: String, reason: String },
    /// The embedded font could not be registered.
    #[error("font error: {reason}")]
    Font { reason: String },
}

/// The frame of a map over a 2-D parameter grid, shared by [`RegionMap`] and
/// [`ScalarMap`]: the title, the axis labels and the cell centres `x` and `y`
/// (in the order each map accepts, see there).
#[derive(Debug, Clone, PartialEq)]
pub struct MapAxes {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl MapAxes {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Self {
        MapAxes {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
        }
    }

    /// The grid's size, `(x.len(), y.len())`.
    pub(crate) fn grid(&self) -> (usize, usize) {
        (self.x.len(), self.y.len())
    }
}

/// Refuses `n` entries (`noun`, e.g. "cells") of a `what` (e.g. "region map") over an `nx` x
/// `ny` grid, unless `n` is `nx * ny`.
pub(crate) fn check_grid_len(
    what: &str,
    noun: &str,
    n: usize,
    (nx, ny): (usize, usize),
) -> Result<(), PlotError> {
    let want = nx * ny;
    if n != want {
        return Err(PlotError::Invalid {
            what: format!("{what} {noun}"),
            reason: format!("{n} {noun} for a {nx} x {ny} grid (expected {want})"),
        });
    }
    Ok(())
}

/// The two files written for `base`: `[base.png, base.svg]`.
///
/// If `base` already ends in `.png` or `.svg` (any case) that extension is
/// replaced; any other extension is kept and the new one appended
/// (`run.v2` → `run.v2.png`).
pub fn output_paths(base: &Path) -> [PathBuf; 2] {
    let stem: PathBuf = match base.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("svg") => {
            base.with_extension("")
        }
        _ => base.to_path_buf(),
    };
    let with = |ext: &str| {
        let mut s = stem.clone().into_os_string();
        s.push(".");
        s.push(ext);
        PathBuf::from(s)
    };
    [with("png"), with("svg")]
}

/// Which backend a picture is being drawn into; some choices (thinning of
/// huge point clouds) differ between the two.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    Png,
    Svg,
}

/// A whole picture's drawing area on a plotters backend.
pub(crate) type Area<DB> = plotters::prelude::DrawingArea<DB, plotters::coord::Shift>;

/// Something that can paint itself onto any plotters backend, over the white background
/// [`save_both`] fills the picture with.
pub(crate) trait Painter {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, target: Target) -> Result<(), String>;
}

/// Fills `area` white and paints `p` over it.
fn paint_on_white<P: Painter, DB: DrawingBackend>(
    p: &P,
    area: &Area<DB>,
    target: Target,
) -> Result<(), String> {
    area.fill(&plotters::style::WHITE).map_err(de)?;
    p.paint(area, target)
}

/// Paints `p` into `base.png` and `base.svg` (creating parent directories)
/// and returns both paths.
///
/// Both pictures are written to temporary files in the target directory
/// first (`.NAME.PID-N.tmp.png` / `.svg`), flushed to disk, and only then
/// renamed into place: a failed drawing, a full disk or a kill leaves any
/// existing `base.png` / `base.svg` untouched (never a half-written picture in
/// their place), and on failure the temporaries are removed. The two renames
/// happen after both pictures have been written, so a failure writing either
/// one replaces neither.
pub(crate) fn save_both<P: Painter>(
    p: &P,
    size: (u32, u32),
    base: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    use plotters::prelude::*;

    font::ensure_font()?;
    let size = (size.0.clamp(16, 16_384), size.1.clamp(16, 16_384));
    let [png, svg] = output_paths(base);
    if let Some(parent) = png.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| PlotError::Write {
            path: parent.to_path_buf(),
            reason: e.to_string(),
        })?;
    }

    // PNG: rendered into memory by plotters, encoded and written to the
    // temporary file on present() (the temporary keeps the `.png` extension,
    // from which the encoder picks the format).
    let png_tmp = TempFile::new(&png, "png");
    {
        let root = BitMapBackend::new(png_tmp.path(), size).into_drawing_area();
        let painted = paint_on_white(p, &root, Target::Png)
            .map_err(|reason| PlotError::Draw {
                path: png.clone(),
                reason,
            })
            .and_then(|()| {
                root.present().map_err(|e| PlotError::Write {
                    path: png.clone(),
                    reason: e.to_string(),
                })
            });
        // Dropping the backend after a failed paint writes a partial image
        // into the temporary file, which `png_tmp` removes when it drops.
        drop(root);
        painted?;
    }
    png_tmp.sync(&png)?;

    // SVG: rendered into a string and written here, for a clean error path.
    let mut doc = String::new();
    {
        let root = SVGBackend::with_string(&mut doc, size).into_drawing_area();
        paint_on_white(p, &root, Target::Svg).map_err(|reason| PlotError::Draw {
            path: svg.clone(),
            reason,
        })?;
        root.present().map_err(|e| PlotError::Draw {
            path: svg.clone(),
            reason: e.to_string(),
        })?;
    }
    let svg_tmp = TempFile::new(&svg, "svg");
    svg_tmp.write(doc.as_bytes(), &svg)?;

    png_tmp.commit(&png)?;
    svg_tmp.commit(&svg)?;
    Ok(vec![png, svg])
}

/// A temporary file next to a picture's final path, removed on drop unless it
/// has been renamed into place by [`TempFile::commit`].
struct TempFile {
    path: PathBuf,
    committed: bool,
}

impl TempFile {
    /// `.NAME.PID-N.tmp.EXT` in the directory of `target` (unique within the
    /// process, so concurrent saves of the same picture do not collide).
    fn new(target: &Path, ext: &str) -> Self {
        use std::sync::atomic::{AtomicU64, Ordering};
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let name = target
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let file = format!(".{name}.{}-{n}.tmp.{ext}", std::process::id());
        let path = match target.parent().filter(|p| !p.as_os_str().is_empty()) {
            Some(dir) => dir.join(file),
            None => PathBuf::from(file),
        };
        TempFile {
            path,
            committed: false,
        }
    }

    fn path(&self) -> &Path {
        &self.path
    }

    fn error(&self, target: &Path, e: std::io::Error) -> PlotError {
        PlotError::Write {
            path: target.to_path_buf(),
            reason: format!("{e} (temporary {})", self.path.display()),
        }
    }

    /// Writes `bytes` into the temporary file and flushes it to disk.
    fn write(&self, bytes: &[u8], target: &Path) -> Result<(), PlotError> {
        use std::io::Write;
        let mut f = std::fs::File::create(&self.path).map_err(|e| self.error(target, e))?;
        f.write_all(bytes)
            .and_then(|_| f.sync_all())
            .map_err(|e| self.error(target, e))
    }

    /// Flushes a temporary file written by someone else to disk.
    fn sync(&self, target: &Path) -> Result<(), PlotError> {
        std::fs::File::open(&self.path)
            .and_then(|f| f.sync_all())
            .map_err(|e| self.error(target, e))
    }

    /// Renames the temporary file onto `target`.
    fn commit(mut self, target: &Path) -> Result<(), PlotError> {
        std::fs::rename(&self.path, target).map_err(|e| self.error(target, e))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Turns any displayable error into the `String` reason used by [`Painter`].
pub(crate) fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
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
