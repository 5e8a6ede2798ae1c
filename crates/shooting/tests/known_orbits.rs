//! Shooting on systems with known periodic orbits (fixtures in `common`).

mod common;

use common::*;
use huntmap_ode::{DimensionMismatch, Dop853, InvalidSetting, Settings};
use huntmap_shooting::{
    floquet, shoot, Complex, MultipleShooting, PoincareSection, ReturnMap, ShootingError,
    ShootingSettings, SingleShooting,
};
use std::f64::consts::PI;

fn settings() -> ShootingSettings {
    ShootingSettings::default()
}

/// Single shooting on Van der Pol (mu = 1) on its section with `s`.
fn vdp1(s: ShootingSettings) -> SingleShooting<VanDerPol> {
    SingleShooting::new(VanDerPol { mu: 1.0 }, VanDerPol::section(), s).unwrap()
}

#[test]
fn van_der_pol_mu1_period_and_multipliers() {
    let mut sh = vdp1(settings());
    let o = sh.solve(&[0.0, 1.0], 1).unwrap();
    println!(
        "VdP mu=1: T = {:.15}, x0 = {:?}, iterations {}, residual {:.1e}, trivial error {:.1e}, \
         multipliers {:?}",
        o.period, o.x0, o.iterations, o.residual, o.trivial_multiplier_error, o.multipliers
    );
    assert!((o.period - VDP1_PERIOD).abs() < 1e-8, "T = {}", o.period);
    assert!(o.trivial_multiplier_error < 1e-8);
    assert!(o.residual < 1e-10);

    // exp(∮ div f dt) by quadrature along the orbit: integrate q' = mu(1 − x²) with it.
    let s = Settings {
        rtol: 1e-12,
        atol: 1e-13,
        ..Settings::default()
    };
    let mut ode = Dop853::new(
        VanDerPolDivergence { mu: 1.0 },
        0.0,
        &[o.x0[0], o.x0[1], 0.0],
        o.period,
        s,
    )
    .unwrap();
    ode.run_to_end().unwrap();
    let closes = (ode.state()[0] - o.x0[0]).hypot(ode.state()[1] - o.x0[1]);
    assert!(closes < 1e-9, "orbit closes to {closes:e}");
    let expected = ode.state()[2].exp();
    let mu2 = o.nontrivial_multipliers()[0];
    println!(
        "  ∮div f = {:.12}, exp = {expected:.12e}, μ2 = {mu2:?}",
        ode.state()[2]
    );
    assert!(mu2.im.abs() < 1e-12);
    assert!(
        (mu2.re - expected).abs() < 1e-8 * expected,
        "{} vs {expected}",
        mu2.re
    );
    assert!(o.is_stable() && o.max_nontrivial_modulus() < 1.0);
}

#[test]
fn stuart_landau_closed_form() {
    let sl = StuartLandau {
        mu: 0.3,
        omega: 2.0,
    };
    let (t, m) = (sl.period(), sl.multiplier());
    let o = shoot(sl, StuartLandau::section(), &[0.9, 0.0], 1, &settings()).unwrap();
    println!(
        "Stuart–Landau: T = {:.15} (π), iterations {}, trivial error {:.1e}, μ = {:?} \
         (expected {m:.15})",
        o.period, o.iterations, o.trivial_multiplier_error, o.multipliers
    );
    assert!((o.period - PI).abs() < 1e-10 && (t - PI).abs() < 1e-15);
    assert!((o.x0[0] - 0.3f64.sqrt()).abs() < 1e-10 && o.x0[1] == 0.0);
    assert!(o.trivial_multiplier_error < 1e-9);
    let mu2 = o.nontrivial_multipliers()[0];
    assert!((mu2.re - m).abs() < 1e-9 && mu2.im.abs() < 1e-12);
}

