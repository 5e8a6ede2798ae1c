//! `huntmap scan --shard I/N`, `huntmap merge` and `huntmap slurm`: shards merged end with the
//! bytes of an unsharded scan (its critical curves too: merge reads those the shards stored); a
//! missing, incomplete, foreign, damaged or other-version shard is a one-line error naming it;
//! the Slurm scripts run the shards as an array with a dependent merge.

mod common;
use common::{huntmap, huntmap_into, ok, scan_file};

use huntmap_scan::shard;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("shard", name, true)
}

/// A failure with one line on stderr, returned.
fn fails(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success(), "should fail; stderr: {err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    err
}

fn run_shard(file: &str, out: &Path, id: &str) -> String {
    ok(&huntmap_into(
        out,
        &["scan", file, "--shard", id, "--threads", "1"],
    ))
}

fn same_results(a: &Path, b: &Path) {
    common::same_files(
        a,
        b,
        &[
            "map.bin",
            "critical.bin",
            "cells.csv",
            "boundaries.csv",
            "critical.csv",
            "regions_w1.svg",
        ],
    );
}

#[test]
fn merged_shards_equal_the_unsharded_scan() {
    let root = tmpdir("equal");
    let file = scan_file("quick-shard.toml");
    let full = root.join("full");
    ok(&huntmap_into(&full, &["scan", &file, "--threads", "2"]));
    // 5 lines in 1, 2, 3 and 5 shards (more shards than lines are refused: one would own no
    // line).
    for n in [1usize, 2, 3, 5] {
        let d = root.join(format!("n{n}"));
        // Shards in reverse order, one of them stopped after a line and resumed.
        for i in (0..n).rev() {
            let id = format!("{i}/{n}");
            if i == 0 && n == 2 {
                let msg = ok(&huntmap_into(
                    &d,
                    &["scan", &file, "--shard", &id, "--max-lines", "1"],
                ));
                assert!(msg.contains("stopped with 1 of 3"), "{msg}");
                let msg = fails(&huntmap(&["merge", d.to_str().unwrap()]));
                assert!(
                    msg.contains("shard 0/2") && msg.contains("incomplete"),
                    "{msg}"
                );
                let msg = run_shard(&file, &d, &id);
                assert!(msg.contains("resuming"), "{msg}");
            } else {
                let msg = run_shard(&file, &d, &id);
                assert!(msg.contains(&format!("shard {id} done")), "{msg}");
            }
        }
        assert!(!d.join("map.bin").exists(), "a shard writes no map.bin");
        let msg = ok(&huntmap(&["merge", d.to_str().unwrap()]));
        assert!(msg.contains(&format!("{n} shards")), "{msg}");
        same_results(&full, &d);
    }
}

