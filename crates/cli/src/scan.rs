//! `huntmap scan scans/X.toml`: a parameter plane into a region map. The scan engine
//! (`huntmap_scan::request`) runs it: lines of the ramped axis in parallel, each finished line
//! checkpointed in `map.bin`, a stopped scan resumed by the same command to the same bytes as an
//! uninterrupted one, the critical curves computed once at the end and stored beside the map.
//! This parses the command, calls the engine and writes the outputs.

use crate::output::{claim, f, f7, git_commit, opt, staged, write_json, Csv, LOCK_FILE};
use clap::Args;
use huntmap_scan::grid::evaluations;
use huntmap_scan::request::{
    default_out, merge_shards, Finished, Progress, RunInfo, ScanHooks, ScanOutcome, ScanRequest,
};
use huntmap_scan::scanfile::parse;
use huntmap_scan::{region_label, set_label, LineResult, ScanSpec};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The scan file and the output directory of a command that runs a scan (`scan`, and `slurm`,
/// whose jobs run it as shards).
#[derive(Args, Debug)]
pub struct ScanFile {
    /// The scan file (TOML), e.g. scans/quick-vkpy.toml.
    pub file: PathBuf,
    /// Output directory (default: results/<name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl ScanFile {
    /// The scan file's text and its parse (the error names the file).
    pub fn read(&self) -> Result<(String, ScanSpec), String> {
        let text = std::fs::read_to_string(&self.file)
            .map_err(|e| format!("scan file {}: {e}", self.file.display()))?;
        let spec = parse(&text).map_err(|e| format!("scan file {}: {e}", self.file.display()))?;
        Ok((text, spec))
    }

    /// --out, or `results/<name>` of the scan `spec`.
    pub fn out_dir(&self, spec: &ScanSpec) -> PathBuf {
        self.out.clone().unwrap_or_else(|| default_out(spec))
    }
}

#[derive(Args, Debug)]
pub struct ScanArgs {
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub scan: ScanFile,
    /// Ignore a checkpoint in the output directory and start afresh.
    #[arg(long)]
    pub fresh: bool,
    /// Replace the results of another scan (a map.bin made from a different scan file) in the
    /// output directory.
    #[arg(long)]
    pub force: bool,
    /// Compute at most N lines in this run, then stop (the next run resumes).
    #[arg(long, value_name = "N")]
    pub max_lines: Option<usize>,
    /// Compute only shard I of N (the lines j with j % N == I) into shard-I-of-N.bin in the
    /// output directory; `huntmap merge` combines the shards.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Run a scan larger than 1e6 cells (its estimated time is printed).
    #[arg(long)]
    pub yes: bool,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The results directory holding shard-I-of-N.bin files (e.g. results/<name>).
    pub dir: PathBuf,
    /// Replace the results of another scan (a map.bin made from a different scan file) in the
    /// directory.
    #[arg(long)]
    pub force: bool,
}

/// The engine's notes on stderr and its progress as a bar (drawn only on a terminal).
#[derive(Default)]
struct Bar(OnceLock<ProgressBar>);

impl Progress for Bar {
    fn note(&self, line: &str) {
        eprintln!("{line}");
    }
    fn start(&self, total: u64, done: u64) {
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cells  {per_sec}  {elapsed} elapsed, {eta} left",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_position(done);
        bar.reset_eta();
        let _ = self.0.set(bar);
    }
    fn cell(&self) {
        if let Some(b) = self.0.get() {
            b.inc(1);
        }
    }
    fn finish(&self) {
        if let Some(b) = self.0.get() {
            b.finish_and_clear();
        }
    }
}

pub fn run(a: &ScanArgs) -> Result<(), String> {
    let (text, spec) = a.scan.read()?;
    let bar = Bar::default();
    let plan = ScanRequest {
        text,
        spec,
        scan_file: a.scan.file.display().to_string(),
        out: a.scan.out.clone(),
        threads: a.threads,
        fresh: a.fresh,
        force: a.force,
        max_lines: a.max_lines,
        shard: a.shard.clone(),
        yes: a.yes,
    }
    .check(&bar)?;
    // Held until the scan returns: a second run into the same folder is refused.
    let lock = plan.lock().unwrap_or_else(|| LOCK_FILE.to_string());
    let _claim = claim(&plan.out, "scan", &lock, a.force)?;
    let hooks = ScanHooks {
        objective: objective(&plan.req.spec),
        curves: &crate::curves_out::compute,
        progress: &bar,
    };
    match plan.run(&hooks)? {
        ScanOutcome::Stopped { done, owned, wall } => eprintln!(
            "scan: stopped with {done} of {owned} lines done ({wall:.1} s); run the same command to resume"
        ),
        ScanOutcome::ShardDone {
            id,
            done,
            computed,
            wall,
        } => eprintln!(
            "scan {}: shard {id} done ({done} lines, {computed} computed in {wall:.1} s), written to {}; combine the shards with huntmap merge {}",
            plan.req.spec.name,
            plan.map_path.display(),
            plan.out.display()
        ),
        ScanOutcome::Finished(f) => {
            write_results(&plan.out, &f).map_err(|e| plan.outputs_failed(&e))?
        }
    }
    Ok(())
}

/// What the centre check and the extension did, over every cell of every start: cells the
/// first record left without a period (`unresolved_before`) and those still unresolved at the
/// end, SHM answers replaced because the centred equilibrium is unstable, cells left as an
/// unstable equilibrium, and the simulated time the extensions cost.
fn cell_checks(lines: &[Option<LineResult>]) -> serde_json::Value {
    use huntmap_scan::classify::Kind;
    let cells: Vec<&huntmap_scan::Cell> =
        lines.iter().flatten().flat_map(|l| l.all_cells()).collect();
    let count = |f: &dyn Fn(&huntmap_scan::Cell) -> bool| cells.iter().filter(|c| f(c)).count();
    let simulated: f64 = cells.iter().map(|c| c.simulated).sum();
    let extended: f64 = cells.iter().map(|c| c.extended).sum();
    serde_json::json!({
        "cells": cells.len(),
        "unresolved_before": count(&|c| c.first_kind == Kind::Unresolved),
        "unresolved_after": count(&|c| c.attractor.kind == Kind::Unresolved),
        "shm_replaced": count(&|c| c.first_kind == Kind::Stationary && c.attractor.kind != Kind::Stationary),
        "unstable_equilibrium": count(&|c| c.attractor.kind == Kind::UnstableEquilibrium),
        "extended_cells": count(&|c| c.extended > 0.0),
        "simulated_s": simulated,
        "extension_simulated_s": extended,
    })
}

/// The evaluator of the scan's scalar objective (None for the classes).
fn objective(spec: &ScanSpec) -> Option<&'static huntmap_scan::grid::LineObjective> {
    match spec.objective {
        huntmap_scan::objective::Objective::Classes => None,
        huntmap_scan::objective::Objective::Disturbance(_) => {
            Some(&huntmap_analysis::disturbance::scan_line)
        }
        huntmap_scan::objective::Objective::Instability(_) => {
            Some(&huntmap_analysis::speeds::scan_line)
        }
    }
}

