//! The Hopf curve (K_py, v_L) of the centred equilibrium traced in the plane equals v_L found
//! by one-parameter bisection of the spectral abscissa at each K_py.

use huntmap_analysis::curves::bogie_hopf_curve;
use huntmap_model::linear::critical_speed;
use huntmap_model::{Param, Params};

#[test]
fn hopf_curve_equals_bisected_critical_speeds() {
    let base = Params::criterion();
    let c = bogie_hopf_curve(&base, Param::K_py, (4e6, 8e6), (20.0, 400.0)).unwrap();
    assert!(c.points.len() >= 5, "{c:?}");
    let last = c.points.last().unwrap();
    assert!(
        (last.p1 - 8e6).abs() < 1.0,
        "ends at {} ({})",
        last.p1,
        c.end
    );
    for q in c.points.iter().step_by((c.points.len() / 4).max(1)) {
        let mut p = base.clone();
        p.set(Param::K_py, q.p1).unwrap();
        let v = critical_speed(&p, 1.0, 500.0, 1.0, 1e-7).unwrap();
        assert!(
            (q.p2 - v.v_linear).abs() < 1e-4,
            "K_py {}: curve {} vs bisection {}",
            q.p1,
            q.p2,
            v.v_linear
        );
        assert!((q.omega / (2.0 * std::f64::consts::PI) - v.frequency_hz).abs() < 1e-3);
    }
}

/// The grazing curve of wheelset 2 in (v, K_py) traced in the plane, against a grazing
/// located by one-parameter continuation in v at the curve's last K_py.
#[test]
fn grazing_curve_equals_one_parameter_location() {
    use huntmap_analysis::branches::{bogie_surfaces, follow, sigma_t, start_orbit, Formulation};
    use huntmap_analysis::curves::bogie_grazing_curve;
    use huntmap_detect::Kind;
    use huntmap_model::Bogie;
    let base = Params::criterion();
    let k0 = base.get(Param::K_py);
    let (v_seed, c) = bogie_grazing_curve(
        &base,
        Param::K_py,
        k0 + 0.3e6,
        1,
        (111.67, -1.0),
        (80.0, 130.0),
    )
    .unwrap();
    assert!((v_seed - 91.6987).abs() < 1e-3, "seed {v_seed}");
    assert!(c.points.len() >= 3, "{c:?}");
    let last = c.points.last().unwrap();
    assert!(
        (last.p2 - (k0 + 0.3e6)).abs() < 1.0,
        "ends at {} ({})",
        last.p2,
        c.end
    );
    // One-parameter location at the last K_py, from the curve's orbit 0.3 m/s away.
    let mut p = base.clone();
    p.set(Param::K_py, last.p2).unwrap();
    p.set(Param::v, last.p1 + 0.3).unwrap();
    let st = start_orbit(&Bogie::new(p.clone()), &last.x, last.p1 + 0.3).unwrap();
    let form = if st.symmetric {
        Formulation::Symmetric
    } else {
        Formulation::Full
    };
    let mut g = None;
    follow(
        &p,
        Param::v,
        &st,
        form,
        -1.0,
        (last.p1 - 0.5, last.p1 + 1.0),
        bogie_surfaces(p.eta),
        Some(vec![Kind::Grazing]),
        &mut |_, sp| {
            if let Some(s) = sp.iter().find(|s| s.wheelset == Some(1)) {
                g = Some(s.param);
                return false;
            }
            true
        },
    )
    .unwrap();
    let g = g.expect("a grazing of wheelset 2");
    assert!(
        (g - last.p1).abs() < 1e-5,
        "curve {} vs one-parameter {g}",
        last.p1
    );
    let _ = sigma_t();
}

/// The fold curve (nonlinear critical speed against K_py) and the period-doubling curve
/// (instability speed) traced in the plane, against the instability search (one-parameter
/// location) at the curves' ends.
#[test]
fn fold_and_period_doubling_curves_equal_one_parameter_location() {
    use huntmap_analysis::curves::{bogie_singular_curve, Singular, SingularSeed};
    use huntmap_analysis::{instability, InstabilitySettings};
    let base = Params::criterion();
    let k0 = base.get(Param::K_py);
    for (kind, k1) in [
        (Singular::Fold, k0 + 0.3e6),
        (Singular::PeriodDoubling, k0 - 0.2e6),
    ] {
        let seed = SingularSeed::Instability;
        let (v_seed, c) =
            bogie_singular_curve(&base, Param::K_py, k1, kind, seed, (60.0, 160.0)).unwrap();
        assert!(c.points.len() >= 3, "{kind:?}: {c:?}");
        let last = c.points.last().unwrap();
        assert!(
            (last.p2 - k1).abs() < 1.0,
            "{kind:?} ends at {} ({})",
            last.p2,
            c.end
        );
        let mut p = base.clone();
        p.set(Param::K_py, k1).unwrap();
        let r = instability(&p, &InstabilitySettings::default()).unwrap();
        let v = match kind {
            Singular::Fold => r.v_nonlinear_critical,
            _ => r.v_instability,
        }
        .unwrap();
        eprintln!(
            "{kind:?}: seed {v_seed:.6}, curve end {:.6} at K_py {k1}, one-parameter {v:.6}",
            last.p1
        );
        assert!(
            (last.p1 - v).abs() < 1e-4,
            "{kind:?}: curve {} vs one-parameter {v}",
            last.p1
        );
    }
}
