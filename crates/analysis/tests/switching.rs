//! Branch switching on the bogie (criterion parameters, new wheels): the branch born at the
//! Hopf point of the centred equilibrium reaches the same folds and pitchfork as the branch
//! through the simulated attractor, and the doubled branch born at the period doubling of the
//! asymmetric orbit is the simulated period-2 attractor.

use huntmap_analysis::branches::{section_point, sigma_t};
use huntmap_analysis::switching::{doubling_begin, hopf_begin, hopf_point};
use huntmap_analysis::{follow_from, instability, Formulation, InstabilitySettings};
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_model::linear::critical_speed;
use huntmap_model::{Bogie, Param, Params};
use huntmap_shooting::{ReturnMap, ShootingSettings};

fn specials(br: &huntmap_detect::orbits::OrbitBranch, kind: Kind) -> Vec<&SpecialPoint> {
    br.special.iter().filter(|s| s.kind == kind).collect()
}

#[test]
fn hopf_branch_meets_the_simulated_family_and_the_doubled_branch_is_the_period_2_attractor() {
    let base = Params::criterion();
    let v_l = critical_speed(&base, 1.0, 500.0, 1.0, 1e-9)
        .unwrap()
        .v_linear;
    let v_h = hopf_point(&base, Param::v, 80.0, 120.0, 1e-9).unwrap();
    assert!((v_h - v_l).abs() < 1e-7, "Hopf {v_h} vs v_L {v_l}");
    let mut all = |_: &huntmap_detect::orbits::OrbitPoint, _: &[SpecialPoint]| true;
    let hopf = follow_from(
        &base,
        Param::v,
        &hopf_begin(&base, Param::v, v_h, 2e-4).unwrap(),
        Formulation::Symmetric,
        1,
        1.0,
        (85.0, 116.0),
        vec![],
        None,
        huntmap_analysis::branches::STEPS,
        &mut all,
    )
    .unwrap();
    let first = &hopf.points[0];
    assert!(
        (first.p - v_h).abs() < 1e-3 && first.x.iter().fold(0.0_f64, |m, v| m.max(v.abs())) < 3e-4,
        "first orbit at {} with {:?}",
        first.p,
        first.x
    );
    // The independent route: the family through the simulated attractor (instability()).
    let r = instability(&base, &InstabilitySettings::default()).unwrap();
    let folds: Vec<f64> = specials(&hopf, Kind::Fold)
        .iter()
        .map(|s| s.param)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", hopf.special);
    // The small orbit born at v_L turns at a fold just above it, then the family turns again
    // at the nonlinear critical speed.
    assert!(folds[0] > v_l && folds[0] < v_l + 1.0, "{folds:?}");
    let vnc = r.v_nonlinear_critical.unwrap();
    assert!((folds[1] - vnc).abs() < 1e-5, "fold {} vs {vnc}", folds[1]);
    let pf = specials(&hopf, Kind::Pitchfork);
    let vsb = r.v_symmetry_breaking.unwrap();
    assert!(
        pf.iter().any(|s| (s.param - vsb).abs() < 1e-5),
        "pitchforks {:?} vs {vsb}",
        pf.iter().map(|s| s.param).collect::<Vec<_>>()
    );

    // The doubled branch at the period doubling of the asymmetric orbit, to v = PD + 0.4.
    let asym = r.branch("asymmetric").expect("the asymmetric branch");
    let pd = specials(asym, Kind::PeriodDoubling)[0].clone();
    let vi = r.v_instability.unwrap();
    assert!((pd.param - vi).abs() < 1e-5);
    // The first step, 0.2 % of the orbit's amplitude (the scale of every coordinate).
    let (begin, mu) = doubling_begin(&base, Param::v, &pd, 2e-3).unwrap();
    assert!((mu + 1.0).abs() < 1e-4, "multiplier {mu}");
    let v_end = pd.param + 0.4;
    let doubled = follow_from(
        &base,
        Param::v,
        &begin,
        Formulation::Full,
        2,
        1.0,
        (pd.param - 1.0, v_end),
        vec![],
        None,
        huntmap_analysis::branches::STEPS,
        &mut all,
    )
    .unwrap();
    // The switched branch starts next to its doubling (a first step 0.2 % of the orbit).
    let gap = doubled.points[0].p - pd.param;
    assert!(
        gap.abs() < 0.05,
        "first doubled orbit {gap} m/s from the doubling"
    );
    let last = doubled.points.last().unwrap();
    assert!(
        (last.p - v_end).abs() < 1e-9,
        "{} at {}",
        doubled.end,
        last.p
    );
    assert!(
        last.stable,
        "the doubled orbit is stable beyond a supercritical doubling"
    );
    // Simulate at v_end from the period-doubling orbit: the attractor's section point is one
    // of the doubled orbit's two points.
    let mut p = base.clone();
    p.v = v_end;
    let b = Bogie::new(p);
    let x_sim = section_point(&b, &sigma_t().embed(&pd.u), 150.0).unwrap();
    let ss = ShootingSettings::default();
    let mut map = ReturnMap::new(b, sigma_t(), &ss).unwrap();
    let image = map.eval(&last.x, 1).unwrap().point.x;
    let d = huntmap_testkit::distance_to_nearest(&x_sim, &[&last.x, &image]);
    assert!(
        d < 1e-6,
        "the doubled orbit is {d} from the simulated attractor"
    );
    assert!(
        huntmap_testkit::max_abs_diff(&last.x, &image) > 1e-4,
        "the two points differ"
    );
    // Twice the period of the period-1 orbit at the doubling (to the first order in the
    // distance from it).
    let t1 = asym.points[pd.index].period;
    assert!((doubled.points[0].period - 2.0 * t1).abs() < 0.01 * t1);
}

/// A motion decaying onto the centred equilibrium (v = 90 m/s from y_w1 = 5 mm, below v_L) is
/// reported as stationary, not after a million steps cut by noise-level section crossings.
#[test]
fn decaying_motion_is_stationary_at_once() {
    let mut p = Params::criterion();
    p.v = 90.0;
    let x0 = huntmap_model::state::hunting_start();
    let e = section_point(&Bogie::new(p), &x0, 60.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("decays onto the centred equilibrium"), "{e}");
}
