//! Unit tests of the stepper: exactness of a step, of the dense output and of the cubic
//! Hermite interpolant on polynomials, the Hermite screen, and the error norm on exact steps.

use super::screen::hermite_near_zero;
use super::*;

/// y' = (p+1) t^p: y = t^(p+1).
struct Monomial(i32);
impl VectorField for Monomial {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = (self.0 + 1) as f64 * t.powi(self.0);
    }
}

/// One fixed step of h = 1 from 0 on [`Monomial`]`(p)`, with or without the dense output.
fn one_unit_step(p: i32, dense_output: bool) -> Dop853<Monomial> {
    let s = Settings {
        dense_output,
        ..Settings::fixed(1.0)
    };
    let mut ode = Dop853::new(Monomial(p), 0.0, &[0.0], 1.0, s).unwrap();
    ode.step().unwrap();
    ode
}

#[test]
fn one_step_is_exact_for_degree_eight() {
    let mut ode = Dop853::new(Monomial(7), 0.0, &[0.0], 1.0, Settings::fixed(1.0)).unwrap();
    assert_eq!(ode.step().unwrap(), StopReason::Done);
    assert!((ode.state()[0] - 1.0).abs() < 1e-14, "{}", ode.state()[0]);
}

#[test]
fn dense_output_is_exact_for_degree_seven() {
    let ode = one_unit_step(6, true);
    for j in 0..=10 {
        let t = j as f64 / 10.0;
        let y = ode.interpolate_component(t, 0);
        assert!((y - t.powi(7)).abs() < 1e-14, "t = {t}: {y}");
    }
}

#[test]
fn cubic_hermite_without_dense_output() {
    // Cubic Hermite reproduces cubics.
    let ode = one_unit_step(2, false);
    assert_eq!(ode.stats().rhs_evals, 1 + 12);
    let y = ode.interpolate_component(0.3, 0);
    assert!((y - 0.027).abs() < 1e-15, "{y}");
}

#[test]
fn hermite_screen_sees_dips_and_returns() {
    let atol = 1e-10;
    // Far from zero, moving towards it by less than the margin allows: no.
    assert!(!hermite_near_zero(1.0, 0.9, -0.1, -0.1, atol, false));
    // Ending within a quarter of the step's travel from zero: yes.
    assert!(hermite_near_zero(1.0, 0.2, -0.8, -0.8, atol, false));
    // A dip between positive ends: H(θ) = 1 − 4θ(1 − θ)·0.99 has its minimum 0.01 at
    // θ = 1/2 (slopes ∓3.96 at the ends); the same shape lifted by 2 is not near.
    assert!(hermite_near_zero(1.0, 1.0, -3.96, 3.96, atol, false));
    assert!(!hermite_near_zero(3.0, 3.0, -3.96, 3.96, atol, false));
    // Near only in absolute terms: within 10 atol.
    assert!(hermite_near_zero(5e-10, 5e-10, 0.0, 0.0, atol, false));
    // Leaving a surface: a clean departure is not near, a return is.
    assert!(!hermite_near_zero(0.0, 1.0, 1.5, 0.5, atol, true));
    assert!(hermite_near_zero(0.0, 0.05, 1.0, -1.0, atol, true));
}

#[test]
fn error_norm_vanishes_on_exact_steps() {
    let mut ode = Dop853::new(Monomial(3), 0.0, &[0.0], 10.0, Settings::default()).unwrap();
    ode.run_to_end().unwrap();
    assert_eq!(ode.stats().rejected, 0);
    assert!((ode.state()[0] - 1e4).abs() < 1e-9);
}
