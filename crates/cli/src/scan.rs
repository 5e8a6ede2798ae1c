//! `huntmap scan scans/X.toml`: a parameter plane into a region map. Lines of the ramped axis run
//! in parallel, each finished line is checkpointed in `map.bin`; a stopped scan rerun with the
//! same command resumes and ends with the same bytes as an uninterrupted one.

use crate::output::{claim, f, f7, git_commit, opt, staged, write_json, Csv};
use clap::Args;
use huntmap_scan::grid::{evaluations, run_lines_with, Control};
use huntmap_scan::scanfile::parse;
use huntmap_scan::shard::{self, ShardFile, ShardId};
use huntmap_scan::store::{self, Journal, StoreError, StoredMap};
use huntmap_scan::{region_label, set_label, LineResult, ScanError, ScanSpec};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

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
        self.out
            .clone()
            .unwrap_or_else(|| Path::new("results").join(&spec.name))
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

/// The most worker threads: 4 per core, and never above 1024.
fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).min(1024)
}

/// CPU seconds per second of simulated time, measured on scans/quick-vkpy.toml (253 cells of
/// 10 s transient + 10 s record, 11 first transients of 40 s: 10.5 s on one thread, with the
/// refinement), about 2e-3.
const CPU_PER_SIMULATED_S: f64 = 2e-3;

/// Cells above which a scan runs only with --yes.
const MAX_CELLS_UNASKED: f64 = 1e6;

/// Refuses a scan of more than `MAX_CELLS_UNASKED` cells without --yes, saying how long it would
/// take; prints the estimate for one above 1e5 cells.
fn check_size(spec: &ScanSpec, lines: usize, threads: usize, yes: bool) -> Result<(), String> {
    let (ramp, _) = spec.axes();
    let cells = lines as f64 * ramp.points as f64;
    let simulated =
        cells * (spec.sim.transient + spec.sim.record) + lines as f64 * spec.first_transient;
    let hours = simulated * CPU_PER_SIMULATED_S / 3600.0;
    let estimate = format!(
        "{} cells, about {} CPU hours ({} h on {threads} threads, at {CPU_PER_SIMULATED_S:e} s of CPU per simulated second)",
        huntmap_model::error::short(cells),
        huntmap_model::error::short((hours * 10.0).round() / 10.0),
        huntmap_model::error::short((hours / threads as f64 * 10.0).round() / 10.0),
    );
    if cells > MAX_CELLS_UNASKED && !yes {
        return Err(format!(
            "scan of {estimate}: more than 1e6 cells; add --yes to run it, or use fewer points"
        ));
    }
    if cells > 1e5 {
        eprintln!("scan: {estimate}");
    }
    Ok(())
}

