//! A scan as a command runs it: the checks of the request (threads, shard, size), the policy
//! that protects a results directory (never another scan's results unasked), resumption (the
//! checkpoint `map.bin` or the shard's file, and its journal of the lines finished since), the
//! checkpoint written as lines finish, and the critical curves, computed once when the lines are
//! all done and stored beside the map (`critical.rs`). [`ScanRequest::check`] gives a
//! [`ScanPlan`] (the caller holds the folder's lock before running it); [`ScanPlan::run`] runs
//! it to a [`ScanOutcome`]; [`merge_shards`] combines a finished scan's shards. Writing the
//! outputs (tables, pictures, meta.json) is the caller's.

use crate::critical::{self, StoredCurves};
use crate::grid::{run_lines_with, Control, LineObjective, LineResult};
use crate::scanfile::{parse, ScanSpec};
use crate::shard::{self, ShardFile, ShardId};
use crate::store::{self, Journal, StoreError, StoredMap};
use crate::ScanError;
use huntmap_model::error::short;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// CPU seconds per second of simulated time, measured on scans/quick-vkpy.toml (253 cells of
/// 10 s transient + 10 s record, 11 first transients of 40 s: 10.5 s on one thread, with the
/// refinement), about 2e-3.
pub const CPU_PER_SIMULATED_S: f64 = 2e-3;

/// Cells above which a scan runs only when asked (`yes`).
pub const MAX_CELLS_UNASKED: f64 = 1e6;

/// Cells above which the estimated time is printed.
pub const CELLS_ESTIMATED: f64 = 1e5;

/// The journal is folded into the checkpoint file when it is larger than this and than all
/// the journal bytes folded before.
pub const JOURNAL_FOLD_MIN: u64 = 1 << 20;

/// The most worker threads: 4 per core, and never above 1024.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).min(1024)
}

/// The default results directory of a scan: `results/<name>`.
pub fn default_out(spec: &ScanSpec) -> PathBuf {
    Path::new("results").join(&spec.name)
}

/// What the engine tells the user while it runs: notes (one line each, on stderr) and the
/// progress in cells.
pub trait Progress: Sync {
    /// A line for the user (`scan: resuming ...`).
    fn note(&self, line: &str);
    /// The cells to compute in all (`total`), `done` of them already.
    fn start(&self, total: u64, done: u64);
    /// One more cell done.
    fn cell(&self);
    /// The lines are done (or stopped).
    fn finish(&self);
}

/// The critical curves of a scan's finished lines (`None` for a line not done): the analysis
/// layer's, which the scan crate does not depend on.
pub type CurvesOf = dyn Fn(&ScanSpec, &[Option<LineResult>]) -> StoredCurves + Sync;

/// What the caller hands the engine: the evaluators it does not own and the progress sink.
pub struct ScanHooks<'a> {
    /// The line evaluator of the scan's scalar objective (`None`: the classes).
    pub objective: Option<&'a LineObjective>,
    /// The critical curves (called once the lines are all done; classes only).
    pub curves: &'a CurvesOf,
    pub progress: &'a dyn Progress,
}

/// A scan to run: the scan file and the command's settings.
#[derive(Clone, Debug)]
pub struct ScanRequest {
    /// The scan file's text and its parse.
    pub text: String,
    pub spec: ScanSpec,
    /// The scan file's path as given (meta.json, the shard files).
    pub scan_file: String,
    /// The results directory (default: [`default_out`]).
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Ignore a checkpoint and start afresh.
    pub fresh: bool,
    /// Replace another scan's results in the directory.
    pub force: bool,
    /// Compute at most this many lines in this run.
    pub max_lines: Option<usize>,
    /// Compute only this shard's lines (`I/N`, as given).
    pub shard: Option<String>,
    /// Run a scan larger than [`MAX_CELLS_UNASKED`] cells.
    pub yes: bool,
}

/// A checked request, ready to run once the caller holds the folder's lock ([`Self::lock`]).
#[derive(Clone, Debug)]
pub struct ScanPlan {
    pub req: ScanRequest,
    pub out: PathBuf,
    pub shard: Option<ShardId>,
    /// The checkpoint: `map.bin`, or the shard's file.
    pub map_path: PathBuf,
    n_lines: usize,
}

