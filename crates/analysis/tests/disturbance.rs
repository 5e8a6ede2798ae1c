//! The critical disturbance amplitude of the criterion bogie (new wheels, K_py = 5.2 MN/m:
//! fold 87.0714 m/s, v_L 107.3771 m/s): zero above v_L, none below the fold, and in between a
//! bracket whose ends an independent long simulation, classified by the scan's classifier,
//! puts on the two sides (centred and hunting); A_min falls as v rises; the unstable orbit
//! separates the basins.

use huntmap_analysis::disturbance::{
    band, disturbance_at, Band, Disturbance, DisturbanceSettings, Family, FamilyError, Fate,
};
use huntmap_model::state::{y_w, DIM};
use huntmap_model::{Bogie, Param, Params, Preset};
use huntmap_scan::classify::{classify, ClassifySettings, Kind};
use huntmap_scan::simulate::{simulate, SimSettings};
use std::sync::OnceLock;

fn base() -> Params {
    Params::preset(Preset::New)
}

/// The period-1 family of the criterion bogie, continued once for all tests.
fn the_band() -> &'static Band {
    static B: OnceLock<Band> = OnceLock::new();
    B.get_or_init(|| band(&base(), 110.0).expect("the criterion bogie's period-1 family"))
}

/// The critical disturbance of the leading wheelset at v on [`the_band`].
fn leading_at(v: f64, s: &DisturbanceSettings) -> Disturbance {
    disturbance_at(&base(), the_band(), v, &Family::Leading, s).unwrap()
}

/// The attractor from y_w1 = a at v after a long transient (100 s), by the scan's classifier.
fn long_run(v: f64, a: f64) -> Kind {
    let mut p = base();
    p.set(Param::v, v).unwrap();
    let mut x0 = [0.0; DIM];
    x0[y_w(0)] = a;
    let s = SimSettings {
        transient: 100.0,
        record: 10.0,
        lyapunov: false,
        ..SimSettings::default()
    };
    classify(
        &simulate(&Bogie::new(p), &x0, &s).unwrap(),
        &ClassifySettings::default(),
    )
    .kind
}

#[test]
fn the_band_is_the_criterion_bogies() {
    let b = the_band();
    // The continuation and eigenvalue values of the criterion bogie (critical.csv of make run).
    assert!((b.v_linear - 107.3771).abs() < 1e-3, "v_L {}", b.v_linear);
    let fold = b.v_fold.expect("a fold");
    assert!((fold - 87.0714).abs() < 1e-3, "fold {fold}");
}

#[test]
fn zero_above_the_linear_critical_speed_without_simulating() {
    let r = leading_at(110.0, &DisturbanceSettings::default());
    assert_eq!(r.status, "zero-above-linear-critical");
    assert_eq!(r.a_min, Some(0.0));
    assert_eq!(r.simulations, 0);
}

#[test]
fn none_below_the_fold() {
    let r = leading_at(85.0, &DisturbanceSettings::default());
    assert_eq!(r.status, "none-below-fold");
    assert_eq!(r.a_min, None);
    // One simulation from the largest amplitude (3 eta), which returns to the centre.
    assert_eq!(r.simulations, 1);
    assert_eq!(r.trials[0].fate, Fate::Centred);
    assert!((r.a_max - 3.0 * base().eta).abs() < 1e-15);
}

#[test]
fn the_bracket_straddles_the_basin_boundary_at_100_m_s() {
    let s = DisturbanceSettings {
        orbit_check: true,
        ..DisturbanceSettings::default()
    };
    let r = leading_at(100.0, &s);
    assert_eq!(r.status, "found");
    let (lo, hi) = (r.bracket.0.unwrap(), r.bracket.1.unwrap());
    assert!(hi / lo <= 1.01 + 1e-12, "bracket [{lo}, {hi}]");
    assert!(r.simulations <= 12, "{} simulations", r.simulations);
    // Millimetres: the kick of the leading wheelset that starts hunting at 100 m/s is of the
    // order of the unstable orbit's 5.4 mm.
    let a = r.a_min.unwrap();
    let sep = r.separatrix.as_ref().unwrap();
    assert!(
        (sep.amplitude - 5.43e-3).abs() < 0.05e-3,
        "U {}",
        sep.amplitude
    );
    assert!(a > 0.8 * sep.extent && a < 1.3 * sep.extent, "A_min {a}");
    // An independent check, 100 s from each end of the bracket widened by 1 %.
    assert_eq!(long_run(100.0, 0.99 * lo), Kind::Stationary);
    assert_eq!(long_run(100.0, 1.01 * hi), Kind::Periodic);
    let c = r.orbit_check.as_ref().unwrap();
    assert_eq!((c.inside, c.outside), (Fate::Centred, Fate::Hunting));
    let class = r.class_reached.as_ref().unwrap();
    assert_eq!(class[0], "1-2-2");
}

#[test]
fn a_min_falls_as_the_speed_rises_towards_v_l() {
    let s = DisturbanceSettings::default();
    let at = |v: f64| {
        let r = leading_at(v, &s);
        assert_eq!(r.status, "found", "{:?}", r.notes);
        r.a_min.unwrap()
    };
    let a: Vec<f64> = [100.0, 103.0, 106.0, 107.0]
        .iter()
        .map(|&v| at(v))
        .collect();
    for w in a.windows(2) {
        assert!(w[1] < w[0], "A_min {a:?} does not fall with v");
    }
}

#[test]
fn families_and_settings_are_checked_by_name() {
    assert!(Family::parse("sideways", None)
        .unwrap_err()
        .to_string()
        .contains("\"sideways\""));
    // Typed, the inputs named by their keys, which the caller words.
    let e = Family::parse("direction", None).unwrap_err();
    assert_eq!(e, FamilyError::NoDirection);
    assert_eq!(
        e.text(|k| format!("--{k}")),
        "--family direction needs --direction, e.g. --direction y_w1=1,psi_w1=0.002"
    );
    let e = Family::parse("leading", Some("y_w1=1")).unwrap_err();
    assert_eq!(e, FamilyError::DirectionNotUsed("leading".into()));
    assert_eq!(
        e.to_string(),
        "direction is for family direction, not family leading"
    );
    let Family::Direction(d) = Family::parse("direction", Some("y_w1=2,psi_w1=-4")).unwrap() else {
        panic!("a direction")
    };
    // Scaled to a largest |component| of 1.
    assert_eq!((d[y_w(0)], d[12]), (0.5, -1.0));
    assert!(Family::parse("direction", Some("q=1"))
        .unwrap_err()
        .to_string()
        .contains("\"q\""));
    for (s, field) in [
        (
            DisturbanceSettings {
                ratio: 1.0,
                ..Default::default()
            },
            "ratio = 1",
        ),
        (
            DisturbanceSettings {
                max_simulations: 1000,
                ..Default::default()
            },
            "max_simulations = 1000",
        ),
        (
            DisturbanceSettings {
                max_amplitude: Some(-1.0),
                ..Default::default()
            },
            "max_amplitude = -1",
        ),
        (
            DisturbanceSettings {
                cap: f64::INFINITY,
                ..Default::default()
            },
            "cap = inf",
        ),
    ] {
        let e = s.validate().unwrap_err().to_string();
        assert!(e.starts_with(field), "{e}");
    }
}
