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
    assert!(surface.starts_with("K_px,K_py,objective,v_L_new,v_nc_new,v_nc_kind_new,v_instability_new,v_instability_kind_new\n"), "{surface}");
    // Four designs, each with every speed and its kind (each definition is total), ordered
    // v_nc <= v_L (hunting exists just above v_L), and the objective is the nonlinear
    // critical speed.
    let rows = csv_rows(&surface);
    assert_eq!(rows.len(), 4, "{surface}");
    for r in &rows {
        let v: Vec<f64> = [2, 3, 4, 6]
            .iter()
            .map(|&k| {
                r[k].parse()
                    .unwrap_or_else(|_| panic!("no speed in column {k}: {surface}"))
            })
            .collect();
        assert!(v.iter().all(|v| *v > 40.0 && *v <= 400.0), "{surface}");
        assert_eq!(v[0], v[2], "objective = v_nc: {surface}");
        assert!(v[2] <= v[1] + 1e-9, "v_nc <= v_L: {surface}");
        for k in [5, 7] {
            assert!(!r[k].is_empty() && !r[k].starts_with("error"), "{surface}");
        }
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
            "surface_nonlinear-critical_new.png",
            "surface_linear-critical_new.png",
            "surface_instability_new.png",
            "summary.md",
            "pareto.csv",
            "pareto_kpx.csv",
            "pareto.png",
            "new/scan.toml",
            "new/values.csv",
        ],
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("optimum: K_px ="));
    // Where families end: exactly the neighbour pairs of the 2x2 grid whose speeds differ by
    // more than the default 10 m/s (designs in rows of K_px: 0-1 and 2-3 along K_px, 0-2 and
    // 1-3 along K_py).
    let v: Vec<f64> = rows.iter().map(|r| r[2].parse().unwrap()).collect();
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
    // Another objective re-reads the grid (the same cells, not recomputed), with the
    // Nelder-Mead refinement and the tolerance box around the best design, end to end.
    let o = huntmap_into_ok(
        &resumed,
        &[
            &BOX[..9],
            &[
                "--objective",
                "instability",
                "--refine",
                "3",
                "--tolerance",
                "0.1",
                "--robust-candidates",
                "1",
            ],
        ]
        .concat(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("2 of 2 lines done"), "{err}");
    let paper = read(&resumed.join("surface.csv"));
    let rows2 = csv_rows(&paper);
    for (a, b) in rows.iter().zip(&rows2) {
        assert_eq!(a[3..], b[3..], "the same cells");
        assert_eq!(b[2], b[6], "objective = v_instability");
    }
    let json: serde_json::Value = serde_json::from_str(&read(&resumed.join("match.json"))).unwrap();
    assert_eq!(json["objective"]["speed"], "instability");
    assert_eq!(json["refinement"]["evaluations"], 3);
    let r = &json["robust"]["best"];
    let (nominal, robust) = (
        r["nominal_value"].as_f64().unwrap(),
        r["robust_value"].as_f64().unwrap(),
    );
    assert!(robust <= nominal, "{r}");
    assert_eq!(
        json["robust"]["candidates"][0]["corners"]
            .as_array()
            .unwrap()
            .len(),
        4
    );
    assert!(read(&resumed.join("summary.md")).contains("robust optimum"));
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
        (vec!["--objective", "fast"], "--objective"),
        (vec!["--require", "linear-critical>120"], "--require"),
        (vec!["--require", "v_L>=120"], "--require"),
        (vec!["--tolerance", "0.9"], "--tolerance"),
        (vec!["--pareto", "instability"], "--pareto"),
        (vec!["--pareto", "instability,speed"], "--pareto"),
    ] {
        let mut a = vec!["match", "--out", o];
        a.extend(&args);
        let e = one_line(&huntmap(&a), &format!("{args:?}"));
        assert!(e.contains(want), "{args:?}: want {want} in {e}");
    }
}