/// How a finished map came about (meta.json).
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    pub scan_file: String,
    pub threads: Option<usize>,
    pub wall: f64,
    pub resumed: usize,
    pub computed: usize,
    pub shards: Option<usize>,
    /// Right-hand-side evaluations of this run (the lines computed; none for a merge).
    pub rhs_evaluations: Option<huntmap_ode::Work>,
    /// Thread time (summed over workers) after each cell's first simulation (centre checks,
    /// extensions, Lyapunov split) in this run (none for a merge) [s].
    pub extension_cpu_s: Option<f64>,
}

/// A finished scan: its map and critical curves (both saved), and how it came about.
#[derive(Clone, Debug)]
pub struct Finished {
    pub spec: ScanSpec,
    pub map: StoredMap,
    /// The critical curves (`None` for a scalar objective).
    pub curves: Option<StoredCurves>,
    pub run: RunInfo,
    /// Where the map is saved.
    pub map_path: PathBuf,
}

/// How a run ended.
#[derive(Clone, Debug)]
pub enum ScanOutcome {
    /// Stopped by the line budget with `done` of the `owned` lines done (the same request
    /// resumes).
    Stopped {
        done: usize,
        owned: usize,
        wall: f64,
    },
    /// A shard's lines all done, saved with their critical curves in its file.
    ShardDone {
        id: ShardId,
        done: usize,
        computed: usize,
        wall: f64,
    },
    /// Every line done.
    Finished(Box<Finished>),
}

impl ScanRequest {
    /// Checks the settings (threads, shard, the scan's size: refused above
    /// [`MAX_CELLS_UNASKED`] cells unless `yes`, the estimate noted above [`CELLS_ESTIMATED`]).
    pub fn check(self, progress: &dyn Progress) -> Result<ScanPlan, String> {
        if self.threads == Some(0) {
            return Err("--threads 0: must be at least 1".into());
        }
        if let Some(t) = self.threads.filter(|&t| t > max_threads()) {
            return Err(format!(
                "--threads {t}: at most {} (4 per core of this machine, at most 1024)",
                max_threads()
            ));
        }
        let shard_id = self.shard.as_deref().map(ShardId::parse).transpose()?;
        let n_lines = self.spec.axes().1.points;
        if let Some(id) = shard_id.filter(|id| id.count > n_lines) {
            return Err(format!(
                "--shard {id}: N = {} is above the scan's {n_lines} lines (a shard would own no line)",
                id.count
            ));
        }
        let n_owned_lines =
            shard_id.map_or(n_lines, |id| (n_lines + id.count - 1 - id.index) / id.count);
        let threads_est = self.threads.unwrap_or_else(rayon::current_num_threads);
        check_size(&self.spec, n_owned_lines, threads_est, self.yes, progress)?;
        let out = self.out.clone().unwrap_or_else(|| default_out(&self.spec));
        let map_path = match shard_id {
            Some(id) => out.join(id.file_name()),
            None => out.join("map.bin"),
        };
        Ok(ScanPlan {
            req: self,
            out,
            shard: shard_id,
            map_path,
            n_lines,
        })
    }
}

/// Refuses a scan of more than [`MAX_CELLS_UNASKED`] cells without `yes`, saying how long it
/// would take; notes the estimate for one above [`CELLS_ESTIMATED`] cells.
fn check_size(
    spec: &ScanSpec,
    lines: usize,
    threads: usize,
    yes: bool,
    progress: &dyn Progress,
) -> Result<(), String> {
    let (ramp, _) = spec.axes();
    let cells = lines as f64 * ramp.points as f64;
    let simulated =
        cells * (spec.sim.transient + spec.sim.record) + lines as f64 * spec.first_transient;
    let hours = simulated * CPU_PER_SIMULATED_S / 3600.0;
    let estimate = format!(
        "{} cells, about {} CPU hours ({} h on {threads} threads, at {CPU_PER_SIMULATED_S:e} s of CPU per simulated second)",
        short(cells),
        short((hours * 10.0).round() / 10.0),
        short((hours / threads as f64 * 10.0).round() / 10.0),
    );
    if cells > MAX_CELLS_UNASKED && !yes {
        return Err(format!(
            "scan of {estimate}: more than 1e6 cells; add --yes to run it, or use fewer points"
        ));
    }
    if cells > CELLS_ESTIMATED {
        progress.note(&format!("scan: {estimate}"));
    }
    Ok(())
}

