//! Cells true to the centred equilibrium's stability, and coexisting attractors from both ramps,
//! on the criterion bogie (new wheels: v_L = 107.377 m/s, the fold of the period-1 family at
//! 87.071 m/s; between them the centred running and hunting coexist).

use huntmap_model::state::{y_w, DIM};
use huntmap_scan::cell::{evaluate, params_at};
use huntmap_scan::classify::Kind;
use huntmap_scan::grid::run_line;
use huntmap_scan::scanfile::parse;
use huntmap_scan::{set_label, Start};

const LINE: &str = r#"
name = "coexist-test"
wheelsets = [1]
[x]
param = "v"
values = [85, 90, 100, 105, 110]
[y]
param = "K_py"
values = [5.2e6, 5.3e6]
[sweep]
direction = "both"
"#;

fn tiny() -> [f64; DIM] {
    let mut x = [0.0; DIM];
    x[y_w(0)] = 1e-9;
    x
}

#[test]
fn no_shm_where_the_centred_equilibrium_is_unstable() {
    let spec = parse(LINE).unwrap();
    // 110 m/s: above v_L. A start that has (almost) decayed onto the centre line first looks
    // stationary; the centre check restarts it along the unstable mode and finds hunting.
    let p = params_at(&spec, 5.2e6, 110.0).unwrap();
    let c = evaluate(&spec, &p, 110.0, &tiny(), 10.0).unwrap();
    assert_ne!(
        c.first_kind,
        Kind::Periodic,
        "the tiny start hunted at once"
    );
    assert_eq!(c.attractor.kind, Kind::Periodic, "{:?}", c.attractor.kind);
    assert!(c.attractor.amplitude() > p.eta, "no flange contact");
    assert!(c.extended > 0.0);
    // 100 m/s: below v_L the same start is SHM, with the (negative) growth rate recorded.
    let p = params_at(&spec, 5.2e6, 100.0).unwrap();
    let c = evaluate(&spec, &p, 100.0, &tiny(), 10.0).unwrap();
    assert_eq!(c.attractor.kind, Kind::Stationary);
    let g = c.attractor.growth.expect("no growth rate on an SHM cell");
    assert!(g < 0.0, "growth {g} at 100 m/s");
}

#[test]
fn the_centre_cap_gives_an_unstable_equilibrium_not_shm() {
    // Just above v_L the growth is slow: with 20 s allowed the motion is still at the centre.
    let text = format!("{LINE}[simulation]\ncentre_cap = 20\n");
    let spec = parse(&text).unwrap();
    let v = 107.5;
    let p = params_at(&spec, 5.2e6, v).unwrap();
    let c = evaluate(&spec, &p, v, &tiny(), 10.0).unwrap();
    assert_eq!(c.attractor.kind, Kind::UnstableEquilibrium);
    let g = c.attractor.growth.unwrap();
    assert!(g > 0.0 && g < 0.05, "growth {g} 1/s just above v_L");
    assert!((c.extended - 20.0).abs() < 1e-9, "extended {}", c.extended);
}

#[test]
fn both_ramps_find_hunting_beside_the_centred_state_between_fold_and_v_l() {
    let spec = parse(LINE).unwrap();
    let l = run_line(&spec, 0, &|| {}).unwrap();
    assert_eq!(l.down.len(), l.cells.len());
    let kinds = |i: usize| -> Vec<Kind> {
        l.distinct(i, true)
            .iter()
            .map(|f| f.attractor.kind)
            .collect()
    };
    // 85 m/s: below the fold, only the centred state.
    assert_eq!(kinds(0), vec![Kind::Stationary], "85 m/s");
    // 90-105 m/s: the up ramp stays centred, the down ramp hunts.
    for i in 1..=3 {
        let k = kinds(i);
        assert_eq!(
            k,
            vec![Kind::Stationary, Kind::Periodic],
            "{} m/s",
            l.cells[i].value
        );
        let f = l.distinct(i, true);
        assert_eq!(f[0].starts, vec![Start::Up]);
        assert_eq!(f[1].starts, vec![Start::Down]);
        assert!(
            set_label(&f, 0).starts_with("SHM and 1-0-0 + 1-"),
            "{}",
            set_label(&f, 0)
        );
    }
    // 110 m/s: above v_L, no SHM from either start.
    assert!(
        !kinds(4).contains(&Kind::Stationary),
        "110 m/s: {:?}",
        kinds(4)
    );
}
