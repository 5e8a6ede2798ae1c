//! Properties the bogie model must have (PARAMETERS.md's four checks, the two sign slips, the
//! exact Jacobian, the symmetry S).

mod common;

use common::{random_state, scales, Rng};
use huntmap_model::linear::{centred_eigenvalues, critical_speed, eigenvalues, jacobian_at};
use huntmap_model::state::*;
use huntmap_model::{Bogie, Equations, Params, Preset};
use huntmap_system::{mode_of, Linearize, VectorField};

fn rhs(b: &Bogie, x: &[f64], mode: u64) -> [f64; DIM] {
    let mut f = [0.0; DIM];
    b.rhs(0.0, x, mode, &mut f);
    f
}

/// Jacobian vs central differences at 300 random states, inside and outside flange contact and
/// with saturated creep; the difference must be at the level of the differencing error.
#[test]
fn jacobian_matches_central_differences() {
    let mut p = Params::preset(Preset::New);
    p.v = 110.0;
    let b = Bogie::new(p);
    let mut rng = Rng(7);
    let s = scales();
    let (mut in_contact, mut saturated, mut adhesive, mut worst) = (0, 0, 0, 0.0_f64);
    for k in 0..300 {
        let x = random_state(&mut rng, [1.0, 2.0, 0.05][k % 3]);
        let mode = mode_of(&b, &x);
        if mode != 0b101010 {
            in_contact += 1;
        }
        let beta = b.max_beta(&x);
        if beta > 3.0 {
            saturated += 1;
        } else if beta < 1.0 {
            adhesive += 1;
        }
        let mut jac = [0.0; DIM * DIM];
        b.jacobian(0.0, &x, mode, &mut jac);
        let f0 = rhs(&b, &x, mode);
        let fscale: Vec<f64> = (0..DIM).map(|i| f0[i].abs().max(1e-3)).collect();
        for j in 0..DIM {
            let h = 1e-6 * s[j];
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (rhs(&b, &xp, mode), rhs(&b, &xm, mode));
            for i in 0..DIM {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                // Compare in the units of f_i per unit scale of x_j.
                let err = (fd - jac[i * DIM + j]).abs() * s[j]
                    / (fscale[i] + jac[i * DIM + j].abs() * s[j]);
                worst = worst.max(err);
                assert!(
                    err < 1e-6,
                    "state {k}: dF{i}/dx{j}: fd {fd:e} vs exact {:e}",
                    jac[i * DIM + j]
                );
            }
        }
    }
    assert!(
        in_contact > 60,
        "only {in_contact} states in flange contact"
    );
    assert!(
        saturated > 20,
        "only {saturated} states with saturated creep"
    );
    assert!(
        adhesive > 20,
        "only {adhesive} states with mostly adhesive creep"
    );
    eprintln!(
        "worst scaled Jacobian error {worst:e}, {in_contact} in contact, {saturated} saturated"
    );
}

/// J·V for a block of tangent vectors equals the full Jacobian times V (m = 1, 18 and 5).
#[test]
fn jacobian_times_block_is_consistent() {
    let b = Bogie::new(Params::criterion());
    let mut rng = Rng(11);
    let x = random_state(&mut rng, 1.5);
    let mode = mode_of(&b, &x);
    let mut jac = [0.0; DIM * DIM];
    b.jacobian(0.0, &x, mode, &mut jac);
    for m in [1usize, 5, 18] {
        let v: Vec<f64> = (0..DIM * m).map(|_| rng.sym()).collect();
        let (mut f, mut jv) = ([0.0; DIM], vec![0.0; DIM * m]);
        b.rhs_and_jv(0.0, &x, mode, &v, m, &mut f, &mut jv);
        let f0 = rhs(&b, &x, mode);
        assert!((0..DIM).all(|i| (f[i] - f0[i]).abs() <= 1e-12 * (1.0 + f0[i].abs())));
        for i in 0..DIM {
            for c in 0..m {
                let want: f64 = (0..DIM).map(|k| jac[i * DIM + k] * v[k * m + c]).sum();
                assert!(
                    (jv[i * m + c] - want).abs() <= 1e-9 * (1.0 + want.abs()),
                    "m={m}"
                );
            }
        }
    }
}

