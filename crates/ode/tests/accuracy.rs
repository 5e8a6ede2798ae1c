//! Order of the method, accuracy of the dense output and of event location, on problems with
//! closed-form solutions.

mod common;

use common::{step_to_end, CosGrowth, Harmonic};
use huntmap_ode::{Direction, Dop853, Section, Settings, StopReason};
use std::f64::consts::PI;

/// Global error at t = T of N fixed steps on y' = y cos t (exact exp(sin t)).
fn fixed_step_error(n_steps: usize, t_end: f64) -> f64 {
    let h = t_end / n_steps as f64;
    let mut ode = Dop853::new(CosGrowth, 0.0, &[1.0], t_end, Settings::fixed(h)).unwrap();
    ode.run_to_end().unwrap();
    assert_eq!(ode.t(), t_end);
    assert_eq!(ode.stats().accepted, n_steps as u64);
    (ode.state()[0] - t_end.sin().exp()).abs()
}

#[test]
fn empirical_order_is_eight() {
    let t_end = 10.0;
    let ns = [20usize, 28, 40, 56, 80];
    let errs: Vec<f64> = ns.iter().map(|&n| fixed_step_error(n, t_end)).collect();
    let mut orders = Vec::new();
    for i in 1..ns.len() {
        let p = (errs[i - 1] / errs[i]).ln() / (ns[i] as f64 / ns[i - 1] as f64).ln();
        orders.push(p);
    }
    println!("N = {ns:?}\nerrors = {errs:?}\norders = {orders:?}");
    for p in &orders {
        assert!((7.0..=9.5).contains(p), "order {p} (errors {errs:?})");
    }
    // Least-squares slope over the whole range.
    let (lx, ly): (Vec<f64>, Vec<f64>) = ns
        .iter()
        .zip(&errs)
        .map(|(&n, &e)| ((t_end / n as f64).ln(), e.ln()))
        .unzip();
    let mx = lx.iter().sum::<f64>() / lx.len() as f64;
    let my = ly.iter().sum::<f64>() / ly.len() as f64;
    let slope = lx
        .iter()
        .zip(&ly)
        .map(|(x, y)| (x - mx) * (y - my))
        .sum::<f64>()
        / lx.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>();
    println!("fitted order {slope}");
    assert!((7.5..=8.8).contains(&slope), "fitted order {slope}");
}

#[test]
fn harmonic_fixed_step_order() {
    let err = |n: usize| {
        let h = 2.0 * PI / n as f64;
        let mut ode =
            Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 2.0 * PI, Settings::fixed(h)).unwrap();
        ode.run_to_end().unwrap();
        (ode.state()[0] - 1.0).hypot(ode.state()[1])
    };
    let (e1, e2) = (err(12), err(24));
    let p = (e1 / e2).log2();
    println!("harmonic: e(12) = {e1:e}, e(24) = {e2:e}, order {p}");
    assert!((7.0..=9.5).contains(&p), "order {p}");
}

/// Largest error of the dense output at the middle of each of the fixed steps of size h.
fn midstep_error(h: f64) -> f64 {
    let s = Settings {
        dense_output: true,
        ..Settings::fixed(h)
    };
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 4.0, s).unwrap();
    let mut worst = 0.0f64;
    let mut x = [0.0; 2];
    loop {
        let r = ode.step().unwrap();
        let tm = 0.5 * (ode.t_prev() + ode.t());
        ode.interpolate(tm, &mut x);
        let ex = Harmonic::exact(tm);
        worst = worst.max((x[0] - ex[0]).abs().max((x[1] - ex[1]).abs()));
        if r == StopReason::Done {
            return worst;
        }
    }
}

#[test]
fn dense_output_is_seventh_order() {
    let (e1, e2) = (midstep_error(0.4), midstep_error(0.2));
    // Local error of a 7th-order interpolant is O(h^8); the global error carried from the
    // step's start is O(h^8) too.
    let p = (e1 / e2).log2();
    println!("mid-step error: h = 0.4: {e1:e}, h = 0.2: {e2:e}, order {p}");
    assert!(p > 6.5, "dense order {p}");
    assert!(e1 < 1e-7, "{e1}");
}

#[test]
fn dense_output_matches_end_points() {
    let s = Settings {
        dense_output: true,
        ..Settings::default()
    };
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 10.0, s).unwrap();
    let mut x = [0.0; 2];
    let mut worst = 0.0f64;
    loop {
        let r = ode.step().unwrap();
        ode.interpolate(ode.t(), &mut x);
        assert!((x[0] - ode.state()[0]).abs() < 1e-14);
        // Dense output on 20 points of every step vs the exact solution.
        for j in 0..=20 {
            let t = ode.t_prev() + (ode.t() - ode.t_prev()) * j as f64 / 20.0;
            ode.interpolate(t, &mut x);
            let ex = Harmonic::exact(t);
            worst = worst.max((x[0] - ex[0]).abs().max((x[1] - ex[1]).abs()));
        }
        if r == StopReason::Done {
            break;
        }
    }
    println!("dense vs exact at rtol 1e-8: {worst:e}");
    assert!(worst < 1e-7, "{worst}");
}

#[test]
fn adaptive_error_follows_tolerance() {
    for rtol in [1e-6, 1e-9, 1e-12] {
        let s = Settings::with_tol(rtol, rtol);
        let x = common::flow(Harmonic, 0.0, &[1.0, 0.0], 20.0 * PI, s);
        let err = (x[0] - 1.0).hypot(x[1]);
        println!("rtol {rtol:e}: error after 10 periods {err:e}");
        assert!(err < 100.0 * rtol, "rtol {rtol}: {err}");
    }
}

