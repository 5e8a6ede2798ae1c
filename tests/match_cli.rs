//! `huntmap match` as scans: over a small box it gives the same surface on 1 and 2 threads and
//! after a stop and a resume; bad input is refused in one line.

mod common;
use common::{are_files, csv_rows, huntmap, huntmap_into_ok, one_line, read};

use std::path::{Path, PathBuf};
use std::process::Output;

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("match", name, false)
}

/// The small box: 2 x 2 designs for new wheels, no refinement.
const BOX: [&str; 11] = [
    "match",
    "--wheels",
    "new",
    "--kpx",
    "18e6,22e6",
    "--kpy",
    "6e6,6.5e6",
    "--grid",
    "2",
    "--refine",
    "0",
];

fn run_match(out: &Path, extra: &[&str]) -> Output {
    huntmap_into_ok(out, &[&BOX[..], extra].concat())
}

#[test]
fn a_match_is_the_same_on_one_and_two_threads_and_after_a_resume() {
    let one = tmpdir("one");
    let o = run_match(&one, &["--threads", "1"]);
    let surface = read(&one.join("surface.csv"));
    // Four designs, each with a speed and a kind (the up-ramp rule is total).
    let rows = csv_rows(&surface);
    assert_eq!(rows.len(), 4, "{surface}");
    for r in &rows {
        let v: f64 = r[3]
            .parse()
            .unwrap_or_else(|_| panic!("no speed: {surface}"));
        assert!(v > 50.0 && v <= 400.0, "{surface}");
        assert!(!r[4].is_empty() && !r[4].starts_with("error"), "{surface}");
    }
    let json: serde_json::Value = serde_json::from_str(&read(&one.join("match.json"))).unwrap();
    assert!(json["optimum"]["objective"].as_f64().is_some());
    assert_eq!(
        json["paper_box"]["centre_and_corners"]
            .as_array()
            .unwrap()
            .len(),
        5
    );
    are_files(
        &one,
        &[
            "surface_new.png",
            "surface_min.png",
            "new/scan.toml",
            "new/values.csv",
        ],
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("optimum: K_px ="));
    // Where families end: exactly the neighbour pairs of the 2x2 grid whose speeds differ by
    // more than the default 10 m/s (designs in rows of K_px: 0-1 and 2-3 along K_px, 0-2 and
    // 1-3 along K_py).
    let v: Vec<f64> = rows.iter().map(|r| r[3].parse().unwrap()).collect();
    let want = [(0, 1), (2, 3), (0, 2), (1, 3)]
        .iter()
        .filter(|(a, b)| (v[*a] - v[*b]).abs() > 10.0)
        .count();
    let jumps = read(&one.join("jumps.csv"));
    assert!(jumps.starts_with("state,K_px_a,K_py_a,K_px_b,K_py_b,v_a,kind_a,v_b,kind_b,jump"));
    assert_eq!(jumps.lines().count() - 1, want, "{jumps}\n{surface}");
    for l in jumps.lines().skip(1) {
        let size: f64 = l.rsplit(',').next().unwrap().parse().unwrap();
        assert!(size > 10.0, "{jumps}");
    }
    assert_eq!(json["family_ends"]["neighbour_pairs"], 4);
    assert_eq!(json["family_ends"]["per_state"]["new"]["jumps"], want);
    let two = tmpdir("two");
    run_match(&two, &["--threads", "2"]);
    assert_eq!(read(&two.join("surface.csv")), surface);
    assert_eq!(read(&two.join("jumps.csv")), jumps);
    // Stopped after one grid line, then resumed from the checkpoint.
    let resumed = tmpdir("resumed");
    let o = run_match(&resumed, &["--max-lines", "1"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("resume"));
    assert!(!resumed.join("surface.csv").exists());
    let o = run_match(&resumed, &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("resuming"));
    assert_eq!(read(&resumed.join("surface.csv")), surface);
}

#[test]
fn bad_match_input_is_one_line_naming_it() {
    let out = tmpdir("bad");
    let o = out.to_str().unwrap();
    for (args, want) in [
        (vec!["--grid", "1"], "--grid"),
        (vec!["--grid", "1000"], "--grid"),
        (vec!["--refine", "1000"], "--refine"),
        (vec!["--wheels", "old"], "--wheels"),
        (vec!["--kpx", "5e6"], "--kpx"),
        (vec!["--kpy", "6e6,2e6"], "--kpy"),
        (vec!["--jump", "0"], "--jump"),
    ] {
        let mut a = vec!["match", "--out", o];
        a.extend(&args);
        let e = one_line(&huntmap(&a), &format!("{args:?}"));
        assert!(e.contains(want), "{args:?}: want {want} in {e}");
    }
}
