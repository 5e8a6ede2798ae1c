//! Scalar maps: a grid of cells, each coloured by a continuous value through
//! a perceptually uniform colormap ([`Colormap::Viridis`],
//! [`Colormap::Cividis`]), with labelled contour lines, a colour bar and
//! overlays (marked cells, [`MapCurve`](crate::MapCurve)s, labelled boxes, outlines and
//! points). For maps such as "the instability speed over (K_px, K_py)" or
//! "the smallest disturbance amplitude that starts hunting over (v, K_py)".
//!
//! # Layout
//!
//! Like a [region map](crate::regions), a scalar map is drawn at a fixed
//! size ([`SCALAR_MAP_WIDTH`] × [`SCALAR_MAP_HEIGHT`] for
//! [`save_scalar_map`]): the title spans the picture, the plot area is close
//! to square (its width between 0.75 and 1.15 times its height), the colour
//! bar stands right of it (ticks at the contour levels, the unit caption
//! along it) and the legend takes the rest on the right. The legend lists
//! the boxes, outlines, points, the markers, the no-value swatch (only when
//! a cell has no value) and the curves; it uses a smaller font, shortens
//! texts ("…") and finally lists "… k more" rather than overlap the plot.
//!
//! # Cells
//!
//! The cell centres, `x` and `y` of the map's [`MapAxes`](crate::MapAxes), are strictly
//! ascending (not necessarily uniform); each cell spans halfway to its
//! neighbours (the outer cells extend by half their neighbour spacing). A cell without a value (`None`,
//! or a non-finite value) is drawn light gray and hatched. Values outside an
//! explicit colour range get the colour of the nearer end.
//!
//! # Contours
//!
//! [`contour_lines`] runs marching squares on the cell centres. The levels
//! are the multiples of the step strictly inside the colour range: an
//! explicit [`ScalarMap::contour_step`], or the "nice" step
//! (1, 2, 2.5, 5 × 10^k, see [`nice_step`]) giving 5 to 10 levels. Every
//! level is written on one of its lines at least (more on long lines, where
//! the labels do not collide).
//!
//! # Files
//!
//! One file a step: `colormap.rs` (the tables), `map.rs` (the [`ScalarMap`]), `levels.rs`
//! (nice steps, levels and labels), `contour.rs` (marching squares), `prepared.rs` (the
//! checks, and `save_scalar_map`), `layout.rs` (the picture's layout and legend), and the
//! painting: `paint.rs` calls `cells.rs`, `contour_paint.rs`, `overlays.rs`, `colorbar.rs` and
//! `legend.rs` in turn.

mod cells;
mod colorbar;
mod colormap;
mod contour;
mod contour_paint;
pub(crate) mod layout;
mod legend;
mod levels;
mod map;
mod overlays;
mod paint;
mod prepared;

pub use colormap::{colormap_rgb, Colormap};
pub use contour::contour_lines;
pub use levels::nice_step;
pub use map::{LabelledBox, Marker, ScalarMap, MARKER_LABEL, MAX_CONTOUR_LEVELS, NO_VALUE_LABEL};
pub use prepared::{save_scalar_map, save_scalar_map_sized, SCALAR_MAP_HEIGHT, SCALAR_MAP_WIDTH};
