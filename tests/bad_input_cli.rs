//! Bad input to `huntmap scan`, `merge` and `slurm`: each case is refused with exit status 2 and
//! one line naming the fault, and a finished results directory given as --out is left byte for
//! byte as it was (nothing lost).

mod common;
use common::{
    huntmap, huntmap_into, huntmap_into_ok, huntmap_ok, one_line_error, quick, snapshot, stderr,
};

use std::path::PathBuf;

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("bad", name, true)
}

/// A scratch folder for `name` and the path of an output folder `d` in it (not created).
fn tmpdir_and_out(name: &str) -> (PathBuf, PathBuf) {
    let root = tmpdir(name);
    let d = root.join("d");
    (root, d)
}

/// How a bad scan file is refused: `Invalid`, a file that cannot be read, or a value of the
/// wrong type, sign or range (refused before anything is written, by scan and by slurm);
/// `Limit`, a file that used to hang, run into the step limit or pass nonsense (refused by key
/// and value, in well under 10 s).
#[derive(Clone, Copy, PartialEq)]
enum Fault {
    Invalid,
    Limit,
}
use Fault::{Invalid, Limit};

/// Bad scan files made by one replacement in scans/quick-test.toml. Each: how it is refused,
/// the case's name, the text replaced and by what, what the error must contain.
#[rustfmt::skip]
const REPLACED: [(Fault, &str, &str, &str, &str); 35] = [
    // Refused before anything is written, by scan and by slurm.
    (Invalid, "malformed TOML", "name = \"quick-test\"", "name = \"quick", "line"),
    (Invalid, "unclosed table", "[refine]", "[refine", "line"),
    (Invalid, "unknown key in a section", "[refine]", "[refine]\nspeed = 3", "refine.speed"),
    (Invalid, "points a string", "points = 6", "points = \"6\"", "x.points"),
    (Invalid, "from a string", "from = 100", "from = \"a\"", "x.from"),
    (Invalid, "points fractional", "points = 6", "points = 6.5", "x.points"),
    (Invalid, "wheelsets not a list", "wheelsets = [1, 2]", "wheelsets = 1", "wheelsets"),
    (Invalid, "NaN bound", "from = 100", "from = nan", "x.from"),
    (Invalid, "infinite bound", "to = 125", "to = inf", "x.to"),
    (Invalid, "minus infinite bound", "from = 100", "from = -inf", "x.from"),
    (Invalid, "negative ramp bound", "from = 5.2e6", "from = -1", "y.from"),
    (Invalid, "empty grid", "points = 6", "points = 0", "x.points"),
    (Invalid, "one point", "points = 6", "points = 1", "x.points"),
    (Invalid, "reversed range", "to = 125", "to = 90", "x.to"),
    (Invalid, "empty range", "to = 125", "to = 100", "x.to"),
    (Invalid, "enormous grid", "points = 6", "points = 1000000000", "x.points"),
    (Invalid, "unknown axis name", "param = \"v\"", "param = \"speed\"", "x.param"),
    (Invalid, "same parameter on both axes", "param = \"K_py\"", "param = \"v\"", "y.param"),
    (Invalid, "unknown sweep axis", "axis = \"x\"", "axis = \"z\"", "sweep.axis"),
    (Invalid, "unknown direction", "direction = \"both\"", "direction = \"sideways\"", "sweep.direction"),
    (Invalid, "wheelset 4", "wheelsets = [1, 2]", "wheelsets = [4]", "wheelsets"),
    (Invalid, "wheelset 0", "wheelsets = [1, 2]", "wheelsets = [0]", "wheelsets"),
    (Invalid, "negative transient", "transient = 5", "transient = -5", "simulation.transient"),
    (Invalid, "negative record", "record = 5", "record = -5", "simulation.record"),
    (Invalid, "unknown preset", "preset = \"new\"", "preset = \"old\"", "preset"),
    (Invalid, "negative refine tolerance", "tolerance = 1.0", "tolerance = -1", "refine.tolerance"),
    // Bisection below the float spacing of the axis (every tiny tolerance).
    (Limit, "tolerance 1e-15", "tolerance = 1.0", "tolerance = 1e-15", "refine.tolerance: 1e-15"),
    (Limit, "tolerance 1e-300", "tolerance = 1.0", "tolerance = 1e-300", "refine.tolerance: 1e-300"),
    (Limit, "tolerance 5e-324", "tolerance = 1.0", "tolerance = 5e-324", "refine.tolerance: 5e-324"),
    // Durations past 1e5 s of simulated time.
    (Limit, "first_transient 1e308", "first_transient = 20", "first_transient = 1e308", "simulation.first_transient: 1e308"),
    (Limit, "transient 1e308", "transient = 5", "transient = 1e308", "simulation.transient: 1e308"),
    (Limit, "record 1e6", "record = 5", "record = 1e6", "simulation.record: 1000000 "),
    // An axis end outside the physical range.
    (Limit, "axis end unphysical", "to = 7e6", "to = 1e300", "y.to"),
    // Ranges at the float spacing of their values.
    (Limit, "range at float spacing", "from = 100", "from = 124.99999999999999", "x.to"),
    (Limit, "range 1e-14 wide", "to = 125", "to = 100.00000000000001", "x.to"),
];