/// A failed checkpoint write, in one line: what failed, and that the previous checkpoint (if
/// any) is untouched, so the same command resumes from it.
fn kept(e: &StoreError, map_path: &Path) -> String {
    format!(
        "{e}; {} keeps the lines saved before: run the same command again to resume",
        map_path.display()
    )
}

/// A scan's checkpoint while it runs: the map so far, the journal of the lines finished since
/// the checkpoint file was last written whole, and the journal bytes folded into it so far.
struct Checkpoint {
    map: StoredMap,
    journal: Journal,
    folded: u64,
}

impl ScanPlan {
    /// The lock file the caller holds while the plan runs: a shard's own (so that shards
    /// share a folder), or `None` for the folder's.
    pub fn lock(&self) -> Option<String> {
        self.shard.map(|id| format!(".{}.lock", id.file_name()))
    }

    fn owns(&self, j: usize) -> bool {
        self.shard.is_none_or(|id| id.owns(j))
    }

    /// Never overwrite another scan's results unasked (a damaged map.bin is recomputed), nor
    /// mix shards of two scan files in one folder (merge would refuse them only later).
    fn refuse_foreign(&self) -> Result<(), String> {
        let fingerprint = self.req.spec.fingerprint();
        let out = &self.out;
        if let Ok(Some(m)) = store::load(&out.join("map.bin")) {
            if m.fingerprint != fingerprint {
                return Err(format!(
                    "{} holds the results of another scan (its map.bin was made from a different scan file); use --force to replace them, or another --out",
                    out.display()
                ));
            }
        }
        if let Some(other) = shard::shard_paths(out)?
            .into_iter()
            .find(|p| *p != self.map_path)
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
        Ok(())
    }

    /// The checkpoint's lines (none with `fresh`, or where it holds another scan).
    fn load_checkpoint(&self, p: &dyn Progress) -> Result<Vec<Option<LineResult>>, String> {
        let (map_path, n_lines) = (&self.map_path, self.n_lines);
        let loaded = match self.shard {
            None => store::load(map_path),
            Some(id) => shard::load(map_path).map(|s| {
                s.filter(|s| {
                    let same = s.version == shard::VERSION && s.shard == id;
                    if !same {
                        p.note(&format!(
                            "scan: {} was written by huntmap {} as shard {}; starting it afresh",
                            map_path.display(),
                            s.version,
                            s.shard
                        ));
                    }
                    same
                })
                .map(|s| s.map)
            }),
        };
        match loaded {
            Ok(Some(m))
                if m.fingerprint == self.req.spec.fingerprint() && m.lines.len() == n_lines =>
            {
                let done = m.lines.iter().filter(|l| l.is_some()).count();
                if done > 0 {
                    p.note(&format!(
                        "scan: resuming from {}: {done} of {n_lines} lines done",
                        map_path.display()
                    ));
                }
                Ok(m.lines)
            }
            Ok(Some(_)) => {
                p.note(&format!(
                    "scan: {} holds another scan (the scan file changed); starting afresh",
                    map_path.display()
                ));
                Ok(vec![None; n_lines])
            }
            Ok(None) => Ok(vec![None; n_lines]),
            Err(e @ StoreError::Corrupt { .. }) => {
                p.note(&format!("scan: warning: {e}; its lines are recomputed"));
                Ok(vec![None; n_lines])
            }
            Err(e) => Err(e.to_string()),
        }
    }

    /// The lines to start from: the checkpoint's and its journal's (none with `fresh`), a
    /// shard's own only; and how many the journal gave.
    fn resume(&self, p: &dyn Progress) -> Result<(Vec<Option<LineResult>>, usize), String> {
        let mut lines = if self.req.fresh {
            vec![None; self.n_lines]
        } else {
            self.load_checkpoint(p)?
        };
        // Lines finished after the checkpoint was last written whole.
        let replayed = if self.req.fresh {
            store::Replayed::default()
        } else {
            store::replay(&self.map_path, self.req.spec.fingerprint(), &mut lines)
                .map_err(|e| e.to_string())?
        };
        if let Some(d) = &replayed.damaged {
            p.note(&format!(
                "scan: warning: {d}; the lines after it are recomputed"
            ));
        }
        if replayed.applied > 0 {
            p.note(&format!(
                "scan: {} lines from {}",
                replayed.applied,
                store::journal_path(&self.map_path).display()
            ));
        }
        // Only the shard's own lines count (a shard file never holds others).
        for (j, l) in lines.iter_mut().enumerate() {
            if !self.owns(j) {
                *l = None;
            }
        }
        Ok((lines, replayed.applied))
    }

