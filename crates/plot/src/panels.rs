//! Multi-panel figures: a grid of sub-figures in one picture, like a paper
//! figure with panels (a)–(d).

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::PlotError;
use crate::figure::chrome::scale_for;
use crate::figure::{draw_figure, Figure};
use crate::font::FONT_FAMILY;
use crate::save::{de, save_both, Area, Painter, Target};

struct Panels<'a> {
    figs: &'a [Figure],
    cols: usize,
    title: &'a str,
}

/// Panel letter for index `i`: a, b, …, z, aa, ab, …
fn panel_letter(i: usize) -> String {
    let mut n = i;
    let mut s = Vec::new();
    loop {
        s.push(b'a' + (n % 26) as u8);
        if n < 26 {
            break;
        }
        n = n / 26 - 1;
    }
    s.reverse();
    String::from_utf8(s).unwrap_or_default()
}

impl Painter for Panels<'_> {
    fn paint<DB: DrawingBackend>(&self, area: &Area<DB>, target: Target) -> Result<(), String> {
        let body = if self.title.is_empty() {
            area.clone()
        } else {
            let (w, h) = area.dim_in_pixel();
            let rows = self.figs.len().div_ceil(self.cols) as u32;
            let s = scale_for(w / self.cols as u32, h / rows.max(1));
            area.titled(self.title, (FONT_FAMILY, 30.0 * s))
                .map_err(de)?
        };
        let rows = self.figs.len().div_ceil(self.cols);
        let cells = body.split_evenly((rows, self.cols));
        for (i, (fig, cell)) in self.figs.iter().zip(cells.iter()).enumerate() {
            let letter = panel_letter(i);
            let title = if fig.title.is_empty() {
                format!("({letter})")
            } else {
                format!("({letter}) {}", fig.title)
            };
            draw_figure(cell, fig, &title, target)?;
        }
        Ok(())
    }
}

/// Draws `figs` in a grid with `cols` columns (rows as needed, filled row by
/// row) under an overall `title`, and writes `base.png` and `base.svg`.
///
/// Each panel's caption is prefixed with "(a)", "(b)", …. Every cell has the
/// size of the largest `width` × `height` among the figures, so the whole
/// picture is `cols·W` × `rows·H` pixels plus a title band (clamped to
/// 16 384 px per side). Errors with [`PlotError::Empty`] when `figs` is empty
/// and [`PlotError::Invalid`] when `cols == 0`.
pub fn save_panels(
    figs: &[Figure],
    cols: usize,
    title: &str,
    base: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    if figs.is_empty() {
        return Err(PlotError::Empty {
            what: "panel figure with no panels".into(),
        });
    }
    if cols == 0 {
        return Err(PlotError::Invalid {
            what: "panel layout".into(),
            reason: "cols must be at least 1".into(),
        });
    }
    let cols = cols.min(figs.len());
    let rows = figs.len().div_ceil(cols);
    let cw = figs.iter().map(|f| f.width.max(16)).max().unwrap_or(1000);
    let ch = figs.iter().map(|f| f.height.max(16)).max().unwrap_or(700);
    let band = if title.is_empty() {
        0
    } else {
        (50.0 * scale_for(cw, ch)) as u32
    };
    let w = (cw as u64 * cols as u64).min(16_384) as u32;
    let h = (ch as u64 * rows as u64 + band as u64).min(16_384) as u32;
    save_both(&Panels { figs, cols, title }, (w, h), base)
}

#[cfg(test)]
mod tests {
    use super::panel_letter;

    #[test]
    fn letters() {
        assert_eq!(panel_letter(0), "a");
        assert_eq!(panel_letter(3), "d");
        assert_eq!(panel_letter(25), "z");
        assert_eq!(panel_letter(26), "aa");
        assert_eq!(panel_letter(27), "ab");
    }
}