#[test]
fn harmonic_oscillator_monodromy_is_identity() {
    // v = 0 falling: from (1, 0) the first return is after one full period.
    let mut map = ReturnMap::new(Harmonic, PoincareSection::falling(1, 0.0), &settings()).unwrap();
    let r = map.eval(&[1.0, 0.0], 1).unwrap();
    assert!((r.point.t - 2.0 * PI).abs() < 1e-10, "T = {}", r.point.t);
    assert!((r.point.x[0] - 1.0).abs() < 1e-10 && r.point.x[1] == 0.0);
    let eye = [1.0, 0.0, 0.0, 1.0];
    let err = max_abs_diff(&r.point.fundamental, &eye);
    assert!(err < 1e-9, "|Φ − I| = {err:e}");
    // DP = (I − f e_1ᵀ/f_1) Φ with f = (0, −1): diag(1, 0).
    let dp_err = max_abs_diff(&r.jacobian, &[1.0, 0.0, 0.0, 0.0]);
    assert!(dp_err < 1e-9);
    // Two returns: 4π, still the identity.
    let r2 = map.eval(&[2.0, 0.0], 2).unwrap();
    assert!((r2.point.t - 4.0 * PI).abs() < 1e-9 && (r2.point.x[0] - 2.0).abs() < 1e-9);
    // The orbits form a family (multiplier 1 twice): Newton accepts a guess that is already
    // a solution, at iteration 0.
    let o = shoot(
        Harmonic,
        PoincareSection::falling(1, 0.0),
        &[1.0, 0.0],
        1,
        &settings(),
    )
    .unwrap();
    assert_eq!(o.iterations, 0);
    assert!(o
        .multipliers
        .iter()
        .all(|z| z.distance(Complex::new(1.0, 0.0)) < 1e-9));
}

#[test]
fn dead_band_through_switching_surfaces() {
    let db = DeadBand::new();
    let (t, mults) = (db.period(), db.multipliers());
    let mut sh = SingleShooting::new(db.clone(), DeadBand::section(), settings()).unwrap();
    let o = sh.solve(&[0.0, 0.6, 0.0], 1).unwrap();
    println!(
        "dead band: T = {:.15} (2 + π = {t:.15}), x0 = {:?}, iterations {}, residual {:.1e}, \
         trivial error {:.1e}, μ = {:?} (expected {mults:?})",
        o.period, o.x0, o.iterations, o.residual, o.trivial_multiplier_error, o.multipliers
    );
    assert!((o.period - t).abs() < 1e-9);
    assert!((o.x0[1] - db.band_speed()).abs() < 1e-10);
    assert!(o.trivial_multiplier_error < 1e-8);
    let nt = o.nontrivial_multipliers();
    for (z, m) in nt.iter().zip(mults) {
        assert!(
            (z.re - m).abs() < 1e-8 && z.im.abs() < 1e-12,
            "{z:?} vs {m}"
        );
    }
    assert!(o.iterations >= 3, "the guess is far: several iterations");

    // DP from the variational equations against central differences of the return map in
    // the free coordinates (v, z); the orbit crosses |x| = e four times.
    let map = sh.return_map_mut();
    let r = map.eval(&o.x0, 1).unwrap();
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for j in [1, 2] {
        let (mut xp, mut xm) = (o.x0.clone(), o.x0.clone());
        xp[j] += h;
        xm[j] -= h;
        let (pp, pm) = (map.eval(&xp, 1).unwrap(), map.eval(&xm, 1).unwrap());
        for i in 0..3 {
            let fd = (pp.point.x[i] - pm.point.x[i]) / (2.0 * h);
            worst = worst.max((fd - r.jacobian[i * 3 + j]).abs());
        }
    }
    println!("  |DP − central differences| = {worst:.1e}");
    assert!(worst < 1e-6);
}

