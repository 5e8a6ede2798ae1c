//! `huntmap match`: the paper's section-4 suspension matching. The instability speed of
//! period-1 hunting (the up-ramp rule) over a (K_px, K_py) box is a scan per wheel state
//! (objective = "instability", written to `<out>/<state>/scan.toml` and run by the scan
//! engine: parallel, checkpointed, resumable; shardable on Slurm by `huntmap slurm` on that
//! file). The objective is the smallest speed over the wheel states; Nelder-Mead refines the
//! grid's best cell. Reported: the optimum, the regions within 1 and 5 m/s of it (contours of
//! the grid), and the speeds at the paper's matched box (K_px 18-22 MN/m, K_py 6-6.5 MN/m).

use crate::output::{f, opt, write_atomic, Csv};
use crate::params::ParamArgs;
use crate::scalar_out::{field, scalar_map, Field};
use clap::Args;
use huntmap_analysis::matching::{evaluate, jumps, nelder_mead, Design, Jump};
use huntmap_model::{Param, Params, Preset};
use huntmap_plot::{contour_lines, save_scalar_map, MapAxes, Marker, ScalarMap};
use huntmap_scan::{store, LineResult, ScanSpec};

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct MatchArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Wheel states: new, worn or both (the objective is the smallest instability speed).
    #[arg(long, default_value = "both")]
    pub wheels: String,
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
    /// Where families end: neighbouring grid designs whose instability speeds (per wheel
    /// state) differ by more than this [m/s] are listed in jumps.csv and match.json.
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

/// The paper's matched box (section 4) [N/m].
const PAPER_KPX: (f64, f64) = (18e6, 22e6);
const PAPER_KPY: (f64, f64) = (6e6, 6.5e6);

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
        "# Written by huntmap match: the instability speed over the (K_px, K_py) box, {state} wheels.\n\
         name = \"match-{state}\"\n\
         description = \"instability speed of period-1 hunting over (K_px, K_py), {state} wheels\"\n\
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
    lines: Vec<Option<LineResult>>,
    field: Field,
}

