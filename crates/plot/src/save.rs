//! Saving a picture: both backends (PNG and SVG) painted over white into temporary files, then
//! renamed into place.

use std::path::{Path, PathBuf};

use plotters::prelude::DrawingBackend;

use crate::error::PlotError;
use crate::font;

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