/// Bad scan files made by adding a [params] line. Each: how it is refused, the case's name, the
/// line, what the error must contain.
#[rustfmt::skip]
const PARAMS: [(Fault, &str, &str, &str); 14] = [
    // Values of the wrong sign or not finite, a name that is no parameter.
    (Invalid, "negative mass", "m_w = -1", "m_w"),
    (Invalid, "zero mass", "m_t = 0", "m_t"),
    (Invalid, "negative stiffness", "K_px = -1e6", "K_px"),
    (Invalid, "NaN stiffness", "K_sy = nan", "K_sy"),
    (Invalid, "infinite parameter", "K_pz = inf", "K_pz"),
    (Invalid, "unknown parameter", "K_foo = 1", "K_foo"),
    // Outside their physical ranges (masses, stiffnesses, geometry, mu, lambda).
    (Limit, "m_w tiny", "m_w = 5e-324", "m_w = 5e-324"),
    (Limit, "m_w huge", "m_w = 1e308", "m_w = 1e308"),
    (Limit, "m_t tiny", "m_t = 5e-324", "m_t = 5e-324"),
    (Limit, "K_r huge", "K_r = 1e308", "K_r = 1e308"),
    (Limit, "C_sy huge", "C_sy = 1e17", "C_sy = 1e17"),
    (Limit, "eta huge", "eta = 3", "eta = 3"),
    (Limit, "mu above 1", "mu = 5", "mu = 5"),
    (Limit, "lambda above 1", "lambda = 7", "lambda = 7"),
];

/// The cases of `fault` in REPLACED and PARAMS: name, scan file, what the error must contain.
/// The files are `text` with the replacement, or `params` of the [params] line.
fn scan_file_cases(
    fault: Fault,
    text: &str,
    params: impl Fn(&str) -> String,
) -> Vec<(&'static str, String, &'static str)> {
    let replaced = REPLACED.iter().filter(|c| c.0 == fault);
    let added = PARAMS.iter().filter(|c| c.0 == fault);
    replaced
        .map(|&(_, case, from, to, want)| (case, text.replace(from, to), want))
        .chain(added.map(|&(_, case, line, want)| (case, params(line), want)))
        .collect()
}

