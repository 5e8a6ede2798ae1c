//! Region maps: a grid of cells, each labelled with a hunting class, drawn as
//! coloured rectangles (plain, striped for a coexistence set, hatched for
//! unresolved cells) with boundary polylines, labelled curves and a legend.
//!
//! # Layout
//!
//! A map is drawn at a fixed picture size ([`REGION_MAP_WIDTH`] ×
//! [`REGION_MAP_HEIGHT`] for [`save_region_map`]), whatever the number of
//! classes: the title spans the picture, the plot area is close to square
//! (its width between 0.75 and 1.15 times its height) and the legend takes
//! the rest on the right. Each legend entry shows its class's cell count
//! ("1-2-2 (57)", [`RegionMap::show_counts`]); when the entries do not fit
//! in one column at the largest font, the legend uses a smaller font and up
//! to three columns, and when they still do not fit, the rarest classes are
//! grouped into one hatched entry "other (k classes, m cells)" (their cells
//! keep their own colours). Legend text is never cut and entries never
//! overlap.
//!
//! # Colours
//!
//! [`ClassStyle::auto`] takes the project-wide palette of
//! [`crate::palette`]: one fixed colour per class label, never by order of
//! appearance. A coexistence set "A + B" is drawn in diagonal stripes of its
//! members' colours, in the cells and in its legend swatch.
//!
//! # Curves
//!
//! [`MapCurve`]s (traced bifurcation curves) are drawn over everything on a
//! white halo, so that they stay visible over any class colour; a dashed
//! curve shows its colour and the halo's white in turn. [`MapCurve::hopf`]
//! and [`MapCurve::fold`] give the two critical-speed curves their standard
//! look (black solid and black dashed).

//!
//! # Files
//!
//! One file a step: `map.rs` (the [`RegionMap`], its classes and curves), `grid.rs` (the cell
//! edges), `legend.rs` (the legend's layout), `fill.rs` (plain, striped and hatched fills),
//! `curves.rs` (curves on a halo, shared with the scalar maps) and `paint.rs` (painting the
//! map step by step, and `save_region_map`).

pub(crate) mod curves;
pub(crate) mod fill;
mod grid;
mod legend;
pub(crate) mod map;
mod paint;

pub use map::{ClassStyle, MapCurve, RegionMap, FOLD_LABEL, HOPF_LABEL};
pub use paint::{save_region_map, save_region_map_sized, REGION_MAP_HEIGHT, REGION_MAP_WIDTH};
