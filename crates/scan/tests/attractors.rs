//! The bogie's attractors, classified: properties that must hold whatever the parameters'
//! exact values (low-speed stationarity, the mirror symmetry of the classification, tolerance
//! independence of the impact velocities, divergence as an outcome).

use huntmap_model::state::*;
use huntmap_model::{Bogie, Params, Preset};
use huntmap_scan::diagram::attractor_at;
use huntmap_scan::{classify, simulate, ClassifySettings, Impact, Kind, Outcome, SimSettings};

fn bogie(v: f64) -> Bogie {
    let mut p = Params::preset(Preset::New);
    p.v = v;
    Bogie::new(p)
}

fn x0() -> [f64; DIM] {
    huntmap_model::state::hunting_start()
}

fn quick() -> SimSettings {
    SimSettings {
        transient: 40.0,
        record: 10.0,
        lyapunov: false,
        ..SimSettings::default()
    }
}

#[test]
fn low_speed_decays_to_the_centre_line() {
    let (a, _) = attractor_at(&bogie(30.0), &x0(), &quick(), &ClassifySettings::default()).unwrap();
    assert_eq!(a.kind, Kind::Stationary);
    assert!(
        a.wheelsets
            .iter()
            .all(|w| w.symbol == "SHM" && w.max_abs_y < 1e-6),
        "{a:?}"
    );
}

/// Symmetric period-1 hunting with flange contact: p = q on every wheelset and the left impact
/// velocities mirror the right ones.
#[test]
fn symmetric_period_one_hunting_has_mirrored_impacts() {
    let (a, _) =
        attractor_at(&bogie(114.0), &x0(), &quick(), &ClassifySettings::default()).unwrap();
    assert_eq!(
        (a.kind, a.n, a.symmetric),
        (Kind::Periodic, Some(1), Some(true)),
        "{a:?}"
    );
    for w in &a.wheelsets {
        assert_eq!(w.p, w.q);
        assert!(w.p.unwrap() >= 1, "flange contact expected: {w:?}");
        for (r, l) in w
            .impact_velocities_right
            .iter()
            .zip(&w.impact_velocities_left)
        {
            assert!((r + l).abs() < 1e-6 * r.abs(), "{r} vs {l}");
            assert!(*r > 0.0);
        }
        assert!(w.max_abs_y > 9.1e-3);
    }
    // Period near 1/(2.1 Hz): the hunting frequency of the linear analysis.
    assert!((a.period.unwrap() - 0.47).abs() < 0.05, "{:?}", a.period);
}

/// The mirror image of an attractor (started from -x0) is classified with p and q exchanged and
/// the impact velocities negated. The two runs are not bit-mirrored (the integrator's
/// arithmetic is not odd to the last bit), so they agree to what is left of the transient.
#[test]
fn mirrored_start_gives_mirrored_classification() {
    let b = bogie(140.0);
    let x = x0();
    let mx: [f64; DIM] = std::array::from_fn(|i| -x[i]);
    let c = ClassifySettings::default();
    let (a, _) = attractor_at(&b, &x, &quick(), &c).unwrap();
    let (m, _) = attractor_at(&b, &mx, &quick(), &c).unwrap();
    assert_eq!(a.kind, m.kind);
    assert_eq!(a.n, m.n);
    for (w, wm) in a.wheelsets.iter().zip(&m.wheelsets) {
        assert_eq!((w.p, w.q), (wm.q, wm.p));
        for (r, l) in w
            .impact_velocities_right
            .iter()
            .zip(&wm.impact_velocities_left)
        {
            assert!((r + l).abs() < 1e-5 * r.abs(), "{r} vs {l}");
        }
    }
}