#[test]
fn section_crossings_of_cosine() {
    // x = cos t crosses 0.5 falling at π/3 + 2πk and rising at 5π/3 + 2πk.
    let s = Settings::with_tol(1e-12, 1e-12);
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 20.0 * PI, s)
        .unwrap()
        .with_sections(vec![Section::new(0, 0.5, Direction::Both)])
        .unwrap();
    let mut events = Vec::new();
    loop {
        match ode.step().unwrap() {
            StopReason::Event { t, section, rising } => {
                assert_eq!(section, 0);
                let xe = ode.event_state();
                assert!((xe[0] - 0.5).abs() < 1e-11, "{xe:?}");
                assert!((xe[1] + t.sin()).abs() < 1e-10);
                events.push((t, rising));
            }
            StopReason::Done => break,
            _ => {}
        }
    }
    assert_eq!(events.len(), 20);
    let mut worst = 0.0f64;
    for (i, &(t, rising)) in events.iter().enumerate() {
        let k = (i / 2) as f64;
        let (expect, expect_rising) = if i % 2 == 0 {
            (PI / 3.0 + 2.0 * PI * k, false)
        } else {
            (5.0 * PI / 3.0 + 2.0 * PI * k, true)
        };
        assert_eq!(rising, expect_rising, "event {i}");
        worst = worst.max((t - expect).abs());
    }
    println!("worst event time error over 10 periods: {worst:e}");
    assert!(worst < 1e-10, "{worst}");
}

#[test]
fn direction_filter_and_time_order() {
    // Two sections crossed in one (large) step must come out in time order.
    let s = Settings {
        h_init: 2.0,
        fixed_step: true,
        ..Settings::default()
    };
    let secs = vec![
        Section::new(0, 0.2, Direction::Falling),
        Section::new(0, 0.8, Direction::Falling),
        Section::new(0, 0.5, Direction::Rising),
    ];
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 2.0, s)
        .unwrap()
        .with_sections(secs)
        .unwrap();
    let mut got = Vec::new();
    step_to_end(&mut ode, |r| match r {
        StopReason::Event { t, section, rising } => got.push((t, section, rising)),
        r => panic!("{r:?}"),
    });
    assert_eq!(got.len(), 2, "{got:?}");
    assert_eq!((got[0].1, got[1].1), (1, 0));
    // One step of h = 2: the dense output is only ~1e-4 accurate there.
    println!("{got:?}");
    assert!((got[0].0 - 0.8f64.acos()).abs() < 1e-3);
    assert!((got[1].0 - 0.2f64.acos()).abs() < 1e-3);
    assert!(!got[0].2 && !got[1].2);
}

/// Harmonic from (1, 0) with no end, stopping on v = 0 crossed in `direction`.
fn harmonic_to_section(direction: Direction) -> Dop853<Harmonic> {
    let s = Settings::with_tol(1e-12, 1e-12);
    Dop853::new(Harmonic, 0.0, &[1.0, 0.0], f64::INFINITY, s)
        .unwrap()
        .with_sections(vec![Section::terminal(1, 0.0, direction)])
        .unwrap()
}

#[test]
fn terminal_section_stops_on_it() {
    // v = −sin t rises through 0 at t = π, 3π, ...; the state there is (−1, 0).
    let mut ode = harmonic_to_section(Direction::Rising);
    for k in 0..5 {
        let t = ode.step_to_event(0).unwrap().unwrap();
        let expect = PI * (2 * k + 1) as f64;
        assert!((t - expect).abs() < 1e-10, "{t} vs {expect}");
        assert_eq!(ode.t(), t);
        assert_eq!(ode.state(), ode.event_state());
        assert!(ode.state()[1].abs() < 1e-11, "{:?}", ode.state());
        assert!((ode.state()[0] + 1.0).abs() < 1e-10);
    }
}

#[test]
fn shooting_restart_from_section() {
    // Start on the section (v = 0), shoot to the next falling crossing: half a period.
    let mut ode = harmonic_to_section(Direction::Both);
    let mut x = [1.0, 0.0];
    for _ in 0..4 {
        ode.reset(0.0, &x).unwrap();
        let t = ode.step_to_event(0).unwrap().unwrap();
        assert!((t - PI).abs() < 1e-10, "{t}");
        x.copy_from_slice(ode.state());
        // The state left on the section must not fire again at the restart.
        x[0] = -x[0];
        x[1] = -x[1];
    }
}

#[test]
fn backward_integration() {
    let s = Settings::with_tol(1e-11, 1e-11);
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], -2.0 * PI, s)
        .unwrap()
        .with_sections(vec![Section::new(0, 0.5, Direction::Both)])
        .unwrap();
    let mut ts = Vec::new();
    step_to_end(&mut ode, |r| {
        if let StopReason::Event { t, rising, .. } = r {
            ts.push((t, rising));
        }
    });
    assert_eq!(ode.t(), -2.0 * PI);
    assert!((ode.state()[0] - 1.0).abs() < 1e-9);
    assert_eq!(ts.len(), 2);
    // Going back from 1, cos t falls through 0.5 at t = −π/3.
    assert!((ts[0].0 + PI / 3.0).abs() < 1e-10 && !ts[0].1);
    assert!((ts[1].0 + 5.0 * PI / 3.0).abs() < 1e-10 && ts[1].1);
}
