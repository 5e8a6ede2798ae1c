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