/// Writes a finished scan's meta.json: the scan, the run and the map's fingerprint, with the
/// keys `own` of its objective (the keys are written sorted by name).
fn write_meta(
    out: &Path,
    spec: &ScanSpec,
    map: &huntmap_scan::StoredMap,
    run: &RunInfo,
    own: serde_json::Value,
) -> Result<(), String> {
    let mut meta = serde_json::json!({
        "name": spec.name,
        "description": spec.description,
        "scan_file": run.scan_file,
        "preset": spec.preset,
        "params": spec.params,
        "x": spec.x, "y": spec.y,
        "ramped_axis": spec.ramp,
        "simulation": spec.sim,
        "huntmap_version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(),
        "threads": run.threads,
        "wall_time_s": run.wall,
        "lines_resumed": run.resumed,
        "lines_computed": run.computed,
        "merged_shards": run.shards,
        "rhs_evaluations": run.rhs_evaluations,
        "fingerprint": format!("{:016x}", map.fingerprint),
    });
    if let (Some(all), serde_json::Value::Object(own)) = (meta.as_object_mut(), own) {
        all.extend(own);
    }
    write_json(&out.join("meta.json"), &meta)
}

/// The outputs of a finished scan with a scalar objective: values.csv, lines.csv, the colour
/// map and meta.json.
fn write_scalar_results(
    out: &Path,
    spec: &ScanSpec,
    map: &huntmap_scan::StoredMap,
    run: &RunInfo,
) -> Result<(), String> {
    crate::scalar_out::write_tables(out, spec, &map.lines)?;
    staged(out, |dir| crate::scalar_out::draw(dir, spec, &map.lines))?;
    let cells: Vec<&huntmap_scan::objective::ScalarCell> = map
        .lines
        .iter()
        .flatten()
        .filter_map(|l| l.scalar.as_ref())
        .flat_map(|s| &s.cells)
        .collect();
    let mut statuses = std::collections::BTreeMap::<String, usize>::new();
    for c in &cells {
        *statuses.entry(c.status.clone()).or_default() += 1;
    }
    let simulations: usize = cells.iter().map(|c| c.simulations).sum();
    write_meta(
        out,
        spec,
        map,
        run,
        serde_json::json!({
            "objective": spec.objective,
            "cells": cells.len(),
            "statuses": statuses,
            "simulations": simulations,
            "simulations_per_cell": if cells.is_empty() { 0.0 } else { simulations as f64 / cells.len() as f64 },
        }),
    )?;
    let sims = if matches!(
        spec.objective,
        huntmap_scan::objective::Objective::Disturbance(_)
    ) {
        format!(" ({simulations} simulations)")
    } else {
        String::new()
    };
    eprintln!(
        "scan {}: {} cells{sims} in {:.1} s on {} threads, written to {}",
        spec.name,
        cells.len(),
        run.wall,
        run.threads.unwrap_or(1),
        out.display()
    );
    Ok(())
}