/// The variational path's J·V (n = 18 columns: the contact forces differentiated per wheelset
/// with four infinitesimals, the linear rest carried with 18) equals the full dual Jacobian
/// times V to rounding, at 200 random states in and out of flange contact and saturation, for
/// both printed-sign variants too (the assembly is shared).
#[test]
fn split_jacobian_product_equals_the_full_dual_jacobian() {
    let mut rng = Rng(19);
    let mut in_contact = 0;
    for (k, equations) in [
        Equations::Derived,
        Equations::PrintedYaw,
        Equations::PrintedRoll,
    ]
    .into_iter()
    .cycle()
    .take(200)
    .enumerate()
    {
        let mut p = Params::preset(if k % 2 == 0 {
            Preset::New
        } else {
            Preset::Worn
        });
        p.v = 60.0 + k as f64;
        let mut b = Bogie::new(p);
        b.equations = equations;
        let x = random_state(&mut rng, [1.0, 2.0, 0.05][k % 3]);
        let mode = mode_of(&b, &x);
        in_contact += usize::from(mode != 0b101010);
        let mut jac = [0.0; DIM * DIM];
        b.full_jacobian(&x, mode, &mut jac);
        let v: Vec<f64> = (0..DIM * DIM).map(|_| rng.sym()).collect();
        let (mut f, mut jv) = ([0.0; DIM], vec![0.0; DIM * DIM]);
        b.rhs_and_jv(0.0, &x, mode, &v, DIM, &mut f, &mut jv);
        let f0 = rhs(&b, &x, mode);
        for i in 0..DIM {
            assert!(
                (f[i] - f0[i]).abs() <= 1e-13 * (1.0 + f0[i].abs()),
                "f{i}, state {k}"
            );
            // The size of the products' terms sets the rounding.
            let size: f64 = (0..DIM)
                .map(|c| (jac[i * DIM + c] * v[c * DIM]).abs())
                .sum();
            for c in 0..DIM {
                let want: f64 = (0..DIM).map(|r| jac[i * DIM + r] * v[r * DIM + c]).sum();
                assert!(
                    (jv[i * DIM + c] - want).abs() <= 1e-12 * (1.0 + size + want.abs()),
                    "state {k}, row {i}, column {c}: {} vs {want}",
                    jv[i * DIM + c]
                );
            }
        }
    }
    assert!(
        in_contact > 40,
        "only {in_contact} states in flange contact"
    );
}

/// PARAMETERS.md check 4: f(Sx) = S f(x) with S = -I, at random states in and out of contact.
#[test]
fn field_is_odd_under_reflection() {
    let mut rng = Rng(3);
    for preset in [Preset::New, Preset::Worn] {
        let mut p = Params::preset(preset);
        p.v = 130.0;
        let b = Bogie::new(p);
        for _ in 0..200 {
            let x = random_state(&mut rng, 1.5);
            let mx: Vec<f64> = x.iter().map(|v| -v).collect();
            let (f, fm) = (rhs(&b, &x, mode_of(&b, &x)), rhs(&b, &mx, mode_of(&b, &mx)));
            for i in 0..DIM {
                assert!(
                    (f[i] + fm[i]).abs() <= 1e-12 * (1.0 + f[i].abs()),
                    "component {i}: {} vs {}",
                    f[i],
                    fm[i]
                );
            }
        }
    }
    // The centred state is an equilibrium.
    let b = Bogie::new(Params::criterion());
    assert!(rhs(&b, &[0.0; DIM], mode_of(&b, &[0.0; DIM]))
        .iter()
        .all(|v| v.abs() < 1e-12));
}

