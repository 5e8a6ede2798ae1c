//! What a designer reads off a suspension match: the optimum of the chosen objective beside the
//! paper's matched box, the criterion design and the best designs of the grid, each with every
//! speed per wheel state and its kind, and the margins between them, so that an optimum that
//! wins on one speed and loses on another shows it at once.

use crate::matching::{Design, Objective};
use crate::speeds::Speed;
use serde::Serialize;

/// A design of the report with its name ("optimum", "the paper's box centre", ...).
#[derive(Clone, Debug, Serialize)]
pub struct Reported {
    pub label: String,
    #[serde(flatten)]
    pub design: Design,
    /// Per speed, the worst (smallest) over the wheel states [m/s].
    pub worst: Vec<(Speed, Option<f64>)>,
}

impl Reported {
    pub fn new(label: impl Into<String>, design: Design) -> Reported {
        let worst = Speed::ALL.iter().map(|&s| (s, design.worst(s))).collect();
        Reported {
            label: label.into(),
            design,
            worst,
        }
    }

    pub fn worst_of(&self, s: Speed) -> Option<f64> {
        self.worst.iter().find(|w| w.0 == s).and_then(|w| w.1)
    }
}

/// The margins of a design over another, per speed: the difference of their worst cases
/// [m/s] (positive: the first is better).
#[derive(Clone, Debug, Serialize)]
pub struct Margin {
    pub of: String,
    pub over: String,
    pub per_speed: Vec<(Speed, Option<f64>)>,
}

pub fn margin(a: &Reported, b: &Reported) -> Margin {
    Margin {
        of: a.label.clone(),
        over: b.label.clone(),
        per_speed: Speed::ALL
            .iter()
            .map(|&s| (s, a.worst_of(s).zip(b.worst_of(s)).map(|(x, y)| x - y)))
            .collect(),
    }
}

/// The `n` best designs by the objective (designs without a value left out), best first; a
/// design listed twice (the refinement's start is a grid cell) once.
pub fn best(designs: &[Design], n: usize) -> Vec<Design> {
    let mut d: Vec<&Design> = designs.iter().filter(|d| d.objective.is_some()).collect();
    d.sort_by(|a, b| {
        b.objective
            .unwrap_or(f64::NEG_INFINITY)
            .total_cmp(&a.objective.unwrap_or(f64::NEG_INFINITY))
    });
    let mut out: Vec<Design> = vec![];
    for x in d {
        if out.len() >= n {
            break;
        }
        if !out.iter().any(|y| y.k_px == x.k_px && y.k_py == x.k_py) {
            out.push(x.clone());
        }
    }
    out
}

fn speed_text(v: Option<f64>, kind: &str) -> String {
    match v {
        Some(v) if kind.is_empty() => format!("{v:.2}"),
        Some(v) => format!("{v:.2} ({kind})"),
        None => "-".into(),
    }
}

