//! The variational equations of `Tangent` against central finite differences of the flow map,
//! on a smooth field (Van der Pol) and across contacts of the dead-band oscillator.

mod common;

use common::{flow, step_to_end, DeadBand, VanDerPol};
use huntmap_ode::{Dop853, Settings, StopReason, Tangent};
use huntmap_system::{Linearize, VectorField};

/// Flow Jacobian (n×n row-major) by the variational equations.
fn jacobian_variational<F: Linearize + Clone>(
    field: F,
    x0: &[f64],
    t1: f64,
    s: Settings,
) -> (Vec<f64>, Vec<f64>) {
    let n = field.dim();
    let tan = Tangent::full(field);
    let z0 = tan.initial_state(x0).unwrap();
    let mut ode = Dop853::new(tan, 0.0, &z0, t1, s).unwrap();
    ode.run_to_end().unwrap();
    let (x, v) = ode.field().split(ode.state());
    assert_eq!(v.len(), n * n);
    (x.to_vec(), v.to_vec())
}

/// Flow Jacobian by central differences of the base flow, step `delta` per component.
fn jacobian_fd<F: VectorField + Clone>(
    field: F,
    x0: &[f64],
    t1: f64,
    s: Settings,
    delta: f64,
) -> Vec<f64> {
    let n = field.dim();
    let mut jac = vec![0.0; n * n];
    for j in 0..n {
        let mut xp = x0.to_vec();
        let mut xm = x0.to_vec();
        xp[j] += delta;
        xm[j] -= delta;
        let fp = flow(field.clone(), 0.0, &xp, t1, s);
        let fm = flow(field.clone(), 0.0, &xm, t1, s);
        for i in 0..n {
            jac[i * n + j] = (fp[i] - fm[i]) / (2.0 * delta);
        }
    }
    jac
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn van_der_pol_tangent_matches_finite_differences() {
    let s = Settings::with_tol(1e-12, 1e-13);
    let x0 = [2.0, 0.0];
    let t1 = 7.0;
    let (x, jv) = jacobian_variational(VanDerPol { mu: 1.0 }, &x0, t1, s);
    // The base part of the augmented integration is the flow itself.
    let xb = flow(VanDerPol { mu: 1.0 }, 0.0, &x0, t1, s);
    assert!((x[0] - xb[0]).abs() < 1e-9 && (x[1] - xb[1]).abs() < 1e-9);
    let jf = jacobian_fd(VanDerPol { mu: 1.0 }, &x0, t1, s, 1e-5);
    let d = max_rel_diff(&jv, &jf);
    println!("Van der Pol: J = {jv:?}\nFD = {jf:?}\nrelative difference {d:e}");
    assert!(d < 1e-6, "{d}");
}

#[test]
fn dead_band_tangent_matches_finite_differences_across_contacts() {
    let field = DeadBand { k: 4.0, e: 0.5 };
    let s = Settings::with_tol(1e-12, 1e-13);
    let x0 = [0.1, 0.9];
    // Several contacts on both sides, ending in free flight.
    let t1 = 12.0;
    let mut counter = Dop853::new(field, 0.0, &x0, t1, s).unwrap();
    let mut switches = 0;
    step_to_end(&mut counter, |r| {
        if let StopReason::Switch { .. } = r {
            switches += 1;
        }
    });
    assert!(switches >= 6, "{switches} switches");
    let (_, jv) = jacobian_variational(field, &x0, t1, s);
    let jf = jacobian_fd(field, &x0, t1, s, 1e-5);
    let d = max_rel_diff(&jv, &jf);
    println!("dead band ({switches} switches): J = {jv:?}\nFD = {jf:?}\nrelative difference {d:e}");
    assert!(d < 1e-6, "{d}");
    // Undamped and piecewise linear: the flow preserves area, det J = 1.
    let det = jv[0] * jv[3] - jv[1] * jv[2];
    assert!((det - 1.0).abs() < 1e-9, "det {det}");
}

#[test]
fn partial_tangent_block() {
    // m = 1: one tangent vector, the first column of the full Jacobian.
    let f = VanDerPol { mu: 1.0 };
    let s = Settings::with_tol(1e-11, 1e-12);
    let tan = Tangent::new(f, 1);
    assert_eq!(tan.dim(), 4);
    let z0 = tan.initial_state(&[1.0, 1.0]).unwrap();
    assert_eq!(z0, [1.0, 1.0, 1.0, 0.0]);
    let z1 = flow(tan, 0.0, &z0, 3.0, s);
    let (_, full) = jacobian_variational(f, &[1.0, 1.0], 3.0, s);
    assert!((z1[2] - full[0]).abs() < 1e-8 && (z1[3] - full[2]).abs() < 1e-8);
    assert!(Tangent::full(f).initial_state(&[1.0]).is_err());
}
