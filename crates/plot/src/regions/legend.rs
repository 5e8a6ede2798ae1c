//! The layout of a region map's legend: the largest font and fewest columns at which the
//! classes fit, the rarest grouped into "other" when they do not, the curves below.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EntryKind {
    /// A class (index into `RegionMap::classes`).
    Class(usize),
    /// The rarest classes, grouped.
    Other,
    /// A curve (index into `RegionMap::curves`).
    Curve(usize),
}

/// One placed legend entry: its swatch at `(x, y)` (size `Legend::swatch`),
/// its text right of it; `w` is the whole entry's width.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub kind: EntryKind,
    pub text: String,
    pub x: i32,
    pub y: i32,
    pub w: i32,
}

/// A legend laid out in a box (origin top left).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Legend {
    /// Font size in pixels.
    pub font: f64,
    /// Swatch side (class entries) and height (curve entries: twice as wide).
    pub swatch: i32,
    /// Space between a swatch and its text.
    pub gap: i32,
    /// Height of one row.
    pub row: i32,
    pub cols: usize,
    pub entries: Vec<Entry>,
    /// Width and height used.
    pub width: i32,
    pub height: i32,
    /// Classes grouped into the "other" entry.
    pub grouped: Vec<usize>,
}

/// Lays out the legend of `classes` (class index, label, count) and `curves`
/// (labels) in at most `max_h` pixels of height: preferably within
/// `square_w` pixels of width (what a square plot leaves), else within
/// `max_w`. Within a width, the largest font (from 15·s px down to 11·s px)
/// and then the fewest columns (up to 3) at which all classes fit are taken;
/// failing that at `max_w`, the layout that shows most classes, with the
/// rarest grouped into "other (k classes, m cells)". Classes fill the columns
/// top to bottom; curves follow in full-width rows. `measure(text, font_px)`
/// is a text's width. Fonts below 11·s px are used only when even one column
/// does not fit `max_w`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn layout_legend(
    classes: &[(usize, String, usize)],
    show_counts: bool,
    curves: &[String],
    square_w: i32,
    max_w: i32,
    max_h: i32,
    s: f64,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Legend {
    if square_w < max_w {
        let l = layout_within(classes, show_counts, curves, square_w, max_h, s, measure);
        if l.grouped.is_empty() && l.width <= square_w && l.font >= 11.0 * s - 1e-9 {
            return l;
        }
    }
    layout_within(classes, show_counts, curves, max_w, max_h, s, measure)
}