/// The impact velocities of a periodic attractor do not depend on the integrator tolerance
/// (the flange surfaces are located exactly).
#[test]
fn impact_velocities_are_tolerance_independent() {
    let b = bogie(114.0);
    let c = ClassifySettings::default();
    let (a, _) = attractor_at(
        &b,
        &x0(),
        &SimSettings {
            rtol: 1e-7,
            ..quick()
        },
        &c,
    )
    .unwrap();
    let (f, _) = attractor_at(
        &b,
        &x0(),
        &SimSettings {
            rtol: 1e-11,
            atol: 1e-13,
            ..quick()
        },
        &c,
    )
    .unwrap();
    for (w, wf) in a.wheelsets.iter().zip(&f.wheelsets) {
        assert_eq!(w.symbol, wf.symbol);
        for (x, y) in w
            .impact_velocities_right
            .iter()
            .zip(&wf.impact_velocities_right)
        {
            assert!((x - y).abs() < 1e-6, "{x} vs {y}");
        }
    }
}

/// A state far past the rail is a `diverged` outcome, not a panic.
#[test]
fn derailment_is_an_outcome() {
    let mut x = x0();
    x[y_w(1)] = 0.5;
    let out = simulate(&bogie(100.0), &x, &quick()).unwrap();
    assert!(matches!(out, Outcome::Diverged { .. }));
    let a = classify(&out, &ClassifySettings::default());
    assert_eq!(a.kind, Kind::Diverged);
    assert!(a.wheelsets.iter().all(|w| w.symbol == "diverged"));
}

/// The Lyapunov exponent of a stable periodic orbit is ~0 (the flow direction), of the
/// stable centred equilibrium negative.
#[test]
fn lyapunov_exponents_have_the_right_sign() {
    let s = SimSettings {
        lyapunov: true,
        ..quick()
    };
    let Outcome::Finished(r) = simulate(&bogie(114.0), &x0(), &s).unwrap() else {
        panic!()
    };
    let l = r.lyapunov.unwrap();
    assert!(l.abs() < 0.05, "periodic orbit: {l}");
    let Outcome::Finished(r) = simulate(&bogie(60.0), &x0(), &s).unwrap() else {
        panic!()
    };
    assert!(
        r.lyapunov.unwrap() < -0.1,
        "stable equilibrium: {:?}",
        r.lyapunov
    );
}