/// The criterion parameters with those named in `off` set to zero, then `set` applied.
fn criterion_with(off: &[&str], set: &[(&str, f64)]) -> Params {
    let mut p = Params::criterion();
    for &name in off {
        p.set_named(name, 0.0).unwrap();
    }
    for &(name, v) in set {
        p.set_named(name, v).unwrap();
    }
    p
}

/// Mass, damping and stiffness matrices of the suspension alone, read off the linearisation:
/// J = [[-M^-1 C, -M^-1 K], [I, 0]] in the state order of Eq.(13).
fn suspension_matrices(equations: Equations) -> (Vec<f64>, Vec<f64>) {
    // Creep, flange, kinematic roll coupling and gravitational stiffness off.
    let p = criterion_with(
        &["f11", "f22", "f23", "f33", "sigma", "delta0", "eps0"],
        &[("C_px", 3e4), ("C_py", 2e4), ("d_e", 0.3)],
    );
    let masses = {
        let mut m = [0.0; DOF];
        for i in 0..3 {
            m[vy_w(i)] = p.m_w;
            m[vpsi_w(i)] = p.I_wz;
        }
        m[VY_T] = p.m_t;
        m[VPSI_T] = p.I_tz;
        m[VPHI_T] = p.I_tx;
        m
    };
    let b = Bogie {
        params: p,
        equations,
    };
    let j = jacobian_at(&b, &[0.0; DIM]);
    let (mut k, mut c) = (vec![0.0; DOF * DOF], vec![0.0; DOF * DOF]);
    for r in 0..DOF {
        for q in 0..DOF {
            c[r * DOF + q] = -masses[r] * j[r * DIM + q];
            k[r * DOF + q] = -masses[r] * j[r * DIM + DOF + q];
        }
    }
    (k, c)
}

fn symmetric_eigenvalues(m: &[f64]) -> Vec<f64> {
    let mut ev: Vec<f64> = eigenvalues(m).unwrap().iter().map(|z| z.re).collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// PARAMETERS.md check 1 and sign slip 2: with creep, flange and sigma off, the suspension
/// stiffness and damping matrices are symmetric and positive semi-definite; the printed roll
/// sign makes the stiffness indefinite.
#[test]
fn suspension_matrices_are_symmetric_positive() {
    let (k, c) = suspension_matrices(Equations::Derived);
    for m in [&k, &c] {
        let norm = m.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        for r in 0..DOF {
            for q in 0..DOF {
                assert!(
                    (m[r * DOF + q] - m[q * DOF + r]).abs() <= 1e-9 * norm,
                    "asymmetric at ({r},{q})"
                );
            }
        }
        let ev = symmetric_eigenvalues(m);
        assert!(ev[0] >= -1e-9 * norm, "not positive semi-definite: {ev:?}");
    }
    // Stiffness is positive definite except for the wheelset lateral/yaw translation? No: every
    // wheelset is tied to the frame and the frame to the car body, so K > 0.
    let ev = symmetric_eigenvalues(&k);
    assert!(ev[0] > 0.0, "{ev:?}");
    let (k_printed, _) = suspension_matrices(Equations::PrintedRoll);
    let ev = symmetric_eigenvalues(&k_printed);
    assert!(
        ev[0] < -1e5,
        "printed roll sign should give a negative roll stiffness: {ev:?}"
    );
}

/// PARAMETERS.md check 2 and sign slip 1: at 5 m/s every eigenvalue of the centred
/// equilibrium has a negative real part; with the printed yaw sign some are positive.
#[test]
fn low_speed_is_stable_and_printed_yaw_sign_is_not() {
    for preset in [Preset::New, Preset::Worn] {
        let mut p = Params::preset(preset);
        p.v = 5.0;
        let ev = centred_eigenvalues(&p).unwrap();
        assert!(ev[0].re < 0.0, "{preset:?}: max Re = {}", ev[0].re);
        let b = Bogie {
            params: p,
            equations: Equations::PrintedYaw,
        };
        let ev = eigenvalues(&jacobian_at(&b, &[0.0; DIM])).unwrap();
        assert!(ev[0].re > 1.0, "printed yaw sign: max Re = {}", ev[0].re);
    }
}

/// PARAMETERS.md check 3: a free wheelset (no suspension, no gravitational stiffness, no spin)
/// runs a kinematic oscillation of wavelength 2 pi sqrt(r0 b / lambda) at low speed.
#[test]
fn free_wheelset_has_klingel_wavelength() {
    let p = criterion_with(
        &[
            "K_px", "K_py", "K_pz", "C_pz", "sigma", "delta0", "eps0", "f23", "f33",
        ],
        &[("v", 2.0)],
    );
    let klingel = 2.0 * std::f64::consts::PI * (p.r0 * p.b / p.lambda).sqrt();
    let ev = centred_eigenvalues(&p).unwrap();
    // The kinematic mode: the complex pair whose wavelength is nearest Klingel's.
    let best = ev
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| p.v * 2.0 * std::f64::consts::PI / z.im)
        .min_by(|a, b| (a - klingel).abs().total_cmp(&(b - klingel).abs()))
        .unwrap();
    assert!(
        (best - klingel).abs() < 1e-3 * klingel,
        "wavelength {best} m vs Klingel {klingel} m"
    );
    // And it is undamped to first order at low speed (pure rolling).
    let pair = ev
        .iter()
        .find(|z| z.im > 0.0 && (p.v * 2.0 * std::f64::consts::PI / z.im - best).abs() < 1e-9)
        .unwrap();
    assert!(
        pair.re.abs() < 1e-2 * pair.im,
        "kinematic mode damping {} vs frequency {}",
        pair.re,
        pair.im
    );
}