pub fn run(a: &MatchArgs) -> Result<(), String> {
    let base = a.params.resolve()?;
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
        grids.push(Grid {
            spec,
            lines: map.lines,
            field: fl,
        });
    }
    let grid_wall = started.elapsed().as_secs_f64();
    // The objective on the grid: the smallest speed over the states.
    let xs = grids[0].spec.x.values();
    let ys = grids[0].spec.y.values();
    let (nx, ny) = (xs.len(), ys.len());
    let cell = |g: &Grid, k: usize| g.field.cells[k].clone();
    let mut designs: Vec<Design> = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let per: Vec<(Option<f64>, String)> = grids
                .iter()
                .map(|g| cell(g, k).map_or((None, "missing".into()), |c| (c.result, c.status)))
                .collect();
            let objective = if per.iter().all(|p| p.0.is_some()) {
                per.iter().filter_map(|p| p.0).reduce(f64::min)
            } else {
                None
            };
            designs.push(Design {
                k_px: xs[i],
                k_py: ys[j],
                v_instability: per.iter().map(|p| p.0).collect(),
                kind: per.into_iter().map(|p| p.1).collect(),
                objective,
            });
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
        .ok_or("no design of the grid has an instability speed for every wheel state")?;
    // Nelder-Mead from the best cell and its neighbours on the grid.
    let refine_started = std::time::Instant::now();
    let (bi, bj) = (best_k % nx, best_k / nx);
    let step = |i: usize, n: usize| if i + 1 < n { i + 1 } else { i - 1 };
    let simplex = [
        (xs[bi], ys[bj]),
        (xs[step(bi, nx)], ys[bj]),
        (xs[bi], ys[step(bj, ny)]),
    ];
    let refined = if a.refine >= 3 {
        nelder_mead(
            &|x, y| evaluate(&states, x, y),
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
    let optimum = designs
        .iter()
        .chain(&refined)
        .filter(|d| d.objective.is_some())
        .max_by(|p, q| {
            p.objective
                .unwrap_or(f64::NEG_INFINITY)
                .total_cmp(&q.objective.unwrap_or(f64::NEG_INFINITY))
        })
        .cloned()
        .expect("the grid has a best design");
    let v_opt = optimum.objective.unwrap_or(f64::NAN);
    // Regions within 1 and 5 m/s of the optimum: contours of the grid's objective [MN/m].
    let (sx, _) = Param::K_px.display();
    let (sy, _) = Param::K_py.display();
    let gx: Vec<f64> = xs.iter().map(|x| x * sx).collect();
    let gy: Vec<f64> = ys.iter().map(|y| y * sy).collect();
    let objective: Vec<Option<f64>> = designs.iter().map(|d| d.objective).collect();
    let region = |margin: f64| {
        let lines = contour_lines(&gx, &gy, &objective, v_opt - margin);
        let cells: Vec<(f64, f64)> = designs
            .iter()
            .filter(|d| d.objective.is_some_and(|o| o >= v_opt - margin))
            .map(|d| (d.k_px, d.k_py))
            .collect();
        (lines, cells)
    };
    let (r1, c1) = region(1.0);
    let (r5, c5) = region(5.0);
    // The paper's matched box: its centre and corners.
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
    let paper: Vec<Design> = corners
        .iter()
        .map(|&(x, y)| evaluate(&states, x, y))
        .collect();
    let paper_worst = paper
        .iter()
        .map(|d| d.objective.unwrap_or(f64::NEG_INFINITY))
        .fold(f64::INFINITY, f64::min);
    // Outputs.
    let mut header = vec!["K_px".to_string(), "K_py".into(), "objective".into()];
    for n in &names {
        header.push(format!("v_instability_{n}"));
        header.push(format!("kind_{n}"));
    }
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = |ds: &[Design]| {
        let mut csv = Csv::new(&hdr);
        for d in ds {
            let mut row = vec![f(d.k_px), f(d.k_py), opt(d.objective.map(f))];
            for (v, k) in d.v_instability.iter().zip(&d.kind) {
                row.push(opt(v.map(f)));
                row.push(k.clone());
            }
            csv.row(row);
        }
        csv
    };
    rows(&designs).write(&a.output.out.join("surface.csv"))?;
    // Where families end: the jumps between neighbouring designs.
    let family_ends = jumps(&designs, nx, ny, a.jump);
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
    rows(&refined).write(&a.output.out.join("refine.csv"))?;
    let polys = |ls: &[Vec<(f64, f64)>]| -> Vec<Vec<(f64, f64)>> {
        ls.iter()
            .map(|l| l.iter().map(|(x, y)| (x / sx, y / sy)).collect())
            .collect()
    };
    let json = serde_json::json!({
        "wheels": names,
        "k_px_box": kpx,
        "k_py_box": kpy,
        "grid": a.grid,
        "optimum": optimum,
        "optimum_from": if designs.iter().any(|d| d.k_px == optimum.k_px && d.k_py == optimum.k_py) { "grid" } else { "refinement" },
        "within_1_ms": { "contours_N_per_m": polys(&r1), "grid_cells": c1 },
        "within_5_ms": { "contours_N_per_m": polys(&r5), "grid_cells": c5 },
        "paper_box": { "k_px": PAPER_KPX, "k_py": PAPER_KPY, "centre_and_corners": paper, "worst": paper_worst },
        "family_ends": { "threshold_m_s": a.jump, "neighbour_pairs": pairs, "per_state": ends_per_state },
        "refinement": { "evaluations": refined.len(), "wall_time_s": refine_wall },
        "grid_wall_time_s": grid_wall,
        "wall_time_s": started.elapsed().as_secs_f64(),
    });
    crate::output::write_json(&a.output.out.join("match.json"), &json)?;
    draw(a, &names, &grids, &designs, &optimum, &r1)?;
    crate::output::write_run_meta(&a.output.out, "match")?;
    if a.json {
        crate::output::print_json(&json)?;
        return Ok(());
    }
    let per = |d: &Design| -> String {
        names
            .iter()
            .zip(d.v_instability.iter().zip(&d.kind))
            .map(|(n, (v, k))| {
                format!(
                    "{n} {} ({k})",
                    v.map_or("-".to_string(), |v| format!("{v:.2}"))
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    crate::say!(
        "optimum: K_px = {:.3} MN/m, K_py = {:.3} MN/m, instability speed {v_opt:.2} m/s ({})",
        optimum.k_px * 1e-6,
        optimum.k_py * 1e-6,
        per(&optimum)
    );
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
    crate::say!("within 1 m/s of it: {}", span(&c1));
    crate::say!("within 5 m/s of it: {}", span(&c5));
    crate::say!(
        "the paper's box (K_px 18-22, K_py 6-6.5 MN/m): centre {}; worst of centre and corners {paper_worst:.2} m/s",
        per(&paper[0])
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

/// Per wheel state and for the minimum: the colour map with contours every 5 m/s, the cells
/// whose value is the onset (not period 1) marked, the optimum and the 1 m/s region, the
/// paper's box.
fn draw(
    a: &MatchArgs,
    names: &[&str],
    grids: &[Grid],
    designs: &[Design],
    optimum: &Design,
    r1: &[Vec<(f64, f64)>],
) -> Result<(), String> {
    let (sx, _) = Param::K_px.display();
    let (sy, _) = Param::K_py.display();
    let decorate = |m: ScalarMap| -> ScalarMap {
        let mut m = m
            .with_contour_step(5.0)
            .with_point(
                format!("optimum {:.1} m/s", optimum.objective.unwrap_or(f64::NAN)),
                (optimum.k_px * sx, optimum.k_py * sy),
            )
            .with_box(
                "the paper's matched box",
                (PAPER_KPX.0 * sx, PAPER_KPX.1 * sx),
                (PAPER_KPY.0 * sy, PAPER_KPY.1 * sy),
            );
        for (k, l) in r1.iter().enumerate() {
            let label = if k == 0 {
                "within 1 m/s of the optimum (min over the wheels)"
            } else {
                ""
            };
            m = m.with_polygon(label, l.clone());
        }
        m
    };
    for (g, name) in grids.iter().zip(names) {
        let mut m = scalar_map(&g.spec, &g.lines)?;
        m.axes.title = format!("Instability speed, {name} wheels");
        save_scalar_map(&decorate(m), &a.output.out.join(format!("surface_{name}")))
            .map_err(|e| e.to_string())?;
    }
    let f0 = &grids[0].field;
    let values: Vec<Option<f64>> = designs.iter().map(|d| d.objective).collect();
    let markers: Vec<Marker> = designs
        .iter()
        .filter(|d| d.kind.iter().any(|k| k == "onset-not-period-1"))
        .map(|d| Marker::new(d.k_px * sx, d.k_py * sy))
        .collect();
    let m = ScalarMap::new(
        MapAxes::new(
            format!(
                "Instability speed, the smaller of {} wheels",
                names.join(" and ")
            ),
            "K_px [MN/m]",
            "K_py [MN/m]",
            f0.x.clone(),
            f0.y.clone(),
        ),
        values,
        "v_instability [m/s]",
    )
    .with_markers(markers)
    .with_marker_label("a wheel state's onset not period 1 (value = its v_L)")
    .with_no_value_label("no value (error)");
    save_scalar_map(&decorate(m), &a.output.out.join("surface_min")).map_err(|e| e.to_string())?;
    Ok(())
}