#[test]
fn van_der_pol_is_symmetric_and_half_period_squares() {
    let mut sh = vdp1(settings());
    let mut o = sh.solve(&[0.0, 1.0], 1).unwrap();
    let tol = sh.settings().symmetry_tol;
    let flow = sh.flow_mut();
    assert!(floquet::is_symmetric(flow, &o, tol).unwrap());
    assert!(floquet::attach_half_period(flow, &mut o, tol).unwrap());
    let h = o.half_period.clone().unwrap();
    println!(
        "VdP half period: symmetry error {:.1e}, H multipliers {:?}, full {:?}",
        h.symmetry_error, h.multipliers, o.multipliers
    );
    assert!(h.symmetry_error < 1e-9);
    let squares: Vec<_> = h.multipliers.iter().map(|z| z.square()).collect();
    assert!(floquet::match_error(&squares, &o.multipliers) < 1e-9);
    // H's trivial multiplier is +1 (H f(x0) = f(x0)); the other is +√μ2 (det H > 0 in 2D).
    assert!(floquet::trivial_error(&h.multipliers) < 1e-8);
    let other = h.multipliers[1];
    assert!(other.re > 0.0 && other.im.abs() < 1e-12);
    // The same in one call; and multiple shooting agrees on H.
    let o1 = sh.solve_with_half_period(&[0.0, 1.0], 1).unwrap();
    assert_eq!(o1.half_period.as_ref(), Some(&h));
    let mut ms = MultipleShooting::new(
        VanDerPol { mu: 1.0 },
        VanDerPol::section(),
        ShootingSettings {
            segments: 3,
            ..settings()
        },
    )
    .unwrap();
    let om = ms.solve_with_half_period(&[0.0, 2.0], 1).unwrap();
    let hm = om.half_period.unwrap();
    assert!(floquet::match_error(&hm.multipliers, &h.multipliers) < 1e-9);
    // Serializes with its half-period map (serde_json's default float parser may be off in
    // the last bit, hence the tolerance).
    let back: huntmap_shooting::PeriodicOrbit =
        serde_json::from_str(&serde_json::to_string(&o).unwrap()).unwrap();
    let hb = back.half_period.unwrap();
    assert!((back.period - o.period).abs() < 1e-15 * o.period);
    assert!(floquet::match_error(&hb.multipliers, &h.multipliers) < 1e-15);
    assert_eq!(back.monodromy.len(), 4);
    assert_eq!(hb.map.len(), 4);
}

#[test]
fn asymmetric_orbit_of_a_symmetric_system() {
    let tc = TwinCycles {
        mu: 0.25,
        omega: 3.0,
    };
    let mut sh = SingleShooting::new(tc, PoincareSection::rising(1, 0.0), settings()).unwrap();
    let mut o = sh.solve(&[1.3, 0.0, 0.9], 1).unwrap();
    assert!((o.period - 2.0 * PI / 3.0).abs() < 1e-10);
    assert!((o.x0[0] - 1.5).abs() < 1e-10 && (o.x0[2] - 1.0).abs() < 1e-10);
    let nt = o.nontrivial_multipliers();
    let expect = [(-2.0 * 0.25 * o.period).exp(), (-2.0 * o.period).exp()];
    for (z, m) in nt.iter().zip(expect) {
        assert!((z.re - m).abs() < 1e-9, "{z:?} vs {m}");
    }
    let flow = sh.flow_mut();
    let err = floquet::symmetry_error(flow, &o).unwrap();
    assert!(err > 0.5, "symmetry error {err}");
    assert!(!floquet::attach_half_period(flow, &mut o, 1e-7).unwrap());
    assert!(o.half_period.is_none());
}

#[test]
fn multiple_shooting_matches_single_on_stiff_van_der_pol() {
    let vdp = VanDerPol { mu: 5.0 };
    // The orbit crosses x = 0 upwards at y ≈ 4.375; the guess is 0.9 below. (From a guess
    // 2.4 below, single shooting still converges, the orbit being strongly attracting, but
    // multiple shooting does not: it has no contraction to help it.)
    let guess = [0.0, 3.5];
    let single = shoot(vdp, VanDerPol::section(), &guess, 1, &settings()).unwrap();
    let s4 = ShootingSettings {
        segments: 4,
        ..settings()
    };
    let mut ms = MultipleShooting::new(vdp, VanDerPol::section(), s4).unwrap();
    let multi = ms.solve(&guess, 1).unwrap();
    println!(
        "VdP mu=5: single T = {:.12} ({} it), multiple(4) T = {:.12} ({} it), x0 {:?} vs {:?}, \
         μ {:?} vs {:?}, trivial errors {:.1e} / {:.1e}",
        single.period,
        single.iterations,
        multi.period,
        multi.iterations,
        single.x0,
        multi.x0,
        single.multipliers,
        multi.multipliers,
        single.trivial_multiplier_error,
        multi.trivial_multiplier_error
    );
    assert!((single.period - multi.period).abs() < 1e-8);
    for (a, b) in single.x0.iter().zip(&multi.x0) {
        assert!((a - b).abs() < 1e-8);
    }
    assert!(single.trivial_multiplier_error < 1e-8 && multi.trivial_multiplier_error < 1e-8);
    // Strongly stable: μ2 = exp(∮ div f) is tiny; both agree on it absolutely.
    let (a, b) = (
        single.nontrivial_multipliers()[0],
        multi.nontrivial_multipliers()[0],
    );
    assert!(a.distance(b) < 1e-8 && a.norm() < 1e-3);
    // Known period of Van der Pol mu = 5 (≈ 11.6125).
    assert!((single.period - 11.6125).abs() < 1e-3);
}