    /// Writes the checkpoint whole: `map.bin`, or the shard's file (with the curves of its
    /// lines once they are done).
    fn save(&self, m: &StoredMap, curves: Option<&StoredCurves>) -> Result<(), StoreError> {
        match self.shard {
            None => store::save(&self.map_path, m),
            Some(id) => shard::save(
                &self.map_path,
                &ShardFile {
                    version: shard::VERSION.into(),
                    shard: id,
                    scan_file: self.req.scan_file.clone(),
                    map: m.clone(),
                    curves: curves.cloned(),
                },
            ),
        }
    }

    /// Runs the plan: refuses another scan's folder (unless `force`), resumes, computes the
    /// missing lines (checkpointed as they finish), and once they are all done computes and
    /// stores the critical curves.
    pub fn run(&self, hooks: &ScanHooks<'_>) -> Result<ScanOutcome, String> {
        let spec = &self.req.spec;
        let p = hooks.progress;
        if !self.req.force {
            self.refuse_foreign()?;
        }
        let (lines, replayed) = self.resume(p)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.req.threads.unwrap_or(0))
            .build()
            .map_err(|e| format!("--threads: {e}"))?;
        let threads = pool.current_num_threads();
        let cells_per_line =
            spec.axes().0.points * (1 + usize::from(spec.both) + spec.starts.len());
        let n_owned = (0..self.n_lines).filter(|&j| self.owns(j)).count();
        let resumed = lines.iter().filter(|l| l.is_some()).count();
        p.start(
            (n_owned * cells_per_line) as u64,
            (resumed * cells_per_line) as u64,
        );
        let map0 = StoredMap {
            spec_text: self.req.text.clone(),
            fingerprint: spec.fingerprint(),
            lines: lines.clone(),
        };
        // The journal is emptied below: what it held goes into the checkpoint first.
        if replayed > 0 {
            self.save(&map0, None)
                .map_err(|e| kept(&e, &self.map_path))?;
        }
        let state = Mutex::new(Checkpoint {
            journal: Journal::create(&self.map_path).map_err(|e| kept(&e, &self.map_path))?,
            map: map0,
            // What the checkpoint file already holds counts as folded (unless it is replaced).
            folded: if self.req.fresh {
                0
            } else {
                std::fs::metadata(&self.map_path).map_or(0, |m| m.len())
            },
        });
        let control = match self.req.max_lines {
            Some(n) => Control::with_budget(n),
            None => Control::default(),
        };
        let started = Instant::now();
        let w0 = huntmap_ode::work();
        let x0 = crate::cell::extension_cpu_s();
        let lines = pool
            .install(|| {
                run_lines_with(
                    spec,
                    lines,
                    &|j| self.owns(j),
                    hooks.objective,
                    &control,
                    &|| p.cell(),
                    &|l| self.line_done(&state, l),
                )
            })
            .map_err(|e| e.to_string())?;
        p.finish();
        let wall = started.elapsed().as_secs_f64();
        // The lines' work, before the critical curves add theirs.
        let rhs_evaluations = Some(huntmap_ode::work().since(w0));
        let extension_cpu_s = Some(crate::cell::extension_cpu_s() - x0);
        let map = StoredMap {
            spec_text: self.req.text.clone(),
            fingerprint: spec.fingerprint(),
            lines,
        };
        let done = (0..self.n_lines)
            .filter(|&j| self.owns(j) && map.lines[j].is_some())
            .count();
        let wants_curves = done == n_owned && spec.objective.is_classes();
        // A shard stores the curves of its lines in its file; a whole scan beside its map.
        let shard_curves =
            (self.shard.is_some() && wants_curves).then(|| (hooks.curves)(spec, &map.lines));
        self.save(&map, shard_curves.as_ref())
            .map_err(|e| kept(&e, &self.map_path))?;
        let journal = state
            .into_inner()
            .map_err(|_| "checkpoint lock poisoned".to_string())?
            .journal;
        journal.remove().map_err(|e| e.to_string())?;
        let computed = done - resumed;
        if done < n_owned {
            return Ok(ScanOutcome::Stopped {
                done,
                owned: n_owned,
                wall,
            });
        }
        if let Some(id) = self.shard {
            return Ok(ScanOutcome::ShardDone {
                id,
                done,
                computed,
                wall,
            });
        }
        let curves = wants_curves.then(|| (hooks.curves)(spec, &map.lines));
        if let Some(c) = &curves {
            critical::save(&self.out, c).map_err(|e| self.outputs_failed(&e.to_string()))?;
        }
        Ok(ScanOutcome::Finished(Box::new(Finished {
            spec: spec.clone(),
            map,
            curves,
            run: RunInfo {
                scan_file: self.req.scan_file.clone(),
                threads: Some(threads),
                wall,
                resumed,
                computed,
                shards: None,
                rhs_evaluations,
                extension_cpu_s,
            },
            map_path: self.map_path.clone(),
        })))
    }

    /// Records a finished line: appended to the journal, which is folded into the checkpoint
    /// after the first line (so that the results directory says at once whose it is) and
    /// whenever it outgrows what was folded before (whole rewrites then cost a bounded
    /// multiple of the final map's size).
    fn line_done(&self, state: &Mutex<Checkpoint>, l: &LineResult) -> Result<(), ScanError> {
        let mut guard = state
            .lock()
            .map_err(|_| ScanError::Other("checkpoint lock poisoned".into()))?;
        let c = &mut *guard;
        c.map.lines[l.index] = Some(l.clone());
        let failed = |e: StoreError| ScanError::Other(kept(&e, &self.map_path));
        c.journal.append(c.map.fingerprint, l).map_err(failed)?;
        if c.folded == 0 || c.journal.bytes() > c.folded.max(JOURNAL_FOLD_MIN) {
            self.save(&c.map, None).map_err(failed)?;
            c.folded += c.journal.bytes();
            c.journal = Journal::create(&self.map_path).map_err(failed)?;
        }
        Ok(())
    }

    /// A failed write after the finished map was saved, in one line.
    pub fn outputs_failed(&self, e: &str) -> String {
        outputs_failed(e, &self.map_path)
    }
}