/// The linear critical speed is bracketed: stable just below, unstable just above; worn
/// wheels (larger conicity) hunt at a lower speed.
#[test]
fn critical_speed_is_a_stability_change() {
    let new = critical_speed(&Params::preset(Preset::New), 5.0, 400.0, 5.0, 1e-4).unwrap();
    let worn = critical_speed(&Params::preset(Preset::Worn), 5.0, 400.0, 5.0, 1e-4).unwrap();
    for (preset, c) in [(Preset::New, &new), (Preset::Worn, &worn)] {
        let mut p = Params::preset(preset);
        p.v = c.v_linear - 1e-3;
        assert!(centred_eigenvalues(&p).unwrap()[0].re < 0.0);
        p.v = c.v_linear + 1e-3;
        assert!(centred_eigenvalues(&p).unwrap()[0].re > 0.0);
        assert!(c.frequency_hz > 0.5 && c.frequency_hz < 20.0, "{c:?}");
    }
    eprintln!("v_L new {:?}, worn {:?}", new, worn);
    assert!(worn.v_linear < new.v_linear);
}

/// The exact rate of each flange switching function along the flow equals its difference
/// quotient along f (g_k is linear in x, so the quotient is exact up to rounding).
#[test]
fn switch_rate_is_the_derivative_along_the_flow() {
    let b = Bogie::new(Params::preset(Preset::New));
    let mut rng = Rng(11);
    for _ in 0..50 {
        let x = random_state(&mut rng, 1.0);
        let f = rhs(&b, &x, mode_of(&b, &x));
        let eps = 1e-6;
        let xe: Vec<f64> = x.iter().zip(&f).map(|(a, b)| a + eps * b).collect();
        for k in 0..b.n_switch() {
            let rate = b.switch_rate(k, &x, &f).unwrap();
            let quotient = (b.switch_fn(k, &xe) - b.switch_fn(k, &x)) / eps;
            assert!(
                (rate - quotient).abs() <= 1e-8 * (1.0 + rate.abs()),
                "k = {k}: {rate} vs {quotient}"
            );
        }
    }
}
