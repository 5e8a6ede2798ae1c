//! The pictures of `huntmap match`: per speed, per wheel state and for their minimum, the
//! design maps on one colour scale per speed, and the Pareto fronts of the trade-offs.

use crate::output::{f, opt, Csv};
use huntmap_analysis::match_report::Reported;
use huntmap_analysis::matching::{Design, TradeOff, PAPER_KPX, PAPER_KPY};
use huntmap_analysis::speeds::Speed;
use huntmap_model::Param;
use huntmap_plot::{save_scalar_map, MapAxes, Marker, ScalarMap};
use std::path::Path;

/// `pareto.csv` (the front of the two axes), `pareto_kpx.csv` (the objective's speed against
/// K_px) and their pictures: every design evaluated as a grey point, the front joined.
pub fn write_pareto(
    out: &Path,
    (ax, ay): (TradeOff, TradeOff),
    all: &[Design],
    (front, front_kpx): (&[Design], &[Design]),
    speed: Speed,
) -> Result<(), String> {
    use huntmap_plot::{save_figure, Figure, Series};
    let unit = |t: TradeOff, v: f64| if t == TradeOff::KPx { v * 1e-6 } else { v };
    let label = |t: TradeOff| match t {
        TradeOff::KPx => "K_px [MN/m]".to_string(),
        TradeOff::Speed(s) => format!("worst-case {} [m/s]", s.symbol()),
    };
    for ((x, y), designs, file) in [
        ((ax, ay), front, "pareto"),
        (
            (TradeOff::KPx, TradeOff::Speed(speed)),
            front_kpx,
            "pareto_kpx",
        ),
    ] {
        let mut csv = Csv::new(&["K_px", "K_py", x.name(), y.name()]);
        for d in designs {
            csv.row([
                f(d.k_px),
                f(d.k_py),
                opt(x.value(d).map(f)),
                opt(y.value(d).map(f)),
            ]);
        }
        csv.write(&out.join(format!("{file}.csv")))?;
        let pts = |ds: &[Design]| -> Vec<(f64, f64)> {
            ds.iter()
                .filter(|d| d.objective.is_some())
                .filter_map(|d| Some((unit(x, x.value(d)?), unit(y, y.value(d)?))))
                .collect()
        };
        let mut line = pts(designs);
        line.sort_by(|p, q| p.0.total_cmp(&q.0));
        let fig = Figure::new(
            format!("Trade-off: {} against {}", y.name(), x.name()),
            label(x),
            label(y),
        )
        .with_series(
            Series::points(pts(all), 3)
                .with_color((170, 170, 170))
                .with_label("designs evaluated"),
        )
        .with_series(Series::line(line.clone()).with_label("Pareto front"))
        .with_series(Series::markers(line, 6));
        save_figure(&fig, &out.join(file)).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Per speed (v_L, v_nc, v_instability), per wheel state and for their minimum: the colour map
/// (one colour scale per speed across its panels) with contours every 5 m/s, the optimum, the criterion
/// design and the paper's box marked, the 1 m/s region of the objective drawn; on the
/// instability maps the cells whose value is an onset that is not period 1 marked.
pub fn draw(
    out: &Path,
    names: &[&str],
    (gx, gy): (&[f64], &[f64]),
    designs: &[Design],
    rows: &[Reported],
    r1: &[Vec<(f64, f64)>],
) -> Result<(), String> {
    let (sx, _) = Param::K_px.display();
    let (sy, _) = Param::K_py.display();
    let optimum = &rows[0].design;
    let criterion = &rows[2].design;
    // One colour scale per speed across its panels (the wheel states and their minimum).
    let range_of = |sp: Speed| {
        designs
            .iter()
            .flat_map(|d| d.states.iter())
            .filter_map(|s| s.get(sp))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let decorate = |m: ScalarMap, (lo, hi): (f64, f64)| -> ScalarMap {
        let mut m = m
            .with_contour_step(5.0)
            .with_point(
                format!("optimum {:.1} m/s", optimum.objective.unwrap_or(f64::NAN)),
                (optimum.k_px * sx, optimum.k_py * sy),
            )
            .with_point(
                "the criterion design",
                (criterion.k_px * sx, criterion.k_py * sy),
            )
            .with_box(
                "the paper's matched box",
                (PAPER_KPX.0 * sx, PAPER_KPX.1 * sx),
                (PAPER_KPY.0 * sy, PAPER_KPY.1 * sy),
            );
        if lo < hi {
            m = m.with_range(lo, hi);
        }
        for (k, l) in r1.iter().enumerate() {
            let label = if k == 0 {
                "within 1 m/s of the optimum (objective)"
            } else {
                ""
            };
            m = m.with_polygon(label, l.clone());
        }
        m
    };
    for sp in Speed::ALL {
        let map_of = |title: String, values: Vec<Option<f64>>, marked: Vec<Marker>| {
            let m = ScalarMap::new(
                MapAxes::new(
                    title,
                    "K_px [MN/m]",
                    "K_py [MN/m]",
                    gx.to_vec(),
                    gy.to_vec(),
                ),
                values,
                format!("{} [m/s]", sp.symbol()),
            )
            .with_no_value_label("no value");
            let m = if sp == Speed::Instability && !marked.is_empty() {
                m.with_markers(marked)
                    .with_marker_label("onset not period 1 (value = its v_L)")
            } else {
                m
            };
            decorate(m, range_of(sp))
        };
        let onset_not_p1 = |state: Option<usize>| -> Vec<Marker> {
            designs
                .iter()
                .filter(|d| {
                    d.states.iter().enumerate().any(|(k, s)| {
                        state.is_none_or(|st| st == k) && s.instability_kind == "onset-not-period-1"
                    })
                })
                .map(|d| Marker::new(d.k_px * sx, d.k_py * sy))
                .collect()
        };
        for (k, name) in names.iter().enumerate() {
            let values = designs.iter().map(|d| d.states[k].get(sp)).collect();
            let m = map_of(
                format!("{}, {name} wheels", capitalised(sp.meaning())),
                values,
                onset_not_p1(Some(k)),
            );
            save_scalar_map(&m, &out.join(format!("surface_{}_{name}", sp.name())))
                .map_err(|e| e.to_string())?;
        }
        if names.len() > 1 {
            let values = designs.iter().map(|d| d.worst(sp)).collect();
            let m = map_of(
                format!(
                    "{}, the smaller of {} wheels",
                    capitalised(sp.meaning()),
                    names.join(" and ")
                ),
                values,
                onset_not_p1(None),
            );
            save_scalar_map(&m, &out.join(format!("surface_{}_min", sp.name())))
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| {
        f.to_uppercase().collect::<String>() + c.as_str()
    })
}