#[test]
fn bad_settings_are_named() {
    let e = simulate(
        &bogie(100.0),
        &x0(),
        &SimSettings {
            record: -1.0,
            ..quick()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("record") && e.contains("-1"), "{e}");
    let e = simulate(
        &bogie(100.0),
        &x0(),
        &SimSettings {
            rtol: f64::NAN,
            ..quick()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("rtol"), "{e}");
}

/// Just above v_L, a tiny perturbation of the centred state grows: that is not SHM.
#[test]
fn a_growing_tiny_motion_is_not_stationary() {
    let mut x = [0.0; DIM];
    x[y_w(0)] = 1e-9;
    let at = |v: f64| {
        let s = SimSettings {
            transient: 0.0,
            ..quick()
        };
        attractor_at(&bogie(v), &x, &s, &ClassifySettings::default())
            .unwrap()
            .0
    };
    let a = at(109.0);
    assert_ne!(a.kind, Kind::Stationary, "{a:?}");
    let a = at(100.0);
    assert_eq!(a.kind, Kind::Stationary, "{a:?}");
}

/// The 7th-order dense output is computed only on the steps a cubic Hermite screen passes
/// (a section crossing or a flange surface near). Every step it skips would have shown no
/// crossing: with the dense output on every step (as trajectory sampling asks for), each
/// impact, section point and the final state come out bit for bit the same, at 1-2-2 hunting
/// (v = 114) and in a grazing-rich window (v = 116.6, the period doubling), at several times
/// fewer dense evaluations.
#[test]
fn dense_output_screen_misses_no_event() {
    for v in [114.0, 116.6] {
        let run = |sample_dt: f64| {
            let s = SimSettings {
                transient: 10.0,
                record: 10.0,
                lyapunov: false,
                sample_dt,
                ..SimSettings::default()
            };
            let w0 = huntmap_ode::work();
            match simulate(&bogie(v), &x0(), &s).unwrap() {
                Outcome::Finished(r) => (r, huntmap_ode::work().since(w0)),
                o => panic!("v = {v}: {o:?}"),
            }
        };
        let (screened, ws) = run(0.0);
        let (full, wf) = run(0.05);
        assert!(screened.impacts.len() > 50, "{}", screened.impacts.len());
        let first_difference = |a: &[Impact], b: &[Impact]| {
            let i = a.iter().zip(b).position(|(x, y)| x != y);
            format!(
                "{} vs {} impacts, first difference at {i:?}",
                a.len(),
                b.len()
            )
        };
        assert!(
            screened.impacts == full.impacts,
            "v = {v}: {}",
            first_difference(&screened.impacts, &full.impacts)
        );
        assert!(screened.sigma_t == full.sigma_t, "v = {v}: sigma_t");
        assert!(screened.extrema == full.extrema, "v = {v}: extrema");
        assert_eq!(screened.final_state, full.final_state, "v = {v}");
        assert_eq!(screened.steps, full.steps, "v = {v}");
        println!(
            "v = {v}: {} impacts, {} steps; {} evaluations screened, {} with dense output \
             (process-wide counts, other tests included: dense steps {} vs {})",
            screened.impacts.len(),
            screened.steps,
            screened.rhs_evals,
            full.rhs_evals,
            ws.dense,
            wf.dense
        );
        // The dense output costs 3 evaluations a step: at least two thirds of the steps skip it.
        assert!(
            full.rhs_evals - screened.rhs_evals >= 2 * screened.steps,
            "{} vs {} evaluations over {} steps",
            screened.rhs_evals,
            full.rhs_evals,
            screened.steps
        );
    }
}

/// In periodic hunting each flange piece is entered under much the same conditions every
/// period. The step size the controller proposes on the piece it leaves is too large for the
/// first step on the new one about 40 % of the time at v = 114 (663 of 1660 switches in these
/// 40 s); capped by what the controller proposed after the first step the last time it entered
/// the same piece, 10 % (166).
#[test]
fn first_steps_after_flange_switches_are_seldom_rejected() {
    use huntmap_ode::{Dop853, Settings, StopReason};
    let mut ode = Dop853::new(bogie(114.0), 0.0, &x0(), 40.0, Settings::default()).unwrap();
    let (mut switches, mut first_rejected) = (0u32, 0u32);
    let mut after_switch = false;
    loop {
        let before = ode.stats().rejected;
        let r = ode.step().unwrap();
        if after_switch && !matches!(r, StopReason::Switch { .. }) {
            first_rejected += u32::from(ode.stats().rejected > before);
            after_switch = false;
        }
        match r {
            StopReason::Switch { .. } => {
                switches += 1;
                after_switch = true;
            }
            StopReason::Done => break,
            _ => {}
        }
    }
    println!("{first_rejected} of {switches} first steps after a switch rejected");
    assert!(switches > 1000, "{switches}");
    assert!(
        f64::from(first_rejected) < 0.2 * f64::from(switches),
        "{first_rejected} of {switches}"
    );
}

/// A record whose leading-wheelset extrema grow by half: at 1e-8 m that is an unstable centred
/// state being left (unresolved), at 1e-13 m (a decayed motion at the integrator's round-off,
/// where the extrema wander at random) it is SHM.
#[test]
fn growth_of_round_off_is_not_an_unstable_centred_state() {
    use huntmap_scan::classify::{classify_recording, NOISE_FLOOR};
    use huntmap_scan::Recording;
    let record = |size: f64| Recording {
        t0: 0.0,
        t1: 10.0,
        sigma_t: vec![],
        sigma_t_falling: vec![],
        impacts: vec![],
        extrema: (0..40)
            .map(|k| (0.25 * k as f64, 0, size * (1.0 + k as f64 / 80.0)))
            .collect(),
        max_abs_y: [1.5 * size; 3],
        lyapunov: None,
        samples: vec![],
        final_state: [0.0; DIM],
        steps: 0,
        rhs_evals: 0,
    };
    let c = ClassifySettings::default();
    assert_eq!(classify_recording(&record(1e-8), &c).kind, Kind::Unresolved);
    assert_eq!(
        classify_recording(&record(1e-13), &c).kind,
        Kind::Stationary
    );
    const { assert!(1.5e-13 < NOISE_FLOOR && 1e-8 > NOISE_FLOOR) };
}