#[test]
fn errors_are_values() {
    // No return.
    let s = ShootingSettings {
        t_max: 5.0,
        ..settings()
    };
    match shoot(Drift, PoincareSection::rising(0, 0.0), &[0.0, 0.0], 1, &s) {
        Err(ShootingError::NoReturn { t }) => assert_eq!(t, 5.0),
        other => panic!("{other:?}"),
    }
    // Bad settings, named.
    let bad = ShootingSettings {
        t_max: -1.0,
        ..settings()
    };
    let e = SingleShooting::new(VanDerPol { mu: 1.0 }, VanDerPol::section(), bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid setting t_max = -1: must be positive and finite"
    );
    let e = MultipleShooting::new(
        VanDerPol { mu: 1.0 },
        VanDerPol::section(),
        ShootingSettings {
            segments: 0,
            ..settings()
        },
    )
    .unwrap_err();
    assert!(matches!(
        e,
        ShootingError::InvalidSetting(InvalidSetting {
            field: "segments",
            ..
        })
    ));
    // Section off the state, wrong guess length, zero returns.
    assert!(matches!(
        SingleShooting::new(Harmonic, PoincareSection::rising(2, 0.0), settings()),
        Err(ShootingError::InvalidSetting(InvalidSetting {
            field: "section.index",
            value,
            ..
        })) if value == 2.0
    ));
    let mut sh = vdp1(settings());
    assert_eq!(
        sh.solve(&[0.0], 1).unwrap_err(),
        ShootingError::DimensionMismatch(DimensionMismatch {
            expected: 2,
            found: 1
        })
    );
    assert!(matches!(
        sh.solve(&[0.0, 1.0], 0),
        Err(ShootingError::InvalidSetting(InvalidSetting {
            field: "n_returns",
            ..
        }))
    ));
    // No cycle (Stuart–Landau below its Hopf point, a stable focus at 0): Newton converges
    // to the equilibrium on the section, which has no multiplier 1.
    let focus = StuartLandau {
        mu: -0.3,
        omega: 2.0,
    };
    match shoot(focus, StuartLandau::section(), &[0.1, 0.0], 1, &settings()) {
        Err(ShootingError::Degenerate {
            trivial_multiplier_error,
            period,
        }) => {
            // Multipliers exp(mu T) (double), T = π; at the equilibrium the direction of a
            // crossing is undefined, and the half-turn crossing (multiplier -exp(mu π/2)) may
            // count as the return instead. Either way no multiplier is near 1.
            let full = 1.0 - (-0.3 * PI).exp();
            let half = 1.0 + (-0.3 * PI / 2.0).exp();
            let ok = ((trivial_multiplier_error - full).abs() < 1e-6 && (period - PI).abs() < 1e-6)
                || ((trivial_multiplier_error - half).abs() < 1e-6
                    && (period - PI / 2.0).abs() < 1e-6);
            assert!(ok, "{trivial_multiplier_error} after {period}");
        }
        other => panic!("{other:?}"),
    }
    // Too few iterations: NewtonDiverged with the count and the residual.
    let mut sh = vdp1(ShootingSettings {
        max_iter: 1,
        ..settings()
    });
    match sh.solve(&[0.0, 0.5], 1) {
        Err(ShootingError::NewtonDiverged {
            iterations,
            residual,
        }) => {
            assert_eq!(iterations, 1);
            assert!(residual > 1e-10 && residual.is_finite());
        }
        other => panic!("{other:?}"),
    }
    // An integration failure at the guess is reported as such.
    let mut sh = vdp1(ShootingSettings {
        max_steps: 3,
        ..settings()
    });
    assert!(matches!(
        sh.solve(&[0.0, 1.0], 1),
        Err(ShootingError::Integration(_))
    ));
}
