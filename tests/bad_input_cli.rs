//! Bad input to `huntmap scan`, `merge` and `slurm`: each case is refused with exit status 2 and
//! one line naming the fault, and a finished results directory given as --out is left byte for
//! byte as it was (nothing lost).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn huntmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_huntmap"))
        .args(args)
        .output()
        .expect("run huntmap")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("huntmap-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn quick() -> String {
    format!("{}/../../scans/quick-test.toml", env!("CARGO_MANIFEST_DIR"))
}

fn one_line_error(o: &Output, want: &str, case: &str) {
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{case}: {e}");
    assert_eq!(e.trim().lines().count(), 1, "{case}: {e}");
    assert!(
        e.starts_with("error: ") && e.contains(want),
        "{case}: want {want:?} in {e}"
    );
}

fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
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

#[test]
fn bad_scan_files_are_one_line_errors_and_lose_nothing() {
    let root = tmpdir("files");
    let good = root.join("good");
    let o = huntmap(&[
        "scan",
        &quick(),
        "--out",
        good.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(o.status.success());
    let before = snapshot(&good);
    let text = std::fs::read_to_string(quick()).unwrap();
    let params = |extra: &str| {
        text.replace(
            "preset = \"new\"",
            &format!("preset = \"new\"\n[params]\n{extra}"),
        )
    };
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "malformed TOML",
            text.replace("name = \"quick-test\"", "name = \"quick"),
            "line",
        ),
        (
            "unclosed table",
            text.replace("[refine]", "[refine"),
            "line",
        ),
        (
            "unknown top key",
            format!("colour = 3\n{text}"),
            "colour: unknown key",
        ),
        (
            "unknown section",
            format!("{text}\n[foo]\nx = 1\n"),
            "foo: unknown key",
        ),
        (
            "unknown key in a section",
            text.replace("[refine]", "[refine]\nspeed = 3"),
            "refine.speed",
        ),
        (
            "points a string",
            text.replace("points = 6", "points = \"6\""),
            "x.points",
        ),
        (
            "from a string",
            text.replace("from = 100", "from = \"a\""),
            "x.from",
        ),
        (
            "points fractional",
            text.replace("points = 6", "points = 6.5"),
            "x.points",
        ),
        (
            "wheelsets not a list",
            text.replace("wheelsets = [1, 2]", "wheelsets = 1"),
            "wheelsets",
        ),
        (
            "NaN bound",
            text.replace("from = 100", "from = nan"),
            "x.from",
        ),
        (
            "infinite bound",
            text.replace("to = 125", "to = inf"),
            "x.to",
        ),
        (
            "minus infinite bound",
            text.replace("from = 100", "from = -inf"),
            "x.from",
        ),
        ("negative mass", params("m_w = -1"), "m_w"),
        ("zero mass", params("m_t = 0"), "m_t"),
        ("negative stiffness", params("K_px = -1e6"), "K_px"),
        ("NaN stiffness", params("K_sy = nan"), "K_sy"),
        ("infinite parameter", params("K_pz = inf"), "K_pz"),
        ("unknown parameter", params("K_foo = 1"), "K_foo"),
        (
            "negative ramp bound",
            text.replace("from = 5.2e6", "from = -1"),
            "y.from",
        ),
        (
            "empty grid",
            text.replace("points = 6", "points = 0"),
            "x.points",
        ),
        (
            "one point",
            text.replace("points = 6", "points = 1"),
            "x.points",
        ),
        (
            "reversed range",
            text.replace("to = 125", "to = 90"),
            "x.to",
        ),
        ("empty range", text.replace("to = 125", "to = 100"), "x.to"),
        (
            "enormous grid",
            text.replace("points = 6", "points = 1000000000"),
            "x.points",
        ),
        (
            "unknown axis name",
            text.replace("param = \"v\"", "param = \"speed\""),
            "x.param",
        ),
        (
            "same parameter on both axes",
            text.replace("param = \"K_py\"", "param = \"v\""),
            "y.param",
        ),
        (
            "unknown sweep axis",
            text.replace("axis = \"x\"", "axis = \"z\""),
            "sweep.axis",
        ),
        (
            "unknown direction",
            text.replace("direction = \"both\"", "direction = \"sideways\""),
            "sweep.direction",
        ),
        (
            "wheelset 4",
            text.replace("wheelsets = [1, 2]", "wheelsets = [4]"),
            "wheelsets",
        ),
        (
            "wheelset 0",
            text.replace("wheelsets = [1, 2]", "wheelsets = [0]"),
            "wheelsets",
        ),
        (
            "negative transient",
            text.replace("transient = 5", "transient = -5"),
            "simulation.transient",
        ),
        (
            "negative record",
            text.replace("record = 5", "record = -5"),
            "simulation.record",
        ),
        (
            "unknown preset",
            text.replace("preset = \"new\"", "preset = \"old\""),
            "preset",
        ),
        (
            "negative refine tolerance",
            text.replace("tolerance = 1.0", "tolerance = -1"),
            "refine.tolerance",
        ),
        ("empty file", String::new(), "name: missing"),
    ];
    assert!(cases.len() >= 30);
    for (case, body, want) in &cases {
        let f = root.join("bad.toml");
        std::fs::write(&f, body).unwrap();
        // Against the finished directory: refused before anything is written.
        let o = huntmap(&["scan", f.to_str().unwrap(), "--out", good.to_str().unwrap()]);
        one_line_error(&o, want, case);
        let o = huntmap(&[
            "slurm",
            f.to_str().unwrap(),
            "--tasks",
            "2",
            "--out",
            good.to_str().unwrap(),
        ]);
        one_line_error(&o, want, case);
    }
    assert!(
        snapshot(&good) == before,
        "a refused scan changed the results directory"
    );

    // Not a scan file, no such file, an output directory that cannot be created.
    let o = huntmap(&["scan", root.join("none.toml").to_str().unwrap()]);
    one_line_error(&o, "none.toml", "missing scan file");
    std::fs::write(root.join("afile"), "x").unwrap();
    let o = huntmap(&[
        "scan",
        &quick(),
        "--out",
        root.join("afile").to_str().unwrap(),
    ]);
    one_line_error(&o, "cannot create output directory", "--out is a file");
    let o = huntmap(&[
        "scan",
        &quick(),
        "--out",
        root.join("afile/sub").to_str().unwrap(),
    ]);
    one_line_error(&o, "cannot create output directory", "--out under a file");
    let o = huntmap(&[
        "scan",
        &quick(),
        "--out",
        good.to_str().unwrap(),
        "--threads",
        "0",
    ]);
    one_line_error(&o, "--threads", "--threads 0");

    // The results directory of another scan: refused unless --force.
    let other = text.replace("to = 125", "to = 124");
    let f = root.join("other.toml");
    std::fs::write(&f, &other).unwrap();
    let o = huntmap(&["scan", f.to_str().unwrap(), "--out", good.to_str().unwrap()]);
    one_line_error(&o, "another scan", "results of another scan");
    let o = huntmap(&[
        "scan",
        f.to_str().unwrap(),
        "--out",
        good.to_str().unwrap(),
        "--fresh",
    ]);
    one_line_error(&o, "--force", "results of another scan, --fresh");
    assert!(
        snapshot(&good) == before,
        "a refused scan changed the results directory"
    );
    let o = huntmap(&[
        "scan",
        f.to_str().unwrap(),
        "--out",
        good.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&root);
}
