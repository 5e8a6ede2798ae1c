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
//! let map = RegionMap::new("Regions", "v [m/s]", "mu", vec![50.0, 60.0], vec![0.1],
//!                          vec![0, 1], classes);
//! save_region_map(&map, Path::new("out/regions"))?;
//! # Ok::<(), PlotError>(())
//! ```

pub mod figure;
pub mod font;
pub mod panels;
pub mod regions;

use std::path::{Path, PathBuf};

pub use figure::{save_figure, Annotation, Figure, Series, Style, DEFAULT_HEIGHT, DEFAULT_WIDTH};
pub use panels::save_panels;
pub use regions::{class_color, save_region_map, save_region_map_sized, ClassStyle, RegionMap};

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

/// Something that can paint itself onto any plotters backend.
pub(crate) trait Painter {
    fn paint<DB: plotters::prelude::DrawingBackend>(
        &self,
        area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
        target: Target,
    ) -> Result<(), String>;
}

/// Paints `p` into `base.png` and `base.svg` (creating parent directories)
/// and returns both paths.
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

    // PNG: rendered into memory by plotters, encoded and written on present().
    {
        let painted = {
            let root = BitMapBackend::new(&png, size).into_drawing_area();
            match p.paint(&root, Target::Png) {
                Ok(()) => Some(root.present().map_err(|e| PlotError::Write {
                    path: png.clone(),
                    reason: e.to_string(),
                })),
                Err(reason) => {
                    // Dropping the backend writes the partial image; it is
                    // removed below.
                    drop(root);
                    let _ = std::fs::remove_file(&png);
                    return Err(PlotError::Draw { path: png, reason });
                }
            }
        };
        if let Some(Err(e)) = painted {
            return Err(e);
        }
    }

    // SVG: rendered into a string and written here, for a clean error path.
    let mut doc = String::new();
    {
        let root = SVGBackend::with_string(&mut doc, size).into_drawing_area();
        p.paint(&root, Target::Svg)
            .map_err(|reason| PlotError::Draw {
                path: svg.clone(),
                reason,
            })?;
        root.present().map_err(|e| PlotError::Draw {
            path: svg.clone(),
            reason: e.to_string(),
        })?;
    }
    std::fs::write(&svg, doc.as_bytes()).map_err(|e| PlotError::Write {
        path: svg.clone(),
        reason: e.to_string(),
    })?;
    Ok(vec![png, svg])
}

/// Turns any displayable error into the `String` reason used by [`Painter`].
pub(crate) fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}