/// The outputs of a finished scan: cells.csv, boundaries.csv, critical.csv, the region maps
/// and meta.json.
fn write_results(out: &Path, f: &Finished) -> Result<(), String> {
    let (spec, map, run) = (&f.spec, &f.map, &f.run);
    if !spec.objective.is_classes() {
        return write_scalar_results(out, spec, map, run);
    }
    let cells_per_line = spec.axes().0.points * (1 + usize::from(spec.both) + spec.starts.len());
    let wall = run.wall;
    let ev = evaluations(spec, &map.lines);
    write_cells(out, spec, &map.lines)?;
    write_boundaries(out, spec, &map.lines)?;
    if let Some(c) = &f.curves {
        crate::curves_out::write_critical(out, spec, c)?;
    }
    staged(out, |dir| {
        crate::plot_cmd::draw(dir, spec, &map.lines, f.curves.as_ref())
    })?;
    let cells_computed = run.computed * cells_per_line;
    let own = serde_json::json!({
        "direction": if spec.both { "both" } else if spec.up { "up" } else { "down" },
        "starts": spec.starts.iter().map(|x| huntmap_model::state::NAMES.iter().zip(x).filter(|(_, v)| **v != 0.0).map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>()).collect::<Vec<_>>(),
        "extend_cap": spec.extend_cap,
        "centre_cap": spec.centre_cap,
        "cell_checks": cell_checks(&map.lines),
        "checks_thread_s": run.extension_cpu_s,
        "first_transient": spec.first_transient,
        "classify": spec.cls,
        "refine_tolerance": spec.refine_tol,
        "wheelsets": spec.wheelsets.iter().map(|w| w + 1).collect::<Vec<_>>(),
        "cells_per_s": if wall > 0.0 && run.shards.is_none() { (cells_computed as f64) / wall } else { 0.0 },
        "evaluations": ev,
    });
    write_meta(out, spec, map, run, own)?;
    match run.shards {
        None => eprintln!(
            "scan {}: {} cells + {} refinement evaluations (uniform grid to the same tolerance: {}) in {:.1} s on {} threads, written to {}",
            spec.name,
            ev.grid_cells,
            ev.refine_evals,
            ev.uniform_equivalent,
            wall,
            run.threads.unwrap_or(1),
            out.display()
        ),
        Some(n) => eprintln!(
            "merge {}: {n} shards, {} cells + {} refinement evaluations, written to {}",
            spec.name,
            ev.grid_cells,
            ev.refine_evals,
            out.display()
        ),
    }
    Ok(())
}