/// [`layout_legend`] within one width.
fn layout_within(
    classes: &[(usize, String, usize)],
    show_counts: bool,
    curves: &[String],
    max_w: i32,
    max_h: i32,
    s: f64,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Legend {
    let text_of = |label: &str, n: usize| {
        if show_counts {
            format!("{label} ({n})")
        } else {
            label.to_string()
        }
    };
    let texts: Vec<String> = classes.iter().map(|(_, l, n)| text_of(l, *n)).collect();
    let mut fonts: Vec<f64> = [15.0, 14.0, 13.0, 12.0, 11.0]
        .iter()
        .map(|f| (f * s).max(7.0))
        .collect();
    for f in [10.0, 9.0, 8.0, 7.0, 6.0] {
        if f < fonts[fonts.len() - 1] {
            fonts.push(f);
        }
    }
    let readable = 5;
    let n = classes.len();
    // (font index, cols, capacity) of the best grouped layout so far.
    let mut best: Option<(usize, usize, usize)> = None;
    for (fi, &font) in fonts.iter().enumerate() {
        let m = Metrics::new(font);
        let widest = texts.iter().map(|t| measure(t, font)).max().unwrap_or(0);
        let curve_w = curves
            .iter()
            .map(|t| 2 * m.swatch + m.gap + measure(t, font))
            .max()
            .unwrap_or(0);
        let curve_h = if curves.is_empty() {
            0
        } else {
            m.row * curves.len() as i32 + if n > 0 { m.row / 2 } else { 0 }
        };
        let rows = ((max_h - curve_h) / m.row).max(0) as usize;
        if curve_w > max_w || (rows == 0 && n > 0) {
            continue;
        }
        let other_w = measure(&other_text(n, usize::MAX / 2), font);
        for cols in 1..=3usize {
            let col_w = m.swatch + m.gap + widest;
            let width = cols as i32 * col_w + (cols as i32 - 1) * m.pad;
            if width.max(curve_w) > max_w {
                break;
            }
            if n.div_ceil(cols) <= rows {
                return place(classes, &texts, curves, &fonts, fi, cols, n, measure);
            }
            let grouped_w =
                cols as i32 * (m.swatch + m.gap + widest.max(other_w)) + (cols as i32 - 1) * m.pad;
            let cap = cols * rows;
            if grouped_w.max(curve_w) <= max_w
                && cap >= 2
                && (fi < readable || best.is_none())
                && best.is_none_or(|(_, _, c)| cap > c)
            {
                best = Some((fi, cols, cap));
            }
        }
        if fi + 1 >= readable && best.is_some() {
            break;
        }
    }
    let (fi, cols, keep) = match best {
        Some((fi, cols, cap)) => (fi, cols, cap - 1),
        None => {
            // Nothing fits the width: the smallest font, one column.
            let fi = fonts.len() - 1;
            let m = Metrics::new(fonts[fi]);
            let curve_h = m.row * (curves.len() as i32 + 1);
            let rows = ((max_h - curve_h) / m.row).max(2) as usize;
            (fi, 1, if n <= rows { n } else { rows - 1 })
        }
    };
    place(classes, &texts, curves, &fonts, fi, cols, keep, measure)
}

fn other_text(k: usize, cells: usize) -> String {
    format!("other ({k} classes, {cells} cells)")
}

/// Sizes derived from a font size.
struct Metrics {
    swatch: i32,
    gap: i32,
    row: i32,
    pad: i32,
}

impl Metrics {
    fn new(font: f64) -> Metrics {
        let swatch = (font * 1.1).round() as i32;
        Metrics {
            swatch,
            gap: (font * 0.5).round() as i32,
            row: ((font * 1.5).round() as i32).max(swatch + 3),
            pad: (font * 1.0).round() as i32,
        }
    }
}

/// Places the `keep` most common classes (all when `keep >= classes.len()`)
/// and an "other" entry for the rest, in `cols` columns, then the curves.
#[allow(clippy::too_many_arguments)]
fn place(
    classes: &[(usize, String, usize)],
    texts: &[String],
    curves: &[String],
    fonts: &[f64],
    fi: usize,
    cols: usize,
    keep: usize,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Legend {
    let font = fonts[fi];
    let m = Metrics::new(font);
    let mut shown: Vec<usize> = (0..classes.len()).collect();
    let mut grouped = Vec::new();
    if keep < classes.len() {
        // Most cells first; the earlier class first among equal counts.
        let mut by_count = shown.clone();
        by_count.sort_by(|&a, &b| classes[b].2.cmp(&classes[a].2).then(a.cmp(&b)));
        grouped = by_count.split_off(keep);
        grouped.sort_unstable();
        shown = by_count;
        shown.sort_unstable();
    }
    let mut items: Vec<(EntryKind, String)> = shown
        .iter()
        .map(|&i| (EntryKind::Class(classes[i].0), texts[i].clone()))
        .collect();
    if !grouped.is_empty() {
        let cells = grouped.iter().map(|&i| classes[i].2).sum();
        items.push((EntryKind::Other, other_text(grouped.len(), cells)));
    }
    let widths: Vec<i32> = items
        .iter()
        .map(|(_, t)| m.swatch + m.gap + measure(t, font))
        .collect();
    let col_w = widths.iter().copied().max().unwrap_or(0);
    let rows = items.len().div_ceil(cols.max(1)).max(1);
    let mut entries = Vec::new();
    let mut width = 0;
    for (i, ((kind, text), w)) in items.into_iter().zip(widths).enumerate() {
        let (c, r) = ((i / rows) as i32, (i % rows) as i32);
        let x = c * (col_w + m.pad);
        width = width.max(x + w);
        entries.push(Entry {
            kind,
            text,
            x,
            y: r * m.row,
            w,
        });
    }
    let mut height = if entries.is_empty() {
        0
    } else {
        rows as i32 * m.row
    };
    if !curves.is_empty() && height > 0 {
        height += m.row / 2;
    }
    for (k, t) in curves.iter().enumerate() {
        let w = 2 * m.swatch + m.gap + measure(t, font);
        width = width.max(w);
        entries.push(Entry {
            kind: EntryKind::Curve(k),
            text: t.clone(),
            x: 0,
            y: height,
            w,
        });
        height += m.row;
    }
    Legend {
        font,
        swatch: m.swatch,
        gap: m.gap,
        row: m.row,
        cols,
        entries,
        width,
        height,
        grouped: grouped.iter().map(|&i| classes[i].0).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::font::measure;
    use crate::regions::map::{FOLD_LABEL, HOPF_LABEL};

    fn classes(n: usize) -> Vec<(usize, String, usize)> {
        (0..n)
            .map(|k| {
                let label = if k % 7 == 3 {
                    format!("SHM and 1-0-0 + {}-{}-{} AS", k + 1, 2 * k, 2 * k)
                } else {
                    format!("{}-{}-{}", k / 5 + 1, k, k + 1)
                };
                // A few big classes, many rare ones.
                (k, label, if k < 6 { 1000 - k } else { 1 + k % 9 })
            })
            .collect()
    }

    /// Entries lie inside the box, their texts do not overlap.
    fn check_inside(l: &Legend, max_w: i32, max_h: i32) {
        assert!(
            l.width <= max_w && l.height <= max_h,
            "{} x {}",
            l.width,
            l.height
        );
        for (i, a) in l.entries.iter().enumerate() {
            assert!(a.x >= 0 && a.y >= 0 && a.x + a.w <= max_w && a.y + l.row <= max_h);
            for b in &l.entries[i + 1..] {
                let apart = a.x + a.w <= b.x
                    || b.x + b.w <= a.x
                    || a.y + l.row <= b.y
                    || b.y + l.row <= a.y;
                assert!(apart, "{:?} overlaps {:?}", a.text, b.text);
            }
        }
    }

    #[test]
    fn legend_columns_and_grouping() {
        let mut m = measure();
        let curves = vec![HOPF_LABEL.to_string(), FOLD_LABEL.to_string()];
        // Few classes: one column at the largest font, with counts.
        let l = layout_legend(&classes(8), true, &curves, 400, 600, 740, 1.0, &mut m);
        assert_eq!((l.cols, l.font), (1, 15.0));
        assert!(l.grouped.is_empty());
        assert_eq!(l.entries[0].text, "1-0-1 (1000)");
        assert_eq!(l.entries.len(), 10);
        check_inside(&l, 400, 740);
        // 45 classes: more columns or a smaller font, nothing grouped.
        let l = layout_legend(&classes(45), true, &curves, 400, 600, 740, 1.0, &mut m);
        assert!(l.grouped.is_empty() && (l.cols > 1 || l.font < 15.0));
        assert_eq!(l.entries.len(), 47);
        check_inside(&l, 600, 740);
        // 200 classes: the rarest grouped into one "other" entry that counts them.
        let cl = classes(200);
        let l = layout_legend(&cl, true, &curves, 400, 600, 740, 1.0, &mut m);
        assert!(!l.grouped.is_empty());
        check_inside(&l, 600, 740);
        let other: Vec<&Entry> = l
            .entries
            .iter()
            .filter(|e| e.kind == EntryKind::Other)
            .collect();
        assert_eq!(other.len(), 1);
        let cells: usize = l.grouped.iter().map(|&k| cl[k].2).sum();
        assert_eq!(
            other[0].text,
            format!("other ({} classes, {cells} cells)", l.grouped.len())
        );
        let shown = l
            .entries
            .iter()
            .filter(|e| matches!(e.kind, EntryKind::Class(_)))
            .count();
        assert_eq!(shown + l.grouped.len(), 200);
        // The big classes are never grouped; the curves are always shown.
        assert!(l.grouped.iter().all(|&k| k >= 6));
        assert_eq!(
            l.entries
                .iter()
                .filter(|e| matches!(e.kind, EntryKind::Curve(_)))
                .count(),
            2
        );
        // A narrow box: a smaller font rather than cut text.
        let l = layout_legend(&classes(10), true, &curves, 150, 150, 740, 1.0, &mut m);
        check_inside(&l, 150, 740);
    }
}
