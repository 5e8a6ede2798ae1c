//! `huntmap scan` and `huntmap plot` as a user runs them: a quick scan stopped (by a line budget,
//! and by a kill) and rerun ends with the same bytes as an uninterrupted run on another thread
//! count; a damaged checkpoint is reported and recomputed; a bad scan file is refused with one
//! line naming the key.

mod common;
use common::{csv_rows, huntmap, ok, quick, scan_file_refused};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("scan", name, true)
}

fn scan(out: &Path, extra: &[&str]) -> String {
    let file = quick();
    let mut args = vec!["scan", file.as_str(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    ok(&huntmap(&args))
}

fn same_results(a: &Path, b: &Path) {
    common::same_files(a, b, &["map.bin", "cells.csv", "boundaries.csv"]);
}

#[test]
fn stopped_and_killed_scans_resume_to_identical_bytes() {
    let root = tmpdir("resume");
    let (a, b, c) = (root.join("a"), root.join("b"), root.join("c"));
    let msg = scan(&a, &["--threads", "1"]);
    assert!(msg.contains("refinement evaluations"), "{msg}");
    for f in [
        "cells.csv",
        "boundaries.csv",
        "meta.json",
        "regions_w1.png",
        "regions_w1.svg",
        "regions_w2.png",
    ] {
        assert!(a.join(f).exists(), "{f} missing");
    }
    let meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("meta.json")).unwrap()).unwrap();
    // Both ramps: 12 cells up and 12 down.
    assert_eq!(meta["evaluations"]["grid_cells"], 24);
    assert!(meta["evaluations"]["uniform_equivalent"].as_u64().unwrap() > 24);
    assert_eq!(meta["direction"], "both");
    let cells = std::fs::read_to_string(a.join("cells.csv")).unwrap();
    // One row per cell, distinct attractor and wheelset; attractor 0 (the up ramp's) in every
    // cell, at most one more (the down ramp's) per cell.
    let rows = csv_rows(&cells);
    assert_eq!(
        rows.iter().filter(|r| r[4] == "0").count(),
        12 * 2,
        "{cells}"
    );
    assert!(rows.len() <= 12 * 2 * 2, "{cells}");
    assert!(
        rows.iter().all(|r| r[5].contains("up") || r[5] == "down"),
        "{cells}"
    );

    // A line budget stops it; the same command (other thread count) resumes.
    let msg = scan(&b, &["--threads", "2", "--max-lines", "1"]);
    assert!(msg.contains("stopped with 1 of 2 lines"), "{msg}");
    assert!(!b.join("cells.csv").exists());
    let msg = scan(&b, &["--threads", "2"]);
    assert!(msg.contains("resuming"), "{msg}");
    same_results(&a, &b);

    // Killed once its first line is checkpointed.
    let file = quick();
    let mut child = Command::new(env!("CARGO_BIN_EXE_huntmap"))
        .args([
            "scan",
            &file,
            "--threads",
            "1",
            "--out",
            c.to_str().unwrap(),
        ])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !c.join("map.bin").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    scan(&c, &[]);
    same_results(&a, &c);

    // A damaged checkpoint is reported and recomputed.
    let bytes = std::fs::read(c.join("map.bin")).unwrap();
    std::fs::write(c.join("map.bin"), &bytes[..bytes.len() / 2]).unwrap();
    let msg = scan(&c, &[]);
    assert!(
        msg.contains("damaged") && msg.contains("truncated"),
        "{msg}"
    );
    same_results(&a, &c);

    // plot redraws from the stored map and the critical curves stored beside it (computed
    // once, by the scan).
    std::fs::remove_file(a.join("regions_w1.png")).unwrap();
    let o = huntmap(&["plot", a.to_str().unwrap()]);
    let msg = ok(&o);
    assert!(a.join("regions_w1.png").exists());
    assert!(!msg.contains("computing"), "{msg}");
    // Without them (a scan of an older huntmap) it computes them, and says so.
    std::fs::remove_file(a.join("critical.bin")).unwrap();
    let msg = ok(&huntmap(&["plot", a.to_str().unwrap()]));
    assert!(
        msg.contains("critical.bin are missing: computing them"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn bad_scan_files_are_refused_by_key() {
    let root = tmpdir("bad");
    let text = std::fs::read_to_string(quick()).unwrap();
    let cases = [
        ("[refine]", "[refine]\nspeed = 3", "refine.speed"),
        ("from = 100", "from = 130", "x.to"),
        ("from = 5.2e6", "from = -1", "y.from"),
        ("record = 5", "record = -5", "simulation.record"),
        ("param = \"v\"", "param = \"vv\"", "x.param"),
    ];
    for (from, to, key) in cases {
        scan_file_refused(&root, &text.replace(from, to), key, key);
    }
    let o = huntmap(&["plot", root.join("nothing").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&root);
}
