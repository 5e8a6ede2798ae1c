//! `huntmap match`: suspension matching over a (K_px, K_py) box. Every speed of every design
//! (v_L, the nonlinear critical speed, the paper's instability speed, per wheel state) is a scan
//! per wheel state (objective = "instability", which stores them all per cell, written to
//! `<out>/<state>/scan.toml` and run by the scan engine: parallel, checkpointed, resumable;
//! shardable on Slurm by `huntmap slurm` on that file). The objective (`--objective`, default the
//! nonlinear critical speed) is the worst case over the wheel states among the designs that meet
//! `--require`; Nelder-Mead refines the grid's best cell. Reported (match.json, summary.md): the
//! optimum beside the paper's matched box (K_px 18-22 MN/m, K_py 6-6.5 MN/m), the criterion
//! design and the best designs, with every speed and the margins; the regions within 1 and 5 m/s
//! of the optimum (contours of the grid).

use crate::match_pictures::{draw, write_pareto};
use crate::output::{f, opt, write_atomic, Csv};
use crate::params::ParamArgs;
use crate::scalar_out::{field, Field};
use clap::Args;
use huntmap_analysis::match_report::{best, margin, summary_markdown, Reported};
use huntmap_analysis::matching::{
    evaluate, jumps, nelder_mead, pareto_front, robust, speed_names, Design, Jump, Objective,
    Requirement, Robust, TradeOff, PAPER_KPX, PAPER_KPY,
};
use huntmap_analysis::speeds::{Speed, StateSpeeds};
use huntmap_model::{Param, Params, Preset};
use huntmap_plot::contour_lines;
use huntmap_scan::{store, ScanSpec};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct MatchArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Wheel states: new, worn or both (the objective is the worst case over them).
    #[arg(long, default_value = "both")]
    pub wheels: String,
    /// The speed maximised (its worst case over the wheel states): nonlinear-critical (the
    /// lowest speed with stable hunting), linear-critical (v_L) or instability (the paper's).
    #[arg(long, default_value = "nonlinear-critical")]
    pub objective: String,
    /// A requirement every design must meet for every wheel state, SPEED>=V [m/s], e.g.
    /// linear-critical>=120 (repeatable).
    #[arg(long, value_name = "SPEED>=V")]
    pub require: Vec<String>,
    /// Worst case over a manufacturing tolerance: the objective's minimum over the corners and
    /// centre of +-TOL (relative) around each of the best candidates, e.g. 0.1 (0: off).
    #[arg(long, value_name = "TOL", default_value_t = 0.0)]
    pub tolerance: f64,
    /// How many of the best designs the tolerance box is evaluated around.
    #[arg(long, default_value_t = 5)]
    pub robust_candidates: usize,
    /// The trade-off drawn as a Pareto front: two of nonlinear-critical, linear-critical,
    /// instability (each its worst case over the wheel states, the more the better) and K_px
    /// (the less the better).
    #[arg(
        long,
        value_name = "A,B",
        default_value = "nonlinear-critical,instability"
    )]
    pub pareto: String,
    /// K_px range [N/m], e.g. 2e6,100e6.
    #[arg(long, default_value = "2e6,100e6")]
    pub kpx: String,
    /// K_py range [N/m], e.g. 2e6,10e6.
    #[arg(long, default_value = "2e6,10e6")]
    pub kpy: String,
    /// Points per side of the grid.
    #[arg(long, default_value_t = 20)]
    pub grid: usize,
    /// Designs evaluated by the Nelder-Mead refinement of the grid's best cell (0: none).
    #[arg(long, default_value_t = 30)]
    pub refine: usize,
    /// Worker threads of the grid scans (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Ignore the grid scans' checkpoints and start afresh.
    #[arg(long)]
    pub fresh: bool,
    /// Compute at most N grid lines per wheel state in this run, then stop (the next run
    /// resumes).
    #[arg(long, value_name = "N")]
    pub max_lines: Option<usize>,
    /// Where families end: neighbouring grid designs whose objective speeds (per wheel state)
    /// differ by more than this [m/s] are listed in jumps.csv and match.json.
    #[arg(long, default_value_t = 10.0)]
    pub jump: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub output: crate::output::OutDir,
}

fn range(name: &str, s: &str) -> Result<(f64, f64), String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--{name} {s:?}: expected two numbers A,B"))?;
    if v.len() != 2 || !v.iter().all(|x| x.is_finite() && *x >= 0.0) || v[0] >= v[1] {
        return Err(format!(
            "--{name} {s:?}: expected two stiffnesses 0 <= A < B [N/m]"
        ));
    }
    Ok((v[0], v[1]))
}

