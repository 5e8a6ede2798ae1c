//! Helpers shared by the CLI tests: run the binary, make a scratch folder, check a refusal,
//! compare results byte for byte.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the huntmap binary of this build with `args`.
pub fn huntmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_huntmap"))
        .args(args)
        .output()
        .expect("run huntmap")
}

/// Runs huntmap with `args` and asserts that it succeeded (its stderr in the message).
pub fn huntmap_ok(args: &[&str]) -> Output {
    let o = huntmap(args);
    ok(&o);
    o
}

/// Asserts that `o` succeeded; returns its stderr.
pub fn ok(o: &Output) -> String {
    let err = stderr(o);
    assert!(o.status.success(), "stderr: {err}");
    err
}

/// The stderr of `o` as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Asserts that `o` was refused with exit status 2 and one line on stderr; returns that
/// stderr. `case` names the case in the failure messages.
pub fn one_line(o: &Output, case: &str) -> String {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{case}: {e}");
    assert_eq!(e.trim().lines().count(), 1, "{case}: {e}");
    e
}

/// Asserts that `o` was refused with exit status 2 and one line `error: ...` containing
/// `want`. `case` names the case in the failure messages.
pub fn one_line_error(o: &Output, want: &str, case: &str) {
    let e = one_line(o, case);
    assert!(
        e.starts_with("error: ") && e.contains(want),
        "{case}: want {want:?} in {e}"
    );
}

/// The path of `scans/<name>` in the repository.
pub fn scan_file(name: &str) -> String {
    format!("{}/../../scans/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The quick test scan, scans/quick-test.toml.
pub fn quick() -> String {
    scan_file("quick-test.toml")
}

/// The text of file `p` (its path in the panic message).
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every file of `dir` (not its folders) with its bytes, sorted by name.
pub fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().to_string(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// A scratch path `huntmap-<suite>-<pid>-<name>` in the temporary folder, emptied; created
/// when `create`.
pub fn scratch(suite: &str, name: &str, create: bool) -> PathBuf {
    let d = std::env::temp_dir().join(format!("huntmap-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    if create {
        std::fs::create_dir_all(&d).unwrap();
    }
    d
}

/// Asserts that each of `files` has the same bytes in folders `a` and `b`.
pub fn same_files(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// Runs huntmap with `args` and `--out <out>`.
pub fn huntmap_into(out: &Path, args: &[&str]) -> Output {
    huntmap(&[args, &["--out", out.to_str().unwrap()]].concat())
}

/// Runs huntmap with `args` and `--out <out>` and asserts that it succeeded.
pub fn huntmap_into_ok(out: &Path, args: &[&str]) -> Output {
    let o = huntmap_into(out, args);
    ok(&o);
    o
}

/// Writes `text` as the scan file `dir/bad.toml` and asserts that `huntmap scan` refuses it
/// (with `--out dir/o`) in one line `error: ...` containing `want`.
pub fn scan_file_refused(dir: &Path, text: &str, want: &str, case: &str) {
    let f = dir.join("bad.toml");
    std::fs::write(&f, text).unwrap();
    let o = huntmap_into(&dir.join("o"), &["scan", f.to_str().unwrap()]);
    one_line_error(&o, want, case);
}

/// Asserts that each of `files` is a file in folder `dir`.
pub fn are_files(dir: &Path, files: &[&str]) {
    for f in files {
        assert!(dir.join(f).is_file(), "{f}");
    }
}

/// Asserts that each of `files` in folder `dir` holds more than `bytes` bytes.
pub fn larger_than(dir: &Path, bytes: u64, files: &[&str]) {
    for f in files {
        assert!(dir.join(f).metadata().unwrap().len() > bytes, "{f}");
    }
}

/// The rows of a CSV text below its header, split at the commas.
pub fn csv_rows(text: &str) -> Vec<Vec<&str>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect()
}