#[test]
fn bad_scan_files_are_one_line_errors_and_lose_nothing() {
    let root = tmpdir("files");
    let good = root.join("good");
    huntmap_into_ok(&good, &["scan", &quick(), "--threads", "2"]);
    let before = snapshot(&good);
    let text = std::fs::read_to_string(quick()).unwrap();
    let params = |extra: &str| {
        text.replace(
            "preset = \"new\"",
            &format!("preset = \"new\"\n[params]\n{extra}"),
        )
    };
    #[rustfmt::skip]
    let mut cases: Vec<(&str, String, &str)> = vec![
        ("unknown top key", format!("colour = 3\n{text}"), "colour: unknown key"),
        ("unknown section", format!("{text}\n[foo]\nx = 1\n"), "foo: unknown key"),
        ("empty file", String::new(), "name: missing"),
    ];
    cases.extend(scan_file_cases(Invalid, &text, params));
    assert!(cases.len() >= 30);
    for (case, body, want) in &cases {
        let f = root.join("bad.toml");
        std::fs::write(&f, body).unwrap();
        // Against the finished directory: refused before anything is written.
        let o = huntmap_into(&good, &["scan", f.to_str().unwrap()]);
        one_line_error(&o, want, case);
        let o = huntmap_into(&good, &["slurm", f.to_str().unwrap(), "--tasks", "2"]);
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
    for (out, case) in [
        ("afile", "--out is a file"),
        ("afile/sub", "--out under a file"),
    ] {
        let o = huntmap_into(&root.join(out), &["scan", &quick()]);
        one_line_error(&o, "cannot create output directory", case);
    }
    let o = huntmap_into(&good, &["scan", &quick(), "--threads", "0"]);
    one_line_error(&o, "--threads", "--threads 0");

    // The results directory of another scan: refused unless --force.
    let other = text.replace("to = 125", "to = 124");
    let f = root.join("other.toml");
    std::fs::write(&f, &other).unwrap();
    let o = huntmap_into(&good, &["scan", f.to_str().unwrap()]);
    one_line_error(&o, "another scan", "results of another scan");
    let o = huntmap_into(&good, &["scan", f.to_str().unwrap(), "--fresh"]);
    one_line_error(&o, "--force", "results of another scan, --fresh");
    assert!(
        snapshot(&good) == before,
        "a refused scan changed the results directory"
    );
    huntmap_into_ok(&good, &["scan", f.to_str().unwrap(), "--force"]);
    let _ = std::fs::remove_dir_all(&root);
}

/// A short diagram and a short simulation, each but the folder after its --out.
const DIAGRAM: [&str; 14] = [
    "diagram",
    "--from",
    "110",
    "--to",
    "112",
    "--step",
    "1",
    "--transient",
    "1",
    "--record",
    "1",
    "--first-transient",
    "1",
    "--out",
];
const SIMULATE: [&str; 8] = [
    "simulate",
    "--v",
    "114",
    "--transient",
    "1",
    "--record",
    "1",
    "--out",
];

/// Runs huntmap and checks the one-line refusal, and that it came in well under 10 s (a
/// refusal never computes).
fn refused_fast(args: &[&str], want: &str, case: &str) {
    let t = std::time::Instant::now();
    let o = huntmap(args);
    one_line_error(&o, want, case);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.len() < 400, "{case}: a {}-byte line", e.len());
    assert!(
        t.elapsed().as_secs_f64() < 10.0,
        "{case}: {:?}",
        t.elapsed()
    );
}

/// Scan files that used to hang, run into the step limit, or pass nonsense: refused by key
/// and value, in well under 10 s (the runs without the checks never ended).
#[test]
fn scan_files_that_cannot_be_computed_are_refused() {
    let root = tmpdir("limits");
    let text = std::fs::read_to_string(quick()).unwrap();
    let params = |extra: &str| format!("{text}\n[params]\n{extra}\n");
    let long = "9".repeat(100_000);
    // Messages: the key that is wrong, a date called a date, long values cut.
    #[rustfmt::skip]
    let mut cases: Vec<(&str, String, &str)> = vec![
        ("n_max 0", format!("{text}\n[classify]\nn_max = 0\n"), "classify.n_max: 0"),
        ("a date", params("K_py = 1979-05-27"), "is a date, not a number"),
        ("a 100000-digit number", params(&format!("K_px = \"{long}\"")), "K_px"),
        ("a 100000-character key", params(&format!("{} = 1", "K".repeat(100_000))),
            "unknown parameter"),
    ];
    cases.extend(scan_file_cases(Limit, &text, params));
    for (case, body, want) in &cases {
        let f = root.join("bad.toml");
        std::fs::write(&f, body).unwrap();
        let out = root.join("out");
        refused_fast(
            &["scan", f.to_str().unwrap(), "--out", out.to_str().unwrap()],
            want,
            case,
        );
        let e = stderr(&huntmap(&["scan", f.to_str().unwrap()]));
        assert!(
            !e.contains("toml_private") && !e.contains("early_stop.n_max"),
            "{case}: {e}"
        );
        assert!(!out.exists(), "{case}: a refused scan created its folder");
    }
    // The documented way outside the ranges.
    let f = root.join("unphysical.toml");
    std::fs::write(
        &f,
        format!("allow_unphysical = true\n{}", params("K_r = 1e12")),
    )
    .unwrap();
    huntmap_ok(&[
        "scan",
        f.to_str().unwrap(),
        "--out",
        root.join("u").to_str().unwrap(),
    ]);
    let _ = std::fs::remove_dir_all(&root);
}