/// A failed write of a finished scan's outputs, in one line: the map is saved, and the same
/// command writes them.
pub fn outputs_failed(e: &str, map_path: &Path) -> String {
    format!(
        "{e}; the finished map is saved in {}: run the same command again to write the outputs",
        map_path.display()
    )
}

/// Combines the shards in `dir` into its `map.bin` and `critical.bin` (refusing to replace
/// another scan's map unless `force`); the caller holds the folder's lock.
pub fn merge_shards(dir: &Path, force: bool) -> Result<Finished, String> {
    let started = Instant::now();
    let merged = shard::merge(dir)?;
    let map = merged.map;
    // Never replace another scan's finished map unasked (as scan refuses the same).
    if !force {
        if let Ok(Some(m)) = store::load(&dir.join("map.bin")) {
            if m.fingerprint != map.fingerprint {
                return Err(format!(
                    "{} holds the results of another scan (its map.bin was made from a different scan file than the shards); use --force to replace them",
                    dir.display()
                ));
            }
        }
    }
    let spec = parse(&map.spec_text).map_err(|e| format!("scan file stored in the shards: {e}"))?;
    if spec.fingerprint() != map.fingerprint {
        return Err(format!(
            "the shards in {} were made from a scan that this huntmap reads differently; rerun them",
            dir.display()
        ));
    }
    let curves = if spec.objective.is_classes() {
        if let Some(p) = &merged.without_curves {
            return Err(format!(
                "{} holds no critical curves (its task stopped before it finished); rerun its task to finish it",
                p.display()
            ));
        }
        merged.curves
    } else {
        None
    };
    let map_path = dir.join("map.bin");
    store::save(&map_path, &map).map_err(|e| e.to_string())?;
    if let Some(c) = &curves {
        critical::save(dir, c).map_err(|e| e.to_string())?;
    }
    Ok(Finished {
        spec,
        run: RunInfo {
            scan_file: merged.scan_file,
            threads: None,
            wall: started.elapsed().as_secs_f64(),
            resumed: map.lines.len(),
            computed: 0,
            shards: Some(merged.shards),
            rhs_evaluations: None,
            extension_cpu_s: None,
        },
        map,
        curves,
        map_path,
    })
}
