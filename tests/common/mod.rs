//! Helpers shared by the CLI tests: run the binary, make a scratch folder, compare results
//! byte for byte.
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
