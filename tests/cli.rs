//! The `huntmap` command as a user runs it: outputs, JSON fields, and bad input refused with a
//! one-line error that names the field and the value (exit status 2), destroying nothing.

mod common;
use common::{
    csv_rows, huntmap, huntmap_into, huntmap_into_ok, huntmap_ok, larger_than, one_line_error, read,
};

use std::path::PathBuf;
use std::process::Output;

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("cli", name, true)
}

fn json(o: &Output) -> serde_json::Value {
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// v_L is located once (Newton on the Hopf condition to 1e-9 m/s) and every command reports
/// that value, to the last bit.
#[test]
fn every_command_reports_the_same_linear_critical_speed() {
    for preset in ["new", "worn"] {
        let critical = json(&huntmap(&["critical", "--preset", preset, "--json"]));
        let inst = json(&huntmap(&[
            "instability",
            "--preset",
            preset,
            "--no-families",
            "--json",
        ]));
        let v = if preset == "new" { "100" } else { "60" };
        let dist = json(&huntmap(&[
            "disturbance",
            "--preset",
            preset,
            "--v",
            v,
            "--no-orbit-check",
            "--json",
        ]));
        let v_l = critical["v_linear"].as_f64().unwrap();
        assert_eq!(inst["v_linear"].as_f64(), Some(v_l), "{preset}");
        assert_eq!(dist["v_linear"].as_f64(), Some(v_l), "{preset}");
    }
}

#[test]
fn critical_json_brackets_a_stability_change() {
    let v: Vec<f64> = ["new", "worn"]
        .iter()
        .map(|p| {
            let j = json(&huntmap(&["critical", "--preset", p, "--json"]));
            assert!(j["frequency_hz"].as_f64().unwrap() > 0.5);
            j["v_linear"].as_f64().unwrap()
        })
        .collect();
    assert!(v[1] < v[0], "worn wheels hunt earlier: {v:?}");
    // --set reaches the model: a softer primary yaw stiffness changes v_L.
    let soft = json(&huntmap(&["critical", "--set", "K_px=2e7", "--json"]))["v_linear"]
        .as_f64()
        .unwrap();
    assert!((soft - v[0]).abs() > 0.1, "{soft} vs {}", v[0]);
}

#[test]
fn simulate_json_has_the_documented_fields() {
    let j = json(&huntmap(&[
        "simulate", "--v", "114", "--record", "10", "--json",
    ]));
    assert_eq!(j["n"], 1);
    let w = j["wheelsets"].as_array().unwrap();
    assert_eq!(w.len(), 3);
    for ws in w {
        let sym = ws["symbol"].as_str().unwrap();
        let (p, q) = (ws["p"].as_u64().unwrap(), ws["q"].as_u64().unwrap());
        assert_eq!(sym, format!("1-{p}-{q}"));
        assert_eq!(ws["symmetric"], true);
        assert_eq!(
            ws["impact_velocities_right"].as_array().unwrap().len() as u64,
            q
        );
        assert_eq!(
            ws["impact_velocities_left"].as_array().unwrap().len() as u64,
            p
        );
    }
    assert!(j["lyapunov"].as_f64().unwrap().abs() < 0.1);
}

#[test]
fn simulate_writes_time_series_and_phase_portraits() {
    let d = tmpdir("sim");
    huntmap_into_ok(
        &d,
        &[
            "simulate",
            "--v",
            "114",
            "--transient",
            "20",
            "--record",
            "2",
            "--no-lyapunov",
        ],
    );
    let ts = read(&d.join("timeseries.csv"));
    assert!(ts.starts_with("t,ydot_w1"));
    assert!(ts.lines().count() > 900, "2 s at 2 ms");
    larger_than(
        &d,
        100,
        &["phase.png", "phase.svg", "sections.csv", "attractor.json"],
    );
}

#[test]
fn diagram_writes_sections_classes_and_pictures() {
    let d = tmpdir("diag");
    huntmap_into_ok(
        &d,
        &[
            "diagram",
            "--from",
            "112",
            "--to",
            "116",
            "--step",
            "2",
            "--both",
            "--first-transient",
            "20",
            "--transient",
            "3",
            "--record",
            "3",
        ],
    );
    let classes = read(&d.join("classes.csv"));
    assert_eq!(classes.lines().count(), 1 + 2 * 3, "{classes}");
    let sections = read(&d.join("sections.csv"));
    assert!(
        sections.lines().any(|l| l.contains("sigma_w"))
            && sections.lines().any(|l| l.contains("sigma_t"))
    );
    for f in ["diagram.png", "diagram.svg", "meta.json"] {
        assert!(d.join(f).exists(), "{f}");
    }
}

/// Each case: arguments, a word the one-line error must contain.
#[test]
fn bad_input_gives_one_line_errors() {
    let d = tmpdir("bad");
    let write = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let malformed = write("malformed.toml", "K_py = [1, \n");
    let unknown = write("unknown.toml", "K_pyy = 5e6\n");
    let negative = write("negative.toml", "m_t = -24373\n");
    let text = write("text.toml", "mu = \"high\"\n");
    // `critical --set`: values out of range, not finite or not a number, no NAME=VALUE, no
    // parameter's name.
    let set = [
        ("K_py=-1", "K_py"),
        ("mu=0", "mu"),
        ("eta=-0.001", "eta"),
        ("m_w=nan", "m_w"),
        ("K_px=inf", "K_px"),
        ("Kpy=5e6", "Kpy"),
        ("K_py", "NAME=VALUE"),
        ("K_py=abc", "abc"),
    ];
    let mut cases: Vec<(Vec<&str>, &str)> = set
        .map(|(value, word)| (vec!["critical", "--set", value], word))
        .into();
    #[rustfmt::skip]
    cases.extend([
        (vec!["critical", "--preset", "old"], "old"),
        (vec!["critical", "--params", &malformed], "malformed.toml"),
        (vec!["critical", "--params", &unknown], "K_pyy"),
        (vec!["critical", "--params", &negative], "m_t"),
        (vec!["critical", "--params", &text], "mu"),
        (vec!["critical", "--params", "/nonexistent/p.toml"], "/nonexistent/p.toml"),
        (vec!["simulate", "--v", "0"], "v"),
        (vec!["simulate", "--v", "-5"], "v"),
        (vec!["simulate", "--v", "100", "--init", "yw9=0.1"], "yw9"),
        (vec!["simulate", "--v", "100", "--init", "yw1=x"], "yw1"),
        (vec!["simulate", "--v", "100", "--record", "0"], "record"),
        (vec!["simulate", "--v", "100", "--rtol", "-1"], "rtol"),
        (vec!["diagram", "--from", "30", "--to", "40", "--step", "0", "--out", "/tmp/x"], "step"),
        (vec!["diagram", "--axis", "speed", "--from", "30", "--to", "40", "--step", "1", "--out",
            "/tmp/x"], "speed"),
        (vec!["diagram", "--axis", "mu", "--from", "-0.1", "--to", "0.2", "--step", "0.1",
            "--out", "/tmp/x"], "mu"),
    ]);
    for (args, word) in cases {
        one_line_error(&huntmap(&args), word, &format!("{args:?}"));
    }
}

/// A failed write (an output path that is a file) reports the path and leaves the file alone.
#[test]
fn unwritable_output_is_reported_and_nothing_is_destroyed() {
    let d = tmpdir("unwritable");
    let file = d.join("results");
    std::fs::write(&file, "precious").unwrap();
    let o = huntmap_into(
        &file,
        &["simulate", "--v", "60", "--transient", "1", "--record", "1"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("results"));
    assert_eq!(read(&file), "precious");
}

#[test]
fn instability_json_has_the_documented_fields() {
    let j = json(&huntmap(&["instability", "--json"]));
    for k in ["v_instability", "v_nonlinear_critical", "v_linear"] {
        assert!(j[k].as_f64().is_some(), "{k}: {j}");
    }
    assert!(j.get("v_symmetry_breaking").is_some());
    let kind = j["instability_kind"].as_str().unwrap();
    assert!(
        ["period-doubling", "fold", "neimark-sacker", "pitchfork"].contains(&kind),
        "{kind}"
    );
    assert!(j["v_nonlinear_critical"].as_f64() < j["v_instability"].as_f64());
}

#[test]
fn continue_writes_branch_special_points_and_plot() {
    let d = tmpdir("cont");
    let j = json(&huntmap_into(
        &d,
        &["continue", "--from", "114", "--to", "116", "--json"],
    ));
    let kinds: Vec<&str> = j["special"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["kind"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"pitchfork") && kinds.contains(&"grazing"),
        "{kinds:?}"
    );
    larger_than(
        &d,
        50,
        &[
            "branch.json",
            "branch.csv",
            "special.csv",
            "branch.png",
            "branch.svg",
        ],
    );
    let e = huntmap_into(
        &d,
        &[
            "continue", "--axis", "speed", "--from", "114", "--to", "116",
        ],
    );
    assert_eq!(e.status.code(), Some(2));
}

#[test]
fn continue_from_the_hopf_point_and_switch_at_a_pitchfork() {
    let d = tmpdir("cont-hopf");
    let j = json(&huntmap_into(
        &d,
        &[
            "continue", "--start", "hopf", "--from", "100", "--to", "110", "--json",
        ],
    ));
    assert!(
        j["start"]
            .as_str()
            .unwrap()
            .contains("Hopf point v = 107.377"),
        "{j}"
    );
    // Born at v_L, the small orbit turns back at a fold near 107.80 m/s and the branch runs
    // down to the range's end.
    let folds: Vec<f64> = j["special"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["kind"] == "fold")
        .map(|s| s["param"].as_f64().unwrap())
        .collect();
    assert!(
        folds.len() == 1 && folds[0] > 107.7 && folds[0] < 107.9,
        "{j}"
    );
    // Switch onto the asymmetric orbit at the pitchfork of a symmetric branch.
    let sym = tmpdir("cont-sym");
    huntmap_into(&sym, &["continue", "--from", "115", "--to", "115.6"]);
    let asym = tmpdir("cont-asym");
    let j = json(&huntmap_into(
        &asym,
        &[
            "continue",
            "--start",
            sym.join("branch.json").to_str().unwrap(),
            "--switch",
            "pitchfork",
            "--from",
            "115.3",
            "--to",
            "116",
            "--json",
        ],
    ));
    assert!(j["start"].as_str().unwrap().contains("pitchfork"), "{j}");
    let b: serde_json::Value = serde_json::from_str(&read(&asym.join("branch.json"))).unwrap();
    let pts = b["points"].as_array().unwrap();
    assert!(pts.len() > 3, "{b}");
    // Every point of the switched branch is asymmetric.
    assert!(pts.iter().all(|o| o["symmetric"] == false), "{b}");
    // Bad switches are one-line errors.
    for (args, needle) in [
        (vec!["--start", "hopf", "--switch", "pitchfork"], "--switch"),
        (
            vec![
                "--start",
                sym.join("branch.json").to_str().unwrap(),
                "--switch",
                "period-doubling",
            ],
            "no period-doubling",
        ),
    ] {
        let mut a = vec!["continue", "--from", "115.3", "--to", "116", "--out"];
        a.push(asym.to_str().unwrap());
        a.extend(args);
        let o = huntmap(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.code() != Some(0)
                && err.contains(needle)
                && err.trim_end().lines().count() == 1,
            "{err}"
        );
    }
}

#[test]
fn trace_hopf_curve_matches_critical() {
    let d = tmpdir("trace");
    let j = json(&huntmap_into(
        &d,
        &[
            "trace", "--kind", "hopf", "--axis", "K_py", "--from", "6e6", "--to", "7e6", "--json",
        ],
    ));
    let pts = j["points"].as_array().unwrap();
    assert!(pts.len() >= 3, "{j}");
    // The curve's value at K_py = 7e6 is `critical` at K_py = 7e6.
    let last = pts.last().unwrap();
    assert!((last["p1"].as_f64().unwrap() - 7e6).abs() < 1.0, "{j}");
    let c = json(&huntmap(&["critical", "--set", "K_py=7e6", "--json"]));
    let (a, b) = (
        last["p2"].as_f64().unwrap(),
        c["v_linear"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-3, "trace {a} vs critical {b}");
    assert!(d.join("curves.csv").metadata().unwrap().len() > 30);
    let o = huntmap_into(
        &d,
        &[
            "trace", "--kind", "torus", "--axis", "K_py", "--from", "6e6", "--to", "7e6",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2) && err.contains("--kind") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}

#[test]
fn diagram_spec_files_are_checked() {
    let d = tmpdir("spec");
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"x\"\naxis = \"v\"\nfrom = 30.0\nto = 40.0\nstep = 1.0\nstpe = 2\n",
    )
    .unwrap();
    let o = huntmap(&["diagram", "--spec", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("stpe") && err.trim_end().lines().count() == 1,
        "{err}"
    );
    // Every shipped spec parses (a dry check: an unknown axis or key would fail at once).
    for e in
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scans/diagrams")).unwrap()
    {
        let text = read(&e.unwrap().path());
        let t: toml::Table = text.parse().unwrap();
        for k in t.keys() {
            assert!(
                [
                    "name",
                    "description",
                    "preset",
                    "params",
                    "axis",
                    "from",
                    "to",
                    "step",
                    "directions",
                    "keep"
                ]
                .contains(&k.as_str()),
                "{k}"
            );
        }
    }
}

/// `trace --from` a scan: the scan's class change 1-2-2 -> asymmetric is read as the
/// pitchfork, seeded from the scan's cell, traced across the scan's K_py range; the curve sits
/// on the scan's refined boundaries to the scan's tolerance (0.05 m/s) and, at K_py = 5.2 MN/m,
/// on the symmetry-breaking speed `instability` locates independently (1e-5 m/s).
#[test]
fn trace_from_a_scan_follows_its_pitchfork_boundary() {
    let d = tmpdir("trace-scan");
    huntmap_ok(&[
        "scan",
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../scans/quick-trace.toml"),
        "--out",
        d.to_str().unwrap(),
    ]);
    huntmap_ok(&[
        "trace",
        "--from",
        d.to_str().unwrap(),
        "--kind",
        "pitchfork",
    ]);
    let cmp = read(&d.join("comparison.csv"));
    let rows = csv_rows(&cmp);
    // One pitchfork boundary on each of the three lines, all within the tolerance.
    assert_eq!(rows.len(), 3, "{cmp}");
    for r in &rows {
        assert_eq!(r[1], "pitchfork", "{cmp}");
        let diff: f64 = r[8]
            .parse()
            .unwrap_or_else(|_| panic!("no curve value: {cmp}"));
        assert!(diff.abs() <= 0.05, "{cmp}");
    }
    let curve = read(&d.join("curves.csv"));
    let pts: Vec<(f64, f64)> = csv_rows(&curve)
        .iter()
        .map(|c| (c[3].parse().unwrap(), c[4].parse().unwrap()))
        .collect();
    // Across the scan's range 5.0-5.4 MN/m, falling in v as K_py grows.
    let (lo, hi) = (pts.first().unwrap(), pts.last().unwrap());
    assert!(
        (lo.1 - 5.0e6).abs() < 1.0 && (hi.1 - 5.4e6).abs() < 1.0,
        "{curve}"
    );
    assert!(lo.0 > hi.0 + 3.0, "{curve}");
    let at = |a: f64| {
        pts.windows(2)
            .find(|w| (w[0].1 - a) * (w[1].1 - a) <= 0.0)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (a - w[0].1) / (w[1].1 - w[0].1))
            .unwrap()
    };
    let inst = json(&huntmap(&["instability", "--json"]));
    let v_sb = inst["v_symmetry_breaking"].as_f64().unwrap();
    // The seed line is K_py = 5.2 MN/m: the curve passes through the located point itself.
    assert!(
        (at(5.2e6) - v_sb).abs() < 1e-5,
        "curve {} vs instability {v_sb}",
        at(5.2e6)
    );
    larger_than(
        &d,
        1000,
        &["regions_w1_traced.png", "regions_w1_traced.svg"],
    );
    // A seed given by hand: the pitchfork on the family through the attractor at 114 m/s.
    let hand = tmpdir("trace-seed");
    huntmap_into_ok(
        &hand,
        &[
            "trace",
            "--seed",
            "v=114,K_py=5.2e6",
            "--kind",
            "pitchfork",
            "--v-dir",
            "up",
            "--to",
            "5.3e6",
        ],
    );
    let first = read(&hand.join("curves.csv"));
    let v0: f64 = first
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (v0 - v_sb).abs() < 1e-5,
        "seeded by hand at {v0}, instability {v_sb}"
    );
    for bad in [
        "v=114",
        "K_py=5e6,K_px=1e7",
        "v=114,K_py=abc",
        "v=-1,K_py=5e6",
    ] {
        let o = huntmap_into(&hand, &["trace", "--seed", bad, "--to", "6e6"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.code() == Some(2)
                && err.contains("--seed")
                && err.trim_end().lines().count() == 1,
            "{bad}: {err}"
        );
    }
    // --to does not go with --from a scan; a missing directory is named.
    let o = huntmap(&["trace", "--from", d.to_str().unwrap(), "--to", "6e6"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(2) && err.contains("--to"), "{err}");
    let o = huntmap(&["trace", "--from", "/nonexistent/scan"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2) && err.contains("--from"),
        "{err}"
    );
}