pub fn run(a: &ScanArgs) -> Result<(), String> {
    let (text, spec) = a.scan.read()?;
    if a.threads == Some(0) {
        return Err("--threads 0: must be at least 1".into());
    }
    if let Some(t) = a.threads.filter(|&t| t > max_threads()) {
        return Err(format!(
            "--threads {t}: at most {} (4 per core of this machine, at most 1024)",
            max_threads()
        ));
    }
    let shard_id = a.shard.as_deref().map(ShardId::parse).transpose()?;
    let n_lines = spec.axes().1.points;
    if let Some(id) = shard_id.filter(|id| id.count > n_lines) {
        return Err(format!(
            "--shard {id}: N = {} is above the scan's {n_lines} lines (a shard would own no line)",
            id.count
        ));
    }
    let n_owned_lines =
        shard_id.map_or(n_lines, |id| (n_lines + id.count - 1 - id.index) / id.count);
    let threads_est = a.threads.unwrap_or_else(|| rayon::current_num_threads());
    check_size(&spec, n_owned_lines, threads_est, a.yes)?;
    let out = a.scan.out_dir(&spec);
    // Held until the scan returns: a second run into the same folder is refused.
    let lock = shard_id.map_or(crate::output::LOCK_FILE.to_string(), |id| {
        format!(".{}.lock", id.file_name())
    });
    let _claim = claim(&out, "scan", &lock, a.force)?;
    let map_path = match shard_id {
        Some(id) => out.join(id.file_name()),
        None => out.join("map.bin"),
    };
    let fingerprint = spec.fingerprint();
    let mut lines: Vec<Option<LineResult>> = vec![None; n_lines];
    // Never overwrite another scan's results unasked (a damaged map.bin is recomputed below).
    if !a.force {
        if let Ok(Some(m)) = store::load(&out.join("map.bin")) {
            if m.fingerprint != fingerprint {
                return Err(format!(
                    "{} holds the results of another scan (its map.bin was made from a different scan file); use --force to replace them, or another --out",
                    out.display()
                ));
            }
        }
        // Nor mix shards of two scan files in one folder (merge would refuse them only later).
        if let Some(other) = shard::shard_paths(&out)?
            .into_iter()
            .find(|p| *p != map_path)
        {
            if let Ok(Some(s)) = shard::load(&other) {
                if s.map.fingerprint != fingerprint {
                    return Err(format!(
                        "{} holds shards of another scan ({} was made from a different scan file); use --force to add to them anyway, or another --out",
                        out.display(),
                        other.display()
                    ));
                }
            }
        }
    }
    if !a.fresh {
        let loaded = match shard_id {
            None => store::load(&map_path),
            Some(id) => shard::load(&map_path).map(|s| {
                s.filter(|s| {
                    let same = s.version == shard::VERSION && s.shard == id;
                    if !same {
                        eprintln!(
                            "scan: {} was written by huntmap {} as shard {}; starting it afresh",
                            map_path.display(),
                            s.version,
                            s.shard
                        );
                    }
                    same
                })
                .map(|s| s.map)
            }),
        };
        match loaded {
            Ok(Some(m)) if m.fingerprint == fingerprint && m.lines.len() == n_lines => {
                let done = m.lines.iter().filter(|l| l.is_some()).count();
                if done > 0 {
                    eprintln!(
                        "scan: resuming from {}: {done} of {n_lines} lines done",
                        map_path.display()
                    );
                }
                lines = m.lines;
            }
            Ok(Some(_)) => eprintln!(
                "scan: {} holds another scan (the scan file changed); starting afresh",
                map_path.display()
            ),
            Ok(None) => {}
            Err(e @ StoreError::Corrupt { .. }) => {
                eprintln!("scan: warning: {e}; its lines are recomputed")
            }
            Err(e) => return Err(e.to_string()),
        }
    }
    // Lines finished after the checkpoint was last written whole.
    let replayed = if a.fresh {
        store::Replayed::default()
    } else {
        store::replay(&map_path, fingerprint, &mut lines).map_err(|e| e.to_string())?
    };
    if let Some(d) = &replayed.damaged {
        eprintln!("scan: warning: {d}; the lines after it are recomputed");
    }
    if replayed.applied > 0 {
        eprintln!(
            "scan: {} lines from {}",
            replayed.applied,
            store::journal_path(&map_path).display()
        );
    }
    if let Some(id) = shard_id {
        // Only the shard's own lines count (a shard file never holds others).
        for (j, l) in lines.iter_mut().enumerate() {
            if !id.owns(j) {
                *l = None;
            }
        }
    }
    let owned = |j: usize| shard_id.map_or(true, |id| id.owns(j));
    let n_owned = (0..n_lines).filter(|&j| owned(j)).count();
    let threads = a.threads.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("--threads: {e}"))?;
    let threads = pool.current_num_threads();
    let cells_per_line = spec.axes().0.points * (1 + usize::from(spec.both) + spec.starts.len());
    let total = (n_owned * cells_per_line) as u64;
    let resumed = lines.iter().filter(|l| l.is_some()).count();
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} cells  {per_sec}  {elapsed} elapsed, {eta} left",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_position((resumed * cells_per_line) as u64);
    bar.reset_eta();
    let scan_file = a.scan.file.display().to_string();
    let save = |m: &StoredMap| -> Result<(), StoreError> {
        match shard_id {
            None => store::save(&map_path, m),
            Some(id) => shard::save(
                &map_path,
                &ShardFile {
                    version: shard::VERSION.into(),
                    shard: id,
                    scan_file: scan_file.clone(),
                    map: m.clone(),
                },
            ),
        }
    };
    let map0 = StoredMap {
        spec_text: text.clone(),
        fingerprint,
        lines: lines.clone(),
    };
    // The journal is emptied below: what it held goes into the checkpoint first.
    if replayed.applied > 0 {
        save(&map0).map_err(|e| kept(&e, &map_path))?;
    }
    let state = Mutex::new(Checkpoint {
        journal: Journal::create(&map_path).map_err(|e| kept(&e, &map_path))?,
        map: map0,
        // What the checkpoint file already holds counts as folded (unless it is replaced).
        folded: if a.fresh {
            0
        } else {
            std::fs::metadata(&map_path).map_or(0, |m| m.len())
        },
    });
    let line_done = |l: &LineResult| -> Result<(), ScanError> {
        let mut guard = state
            .lock()
            .map_err(|_| ScanError::Other("checkpoint lock poisoned".into()))?;
        let c = &mut *guard;
        c.map.lines[l.index] = Some(l.clone());
        let failed = |e: StoreError| ScanError::Other(kept(&e, &map_path));
        c.journal.append(fingerprint, l).map_err(failed)?;
        // Fold the journal into the checkpoint after the first line (so that the results
        // directory says at once whose it is) and whenever it outgrows what was folded
        // before: whole rewrites then cost a bounded multiple of the final map's size.
        if c.folded == 0 || c.journal.bytes() > c.folded.max(JOURNAL_FOLD_MIN) {
            save(&c.map).map_err(failed)?;
            c.folded += c.journal.bytes();
            c.journal = Journal::create(&map_path).map_err(failed)?;
        }
        Ok(())
    };
    let control = match a.max_lines {
        Some(n) => Control::with_budget(n),
        None => Control::default(),
    };
    let started = Instant::now();
    let w0 = huntmap_ode::work();
    let x0 = huntmap_scan::cell::extension_cpu_s();
    let lines = pool
        .install(|| {
            run_lines_with(
                &spec,
                lines,
                &owned,
                objective(&spec),
                &control,
                &|| bar.inc(1),
                &line_done,
            )
        })
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let map = StoredMap {
        spec_text: text,
        fingerprint,
        lines,
    };
    save(&map).map_err(|e| kept(&e, &map_path))?;
    let journal = state
        .into_inner()
        .map_err(|_| "checkpoint lock poisoned".to_string())?
        .journal;
    journal.remove().map_err(|e| e.to_string())?;
    let done = (0..n_lines)
        .filter(|&j| owned(j) && map.lines[j].is_some())
        .count();
    let computed = done - resumed;
    if done < n_owned {
        eprintln!(
            "scan: stopped with {done} of {n_owned} lines done ({:.1} s); run the same command to resume",
            wall
        );
        return Ok(());
    }
    if let Some(id) = shard_id {
        eprintln!(
            "scan {}: shard {id} done ({done} lines, {computed} computed in {wall:.1} s), written to {}; combine the shards with huntmap merge {}",
            spec.name,
            map_path.display(),
            out.display()
        );
        return Ok(());
    }
    let run = RunInfo {
        scan_file: scan_file.clone(),
        threads: Some(threads),
        wall,
        resumed,
        computed,
        shards: None,
        rhs_evaluations: Some(huntmap_ode::work().since(w0)),
        extension_cpu_s: Some(huntmap_scan::cell::extension_cpu_s() - x0),
    };
    write_results(&out, &spec, &map, &run).map_err(|e| {
        format!(
            "{e}; the finished map is saved in {}: run the same command again to write the outputs",
            map_path.display()
        )
    })
}