/// The scan file of one wheel state: the preset, the parameters the user changed (K_px,
/// K_py1-3 and lambda are the axes' and the preset's), the grid.
fn scan_text(
    a: &MatchArgs,
    base: &Params,
    state: &str,
    kpx: (f64, f64),
    kpy: (f64, f64),
) -> String {
    let preset = Params::preset(Preset::New);
    let mut params = String::new();
    for &p in Param::ALL {
        if matches!(
            p,
            Param::K_px | Param::K_py | Param::K_py1 | Param::K_py2 | Param::K_py3 | Param::lambda
        ) {
            continue;
        }
        if base.get(p) != preset.get(p) {
            params.push_str(&format!("{} = {:e}\n", p.name(), base.get(p)));
        }
    }
    let unchecked = if a.params.unchecked {
        "allow_unphysical = true\n"
    } else {
        ""
    };
    format!(
        "# Written by huntmap match: every speed over the (K_px, K_py) box, {state} wheels.\n\
         name = \"match-{state}\"\n\
         description = \"every speed (v_L, nonlinear critical, instability) over (K_px, K_py), {state} wheels\"\n\
         preset = \"{state}\"\n\
         objective = \"instability\"\n{unchecked}\
         [params]\n{params}\
         [x]\nparam = \"K_px\"\nfrom = {:e}\nto = {:e}\npoints = {}\n\
         [y]\nparam = \"K_py\"\nfrom = {:e}\nto = {:e}\npoints = {}\n",
        kpx.0, kpx.1, a.grid, kpy.0, kpy.1, a.grid
    )
}

/// One wheel state's finished grid.
struct Grid {
    spec: ScanSpec,
    field: Field,
}

/// The objective of the flags: `--objective` and every `--require`.
pub fn objective_of(a: &MatchArgs) -> Result<Objective, String> {
    let speed = Speed::parse(&a.objective).ok_or_else(|| {
        format!(
            "--objective {:?}: expected one of {}",
            a.objective,
            speed_names()
        )
    })?;
    let require = a
        .require
        .iter()
        .map(|r| Requirement::parse(r).map_err(|e| format!("--require {e}")))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Objective { speed, require })
}

/// The two axes of `--pareto A,B`.
fn pareto_of(s: &str) -> Result<(TradeOff, TradeOff), String> {
    let axes: Vec<&str> = s.split(',').map(str::trim).collect();
    let parse = |n: &str| {
        TradeOff::parse(n).ok_or_else(|| {
            format!(
                "--pareto {s:?}: unknown axis {n:?} (expected two of {}, K_px)",
                speed_names()
            )
        })
    };
    match axes.as_slice() {
        [x, y] if x != y => Ok((parse(x)?, parse(y)?)),
        _ => Err(format!(
            "--pareto {s:?}: expected two different axes A,B, e.g. nonlinear-critical,instability"
        )),
    }
}

/// A wheel state's cell as the study's speeds.
fn state_of(c: Option<&huntmap_scan::objective::ScalarCell>) -> StateSpeeds {
    match c {
        Some(c) => StateSpeeds::from_named(&c.speeds, c.error.clone()),
        None => StateSpeeds::failed("missing".into()),
    }
}

