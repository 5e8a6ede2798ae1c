//! `huntmap disturbance` and scans with objective = "disturbance": bad input refused in one
//! line; at the criterion bogie A_min is zero above v_L, absent below the fold and bracketed in
//! between; a disturbance map is the same on 1 and 2 threads, resumed after a stop, and
//! merged from shards.

mod common;
use common::{
    are_files, csv_rows, huntmap, huntmap_into_ok, huntmap_ok, one_line_error, read,
    scan_file_refused,
};

use std::path::{Path, PathBuf};
use std::process::Output;

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("dist", name, true)
}

#[test]
fn bad_disturbance_input_is_one_line_naming_it() {
    let out = tmpdir("bad");
    let o = out.to_str().unwrap();
    #[rustfmt::skip]
    let cases = [
        (vec!["--v", "2000"], "v"),
        (vec!["--v", "-5"], "v"),
        (vec!["--v", "100", "--family", "sideways"], "\"sideways\""),
        (vec!["--v", "100", "--family", "direction"], "--direction"),
        (vec!["--v", "100", "--family", "direction", "--direction", "y_q=1"], "\"y_q\""),
        (vec!["--v", "100", "--ratio", "1"], "--ratio"),
        (vec!["--v", "100", "--max-simulations", "0"], "--max-simulations"),
        (vec!["--v", "100", "--max-amplitude", "-1"], "--max-amplitude"),
        (vec!["--v", "100", "--cap", "1e9"], "--cap"),
        (vec!["--axis", "K_py", "--from", "1", "--to", "2", "--out", o], "--axis"),
        (vec!["--axis", "v", "--from", "100", "--to", "90", "--out", o], "--to"),
        (vec!["--axis", "v", "--from", "90", "--to", "100"], "--out"),
        (vec![], "--v"),
    ];
    for (args, want) in cases {
        let mut a = vec!["disturbance"];
        a.extend(&args);
        one_line_error(&huntmap(&a), want, &args.join(" "));
    }
}

fn json(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["disturbance", "--json"];
    a.extend(args);
    let o = huntmap_ok(&a);
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn zero_above_v_l_none_below_the_fold_and_a_bracket_between() {
    let above = json(&["--v", "108"]);
    assert_eq!(above["status"], "zero-above-linear-critical");
    assert_eq!(above["a_min"], 0.0);
    assert_eq!(above["simulations"], 0);
    let below = json(&["--v", "86"]);
    assert_eq!(below["status"], "none-below-fold");
    assert!(below["a_min"].is_null());
    let out = tmpdir("one");
    let r = json(&["--v", "104", "--out", out.to_str().unwrap()]);
    are_files(
        &out,
        &[
            "disturbance.json",
            "meta.json",
            "separatrix.png",
            "separatrix.svg",
        ],
    );
    assert_eq!(r["status"], "found");
    let lo = r["bracket"][0].as_f64().unwrap();
    let hi = r["bracket"][1].as_f64().unwrap();
    assert!(hi / lo <= 1.0101 && lo < hi, "[{lo}, {hi}]");
    assert!(r["simulations"].as_u64().unwrap() <= 12);
    // The trials on either side of A_min end on the two sides.
    let fates: Vec<(f64, String)> = r["trials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            (
                t["amplitude"].as_f64().unwrap(),
                t["fate"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    assert!(fates.contains(&(lo, "centred".into())), "{fates:?}");
    assert!(fates.contains(&(hi, "hunting".into())), "{fates:?}");
    for (a, f) in &fates {
        // The basin is a star about the centre along y_w1 this close to v_L.
        assert_eq!(f == "hunting", *a >= hi, "{fates:?}");
    }
    assert_eq!(r["orbit_check"]["inside"], "centred");
    assert_eq!(r["orbit_check"]["outside"], "hunting");
}

const MAP: &str = r#"name = "dist-test"
preset = "new"
objective = "disturbance"
[x]
param = "v"
values = [86, 104, 108]
[y]
param = "K_py"
values = [5.2e6, 6e6]
[disturbance]
family = "leading"
"#;

fn scan(file: &Path, out: &Path, extra: &[&str]) -> Output {
    huntmap_into_ok(out, &[&["scan", file.to_str().unwrap()], extra].concat())
}

#[test]
fn a_disturbance_map_is_the_same_however_it_is_run() {
    let root = tmpdir("map");
    let file = root.join("dist-test.toml");
    std::fs::write(&file, MAP).unwrap();
    let one = root.join("one");
    scan(&file, &one, &["--threads", "1"]);
    let values = read(&one.join("values.csv"));
    let rows = csv_rows(&values);
    assert_eq!(rows.len(), 6, "{values}");
    // Per line: below the fold, found, above v_L (v_L 107.38 and 104.22 m/s).
    for line in rows.chunks(3) {
        assert_eq!(line[0][2], "none-below-fold", "{values}");
        assert_eq!(line[1][2], "found", "{values}");
        assert_eq!(line[2][2], "zero-above-linear-critical", "{values}");
    }
    assert!(read(&one.join("lines.csv")).contains("1.073771"));
    assert!(one.join("a_min.png").is_file() && one.join("a_min.svg").is_file());
    let meta: serde_json::Value = serde_json::from_str(&read(&one.join("meta.json"))).unwrap();
    assert_eq!(meta["statuses"]["found"], 2);
    // Two threads; a run stopped after one line and resumed; two shards merged.
    let two = root.join("two");
    scan(&file, &two, &["--threads", "2"]);
    assert_eq!(read(&two.join("values.csv")), values);
    let resumed = root.join("resumed");
    scan(&file, &resumed, &["--max-lines", "1"]);
    assert!(!resumed.join("values.csv").exists());
    let msg = scan(&file, &resumed, &[]);
    assert!(String::from_utf8_lossy(&msg.stderr).contains("resuming"));
    assert_eq!(read(&resumed.join("values.csv")), values);
    let sharded = root.join("sharded");
    scan(&file, &sharded, &["--shard", "0/2"]);
    scan(&file, &sharded, &["--shard", "1/2"]);
    huntmap_ok(&["merge", sharded.to_str().unwrap()]);
    assert_eq!(read(&sharded.join("values.csv")), values);
}

#[test]
fn a_disturbance_scan_file_is_checked_by_key() {
    let root = tmpdir("keys");
    let cases = [
        (
            "family = \"leading\"",
            "family = \"sideways\"",
            "disturbance.family",
        ),
        (
            "family = \"leading\"",
            "family = \"leading\"\nratio = 0.5",
            "disturbance.ratio",
        ),
        (
            "family = \"leading\"",
            "family = \"leading\"\nspeed = 3",
            "disturbance.speed",
        ),
        (
            "family = \"leading\"",
            "family = \"direction\"",
            "disturbance.direction",
        ),
        (
            "objective = \"disturbance\"",
            "objective = \"speed\"",
            "objective",
        ),
        (
            "[disturbance]",
            "[refine]\ntolerance = 1\n[disturbance]",
            "refine.tolerance",
        ),
    ];
    for (from, to, want) in cases {
        scan_file_refused(&root, &MAP.replace(from, to), want, to);
    }
}