/// The journal is folded into the checkpoint file when it is larger than this and than all
/// the journal bytes folded before.
const JOURNAL_FOLD_MIN: u64 = 1 << 20;

/// A scan's checkpoint while it runs: the map so far, the journal of the lines finished since
/// the checkpoint file was last written whole, and the journal bytes folded into it so far.
struct Checkpoint {
    map: StoredMap,
    journal: Journal,
    folded: u64,
}

/// A failed checkpoint write, in one line: what failed, and that the previous checkpoint (if
/// any) is untouched, so the same command resumes from it.
fn kept(e: &StoreError, map_path: &Path) -> String {
    format!(
        "{e}; {} keeps the lines saved before: run the same command again to resume",
        map_path.display()
    )
}

/// How a finished map came about, for meta.json.
struct RunInfo {
    scan_file: String,
    threads: Option<usize>,
    wall: f64,
    resumed: usize,
    computed: usize,
    shards: Option<usize>,
    /// Right-hand-side evaluations of this run (the lines computed; none for a merge).
    rhs_evaluations: Option<huntmap_ode::Work>,
    /// Thread time (summed over workers) after each cell's first simulation (centre checks, extensions, Lyapunov split)
    /// in this run (none for a merge) [s].
    extension_cpu_s: Option<f64>,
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
    map: &StoredMap,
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
    map: &StoredMap,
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

/// The outputs of a finished scan: cells.csv, boundaries.csv, the region maps and meta.json.
fn write_results(
    out: &Path,
    spec: &ScanSpec,
    map: &StoredMap,
    run: &RunInfo,
) -> Result<(), String> {
    if !spec.objective.is_classes() {
        return write_scalar_results(out, spec, map, run);
    }
    let cells_per_line = spec.axes().0.points * (1 + usize::from(spec.both) + spec.starts.len());
    let wall = run.wall;
    let ev = evaluations(spec, &map.lines);
    write_cells(out, spec, &map.lines)?;
    write_boundaries(out, spec, &map.lines)?;
    let done: Vec<LineResult> = map.lines.iter().flatten().cloned().collect();
    let curves = huntmap_analysis::critical_curves::critical_curves(spec, &done);
    if let Some(c) = &curves {
        write_critical(out, spec, c)?;
    }
    staged(out, |dir| {
        crate::plot_cmd::draw(dir, spec, &map.lines, curves.as_ref())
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

/// `huntmap merge results/<name>`: checks the shards and writes map.bin and the usual outputs,
/// the same bytes as an unsharded scan.
pub fn merge(a: &MergeArgs) -> Result<(), String> {
    let started = Instant::now();
    if !a.dir.is_dir() {
        return Err(format!(
            "cannot read {}: no such directory",
            a.dir.display()
        ));
    }
    let _claim = claim(&a.dir, "scan", crate::output::LOCK_FILE, a.force)?;
    let (map, scan_file) = shard::merge(&a.dir)?;
    // Never replace another scan's finished map unasked (as scan refuses the same).
    if !a.force {
        if let Ok(Some(m)) = store::load(&a.dir.join("map.bin")) {
            if m.fingerprint != map.fingerprint {
                return Err(format!(
                    "{} holds the results of another scan (its map.bin was made from a different scan file than the shards); use --force to replace them",
                    a.dir.display()
                ));
            }
        }
    }
    let spec = parse(&map.spec_text).map_err(|e| format!("scan file stored in the shards: {e}"))?;
    if spec.fingerprint() != map.fingerprint {
        return Err(format!(
            "the shards in {} were made from a scan that this huntmap reads differently; rerun them",
            a.dir.display()
        ));
    }
    let n = shard::shard_paths(&a.dir)?.len();
    store::save(&a.dir.join("map.bin"), &map).map_err(|e| e.to_string())?;
    let run = RunInfo {
        scan_file,
        threads: None,
        wall: started.elapsed().as_secs_f64(),
        resumed: map.lines.len(),
        computed: 0,
        shards: Some(n),
        rhs_evaluations: None,
        extension_cpu_s: None,
    };
    write_results(&a.dir, &spec, &map, &run)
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

/// `critical.csv`: per line, the linear critical speed v_L (Hopf of the centred equilibrium)
/// and the fold of the period-1 family (nonlinear critical speed, by continuation), beside the
/// scan's own boundaries where the centred state gives way (up ramp) and where hunting stops
/// (down ramp; the lowest hunting cell where the refinement stopped at an intermediate class,
/// `fold_scan_refined` false), and the width of the bistable band (v_L - fold).
fn write_critical(
    dir: &Path,
    spec: &ScanSpec,
    c: &huntmap_analysis::critical_curves::CriticalCurves,
) -> Result<(), String> {
    let (_, line) = spec.axes();
    let mut csv = Csv::new(&[
        line.param.name(),
        "v_linear",
        "v_fold",
        "v_leave_scan",
        "v_fold_scan",
        "fold_scan_refined",
        "bistable_width",
    ]);
    for k in 0..c.line_values.len() {
        let width = match (c.v_linear[k], c.v_fold[k]) {
            (Some(l), Some(f)) => Some(f7(l - f)),
            _ => None,
        };
        csv.row([
            f(c.line_values[k]),
            opt(c.v_linear[k].map(f7)),
            opt(c.v_fold[k].map(f7)),
            opt(c.v_leave_scan[k].map(f7)),
            opt(c.v_fold_scan[k].map(f7)),
            c.fold_scan_refined[k].to_string(),
            opt(width),
        ]);
    }
    csv.write(&dir.join("critical.csv"))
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
