//! Hopf points of equilibrium branches: the Hopf normal form (Hopf at mu = 0, frequency omega,
//! in closed form) with a moving equilibrium, and the bogie's centred equilibrium against the
//! eigenvalue bisection of `huntmap critical`.

use huntmap_continuation::ContSettings;
use huntmap_detect::equilibria::continue_equilibrium;
use huntmap_detect::Kind;
use huntmap_model::linear::critical_speed;
use huntmap_model::{Bogie, Param, Params, DIM};
use huntmap_system::{Mode, VectorField};

/// Stuart-Landau in Cartesian form, shifted so the equilibrium sits at (mu, 0):
/// with (x, y) = (X - mu, Y): x' = mu x - w y - x r^2, y' = w x + mu y - y r^2.
struct ShiftedHopf {
    mu: f64,
    w: f64,
}

impl ShiftedHopf {
    fn f(&self, x: &[f64]) -> [f64; 2] {
        let (a, b) = (x[0] - self.mu, x[1]);
        let r2 = a * a + b * b;
        [
            self.mu * a - self.w * b - a * r2,
            self.w * a + self.mu * b - b * r2,
        ]
    }
}

impl VectorField for ShiftedHopf {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out.copy_from_slice(&self.f(x));
    }
}

impl ShiftedHopf {
    /// J·V on the piece `mode`, for `Linearize`.
    fn jv(&self, x: &[f64], _mode: Mode, v: &[f64], m: usize, jv: &mut [f64]) {
        let (a, b) = (x[0] - self.mu, x[1]);
        let j = [
            self.mu - 3.0 * a * a - b * b,
            -self.w - 2.0 * a * b,
            self.w - 2.0 * a * b,
            self.mu - a * a - 3.0 * b * b,
        ];
        for c in 0..m {
            jv[c] = j[0] * v[c] + j[1] * v[m + c];
            jv[m + c] = j[2] * v[c] + j[3] * v[m + c];
        }
    }
}
huntmap_testkit::linearize_from_jac!(ShiftedHopf, jv);

#[test]
fn hopf_normal_form_hopf_at_zero() {
    let field = ShiftedHopf { mu: -0.5, w: 2.0 };
    let s = ContSettings {
        ds0: 0.01,
        ds_max: 0.05,
        p_min: -0.6,
        p_max: 0.5,
        ..ContSettings::default()
    };
    let branch = continue_equilibrium(
        field,
        |f: &mut ShiftedHopf, p| {
            f.mu = p;
            Ok(())
        },
        &[-0.5, 0.0],
        -0.5,
        s,
        1e-8,
    )
    .unwrap();
    let hopf: Vec<_> = branch
        .special
        .iter()
        .filter(|s| s.kind == Kind::Hopf)
        .collect();
    assert_eq!(hopf.len(), 1, "{:?}", branch.special);
    assert!(hopf[0].param.abs() < 1e-6, "Hopf at {}", hopf[0].param);
    // The equilibrium followed the shift, and the critical pair is ±i omega.
    assert!((hopf[0].u[0] - hopf[0].param).abs() < 1e-8);
    assert!(hopf[0]
        .spectrum
        .iter()
        .any(|z| z.0.abs() < 1e-5 && (z.1.abs() - 2.0).abs() < 1e-6));
}

#[test]
fn bogie_hopf_by_continuation_equals_eigenvalue_bisection() {
    let p = Params::criterion();
    let v_l = critical_speed(&p, 5.0, 400.0, 5.0, 1e-7).unwrap().v_linear;
    let mut p0 = p.clone();
    p0.v = 60.0;
    let s = ContSettings {
        ds0: 0.1,
        ds_max: 0.2,
        p_min: 50.0,
        p_max: 150.0,
        p_scale: 100.0,
        ..ContSettings::default()
    };
    let branch =
        continue_equilibrium(Bogie::new(p0), Param::v, &[0.0; DIM], 60.0, s, 1e-6).unwrap();
    let h = branch
        .special
        .iter()
        .find(|s| s.kind == Kind::Hopf)
        .expect("a Hopf point");
    assert!(
        (h.param - v_l).abs() < 1e-4,
        "continuation {} vs bisection {v_l}",
        h.param
    );
}
