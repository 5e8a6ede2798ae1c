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
