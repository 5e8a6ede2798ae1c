//! Line and scatter figures: bifurcation diagrams, phase portraits, time
//! series.
//!
//! One file a step: `series.rs` (the [`Figure`], its series and annotations), `range.rs`
//! (axis ranges), `chrome.rs` (what every picture shares: colours, scale, title, axes,
//! ticks, frame), `clip.rs` (clipping polylines to the plot), `cloud.rs` (point clouds on
//! the pixel grid, the SVG's thinning), `legend.rs` (the series legend) and `draw.rs`
//! (drawing a figure step by step, and `save_figure`).

pub(crate) mod chrome;
pub(crate) mod clip;
pub(crate) mod cloud;
mod draw;
mod legend;
mod range;
mod series;

pub(crate) use draw::draw_figure;
pub use draw::save_figure;
pub use series::{Annotation, Figure, Series, Style, DEFAULT_HEIGHT, DEFAULT_WIDTH};
