//! The bogie's Neimark-Sacker curve in (v, K_py), against one-parameter location in v at the
//! curve's end. At K_py = 2.5 MN/m the symmetric period-1 family (followed down in v from the
//! attractor at 143.5 m/s, on the half-period map H) is stable below v = 115.3212 m/s and
//! unstable above: a complex pair of multipliers (-0.933 ± 0.359i; H's pair at theta = 1.387
//! rad) leaves the unit circle there, a Neimark-Sacker point. (At 114 m/s the simulation from
//! y_w1 = 5 mm decays: the orbit coexists with the stable centred equilibrium.)

use huntmap_analysis::branches::sigma_t;
use huntmap_analysis::curves::{bogie_ns_curve, bogie_ns_seed};
use huntmap_analysis::from_scan::locate_on_family;
use huntmap_detect::{Kind, SpecialPoint};
use huntmap_model::{Param, Params};

#[test]
fn ns_curve_equals_one_parameter_location() {
    let started = std::time::Instant::now();
    let mut base = Params::criterion();
    base.set(Param::K_py, 2.5e6).unwrap();
    let v_range = (100.0, 150.0);
    let (seed, symmetric) = bogie_ns_seed(&base, (143.5, -1.0), v_range).unwrap();
    eprintln!(
        "seed: v = {:.6} (symmetric {symmetric}) in {:.1} s",
        seed.param,
        started.elapsed().as_secs_f64()
    );
    assert!((seed.param - 115.3212).abs() < 1e-3, "seed {seed:?}");
    let k1 = 2.6e6;
    let c = bogie_ns_curve(&base, Param::K_py, k1, &seed, symmetric, v_range).unwrap();
    eprintln!(
        "curve: {} points in {:.1} s, ended: {}",
        c.points.len(),
        started.elapsed().as_secs_f64(),
        c.end
    );
    for q in &c.points {
        eprintln!(
            "  K_py {:.1}  v {:.6}  kappa {:.6}  theta {:.6}",
            q.p2,
            q.p1,
            q.kappa.unwrap(),
            q.theta.unwrap()
        );
    }
    let last = c.points.last().unwrap();
    let reached = (last.p2 - k1).abs() < 1.0;
    assert!(reached && c.points.len() >= 3, "{c:?}");
    for q in &c.points {
        assert!(
            q.kappa.unwrap().abs() < 1.0 && q.theta.unwrap() > 0.0,
            "{q:?}"
        );
    }
    // One-parameter location at the last K_py: the family through the attractor reached from
    // the curve's orbit 0.3 m/s below (stable there), followed up in v.
    let mut p = base.clone();
    p.set(Param::K_py, last.p2).unwrap();
    p.set(Param::v, last.p1 - 0.3).unwrap();
    let (sp, sym) = locate_on_family(
        &p,
        &sigma_t().embed(&last.u),
        (Kind::NeimarkSacker, 1.0),
        (last.p1 - 0.5, last.p1 + 1.0),
        &|s: &SpecialPoint| !s.jump,
        "no Neimark-Sacker point",
    )
    .unwrap();
    assert_eq!(sym, symmetric);
    let ns = sp.param;
    eprintln!(
        "K_py {}: curve v = {:.9}, one-parameter v = {ns:.9} (difference {:.1e}) in {:.1} s",
        last.p2,
        last.p1,
        (ns - last.p1).abs(),
        started.elapsed().as_secs_f64()
    );
    assert!(
        (ns - last.p1).abs() < 1e-5,
        "curve {} vs one-parameter {ns}",
        last.p1
    );
}
