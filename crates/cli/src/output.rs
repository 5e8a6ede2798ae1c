//! Writing result files: each file is written to a temporary name and renamed, so that a
//! failed write never leaves a half-written file in place of a good one.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Creates `dir` (and parents); the error names it.
pub fn ensure_dir(dir: &Path) -> Result<(), String> {
    fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))
}

/// `--out DIR` and `--force` of a command that needs a folder of its own (`continue`,
/// `match`).
#[derive(clap::Args, Debug)]
pub struct OutDir {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the results of another command (a scan, a diagram) in --out.
    #[arg(long)]
    pub force: bool,
}

impl OutDir {
    /// Claims the folder for `command` (see [`claim`]).
    pub fn claim(&self, command: &str) -> Result<Claim, String> {
        claim(&self.out, command, LOCK_FILE, self.force)
    }
}

/// `--out DIR` and `--force` of a command that writes a folder only when asked (`simulate`,
/// `trace`, and through [`AxisCurve`] `instability` and `disturbance`). Each command gives the
/// flags their help texts (`#[command(mut_arg(..))]`), since what the folder holds differs.
#[derive(clap::Args, Debug)]
pub struct OptionalOutDir {
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub force: bool,
}

impl OptionalOutDir {
    /// The --out folder, claimed for `command` (see [`claim`]); `None` without --out.
    pub fn claim(&self, command: &str) -> Result<Option<(&Path, Claim)>, String> {
        match self.out.as_deref() {
            Some(out) => Ok(Some((out, claim(out, command, LOCK_FILE, self.force)?))),
            None => Ok(None),
        }
    }
}

/// `--axis`, `--from`, `--to`, `--points`, `--out` and `--force` of a command that also traces
/// its result along one parameter (`instability`, `disturbance`). Each command gives the
/// flags their help texts and `--points` its default (`#[command(mut_arg(..))]`), since what
/// the axis may be and what the folder holds differ.
#[derive(clap::Args, Debug)]
pub struct AxisCurve {
    #[arg(long)]
    pub axis: Option<String>,
    #[arg(long)]
    pub from: Option<f64>,
    #[arg(long)]
    pub to: Option<f64>,
    #[arg(long)]
    pub points: usize,
    #[command(flatten)]
    pub output: OptionalOutDir,
}

impl AxisCurve {
    /// --from and --to, each checked by `check(flag, value)` (refused: either left out, with
    /// `axis` the --axis named in the message, e.g. "--axis v").
    pub fn range(
        &self,
        axis: &str,
        check: impl Fn(&str, f64) -> Result<(), String>,
    ) -> Result<(f64, f64), String> {
        let (Some(from), Some(to)) = (self.from, self.to) else {
            return Err(format!("{axis} needs --from and --to"));
        };
        check("--from", from)?;
        check("--to", to)?;
        Ok((from, to))
    }

    /// The --points values, evenly from `from` to `to`, and the --out folder, claimed for
    /// `command` (refused: fewer than 2 or more than 1000 points, no --out).
    pub fn values_into(
        &self,
        command: &str,
        (from, to): (f64, f64),
    ) -> Result<(Vec<f64>, &Path, Claim), String> {
        let n = self.points;
        if !(2..=1000).contains(&n) {
            return Err(format!("--points = {n}: must lie in [2, 1000]"));
        }
        let (out, claim) = self
            .output
            .claim(command)?
            .ok_or("--axis needs --out DIR")?;
        let values = (0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect();
        Ok((values, out, claim))
    }
}

/// The file in an output folder naming the command whose results it holds.
const OWNER_FILE: &str = ".huntmap-owner";
/// The file in an output folder that a running huntmap holds an advisory lock on (a shard
/// of a scan locks its own, so that the shards of one scan run side by side).
pub const LOCK_FILE: &str = ".lock";

/// An output folder claimed by one run: the advisory lock on its `.lock` is held (and so no
/// other huntmap run writes into it) until this is dropped.
pub struct Claim {
    _lock: fs::File,
}

/// The command whose results a folder of an older huntmap (without an owner file) holds, from
/// the files it left.
fn owner_from_files(dir: &Path) -> Option<&'static str> {
    let has = |f: &str| dir.join(f).exists();
    let shard = fs::read_dir(dir).ok()?.filter_map(|e| e.ok()).any(|e| {
        let n = e.file_name().to_string_lossy().to_string();
        n.starts_with("shard-") && n.ends_with(".bin")
    });
    if has("map.bin") || has("map.journal") || shard {
        Some("scan")
    } else if has("classes.csv") {
        Some("diagram")
    } else if has("attractor.json") {
        Some("simulate")
    } else if has("branch.json") {
        Some("continue")
    } else {
        None
    }
}

