//! The embedded font.
//!
//! DejaVu Sans is compiled into the crate and registered with plotters'
//! `ab_glyph` text support under the family name `"sans-serif"` the first
//! time anything is drawn, so no system font libraries (fontconfig,
//! freetype) are needed. The SVG output refers to the family `sans-serif`
//! and lets the viewer pick its own font.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use crate::error::PlotError;

/// The raw bytes of the embedded DejaVu Sans font.
pub static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The family name the font is registered under.
pub const FONT_FAMILY: &str = "sans-serif";

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the embedded font with plotters (once per process; later calls
/// return the first result).
pub fn ensure_font() -> Result<(), PlotError> {
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "embedded DejaVuSans.ttf could not be parsed".to_string())
        })
        .clone()
        .map_err(|reason| PlotError::Font { reason })
}

/// Text widths from the embedded font, as the painters measure them (for the layout tests).
#[cfg(test)]
pub(crate) fn measure() -> impl FnMut(&str, f64) -> i32 {
    use plotters::prelude::*;
    ensure_font().unwrap();
    |t: &str, font: f64| {
        let mut buf = vec![0u8; 3 * 4 * 4];
        let root = BitMapBackend::with_buffer(&mut buf, (4, 4)).into_drawing_area();
        root.estimate_text_size(t, &TextStyle::from((FONT_FAMILY, font)))
            .unwrap()
            .0 as i32
    }
}
