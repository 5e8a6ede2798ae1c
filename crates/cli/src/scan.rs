//! `huntmap scan scans/X.toml`: a parameter plane into a region map. Lines of the ramped axis run
//! in parallel, each finished line is checkpointed in `map.bin`; a stopped scan rerun with the
//! same command resumes and ends with the same bytes as an uninterrupted one.

use crate::output::{ensure_dir, f, f7, opt, write_atomic, Csv};
use clap::Args;
use huntmap_scan::grid::{evaluations, run_scan, Control};
use huntmap_scan::scanfile::parse;
use huntmap_scan::store::{self, StoreError, StoredMap};
use huntmap_scan::{region_label, LineResult, ScanError, ScanSpec};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct ScanArgs {
    /// The scan file (TOML), e.g. scans/quick-vkpy.toml.
    pub file: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output directory (default: results/<name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Ignore a checkpoint in the output directory and start afresh.
    #[arg(long)]
    pub fresh: bool,
    /// Compute at most N lines in this run, then stop (the next run resumes).
    #[arg(long, value_name = "N")]
    pub max_lines: Option<usize>,
}

pub fn run(a: &ScanArgs) -> Result<(), String> {
    let text = std::fs::read_to_string(&a.file)
        .map_err(|e| format!("scan file {}: {e}", a.file.display()))?;
    let spec = parse(&text).map_err(|e| format!("scan file {}: {e}", a.file.display()))?;
    if a.threads == Some(0) {
        return Err("--threads 0: must be at least 1".into());
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&spec.name));
    ensure_dir(&out)?;
    let map_path = out.join("map.bin");
    let n_lines = spec.axes().1.points;
    let fingerprint = spec.fingerprint();
    let mut lines: Vec<Option<LineResult>> = vec![None; n_lines];
    if !a.fresh {
        match store::load(&map_path) {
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
    let threads = a.threads.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("--threads: {e}"))?;
    let threads = pool.current_num_threads();
    let cells_per_line = spec.axes().0.points;
    let total = (n_lines * cells_per_line) as u64;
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
    let state = Mutex::new(StoredMap {
        spec_text: text.clone(),
        fingerprint,
        lines: lines.clone(),
    });
    let line_done = |l: &LineResult| -> Result<(), ScanError> {
        let mut m = state
            .lock()
            .map_err(|_| ScanError::Other("checkpoint lock poisoned".into()))?;
        m.lines[l.index] = Some(l.clone());
        store::save(&map_path, &m).map_err(|e| ScanError::Other(e.to_string()))
    };
    let control = match a.max_lines {
        Some(n) => Control::with_budget(n),
        None => Control::default(),
    };
    let started = Instant::now();
    let lines = pool
        .install(|| run_scan(&spec, lines, &control, &|| bar.inc(1), &line_done))
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let map = StoredMap {
        spec_text: text,
        fingerprint,
        lines,
    };
    store::save(&map_path, &map).map_err(|e| e.to_string())?;
    let done = map.lines.iter().filter(|l| l.is_some()).count();
    let computed = done - resumed;
    if !map.complete() {
        eprintln!(
            "scan: stopped with {done} of {n_lines} lines done ({:.1} s); run the same command to resume",
            wall
        );
        return Ok(());
    }
    let ev = evaluations(&spec, &map.lines);
    write_cells(&out, &spec, &map.lines)?;
    write_boundaries(&out, &spec, &map.lines)?;
    crate::plot_cmd::draw(&out, &spec, &map.lines)?;
    let cells_computed = computed * cells_per_line;
    let meta = serde_json::json!({
        "name": spec.name,
        "description": spec.description,
        "scan_file": a.file.display().to_string(),
        "preset": spec.preset,
        "params": spec.params,
        "x": spec.x, "y": spec.y,
        "ramped_axis": spec.ramp, "direction": if spec.up { "up" } else { "down" },
        "first_transient": spec.first_transient,
        "simulation": spec.sim,
        "classify": spec.cls,
        "refine_tolerance": spec.refine_tol,
        "wheelsets": spec.wheelsets.iter().map(|w| w + 1).collect::<Vec<_>>(),
        "huntmap_version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(),
        "threads": threads,
        "wall_time_s": wall,
        "lines_resumed": resumed,
        "lines_computed": computed,
        "cells_per_s": if wall > 0.0 { (cells_computed as f64) / wall } else { 0.0 },
        "evaluations": ev,
        "fingerprint": format!("{fingerprint:016x}"),
    });
    write_atomic(
        &out.join("meta.json"),
        serde_json::to_string_pretty(&meta)
            .map_err(|e| e.to_string())?
            .as_bytes(),
    )?;
    eprintln!(
        "scan {}: {} cells + {} refinement evaluations (uniform grid to the same tolerance: {}) in {:.1} s on {threads} threads, written to {}",
        spec.name,
        ev.grid_cells,
        ev.refine_evals,
        ev.uniform_equivalent,
        wall,
        out.display()
    );
    Ok(())
}

fn git_commit() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

fn joined(v: &[f64]) -> String {
    v.iter().map(|x| f7(*x)).collect::<Vec<_>>().join(";")
}

/// `cells.csv`: one row per cell and mapped wheelset (the lists of values with 7 digits; map.bin
/// has them in full).
fn write_cells(dir: &Path, spec: &ScanSpec, lines: &[Option<LineResult>]) -> Result<(), String> {
    let (ramp, line) = spec.axes();
    let mut csv = Csv::new(&[
        "line",
        "cell",
        line.param.name(),
        ramp.param.name(),
        "wheelset",
        "label",
        "symbol",
        "kind",
        "n",
        "p",
        "q",
        "symmetric",
        "period",
        "lyapunov",
        "max_abs_y",
        "impact_velocities_right",
        "impact_velocities_left",
        "sigma_t",
    ]);
    for l in lines.iter().flatten() {
        for (i, c) in l.cells.iter().enumerate() {
            let a = &c.attractor;
            for &w in &spec.wheelsets {
                let ws = &a.wheelsets[w];
                csv.row([
                    l.index.to_string(),
                    i.to_string(),
                    f(l.value),
                    f(c.value),
                    (w + 1).to_string(),
                    region_label(a, w),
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
                    f(ws.max_abs_y),
                    joined(&ws.impact_velocities_right),
                    joined(&ws.impact_velocities_left),
                    joined(&a.sigma_t),
                ]);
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
        "wheelset",
        line.param.name(),
        r,
        &format!("{r}_from"),
        &format!("{r}_to"),
        "before",
        "after",
    ]);
    for l in lines.iter().flatten() {
        for b in &l.boundaries {
            csv.row([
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
