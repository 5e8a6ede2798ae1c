use super::*;

const OK: &str = r#"
name = "t"
[x]
param = "v"
from = 90
to = 130
points = 5
[y]
param = "K_py"
from = 4e6
to = 8e6
points = 3
[refine]
tolerance = 0.5
"#;

fn err(extra: &str) -> String {
    parse(&format!("{OK}{extra}")).unwrap_err().to_string()
}
/// Top-level keys go before the first table.
fn top(extra: &str) -> String {
    parse(&format!("{extra}{OK}")).unwrap_err().to_string()
}

#[test]
fn parses_and_defaults() {
    let s = parse(OK).unwrap();
    assert_eq!(s.x.values(), vec![90.0, 100.0, 110.0, 120.0, 130.0]);
    assert_eq!(s.y.values(), vec![4e6, 6e6, 8e6]);
    assert_eq!(s.ramp, Which::X);
    assert!(s.up);
    assert_eq!(s.wheelsets, vec![0]);
    assert!(s.sim.early_stop.is_some());
    assert_eq!(s.refine_tol, 0.5);
}

#[test]
fn refuses_by_key() {
    assert!(err("[sweep]\nfoo = 1\n").contains("sweep.foo: unknown key"));
    assert!(
        top("bar = 1\n").starts_with("bar: unknown key"),
        "{}",
        top("bar = 1\n")
    );
    assert!(err("[simulation]\nrtol = -1\n").contains("simulation.rtol"));
    assert!(err("[simulation]\nrecord = 0\n").contains("simulation.record"));
    assert!(err("[sweep]\ndirection = \"sideways\"\n").contains("sweep.direction"));
    let rev = OK.replace("from = 90", "from = 140");
    assert!(parse(&rev).unwrap_err().to_string().contains("x.to"));
    let neg = OK.replace("from = 4e6", "from = -4e6");
    assert!(parse(&neg).unwrap_err().to_string().contains("y.from"));
    let one = OK.replace("points = 5", "points = 1");
    assert!(parse(&one).unwrap_err().to_string().contains("x.points"));
    let unknown = OK.replace("param = \"v\"", "param = \"speed\"");
    assert!(parse(&unknown).unwrap_err().to_string().contains("x.param"));
    let params = format!("{OK}[params]\nmu = 0\n");
    assert!(parse(&params).unwrap_err().to_string().contains("mu"));
    assert!(err("[init]\nzz = 1\n").contains("init.zz"));
    assert!(top("wheelsets = [4]\n").contains("wheelsets"));
    let coarse = OK.replace("tolerance = 0.5", "tolerance = 20");
    assert!(parse(&coarse)
        .unwrap_err()
        .to_string()
        .contains("refine.tolerance"));
    // one line each
    assert!(!err("[sweep]\nfoo = 1\n").contains('\n'));
}

#[test]
fn refuses_what_cannot_be_computed() {
    // Refinement below the float spacing of the ramped axis (it would bisect forever).
    for tol in ["1e-15", "1e-300", "5e-324"] {
        let e = parse(&OK.replace("tolerance = 0.5", &format!("tolerance = {tol}")))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("refine.tolerance: ") && e.contains(tol),
            "{e}"
        );
    }
    // Ranges at the float spacing of their values, by range and by spacing.
    for (to, points) in [("90.00000000000001", "5"), ("90.0000000001", "100000")] {
        let text = OK
            .replace("to = 130", &format!("to = {to}"))
            .replace("points = 5", &format!("points = {points}"));
        let e = parse(&text).unwrap_err().to_string();
        assert!(e.starts_with("x.to: ") && e.contains("too close"), "{e}");
    }
    // Durations beyond 1e5 s of simulated time.
    for key in ["first_transient", "transient", "record"] {
        let e = err(&format!("[simulation]\n{key} = 1e308\n"));
        assert!(e.starts_with(&format!("simulation.{key}: 1e308")), "{e}");
    }
    // A parameter or an axis outside its physical range, unless allowed.
    let e = err("[params]\nm_w = 5e-324\n");
    assert!(
        e.contains("m_w = 5e-324") && e.contains("physical range"),
        "{e}"
    );
    let big = OK.replace("to = 8e6", "to = 1e300");
    let e = parse(&big).unwrap_err().to_string();
    assert!(e.starts_with("y.to: ") && e.contains("1e300"), "{e}");
    let allowed = format!("allow_unphysical = true\n{big}[params]\nm_w = 1e7\n");
    let spec = parse(&allowed).unwrap();
    assert!(spec.allow_unphysical && spec.params.m_w == 1e7);
    // The flag stays out of the fingerprint when off.
    assert!(!serde_json::to_string(&parse(OK).unwrap())
        .unwrap()
        .contains("allow_unphysical"));
    // The key that is wrong, a date called a date, values cut short.
    let e = err("[classify]\nn_max = 0\n");
    assert!(e.starts_with("classify.n_max: 0 "), "{e}");
    let e = err("[params]\nK_py = 1979-05-27\n");
    assert!(
        e.contains("is a date") && !e.contains("toml_private"),
        "{e}"
    );
    let long = format!("name = \"{}\"\n", "x y".repeat(100_000));
    let e = parse(&format!("{long}{}", OK.replace("name = \"t\"", "")))
        .unwrap_err()
        .to_string();
    assert!(e.len() < 200, "{}", e.len());
    let e = err("[simulation]\nrecord = 1e300\n");
    assert!(e.contains("1e300") && e.len() < 200, "{e}");
}