/// The report as Markdown (`summary.md`): the answer first, then every design's speeds per
/// wheel state, then the margins.
pub fn summary_markdown(
    objective: &Objective,
    wheels: &[&str],
    rows: &[Reported],
    margins: &[Margin],
) -> String {
    let mut s = String::new();
    s.push_str("# Suspension match\n\n");
    let req = if objective.require.is_empty() {
        String::new()
    } else {
        format!(
            ", subject to {}",
            objective
                .require
                .iter()
                .map(|r| format!("{} >= {} m/s", r.speed.symbol(), r.min))
                .collect::<Vec<_>>()
                .join(" and ")
        )
    };
    s.push_str(&format!(
        "Objective: the largest worst-case {} over the {} wheels{req}.\n\n",
        objective.speed.meaning(),
        wheels.join(" and ")
    ));
    if let Some(o) = rows.first() {
        s.push_str(&format!(
            "**{}: K_px = {:.2} MN/m, K_py = {:.2} MN/m**, worst-case {} = {}; worst-case v_L {}, v_nc {}, v_instability {} m/s.\n\n",
            o.label,
            o.design.k_px * 1e-6,
            o.design.k_py * 1e-6,
            objective.speed.symbol(),
            o.design.objective.map_or("-".into(), |v| format!("{v:.2} m/s")),
            o.worst_of(Speed::LinearCritical).map_or("-".into(), |v| format!("{v:.2}")),
            o.worst_of(Speed::NonlinearCritical).map_or("-".into(), |v| format!("{v:.2}")),
            o.worst_of(Speed::Instability).map_or("-".into(), |v| format!("{v:.2}")),
        ));
    }
    s.push_str("| design | K_px [MN/m] | K_py [MN/m] | objective [m/s] |");
    for w in wheels {
        s.push_str(&format!(" v_L {w} | v_nc {w} | v_instability {w} |"));
    }
    s.push('\n');
    s.push_str("|---|---|---|---|");
    for _ in wheels {
        s.push_str("---|---|---|");
    }
    s.push('\n');
    for r in rows {
        let d = &r.design;
        s.push_str(&format!(
            "| {} | {:.2} | {:.2} | {} |",
            r.label,
            d.k_px * 1e-6,
            d.k_py * 1e-6,
            d.objective.map_or("-".into(), |v| format!("{v:.2}"))
        ));
        for st in &d.states {
            for sp in Speed::ALL {
                let kind = if sp == Speed::LinearCritical {
                    ""
                } else {
                    st.kind(sp)
                };
                s.push_str(&format!(" {} |", speed_text(st.get(sp), kind)));
            }
        }
        s.push('\n');
    }
    if !margins.is_empty() {
        s.push_str("\nMargins (worst case over the wheel states; positive: the first is better) [m/s]:\n\n");
        s.push_str("| | v_L | v_nc | v_instability |\n|---|---|---|---|\n");
        for m in margins {
            s.push_str(&format!("| {} over {} |", m.of, m.over));
            for (_, v) in &m.per_speed {
                s.push_str(&format!(
                    " {} |",
                    v.map_or("-".into(), |v| format!("{v:+.2}"))
                ));
            }
            s.push('\n');
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speeds::StateSpeeds;

    fn d(k_px: f64, v_l: f64, v_nc: f64, v_i: f64) -> Design {
        let s = StateSpeeds {
            v_linear: Some(v_l),
            v_nonlinear_critical: Some(v_nc),
            nonlinear_critical_kind: "fold".into(),
            v_instability: Some(v_i),
            instability_kind: "period-doubling".into(),
            error: None,
        };
        Design::new(k_px, 5e6, vec![s], &Objective::default())
    }

    #[test]
    fn margins_and_the_table_show_what_the_optimum_costs_elsewhere() {
        // The optimum wins on v_nc and loses on v_instability against the other design.
        let opt = Reported::new("optimum", d(30e6, 120.0, 95.0, 110.0));
        let other = Reported::new("the paper's box centre", d(20e6, 130.0, 90.0, 140.0));
        let m = margin(&opt, &other);
        assert_eq!(
            m.per_speed,
            vec![
                (Speed::LinearCritical, Some(-10.0)),
                (Speed::NonlinearCritical, Some(5.0)),
                (Speed::Instability, Some(-30.0))
            ]
        );
        let md = summary_markdown(&Objective::default(), &["new"], &[opt, other], &[m]);
        assert!(md.contains("K_px = 30.00 MN/m"), "{md}");
        assert!(
            md.contains("| optimum over the paper's box centre | -10.00 | +5.00 | -30.00 |"),
            "{md}"
        );
        assert!(md.contains("95.00 (fold)"), "{md}");
    }

    #[test]
    fn best_lists_each_design_once_best_first() {
        let ds = vec![
            d(1e6, 1.0, 80.0, 1.0),
            d(2e6, 1.0, 95.0, 1.0),
            d(2e6, 1.0, 95.0, 1.0),
            d(3e6, 1.0, 90.0, 1.0),
        ];
        let b = best(&ds, 2);
        assert_eq!(b.iter().map(|x| x.k_px).collect::<Vec<_>>(), vec![2e6, 3e6]);
    }
}
