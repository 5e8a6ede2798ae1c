//! The layout of a scalar map picture: the chart's width, the colour bar and its caption, and
//! the one-column legend right of them.

/// What a legend entry stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Item {
    Box(usize),
    Polygon(usize),
    Point(usize),
    Markers,
    NoValue,
    Curve(usize),
    /// "… k more" (entries that did not fit).
    More,
}

/// A one-column legend laid out in a box (origin top left).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ColumnLegend {
    pub font: f64,
    /// Swatch height; swatches are twice as wide.
    pub swatch: i32,
    pub gap: i32,
    pub row: i32,
    /// The entries shown, with their (possibly shortened) texts, one a row.
    pub entries: Vec<(Item, String)>,
    pub width: i32,
    pub height: i32,
}

/// Lays out `items` in one column within `max_w` × `max_h` pixels: the
/// largest font (15·s px down to 9·s px) at which all fit; at the smallest
/// font, texts too wide are shortened with "…" and entries that do not fit
/// are replaced by a last "… k more".
pub(crate) fn layout_column(
    items: &[(Item, String)],
    max_w: i32,
    max_h: i32,
    s: f64,
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> ColumnLegend {
    let sizes: Vec<f64> = [15.0, 14.0, 13.0, 12.0, 11.0, 10.0, 9.0]
        .iter()
        .map(|f| (f * s).max(6.0))
        .collect();
    let metrics = |font: f64| {
        let swatch = (font * 1.1).round() as i32;
        let gap = (font * 0.5).round() as i32;
        let row = ((font * 1.5).round() as i32).max(swatch + 3);
        (swatch, gap, row)
    };
    let last = sizes.len() - 1;
    for (fi, &font) in sizes.iter().enumerate() {
        let (swatch, gap, row) = metrics(font);
        let widths: Vec<i32> = items
            .iter()
            .map(|(_, t)| 2 * swatch + gap + measure(t, font))
            .collect();
        let width = widths.iter().copied().max().unwrap_or(0);
        let height = row * items.len() as i32;
        if (width <= max_w && height <= max_h) || fi == last {
            let rows = (max_h / row).max(1) as usize;
            let mut entries: Vec<(Item, String)> = Vec::new();
            let keep = if items.len() <= rows {
                items.len()
            } else {
                rows - 1
            };
            let text_w = (max_w - 2 * swatch - gap).max(1);
            for (item, text) in &items[..keep] {
                entries.push((*item, shorten(text, text_w, font, measure)));
            }
            if keep < items.len() {
                let more = format!("… {} more", items.len() - keep);
                entries.push((Item::More, shorten(&more, max_w, font, measure)));
            }
            let width = entries
                .iter()
                .map(|(item, t)| {
                    let sw = if *item == Item::More {
                        0
                    } else {
                        2 * swatch + gap
                    };
                    sw + measure(t, font)
                })
                .max()
                .unwrap_or(0);
            return ColumnLegend {
                font,
                swatch,
                gap,
                row,
                height: row * entries.len() as i32,
                entries,
                width,
            };
        }
    }
    unreachable!("the smallest font always returns")
}

/// `text`, shortened with "…" to at most `max_w` pixels.
fn shorten(text: &str, max_w: i32, font: f64, measure: &mut dyn FnMut(&str, f64) -> i32) -> String {
    if measure(text, font) <= max_w {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    for n in (0..chars.len()).rev() {
        let t: String = chars[..n].iter().collect::<String>() + "…";
        if measure(&t, font) <= max_w || n == 0 {
            return t;
        }
    }
    "…".to_string()
}

/// Horizontal layout of a scalar map picture (pixels).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    pub margin: i32,
    pub x_area: i32,
    pub y_area: i32,
    /// Width of the chart (axes and plot) from the left edge; the plot area
    /// lies inside it.
    pub chart_w: i32,
    /// Left edge and width of the colour bar.
    pub bar_x: i32,
    pub bar_w: i32,
    /// Tick length and the tick labels' font.
    pub tick: i32,
    pub tick_font: f64,
    /// Left edge and font of the rotated caption.
    pub caption_x: i32,
    pub caption_font: f64,
    /// Left edge of the legend.
    pub legend_x: i32,
    pub legend: ColumnLegend,
}

/// Lays out a `w` × `h` picture whose body (below a title of `title_h`
/// pixels) holds the chart, the colour bar (`bar_labels` at its ticks,
/// `caption` along it) and the legend of `items`. The legend never reaches
/// into the chart: the plot shrinks to 0.75 times its height at most, then
/// the legend gets smaller.
#[allow(clippy::too_many_arguments)]
pub(crate) fn layout(
    w: i32,
    h: i32,
    title_h: i32,
    s: f64,
    bar_labels: &[String],
    caption: &str,
    items: &[(Item, String)],
    measure: &mut dyn FnMut(&str, f64) -> i32,
) -> Layout {
    let px = |v: f64| (v * s).round() as i32;
    let margin = px(14.0);
    let (x_area, y_area) = (px(60.0), px(90.0));
    let bh = h - title_h;
    let plot_h = (bh - 2 * margin - x_area).max(10);
    let chrome_x = 2 * margin + y_area;

    let tick_font = 14.0 * s;
    let label_w = bar_labels
        .iter()
        .map(|t| measure(t, tick_font))
        .max()
        .unwrap_or(0);
    let (bar_gap, bar_w, tick) = (px(10.0), px(22.0), px(6.0));
    // The caption runs along the bar: shrink it to the plot height.
    let mut caption_font = 18.0 * s;
    while !caption.is_empty() && measure(caption, caption_font) > plot_h && caption_font > 8.0 {
        caption_font *= 0.9;
    }
    let caption_h = if caption.is_empty() {
        0
    } else {
        (caption_font * 1.25).round() as i32
    };
    let bar_col = bar_gap + bar_w + tick + px(4.0) + label_w + px(8.0) + caption_h;

    let legend_gap = px(16.0);
    let room = |plot_w: f64| w - chrome_x - bar_col - legend_gap - margin - plot_w as i32;
    let max_legend_h = bh - 2 * margin;
    let legend = if items.is_empty() {
        ColumnLegend {
            font: 15.0 * s,
            swatch: 0,
            gap: 0,
            row: 0,
            entries: Vec::new(),
            width: 0,
            height: 0,
        }
    } else {
        let roomy = layout_column(items, room(plot_h as f64), max_legend_h, s, measure);
        if roomy.font >= 13.0 * s - 1e-9 && roomy.entries.len() == items.len() {
            roomy
        } else {
            layout_column(
                items,
                room(0.75 * plot_h as f64).max(px(60.0)),
                max_legend_h,
                s,
                measure,
            )
        }
    };
    let legend_w = if legend.entries.is_empty() {
        0
    } else {
        legend.width + legend_gap
    };
    let plot_w = (w - chrome_x - bar_col - legend_w - margin)
        .min((1.15 * plot_h as f64) as i32)
        .max(10);
    let chart_w = chrome_x + plot_w;
    let bar_x = chart_w + bar_gap;
    Layout {
        margin,
        x_area,
        y_area,
        chart_w,
        bar_x,
        bar_w,
        tick,
        tick_font,
        caption_x: bar_x + bar_w + tick + px(4.0) + label_w + px(8.0),
        caption_font,
        legend_x: chart_w + bar_col + legend_gap,
        legend,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::chrome::scale_for;
    use crate::font::measure;

    #[test]
    fn legend_stays_right_of_the_plot() {
        let mut m = measure();
        let (w, h, title_h, s) = (1200, 800, 40, scale_for(1200, 800));
        let labels: Vec<String> = ["50", "52.5", "55", "57.5"].map(String::from).to_vec();
        let few = vec![
            (Item::Box(0), "paper's matched box".to_string()),
            (Item::Point(0), "optimum".to_string()),
            (Item::NoValue, "no value".to_string()),
        ];
        let long = "within 1 m/s of the optimum speed for every wheel profile and every load case";
        let many: Vec<(Item, String)> = (0..80)
            .map(|k| (Item::Polygon(k), format!("{long} {k}")))
            .collect();
        for items in [Vec::new(), few, many] {
            let l = layout(w, h, title_h, s, &labels, "v_crit [m/s]", &items, &mut m);
            let plot_h = h - title_h - 2 * l.margin - l.x_area;
            let plot_w = l.chart_w - 2 * l.margin - l.y_area;
            assert!(
                plot_w >= (0.75 * plot_h as f64) as i32 - 1,
                "plot {plot_w} x {plot_h}"
            );
            assert!(plot_w <= (1.15 * plot_h as f64) as i32);
            assert!(l.bar_x > l.chart_w && l.caption_x > l.bar_x + l.bar_w);
            assert!(l.legend_x > l.caption_x, "{l:?}");
            assert!(
                l.legend_x + l.legend.width <= w,
                "legend {} px wide at {}",
                l.legend.width,
                l.legend_x
            );
            assert!(l.legend.height <= h - title_h - 2 * l.margin);
            assert!(l.legend.entries.len() <= items.len().max(1));
            for (_, t) in &l.legend.entries {
                assert!(m(t, l.legend.font) <= l.legend.width);
            }
        }
    }
}