/// `huntmap merge results/<name>`: checks the shards and writes map.bin, critical.bin and the
/// usual outputs, the same bytes as an unsharded scan.
pub fn merge(a: &MergeArgs) -> Result<(), String> {
    if !a.dir.is_dir() {
        return Err(format!(
            "cannot read {}: no such directory",
            a.dir.display()
        ));
    }
    let _claim = claim(&a.dir, "scan", LOCK_FILE, a.force)?;
    let merged = merge_shards(&a.dir, a.force)?;
    write_results(&a.dir, &merged)
}

fn joined(v: &[f64]) -> String {
    v.iter().map(|x| f7(*x)).collect::<Vec<_>>().join(";")
}

/// `cells.csv`: one row per cell, distinct attractor of the cell and mapped wheelset.
/// `attractor` numbers the cell's distinct attractors (0: the primary ramp's, the map of the
/// paper's convention), `starts` lists the starts that reached it ("up", "down", "start1", ..),
/// `mirror_pair` says its mirror image was reached too (folded into the row), `set` is the
/// cell's coexistence label. Lists of values have 7 digits (map.bin has them in full); a
/// stationary attractor has no sigma_t values.
fn write_cells(dir: &Path, spec: &ScanSpec, lines: &[Option<LineResult>]) -> Result<(), String> {
    let (ramp, line) = spec.axes();
    let mut csv = Csv::new(&[
        "line",
        "cell",
        line.param.name(),
        ramp.param.name(),
        "attractor",
        "starts",
        "mirror_pair",
        "wheelset",
        "label",
        "set",
        "symbol",
        "kind",
        "n",
        "p",
        "q",
        "symmetric",
        "period",
        "lyapunov",
        "growth",
        "max_abs_y",
        "impact_velocities_right",
        "impact_velocities_left",
        "sigma_t",
    ]);
    for l in lines.iter().flatten() {
        for (i, c) in l.cells.iter().enumerate() {
            let found = l.distinct(i, spec.up);
            for (k, fd) in found.iter().enumerate() {
                let a = fd.attractor;
                let starts: Vec<String> = fd.starts.iter().map(|s| s.name()).collect();
                for &w in &spec.wheelsets {
                    let ws = &a.wheelsets[w];
                    csv.row([
                        l.index.to_string(),
                        i.to_string(),
                        f(l.value),
                        f(c.value),
                        k.to_string(),
                        starts.join(";"),
                        fd.mirror_pair.to_string(),
                        (w + 1).to_string(),
                        region_label(a, w),
                        set_label(&found, w),
                        ws.symbol.clone(),
                        serde_json::to_value(a.kind)
                            .ok()
                            .and_then(|v| v.as_str().map(str::to_string))
                            .unwrap_or_default(),
                        opt(a.n),
                        opt(ws.p),
                        opt(ws.q),
                        opt(ws.symmetric),
                        opt(a.period.map(f)),
                        opt(a.lyapunov.map(f)),
                        opt(a.growth.map(f)),
                        f(ws.max_abs_y),
                        joined(&ws.impact_velocities_right),
                        joined(&ws.impact_velocities_left),
                        joined(&a.sigma_t),
                    ]);
                }
            }
        }
    }
    csv.write(&dir.join("cells.csv"))
}

/// `boundaries.csv`: every refined class change.
fn write_boundaries(
    dir: &Path,
    spec: &ScanSpec,
    lines: &[Option<LineResult>],
) -> Result<(), String> {
    let (ramp, line) = spec.axes();
    let r = ramp.param.name();
    let mut csv = Csv::new(&[
        "direction",
        "wheelset",
        line.param.name(),
        r,
        &format!("{r}_from"),
        &format!("{r}_to"),
        "before",
        "after",
    ]);
    let primary = if spec.up { "up" } else { "down" };
    for l in lines.iter().flatten() {
        let both = l.boundaries.iter().map(|b| (primary, b));
        for (dir, b) in both.chain(l.down_boundaries.iter().map(|b| ("down", b))) {
            csv.row([
                dir.to_string(),
                (b.wheelset + 1).to_string(),
                f(b.line_value),
                f(b.at()),
                f(b.from),
                f(b.to),
                b.before.clone(),
                b.after.clone(),
            ]);
        }
    }
    csv.write(&dir.join("boundaries.csv"))
}
