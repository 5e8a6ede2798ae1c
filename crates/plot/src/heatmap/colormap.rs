//! The colormaps: matplotlib's viridis and cividis, tabulated in `colormaps/`.

use std::sync::OnceLock;

use crate::palette::Rgb;

/// A perceptually uniform colormap, tabulated from matplotlib (256 entries,
/// linearly interpolated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Dark purple (#440154) through teal to yellow (#fde725).
    #[default]
    Viridis,
    /// Dark blue (#00224e) through gray to yellow (#fee838); also readable
    /// with red–green colour blindness.
    Cividis,
}

impl Colormap {
    /// The map's 256 entries (r, g, b in 0..1), read once from its table in `colormaps/`:
    /// matplotlib's `_viridis_data` and `_cividis_data` (lib/matplotlib/_cm_listed.py), one
    /// entry a line.
    fn table(self) -> &'static [[f64; 3]; 256] {
        static VIRIDIS: OnceLock<[[f64; 3]; 256]> = OnceLock::new();
        static CIVIDIS: OnceLock<[[f64; 3]; 256]> = OnceLock::new();
        match self {
            Colormap::Viridis => {
                VIRIDIS.get_or_init(|| parse_table(include_str!("../colormaps/viridis.csv")))
            }
            Colormap::Cividis => {
                CIVIDIS.get_or_init(|| parse_table(include_str!("../colormaps/cividis.csv")))
            }
        }
    }
}

/// A colormap table of 256 lines "r,g,b" (the crate's own files, checked by its tests).
fn parse_table(csv: &str) -> [[f64; 3]; 256] {
    let mut table = [[f64::NAN; 3]; 256];
    let mut lines = csv.lines();
    for row in &mut table {
        let line = lines.next().expect("a colormap table has 256 lines");
        let mut values = line.split(',').map(|v| v.parse::<f64>());
        for v in row.iter_mut() {
            *v = values
                .next()
                .and_then(Result::ok)
                .expect("a colormap entry is three numbers");
        }
    }
    table
}

/// The colour of `t` (clamped to `[0, 1]`; `NaN` gives the low end) in `map`:
/// matplotlib's 256-entry table, linearly interpolated between entries
/// (`t = k / 255` is entry `k`).
pub fn colormap_rgb(map: Colormap, t: f64) -> Rgb {
    let table = map.table();
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let pos = t * 255.0;
    let i = (pos.floor() as usize).min(254);
    let f = pos - i as f64;
    let c = |k: usize| {
        let v = table[i][k] + f * (table[i + 1][k] - table[i][k]);
        (v * 255.0).round().clamp(0.0, 255.0) as u8
    };
    (c(0), c(1), c(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colormap_tables_are_complete() {
        for (map, csv) in [
            (Colormap::Viridis, include_str!("../colormaps/viridis.csv")),
            (Colormap::Cividis, include_str!("../colormaps/cividis.csv")),
        ] {
            assert_eq!(csv.lines().count(), 256, "{map:?}");
            assert!(csv.lines().all(|l| l.split(',').count() == 3), "{map:?}");
            let t = map.table();
            assert!(
                t.iter().flatten().all(|v| (0.0..=1.0).contains(v)),
                "{map:?}"
            );
        }
        assert_eq!(Colormap::Viridis.table()[0], [0.267004, 0.004874, 0.329415]);
        assert_eq!(
            Colormap::Cividis.table()[255],
            [0.995737, 0.909344, 0.217772]
        );
    }
}