#[test]
fn bad_shards_are_named() {
    let root = tmpdir("bad");
    let file = scan_file("quick-shard.toml");
    let d = root.join("s");
    let ds = d.to_str().unwrap();
    for id in ["0/3", "1/3"] {
        run_shard(&file, &d, id);
    }
    // Missing.
    let msg = fails(&huntmap(&["merge", ds]));
    assert!(
        msg.contains("shard 2/3 is missing") && msg.contains("shard-2-of-3.bin"),
        "{msg}"
    );
    run_shard(&file, &d, "2/3");
    ok(&huntmap(&["merge", ds]));
    let good = std::fs::read(d.join("shard-1-of-3.bin")).unwrap();
    // Damaged: reported by merge, reported and recomputed by the shard's rerun.
    let mut bad = good.clone();
    let k = bad.len() / 2;
    bad[k] ^= 0x55;
    std::fs::write(d.join("shard-1-of-3.bin"), &bad).unwrap();
    let msg = fails(&huntmap(&["merge", ds]));
    assert!(
        msg.contains("shard-1-of-3.bin") && msg.contains("checksum"),
        "{msg}"
    );
    std::fs::write(d.join("shard-1-of-3.bin"), &good[..good.len() - 9]).unwrap();
    let msg = fails(&huntmap(&["merge", ds]));
    assert!(msg.contains("truncated"), "{msg}");
    let msg = run_shard(&file, &d, "1/3");
    assert!(
        msg.contains("damaged") && msg.contains("recomputed"),
        "{msg}"
    );
    assert_eq!(std::fs::read(d.join("shard-1-of-3.bin")).unwrap(), good);
    // Another huntmap version.
    let mut s = shard::decode(&good).unwrap();
    s.version = "0.0.0-other".into();
    std::fs::write(d.join("shard-1-of-3.bin"), shard::encode(&s)).unwrap();
    let msg = fails(&huntmap(&["merge", ds]));
    assert!(
        msg.contains("shard-1-of-3.bin") && msg.contains("0.0.0-other"),
        "{msg}"
    );
    std::fs::write(d.join("shard-1-of-3.bin"), &good).unwrap();
    // A shard of another scan file (the same grid, another range of v).
    let e = root.join("other");
    let other = root.join("other.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(&other, text.replace("to = 125", "to = 124")).unwrap();
    run_shard(other.to_str().unwrap(), &e, "0/3");
    std::fs::copy(e.join("shard-0-of-3.bin"), d.join("shard-0-of-3.bin")).unwrap();
    let msg = fails(&huntmap(&["merge", ds]));
    assert!(
        msg.contains("foreign") && msg.contains("another scan file"),
        "{msg}"
    );
    run_shard(&file, &d, "0/3");
    // A shard of another split.
    run_shard(&file, &d, "1/2");
    let msg = fails(&huntmap(&["merge", ds]));
    assert!(msg.contains("different splits"), "{msg}");
    std::fs::remove_file(d.join("shard-1-of-2.bin")).unwrap();
    ok(&huntmap(&["merge", ds]));
    // No shards at all; bad --shard arguments.
    let msg = fails(&huntmap(&[
        "merge",
        root.join("other-empty").to_str().unwrap(),
    ]));
    assert!(msg.contains("cannot read"), "{msg}");
    for bad in ["3/3", "0/0", "x/2", "2"] {
        let msg = fails(&huntmap(&["scan", &file, "--out", ds, "--shard", bad]));
        assert!(msg.contains("--shard"), "{bad}: {msg}");
    }
}

#[test]
fn slurm_writes_an_array_and_a_dependent_merge() {
    let root = tmpdir("slurm");
    let file = scan_file("quick-shard.toml");
    let out = root.join("r");
    let msg = ok(&huntmap_into(
        &out,
        &[
            "slurm",
            &file,
            "--tasks",
            "4",
            "--partition",
            "debug",
            "--time",
            "0:10:00",
        ],
    ));
    assert!(msg.contains("submit.sh"), "{msg}");
    let scan = std::fs::read_to_string(out.join("slurm/scan.sbatch")).unwrap();
    for want in [
        "#SBATCH --array=0-3",
        "#SBATCH --partition=debug",
        "#SBATCH --time=0:10:00",
        "#SBATCH --requeue",
        "--shard \"${SLURM_ARRAY_TASK_ID}/4\"",
    ] {
        assert!(scan.contains(want), "{want} not in:\n{scan}");
    }
    let merge = std::fs::read_to_string(out.join("slurm/merge.sbatch")).unwrap();
    assert!(merge.contains(" merge '"), "{merge}");
    // --submit with a stand-in sbatch that records its arguments.
    let bin = root.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let log = root.join("sbatch.log");
    let fake = format!(
        "#!/bin/sh\necho \"$@\" >> {}\nif [ -e {}.1 ]; then echo 43; else touch {}.1; echo '42;cluster'; fi\n",
        log.display(),
        log.display(),
        log.display()
    );
    std::fs::write(bin.join("sbatch"), fake).unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(bin.join("sbatch"))
        .status()
        .unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = Command::new(env!("CARGO_BIN_EXE_huntmap"))
        .args([
            "slurm",
            &file,
            "--tasks",
            "4",
            "--submit",
            "--out",
            out.to_str().unwrap(),
        ])
        .env("PATH", path)
        .output()
        .unwrap();
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("array job 42, merge job 43"));
    let calls = std::fs::read_to_string(&log).unwrap();
    let calls: Vec<&str> = calls.lines().collect();
    assert_eq!(calls.len(), 2, "{calls:?}");
    assert!(calls[0].ends_with("scan.sbatch"), "{calls:?}");
    assert!(calls[1].contains("--dependency=afterok:42") && calls[1].ends_with("merge.sbatch"));
    // Bad arguments: one line each.
    for bad in [
        &["--tasks", "0"][..],
        &["--tasks", "2", "--time", "1 h"][..],
    ] {
        let mut args = vec!["slurm", file.as_str()];
        args.extend_from_slice(bad);
        fails(&huntmap(&args));
    }
}