pub fn run(a: &MatchArgs) -> Result<(), String> {
    let base = a.params.resolve()?;
    let objective = objective_of(a)?;
    let kpx = range("kpx", &a.kpx)?;
    let kpy = range("kpy", &a.kpy)?;
    for (name, (lo, hi)) in [("--kpx", kpx), ("--kpy", kpy)] {
        for v in [lo, hi] {
            a.params
                .check(Param::K_px, v)
                .map_err(|e| format!("{name}: {e}"))?;
        }
    }
    if !(2..=100).contains(&a.grid) {
        return Err(format!("--grid = {}: must lie in [2, 100]", a.grid));
    }
    if !(a.jump.is_finite() && a.jump > 0.0) {
        return Err(format!(
            "--jump = {}: must be a positive speed [m/s]",
            a.jump
        ));
    }
    if a.refine > 200 {
        return Err(format!("--refine = {}: at most 200", a.refine));
    }
    if !(a.tolerance.is_finite() && (0.0..=0.5).contains(&a.tolerance)) {
        return Err(format!(
            "--tolerance = {}: must lie in [0, 0.5] (a relative tolerance; 0: off)",
            a.tolerance
        ));
    }
    if a.robust_candidates == 0 || a.robust_candidates > 50 {
        return Err(format!(
            "--robust-candidates = {}: must lie in [1, 50]",
            a.robust_candidates
        ));
    }
    let pareto_axes = pareto_of(&a.pareto)?;
    let names: Vec<&str> = match a.wheels.as_str() {
        "new" => vec!["new"],
        "worn" => vec!["worn"],
        "both" => vec!["new", "worn"],
        w => return Err(format!("--wheels {w:?}: expected new, worn or both")),
    };
    let states: Vec<Params> = names
        .iter()
        .map(|n| {
            let mut p = base.clone();
            p.lambda = Params::preset(Preset::from_name(n).expect("a preset")).lambda;
            p
        })
        .collect();
    let _claim = a.output.claim("match")?;
    let started = std::time::Instant::now();
    // The grid: one scan per wheel state.
    let mut grids = vec![];
    for (name, _) in names.iter().zip(&states) {
        let dir = a.output.out.join(name);
        crate::output::ensure_dir(&dir)?;
        let file = dir.join("scan.toml");
        let text = scan_text(a, &base, name, kpx, kpy);
        write_atomic(&file, text.as_bytes())?;
        crate::scan::run(&crate::scan::ScanArgs {
            threads: a.threads,
            scan: crate::scan::ScanFile {
                file: file.clone(),
                out: Some(dir.clone()),
            },
            fresh: a.fresh,
            force: a.output.force,
            max_lines: a.max_lines,
            shard: None,
            yes: true,
        })?;
        let map = store::load(&dir.join("map.bin"))
            .map_err(|e| e.to_string())?
            .ok_or_else(|| format!("{}: no map after the scan", dir.display()))?;
        let spec = huntmap_scan::scanfile::parse(&map.spec_text).map_err(|e| e.to_string())?;
        if !map.complete() {
            let done = map.lines.iter().flatten().count();
            eprintln!(
                "match: the {name} grid stopped with {done} of {} lines; run the same command to resume",
                map.lines.len()
            );
            return Ok(());
        }
        let fl = field(&spec, &map.lines, 1.0);
        grids.push(Grid { spec, field: fl });
    }
    let grid_wall = started.elapsed().as_secs_f64();
    // The designs of the grid: every speed per state, valued by the objective.
    let xs = grids[0].spec.x.values();
    let ys = grids[0].spec.y.values();
    let (nx, ny) = (xs.len(), ys.len());
    let mut designs: Vec<Design> = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let per: Vec<StateSpeeds> = grids
                .iter()
                .map(|g| state_of(g.field.cells[k].as_ref()))
                .collect();
            designs.push(Design::new(xs[i], ys[j], per, &objective));
        }
    }
    let best_k = (0..designs.len())
        .filter(|&k| designs[k].objective.is_some())
        .max_by(|&p, &q| {
            designs[p]
                .objective
                .unwrap_or(f64::NEG_INFINITY)
                .total_cmp(&designs[q].objective.unwrap_or(f64::NEG_INFINITY))
        })
        .ok_or_else(|| {
            format!(
                "no design of the grid has a {} for every wheel state{}",
                objective.speed.name(),
                if objective.require.is_empty() {
                    ""
                } else {
                    " that meets every --require"
                }
            )
        })?;
    // The paper's matched box (centre and corners) and the criterion design (the parameters'
    // own K_px, K_py), evaluated beside the grid.
    let corners = [
        (
            0.5 * (PAPER_KPX.0 + PAPER_KPX.1),
            0.5 * (PAPER_KPY.0 + PAPER_KPY.1),
        ),
        (PAPER_KPX.0, PAPER_KPY.0),
        (PAPER_KPX.1, PAPER_KPY.0),
        (PAPER_KPX.0, PAPER_KPY.1),
        (PAPER_KPX.1, PAPER_KPY.1),
    ];
    let paper: Vec<Reported> = corners
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| {
            let label = if k == 0 {
                "the paper's box centre".to_string()
            } else {
                format!("the paper's box corner ({:.0}, {:.1})", x * 1e-6, y * 1e-6)
            };
            Reported::new(label, evaluate(&states, x, y, &objective))
        })
        .collect();
    let paper_worst = paper
        .iter()
        .map(|d| d.design.objective.unwrap_or(f64::NEG_INFINITY))
        .fold(f64::INFINITY, f64::min);
    let criterion = Reported::new(
        "the criterion design",
        evaluate(
            &states,
            base.get(Param::K_px),
            base.get(Param::K_py),
            &objective,
        ),
    );
    // Nelder-Mead from the best design known (the grid's best cell, or the paper's box or the
    // criterion design where they are better and inside the box), with its neighbours one grid
    // step away.
    let refine_started = std::time::Instant::now();
    let (bi, bj) = (best_k % nx, best_k / nx);
    let inside =
        |d: &Design| (kpx.0..=kpx.1).contains(&d.k_px) && (kpy.0..=kpy.1).contains(&d.k_py);
    let seed = paper
        .iter()
        .chain(std::iter::once(&criterion))
        .map(|r| &r.design)
        .filter(|d| inside(d))
        .chain(std::iter::once(&designs[best_k]))
        .max_by(|p, q| {
            p.objective
                .unwrap_or(f64::NEG_INFINITY)
                .total_cmp(&q.objective.unwrap_or(f64::NEG_INFINITY))
        })
        .map(|d| (d.k_px, d.k_py))
        .unwrap_or((xs[bi], ys[bj]));
    let (dx, dy) = (
        (kpx.1 - kpx.0) / (nx - 1) as f64,
        (kpy.1 - kpy.0) / (ny - 1) as f64,
    );
    let next = |v: f64, d: f64, hi: f64| if v + d <= hi { v + d } else { v - d };
    let simplex = [
        seed,
        (next(seed.0, dx, kpx.1), seed.1),
        (seed.0, next(seed.1, dy, kpy.1)),
    ];
    let refined = if a.refine >= 3 {
        nelder_mead(
            &|x, y| evaluate(&states, x, y, &objective),
            simplex,
            kpx,
            kpy,
            a.refine,
            1e-3,
        )
    } else {
        vec![]
    };
    let refine_wall = refine_started.elapsed().as_secs_f64();
    // The optimum: the best design evaluated (grid, refinement, and the paper's box and the
    // criterion design where they lie in the box).
    let references: Vec<Design> = paper
        .iter()
        .chain(std::iter::once(&criterion))
        .map(|r| r.design.clone())
        .filter(|d| inside(d))
        .collect();
    let all: Vec<Design> = designs
        .iter()
        .chain(&refined)
        .chain(&references)
        .cloned()
        .collect();
    let top = best(&all, 6);
    let optimum = top.first().cloned().expect("the grid has a best design");
    let v_opt = optimum.objective.unwrap_or(f64::NAN);
    // Regions within 1 and 5 m/s of the optimum: contours of the grid's objective [MN/m].
    let (sx, _) = Param::K_px.display();
    let (sy, _) = Param::K_py.display();
    let gx: Vec<f64> = xs.iter().map(|x| x * sx).collect();
    let gy: Vec<f64> = ys.iter().map(|y| y * sy).collect();
    let values: Vec<Option<f64>> = designs.iter().map(|d| d.objective).collect();
    let region = |margin: f64| {
        let lines = contour_lines(&gx, &gy, &values, v_opt - margin);
        let cells: Vec<(f64, f64)> = designs
            .iter()
            .filter(|d| d.objective.is_some_and(|o| o >= v_opt - margin))
            .map(|d| (d.k_px, d.k_py))
            .collect();
        (lines, cells)
    };
    let (r1, c1) = region(1.0);
    let (r5, c5) = region(5.0);
    // Worst cases over the tolerance box around the best candidates.
    let robust_started = std::time::Instant::now();
    let robust_of: Vec<Robust> = if a.tolerance > 0.0 {
        top.iter()
            .take(a.robust_candidates)
            .map(|d| {
                robust(
                    &|x, y| evaluate(&states, x, y, &objective),
                    d,
                    a.tolerance,
                    (kpx, kpy),
                )
            })
            .collect()
    } else {
        vec![]
    };
    let robust_wall = robust_started.elapsed().as_secs_f64();
    let robust_best = robust_of
        .iter()
        .filter(|r| r.robust.is_some())
        .max_by(|p, q| {
            p.robust
                .unwrap_or(f64::NEG_INFINITY)
                .total_cmp(&q.robust.unwrap_or(f64::NEG_INFINITY))
        })
        .cloned();
    // The trade-offs: the Pareto fronts of the two axes, and of the objective against K_px.
    let front = pareto_front(&all, pareto_axes.0, pareto_axes.1);
    let front_kpx = pareto_front(&all, TradeOff::Speed(objective.speed), TradeOff::KPx);
    let optimum_r = Reported::new("optimum", optimum.clone());
    let margins = vec![
        margin(&optimum_r, &paper[0]),
        margin(&optimum_r, &criterion),
    ];
    let mut rows = vec![optimum_r.clone(), paper[0].clone(), criterion.clone()];
    if let Some(r) = &robust_best {
        rows.push(Reported::new(
            format!("robust optimum (+-{:.0} %)", 100.0 * a.tolerance),
            r.nominal.clone(),
        ));
    }
    rows.extend(
        top.iter()
            .skip(1)
            .enumerate()
            .map(|(k, d)| Reported::new(format!("design {}", k + 2), d.clone())),
    );
    // Outputs.
    let mut header = vec!["K_px".to_string(), "K_py".into(), "objective".into()];
    for n in &names {
        for sp in Speed::ALL {
            header.push(format!("{}_{n}", sp.symbol()));
            if sp != Speed::LinearCritical {
                header.push(format!("{}_kind_{n}", sp.symbol()));
            }
        }
    }
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let csv_rows = |ds: &[Design]| {
        let mut csv = Csv::new(&hdr);
        for d in ds {
            let mut row = vec![f(d.k_px), f(d.k_py), opt(d.objective.map(f))];
            for st in &d.states {
                for sp in Speed::ALL {
                    row.push(opt(st.get(sp).map(f)));
                    if sp != Speed::LinearCritical {
                        row.push(st.kind(sp).to_string());
                    }
                }
            }
            csv.row(row);
        }
        csv
    };
    csv_rows(&designs).write(&a.output.out.join("surface.csv"))?;
    // Where families end: the jumps of the objective's speed between neighbouring designs.
    let family_ends = jumps(&designs, objective.speed, (nx, ny), a.jump);
    let mut jcsv = Csv::new(&[
        "state", "K_px_a", "K_py_a", "K_px_b", "K_py_b", "v_a", "kind_a", "v_b", "kind_b", "jump",
    ]);
    for j in &family_ends {
        jcsv.row([
            names[j.state].to_string(),
            f(j.from.0),
            f(j.from.1),
            f(j.to.0),
            f(j.to.1),
            f(j.v_from),
            j.kind_from.clone(),
            f(j.v_to),
            j.kind_to.clone(),
            f(j.size()),
        ]);
    }
    jcsv.write(&a.output.out.join("jumps.csv"))?;
    let pairs = ny * (nx - 1) + nx * (ny - 1);
    let ends_of: Vec<Vec<&Jump>> = (0..names.len())
        .map(|k| family_ends.iter().filter(|j| j.state == k).collect())
        .collect();
    let ends_per_state: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .zip(&ends_of)
        .map(|(n, mine)| {
            (
                n.to_string(),
                serde_json::json!({ "jumps": mine.len(), "largest": mine.iter().take(5).collect::<Vec<_>>() }),
            )
        })
        .collect();
    csv_rows(&refined).write(&a.output.out.join("refine.csv"))?;
    let polys = |ls: &[Vec<(f64, f64)>]| -> Vec<Vec<(f64, f64)>> {
        ls.iter()
            .map(|l| l.iter().map(|(x, y)| (x / sx, y / sy)).collect())
            .collect()
    };
    let json = serde_json::json!({
        "objective": objective,
        "wheels": names,
        "k_px_box": kpx,
        "k_py_box": kpy,
        "grid": a.grid,
        "optimum": optimum_r,
        "optimum_from": if designs.iter().any(|d| d.k_px == optimum.k_px && d.k_py == optimum.k_py) { "grid" } else if refined.iter().any(|d| d.k_px == optimum.k_px && d.k_py == optimum.k_py) { "refinement" } else { "reference design" },
        "best_designs": rows.iter().skip(3).filter(|r| r.label.starts_with("design")).collect::<Vec<_>>(),
        "robust": if a.tolerance > 0.0 { serde_json::json!({
            "tolerance": a.tolerance,
            "candidates": robust_of,
            "best": robust_best.as_ref().map(|r| serde_json::json!({
                "k_px": r.nominal.k_px, "k_py": r.nominal.k_py,
                "robust_value": r.robust, "nominal_value": r.nominal.objective,
                "loss_against_best_nominal": r.robust.zip(optimum.objective).map(|(x, y)| y - x),
            })),
            "wall_time_s": robust_wall,
        }) } else { serde_json::Value::Null },
        "pareto": {
            "axes": [pareto_axes.0.name(), pareto_axes.1.name()],
            "front": front.iter().map(|d| (d.k_px, d.k_py, pareto_axes.0.value(d), pareto_axes.1.value(d))).collect::<Vec<_>>(),
            "against_k_px": front_kpx.iter().map(|d| (d.k_px, d.k_py, d.worst(objective.speed))).collect::<Vec<_>>(),
        },
        "criterion_design": criterion,
        "margins": margins,
        "within_1_ms": { "contours_N_per_m": polys(&r1), "grid_cells": c1 },
        "within_5_ms": { "contours_N_per_m": polys(&r5), "grid_cells": c5 },
        "paper_box": { "k_px": PAPER_KPX, "k_py": PAPER_KPY, "centre_and_corners": paper, "worst": paper_worst },
        "family_ends": { "speed": objective.speed, "threshold_m_s": a.jump, "neighbour_pairs": pairs, "per_state": ends_per_state },
        "refinement": { "evaluations": refined.len(), "wall_time_s": refine_wall },
        "grid_wall_time_s": grid_wall,
        "wall_time_s": started.elapsed().as_secs_f64(),
    });
    crate::output::write_json(&a.output.out.join("match.json"), &json)?;
    let mut md = summary_markdown(&objective, &names, &rows, &margins);
    if let (Some(r), Some(best)) = (&robust_best, optimum.objective) {
        md.push_str(&format!(
            "\nWith a tolerance of +-{:.0} % on K_px and K_py (the worst of the box's corners and centre, over the {} best designs), the robust optimum is K_px = {:.2}, K_py = {:.2} MN/m: {} m/s at worst, {} m/s below the best nominal design.\n",
            100.0 * a.tolerance,
            robust_of.len(),
            r.nominal.k_px * 1e-6,
            r.nominal.k_py * 1e-6,
            r.robust.map_or("-".into(), |v| format!("{v:.2}")),
            r.robust.map_or("-".into(), |v| format!("{:.2}", best - v)),
        ));
    }
    write_pareto(
        &a.output.out,
        pareto_axes,
        &all,
        (&front, &front_kpx),
        objective.speed,
    )?;
    write_atomic(&a.output.out.join("summary.md"), md.as_bytes())?;
    draw(
        &a.output.out,
        &names,
        (&grids[0].field.x, &grids[0].field.y),
        &designs,
        &rows,
        &r1,
    )?;
    crate::output::write_run_meta(&a.output.out, "match")?;
    if a.json {
        crate::output::print_json(&json)?;
        return Ok(());
    }
    crate::say!("{md}");
    let span = |cells: &[(f64, f64)]| -> String {
        if cells.is_empty() {
            return "no grid cell".into();
        }
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in cells {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
        format!(
            "{} grid cells, K_px {:.1}-{:.1} MN/m, K_py {:.2}-{:.2} MN/m",
            cells.len(),
            x0 * 1e-6,
            x1 * 1e-6,
            y0 * 1e-6,
            y1 * 1e-6
        )
    };
    crate::say!("within 1 m/s of the optimum: {}", span(&c1));
    crate::say!("within 5 m/s of the optimum: {}", span(&c5));
    crate::say!(
        "the paper's box (K_px 18-22, K_py 6-6.5 MN/m): worst of centre and corners {paper_worst:.2} m/s"
    );
    for (n, mine) in names.iter().zip(&ends_of) {
        match mine.first() {
            None => crate::say!(
                "{n} wheels: no jump of more than {} m/s between neighbouring designs",
                a.jump
            ),
            Some(big) => crate::say!(
                "{n} wheels: {} of {} neighbouring pairs jump by more than {} m/s (families end there; jumps.csv), the largest {:.1} m/s between ({:.1}, {:.2}) and ({:.1}, {:.2}) MN/m ({} -> {})",
                mine.len(),
                pairs,
                a.jump,
                big.size(),
                big.from.0 * 1e-6,
                big.from.1 * 1e-6,
                big.to.0 * 1e-6,
                big.to.1 * 1e-6,
                big.kind_from,
                big.kind_to
            ),
        }
    }
    crate::say!(
        "grid {}x{} per wheel state in {grid_wall:.0} s, {} refinement designs in {refine_wall:.0} s, written to {}",
        a.grid,
        a.grid,
        refined.len(),
        a.output.out.display()
    );
    Ok(())
}
