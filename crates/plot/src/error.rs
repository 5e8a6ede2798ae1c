//! The crate's one error type.

use std::path::PathBuf;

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