/// Flags of the other commands: bisection tolerances below the float spacing, durations,
/// parameters outside the physical ranges, reversed and too-narrow ranges, thread counts,
/// shard counts, huge scans, Slurm times.
#[test]
fn flags_that_cannot_be_computed_are_refused() {
    let (root, d) = tmpdir_and_out("flags");
    let ds = d.to_str().unwrap();
    let q = quick();
    #[rustfmt::skip]
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["critical", "--tol", "1e-15"], "--tol = 1e-15"),
        (vec!["critical", "--tol", "1e-300"], "--tol = 1e-300"),
        (vec!["critical", "--v-max", "1e308"], "--v-max"),
        (vec!["critical", "--set", "m_w=1e308"], "m_w = 1e308"),
        (vec!["critical", "--set", "m_t=5e-324"], "m_t = 5e-324"),
        (vec!["critical", "--set", "K_r=1e308"], "K_r = 1e308"),
        (vec!["critical", "--set", "I_wz=1e12"], "I_wz = 1000000000000"),
        (vec!["simulate", "--v", "114", "--set", "m_w=1e308"], "m_w = 1e308"),
        (vec!["simulate", "--v", "1e308"], "--v"),
        (vec!["simulate", "--v", "114", "--record", "1e308"], "--record"),
        (vec!["simulate", "--v", "114", "--transient", "1e308"], "--transient"),
        (vec!["diagram", "--from", "110", "--to", "120", "--step", "1", "--record", "1e308",
            "--out", ds], "--record"),
        (vec!["diagram", "--from", "110", "--to", "120", "--step", "1", "--first-transient",
            "1e308", "--out", ds], "--first-transient"),
        (vec!["diagram", "--from", "120", "--to", "110", "--step", "1", "--out", ds], "--down"),
        (vec!["diagram", "--from", "100", "--to", "100.00000000000001", "--step", "1", "--out",
            ds], "--to"),
        (vec!["diagram", "--from", "100", "--to", "101", "--step", "1e-14", "--out", ds], "--step"),
        (vec!["diagram", "--from", "100", "--to", "1e308", "--step", "1", "--out", ds], "--to"),
        (vec!["diagram", "--axis", "m_w", "--from", "1e-300", "--to", "1", "--step", "0.1",
            "--out", ds], "--from"),
        (vec!["continue", "--from", "114", "--to", "1e308", "--out", ds], "--to"),
        (vec!["simulate", "--v", "114", "--rtol", "1e-300"], "--rtol: setting rtol = 1e-300"),
        (vec!["instability", "--check", "--check-step", "1e-15"], "--check-step = 1e-15"),
        (vec!["instability", "--axis", "K_py", "--from", "4e6", "--to", "4.000000000000001e6",
            "--out", ds], "too close"),
        (vec!["scan", &q, "--out", ds, "--threads", "100000"], "--threads 100000"),
        (vec!["scan", &q, "--out", ds, "--threads", "1025"], "--threads 1025"),
        (vec!["scan", &q, "--out", ds, "--shard", "7/1000000"], "--shard 7/1000000"),
        (vec!["scan", &q, "--out", ds, "--shard", "2/3"], "--shard 2/3"),
        (vec!["slurm", &q, "--tasks", "3", "--out", ds], "--tasks 3"),
        (vec!["slurm", &q, "--tasks", "2", "--time", "abc", "--out", ds], "--time"),
        (vec!["slurm", &q, "--tasks", "2", "--time", "1:2:3:4", "--out", ds], "--time"),
        (vec!["slurm", &q, "--tasks", "2", "--time", "2h", "--out", ds], "--time"),
    ];
    for (args, want) in &cases {
        refused_fast(args, want, &args.join(" "));
    }
    assert!(!d.exists(), "a refused command created its folder");
    // Numbers in short form, not 309 digits.
    let o = huntmap(&["critical", "--set", "m_w=1e308"]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("000000000000"));
    // A 100000 x 100000 scan: the estimate, and --yes asked for.
    let big = std::fs::read_to_string(&q)
        .unwrap()
        .replace("points = 6", "points = 100000")
        .replace("points = 2", "points = 100000")
        .replace("tolerance = 1.0", "tolerance = 0");
    let f = root.join("big.toml");
    std::fs::write(&f, big).unwrap();
    refused_fast(
        &["scan", f.to_str().unwrap(), "--out", ds],
        "--yes",
        "100000 x 100000",
    );
    let e = stderr(&huntmap(&["scan", f.to_str().unwrap(), "--out", ds]));
    assert!(
        e.contains("CPU hours") && e.contains("1e10 cells") || e.contains("10000000000 cells"),
        "{e}"
    );
    // The documented ways on: accepted.
    for args in [
        vec!["critical", "--set", "K_r=1e12", "--unchecked"],
        vec![
            "slurm", &q, "--tasks", "2", "--time", "1-12:30", "--out", ds,
        ],
        vec!["slurm", &q, "--tasks", "2", "--time", "30", "--out", ds],
    ] {
        let o = huntmap(&args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// Every output folder has one owner: another command's folder is refused (and left as it
/// was) unless --force, merge keeps another scan's map unless --force, and a scan's shard
/// cannot join another scan's shards.
#[test]
fn output_folders_belong_to_one_command() {
    let root = tmpdir("owners");
    let q = quick();
    let scan_dir = root.join("scan");
    let s = scan_dir.to_str().unwrap();
    huntmap_ok(&["scan", &q, "--out", s, "--threads", "2"]);
    let before = snapshot(&scan_dir);
    let into_scan: [(Vec<&str>, &str); 6] = [
        ([&DIAGRAM[..], &[s]].concat(), "diagram into a scan"),
        ([&SIMULATE[..], &[s]].concat(), "simulate into a scan"),
        (
            vec!["continue", "--from", "114", "--to", "115", "--out", s],
            "continue into a scan",
        ),
        (
            vec![
                "instability",
                "--axis",
                "K_py",
                "--from",
                "5e6",
                "--to",
                "6e6",
                "--points",
                "2",
                "--out",
                s,
            ],
            "instability --axis into a scan",
        ),
        (
            vec!["match", "--grid", "2", "--refine", "0", "--out", s],
            "match into a scan",
        ),
        (
            vec![
                "trace", "--kind", "hopf", "--axis", "K_py", "--from", "4e6", "--to", "5e6",
                "--out", s,
            ],
            "trace into a scan",
        ),
    ];
    for (args, case) in &into_scan {
        refused_fast(args, "holds the results of huntmap scan", case);
    }
    assert!(
        snapshot(&scan_dir) == before,
        "a refused command changed the scan's folder"
    );

    // A diagram's folder: simulate --out and scan refused, --force lets simulate in.
    let dd = root.join("diagram");
    let dds = dd.to_str().unwrap();
    huntmap_ok(&[&DIAGRAM[..], &[dds]].concat());
    let before_d = snapshot(&dd);
    refused_fast(
        &[&SIMULATE[..], &[dds]].concat(),
        "holds the results of huntmap diagram",
        "simulate into a diagram",
    );
    refused_fast(
        &["scan", &q, "--out", dds],
        "holds the results of huntmap diagram",
        "scan into a diagram",
    );
    assert!(
        snapshot(&dd) == before_d,
        "a refused command changed the diagram's folder"
    );
    huntmap_ok(&[&SIMULATE[..], &[dds, "--force"]].concat());
    refused_fast(
        &[&DIAGRAM[..], &[dds]].concat(),
        "holds the results of huntmap simulate",
        "diagram after --force",
    );

    // Merge into a finished scan's folder holding another scan file's shards.
    let other = std::fs::read_to_string(&q)
        .unwrap()
        .replace("to = 125", "to = 124");
    let f = root.join("other.toml");
    std::fs::write(&f, other).unwrap();
    let shards = root.join("shards");
    for i in ["0/2", "1/2"] {
        huntmap_into_ok(&shards, &["scan", f.to_str().unwrap(), "--shard", i]);
    }
    let mixed = root.join("mixed");
    std::fs::create_dir_all(&mixed).unwrap();
    for (name, bytes) in &before {
        std::fs::write(mixed.join(name), bytes).unwrap();
    }
    let mut before_m = snapshot(&mixed);
    for n in ["shard-0-of-2.bin", "shard-1-of-2.bin"] {
        std::fs::copy(shards.join(n), mixed.join(n)).unwrap();
    }
    before_m = {
        let mut v = snapshot(&mixed);
        v.retain(|(n, _)| before_m.iter().any(|(m, _)| m == n) || n.starts_with("shard-"));
        v
    };
    refused_fast(
        &["merge", mixed.to_str().unwrap()],
        "another scan",
        "merge over another scan's map",
    );
    assert!(
        snapshot(&mixed) == before_m,
        "a refused merge changed the folder"
    );
    // Nor does a shard of the folder's own scan join the other scan's shards.
    refused_fast(
        &[
            "scan",
            &q,
            "--out",
            mixed.to_str().unwrap(),
            "--shard",
            "0/2",
        ],
        "shards of another scan",
        "a shard among another scan's shards",
    );
    huntmap_ok(&["merge", mixed.to_str().unwrap(), "--force"]);
    let _ = std::fs::remove_dir_all(&root);
}

/// A folder another huntmap run holds is refused in one line (the lock is held here, by the
/// test, the way a running scan holds it).
#[test]
fn a_folder_held_by_another_run_is_refused() {
    let (root, d) = tmpdir_and_out("lock");
    std::fs::create_dir_all(&d).unwrap();
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(d.join(".lock"))
        .unwrap();
    lock.try_lock().unwrap();
    let ds = d.to_str().unwrap();
    refused_fast(
        &["scan", &quick(), "--out", ds],
        "another huntmap run holds",
        "scan",
    );
    refused_fast(
        &[
            "diagram", "--from", "110", "--to", "112", "--step", "1", "--out", ds,
        ],
        "another huntmap run holds",
        "diagram",
    );
    refused_fast(
        &[&SIMULATE[..], &[ds]].concat(),
        "another huntmap run holds",
        "simulate",
    );
    assert!(!d.join("meta.json").exists());
    drop(lock);
    huntmap_ok(&["scan", &quick(), "--out", ds, "--threads", "2"]);
    let _ = std::fs::remove_dir_all(&root);
}

/// A diagram that fails while writing leaves the folder as the previous diagram left it (its
/// files are staged and moved in at the end): here the staging folder cannot be made.
#[test]
fn a_failed_diagram_leaves_the_previous_one_whole() {
    let (root, d) = tmpdir_and_out("staged");
    let ds = d.to_str().unwrap();
    let args = [&DIAGRAM[..], &[ds]].concat();
    huntmap_ok(&args);
    let before = snapshot(&d);
    std::fs::write(d.join(".pictures.tmp"), "in the way").unwrap();
    let o = huntmap(&[&DIAGRAM[..12], &["3", "--out", ds]].concat());
    one_line_error(&o, ".pictures.tmp", "staging folder blocked");
    let mut after = snapshot(&d);
    after.retain(|(n, _)| n != ".pictures.tmp");
    assert!(after == before, "a failed diagram changed the folder");
    let _ = std::fs::remove_dir_all(&root);
}

/// The class of an attractor does not depend on --no-lyapunov, and a record too short to
/// decide says so instead of calling a short exponent "chaotic".
#[test]
fn the_class_does_not_depend_on_the_exponent() {
    let class = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "simulate",
            "--v",
            "114",
            "--transient",
            "2",
            "--record",
            "2",
            "--json",
        ];
        args.extend_from_slice(extra);
        let o = huntmap_ok(&args);
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (with, without) = (class(&[]), class(&["--no-lyapunov"]));
    for k in ["kind", "n", "symmetric"] {
        assert_eq!(with[k], without[k], "{k}");
    }
    for w in 0..3 {
        assert_eq!(
            with["wheelsets"][w]["symbol"],
            without["wheelsets"][w]["symbol"]
        );
    }
    assert_eq!(with["kind"], "periodic");
    assert!(with["lyapunov"].is_f64() && without["lyapunov"].is_null());
    // Two sigma_t crossings: too few to decide.
    let o = huntmap(&[
        "simulate",
        "--v",
        "114",
        "--transient",
        "0",
        "--record",
        "1",
        "--json",
    ]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["kind"], "unresolved");
    assert!(
        j["note"].as_str().unwrap().contains("record too short"),
        "{j}"
    );
}

/// Bytes appended to a finished map.bin are called trailing bytes, not a truncation.
#[test]
fn garbage_after_a_map_is_called_trailing_bytes() {
    let (root, d) = tmpdir_and_out("trailing");
    let ds = d.to_str().unwrap();
    huntmap_ok(&["scan", &quick(), "--out", ds, "--threads", "2"]);
    let mut bytes = std::fs::read(d.join("map.bin")).unwrap();
    bytes.extend_from_slice(b"garbage");
    std::fs::write(d.join("map.bin"), bytes).unwrap();
    let o = huntmap(&["scan", &quick(), "--out", ds, "--threads", "2"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("trailing bytes") && !e.contains("truncated"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&root);
}