/// Creates `dir`, locks its file `lock` for this run and claims it for `command`: a folder
/// holding another command's results (`.huntmap-owner`, or for older folders the files they
/// hold) is refused unless `force`, and so is one that another huntmap run holds (one line
/// each).
pub fn claim(dir: &Path, command: &str, lock: &str, force: bool) -> Result<Claim, String> {
    ensure_dir(dir)?;
    let lock_path = dir.join(lock);
    let lock = fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .map_err(|e| format!("cannot open {}: {e}", lock_path.display()))?;
    match lock.try_lock() {
        Ok(()) => {}
        Err(fs::TryLockError::WouldBlock) => {
            return Err(format!(
                "another huntmap run holds {} (it has the lock on {}); wait for it to end, or use another --out",
                dir.display(),
                lock_path.display()
            ))
        }
        Err(fs::TryLockError::Error(e)) => {
            return Err(format!("cannot lock {}: {e}", lock_path.display()))
        }
    }
    let owner_path = dir.join(OWNER_FILE);
    let owner = match fs::read_to_string(&owner_path) {
        Ok(s) => Some(s.trim().to_string()),
        Err(_) => owner_from_files(dir).map(str::to_string),
    };
    let mine = format!("{command}\n");
    match owner {
        Some(o) if o == command => {}
        Some(o) if !force => {
            return Err(format!(
                "{} holds the results of huntmap {}; use another --out, or --force to let {command} replace them",
                dir.display(),
                huntmap_model::error::cut(&o)
            ))
        }
        Some(_) => write_atomic(&owner_path, mine.as_bytes())?,
        // Shards of one scan may start together: the first to create the file names the owner.
        None => match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&owner_path)
        {
            Ok(mut f) => f
                .write_all(mine.as_bytes())
                .map_err(|e| format!("cannot write {}: {e}", owner_path.display()))?,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(format!("cannot write {}: {e}", owner_path.display())),
        },
    }
    Ok(Claim { _lock: lock })
}

/// Writes `bytes` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp: PathBuf = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    // On any failure (a full disk, typically) the temporary file goes too: neither half a file
    // nor the space it holds is left behind, and `path` keeps its previous contents.
    let fail = |what: String| {
        let _ = fs::remove_file(&tmp);
        what
    };
    let mut f =
        fs::File::create(&tmp).map_err(|e| fail(format!("cannot write {}: {e}", tmp.display())))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(|e| fail(format!("cannot write {}: {e}", tmp.display())))?;
    drop(f);
    fs::rename(&tmp, path).map_err(|e| {
        fail(format!(
            "cannot rename {} to {}: {e}",
            tmp.display(),
            path.display()
        ))
    })
}

/// Runs `draw`, which writes pictures into the folder it is given and returns their paths,
/// in a staging folder inside `dir`, then renames each picture into `dir`: a drawing that fails
/// (a full disk) leaves no half-written picture, and never one in place of a good one.
pub fn staged(
    dir: &Path,
    draw: impl FnOnce(&Path) -> Result<Vec<PathBuf>, String>,
) -> Result<Vec<PathBuf>, String> {
    let staging = dir.join(".pictures.tmp");
    let _ = fs::remove_dir_all(&staging);
    ensure_dir(&staging)?;
    let result = draw(&staging).and_then(|files| {
        files
            .iter()
            .map(|f| {
                let to = dir.join(f.file_name().unwrap_or_default());
                fs::rename(f, &to)
                    .map(|_| to.clone())
                    .map_err(|e| format!("cannot rename {} to {}: {e}", f.display(), to.display()))
            })
            .collect()
    });
    let _ = fs::remove_dir_all(&staging);
    result
}

/// A small CSV builder.
#[derive(Default)]
pub struct Csv(String);

impl Csv {
    pub fn new(header: &[&str]) -> Self {
        let mut c = Csv(String::new());
        c.row(header.iter().map(|s| s.to_string()));
        c
    }
    pub fn row<I: IntoIterator<Item = String>>(&mut self, cells: I) {
        let line: Vec<String> = cells.into_iter().collect();
        self.0.push_str(&line.join(","));
        self.0.push('\n');
    }
    pub fn write(&self, path: &Path) -> Result<(), String> {
        write_atomic(path, self.0.as_bytes())
    }
}

/// `value` as pretty-printed JSON.
fn json_text(value: &impl serde::Serialize) -> Result<String, String> {
    serde_json::to_string_pretty(value).map_err(|e| e.to_string())
}

/// Prints `value` as pretty-printed JSON.
pub fn print_json(value: &impl serde::Serialize) -> Result<(), String> {
    crate::say!("{}", json_text(value)?);
    Ok(())
}

/// Writes `value` as pretty-printed JSON to `path` (see [`write_atomic`]).
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), String> {
    write_atomic(path, json_text(value)?.as_bytes())
}

/// Full-precision float for CSV (round-trips).
pub fn f(v: f64) -> String {
    format!("{v:e}")
}

/// Seven significant digits, for bulky section files.
pub fn f7(v: f64) -> String {
    format!("{v:.6e}")
}

/// Optional value for CSV (empty when absent).
pub fn opt<T: ToString>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// `meta.json` of a command whose other outputs do not say how they were made: the command
/// line, the huntmap version and the git commit of the working tree it ran in.
pub fn write_run_meta(dir: &Path, command: &str) -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let meta = serde_json::json!({
        "command": command,
        "arguments": args,
        "huntmap_version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(),
    });
    write_json(&dir.join("meta.json"), &meta)
}

/// The commit of the working tree the command runs in (recorded in meta.json).
pub fn git_commit() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}
