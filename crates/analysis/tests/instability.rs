//! The instability speed of period-1 hunting for the criterion parameters (new wheels), checked
//! against independent simulations on both sides of every located speed.

use huntmap_analysis::{instability, ramp_check, InstabilitySettings};
use huntmap_model::state::*;
use huntmap_model::{Bogie, Params};
use huntmap_scan::diagram::attractor_at;
use huntmap_scan::{Attractor, ClassifySettings, Kind, SimSettings};

fn attractor(v: f64, x0: &[f64; DIM], transient: f64) -> Attractor {
    let mut p = Params::criterion();
    p.v = v;
    let s = SimSettings {
        transient,
        record: 20.0,
        lyapunov: false,
        ..SimSettings::default()
    };
    attractor_at(&Bogie::new(p), x0, &s, &ClassifySettings::default())
        .unwrap()
        .0
}

#[test]
fn criterion_new_wheels_against_simulation() {
    let r = instability(&Params::criterion(), &InstabilitySettings::default()).unwrap();
    eprintln!("{r:?}");
    let (vi, vsb, vnc) = (
        r.v_instability.unwrap(),
        r.v_symmetry_breaking.unwrap(),
        r.v_nonlinear_critical.unwrap(),
    );
    assert_eq!(r.instability_kind.as_deref(), Some("period-doubling"));
    assert!(
        vnc < r.v_linear && r.v_linear < vsb && vsb < vi,
        "{vnc} < {} < {vsb} < {vi}",
        r.v_linear
    );
    assert!(r.precision < 1e-5);
    let mut x0 = [0.0; DIM];
    x0[y_w(0)] = 0.005;
    // Symmetric period 1 below the pitchfork, asymmetric period 1 between it and the period
    // doubling, period 2 above.
    let below = attractor(vsb - 0.3, &x0, 80.0);
    assert_eq!(
        (below.n, below.symmetric),
        (Some(1), Some(true)),
        "{below:?}"
    );
    let between = attractor(0.5 * (vsb + vi), &x0, 80.0);
    assert_eq!(
        (between.n, between.symmetric),
        (Some(1), Some(false)),
        "{between:?}"
    );
    let above = attractor(vi + 0.3, &x0, 80.0);
    assert_eq!(above.n, Some(2), "{above:?}");
    // Period-1 hunting just above the fold, none just below it (started on the orbit).
    // Started on the fold orbit itself.
    let fold = r
        .branches
        .iter()
        .filter(|(n, _)| n.starts_with("down"))
        .flat_map(|(_, b)| b.special.iter())
        .find(|s| s.kind == huntmap_detect::Kind::Fold && (s.param - vnc).abs() < 1e-6)
        .expect("the fold");
    let start: [f64; DIM] = huntmap_analysis::branches::sigma_t()
        .embed(&fold.u)
        .try_into()
        .unwrap();
    let just_above = attractor(vnc + 0.1, &start, 40.0);
    assert_eq!(just_above.n, Some(1), "{just_above:?}");
    let just_below = attractor(vnc - 0.1, &start, 40.0);
    assert_eq!(just_below.kind, Kind::Stationary, "{just_below:?}");
}

/// The built-in ramp cross-check agrees within its step (a long test: `make test-long`).
#[test]
#[ignore]
fn ramp_check_agrees_for_new_wheels() {
    let p = Params::criterion();
    let r = instability(&p, &InstabilitySettings::default()).unwrap();
    let c = ramp_check(&p, &r, 0.1).unwrap();
    assert!(c.agree, "{c:?} vs {r:?}");
}
