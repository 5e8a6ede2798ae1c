//! The bogie of the paper at the criterion parameters, v = 114 m/s: stable symmetric
//! period-1 hunting with flange contact, found by simulation and refined by shooting.

use huntmap_model::{state, Bogie, Params};
use huntmap_ode::{Direction, Dop853, Section, Settings, StopReason};
use huntmap_shooting::{
    floquet, PeriodicOrbit, PoincareSection, ShootingError, ShootingSettings, SingleShooting,
};
use huntmap_testkit::max_abs_diff;
use std::time::Instant;

fn bogie() -> Bogie {
    let mut p = Params::criterion();
    p.v = 114.0;
    Bogie::new(p)
}

/// The centred state with the leading wheelset 5 mm aside, and the tight tolerances the tests
/// simulate it with.
fn displaced() -> ([f64; state::DIM], Settings) {
    let x = state::hunting_start();
    let sim = Settings {
        rtol: 1e-11,
        atol: 1e-13,
        ..Settings::default()
    };
    (x, sim)
}

/// sigma_t of Eq.(15): y_t = 0 crossed with ydot_t > 0.
fn sigma_t() -> PoincareSection {
    PoincareSection::rising(state::Y_T, 0.0)
}

/// Runs `ode` on to its next sigma_t crossing, stopping there: the state.
fn on_to_sigma_t(ode: &mut Dop853<Bogie>) -> Vec<f64> {
    ode.set_t_end(f64::INFINITY).unwrap();
    ode.set_sections(vec![Section::terminal(state::Y_T, 0.0, Direction::Rising)])
        .unwrap();
    ode.step_to_event(0).unwrap().unwrap();
    ode.state().to_vec()
}

#[test]
fn bogie_period_one_hunting_at_114() {
    let clock = Instant::now();
    let (x, sim) = displaced();
    let mut ode = Dop853::new(bogie(), 0.0, &x, 40.0, sim).unwrap();
    ode.run_to_end().unwrap();
    let guess = on_to_sigma_t(&mut ode);
    let t_sim = clock.elapsed();

    let mut sh = SingleShooting::new(bogie(), sigma_t(), ShootingSettings::default()).unwrap();
    let mut o = sh.solve(&guess, 1).unwrap();
    let t_shoot = clock.elapsed() - t_sim;
    let tol = sh.settings().symmetry_tol;
    let symmetric = floquet::attach_half_period(sh.flow_mut(), &mut o, tol).unwrap();

    // The simulated attractor after a longer transient.
    ode.set_sections(Vec::new()).unwrap();
    ode.set_t_end(80.0).unwrap();
    ode.run_to_end().unwrap();
    let attractor = on_to_sigma_t(&mut ode);
    let dist = max_abs_diff(&attractor, &o.x0);
    let guess_dist = max_abs_diff(&guess, &o.x0);
    let impacts = o.x0[state::y_w(0)];
    println!(
        "bogie v = 114: T = {:.12} s, iterations {}, residual {:.1e}, trivial error {:.1e}, \
         |μ|max nontrivial {:.6}, symmetric {symmetric}, |guess − x0| {guess_dist:.1e}, \
         |attractor(80 s) − x0| {dist:.1e}; simulate {t_sim:?}, shoot {t_shoot:?}, all {:?}",
        o.period,
        o.iterations,
        o.residual,
        o.trivial_multiplier_error,
        o.max_nontrivial_modulus(),
        clock.elapsed()
    );
    println!("  x0 = {:?}, y_w1 = {impacts}", o.x0);
    println!("  μ = {:?}", o.multipliers);
    if let Some(h) = &o.half_period {
        println!(
            "  H: symmetry error {:.1e}, μ_H = {:?}",
            h.symmetry_error, h.multipliers
        );
    }
    // Flange contact: the switching surfaces |y_wi| = eta are crossed along the orbit.
    let mut sim1 = Dop853::new(bogie(), 0.0, &o.x0, o.period, sim).unwrap();
    let mut switches = [0usize; 6];
    loop {
        match sim1.step().unwrap() {
            StopReason::Switch { index, .. } => switches[index] += 1,
            StopReason::Done => break,
            _ => {}
        }
    }
    println!("  switch crossings per period (g_0..g_5): {switches:?}");
    assert!(switches.iter().sum::<usize>() >= 4);
    assert!((o.period - 0.470).abs() < 0.005, "T = {}", o.period);
    assert!(o.trivial_multiplier_error < 1e-8);
    assert!(o.is_stable());
    assert!(dist < 1e-8, "attractor differs by {dist:e}");
    assert!(symmetric);
    let h = o.half_period.as_ref().unwrap();
    let squares: Vec<_> = h.multipliers.iter().map(|z| z.square()).collect();
    assert!(floquet::match_error(&squares, &o.multipliers) < 1e-8);
}

/// Newton from rough guesses (the state at the first sigma_t crossings of the transient),
/// and DP^1 against central differences of the return map, through flange contact.
#[test]
fn bogie_newton_from_the_transient_and_finite_differences() {
    let (x, sim) = displaced();
    let mut ode = Dop853::new(bogie(), 0.0, &x, f64::INFINITY, sim)
        .unwrap()
        .with_sections(vec![Section::terminal(state::Y_T, 0.0, Direction::Rising)])
        .unwrap();
    let mut sh = SingleShooting::new(bogie(), sigma_t(), ShootingSettings::default()).unwrap();
    let mut reference: Option<PeriodicOrbit> = None;
    let mut hunting = 0;
    for k in 0..6 {
        let t = ode.step_to_event(0).unwrap().unwrap();
        let guess = ode.state().to_vec();
        let r = sh.solve(&guess, 1);
        println!(
            "  guess {k} (t = {t:.3}): {:?}",
            r.as_ref().map(|o| (o.iterations, o.residual, o.period))
        );
        match r {
            Ok(o) => {
                assert!(
                    o.is_stable() && (o.period - 0.4703).abs() < 1e-3,
                    "guess {k}"
                );
                let first = reference.get_or_insert_with(|| o.clone());
                let d = max_abs_diff(&o.x0, &first.x0);
                assert!(d < 1e-9, "guess {k}: another orbit, {d:e} away");
                hunting += 1;
            }
            // The first crossing is still close to the centred equilibrium (an unstable
            // focus at this speed); Newton may land on it.
            Err(ShootingError::Degenerate { .. }) => assert!(k < 2),
            Err(e) => panic!("guess {k}: {e}"),
        }
    }
    assert!(hunting >= 4);
    let o = reference.unwrap();
    let map = sh.return_map_mut();
    let r = map.eval(&o.x0, 1).unwrap();
    let n = state::DIM;
    let scale = r.jacobian.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut worst: f64 = 0.0;
    // The columns of the wheelsets' lateral motion (through the flange contact) and the
    // frame's; the other columns cost the same and pass the same way.
    let columns = [
        state::vy_w(0),
        state::vy_w(1),
        state::vy_w(2),
        state::VY_T,
        state::y_w(0),
        state::y_w(1),
        state::y_w(2),
        state::PSI_T,
        state::PHI_T,
    ];
    for j in columns {
        let h = 1e-6 * (o.x0[j].abs() + 1e-3);
        let (mut xp, mut xm) = (o.x0.clone(), o.x0.clone());
        xp[j] += h;
        xm[j] -= h;
        let (pp, pm) = (map.eval(&xp, 1).unwrap(), map.eval(&xm, 1).unwrap());
        for i in 0..n {
            let fd = (pp.point.x[i] - pm.point.x[i]) / (2.0 * h);
            worst = worst.max((fd - r.jacobian[i * n + j]).abs());
        }
    }
    println!("  |DP − central differences| = {worst:.1e} (max |DP| = {scale:.2e})");
    assert!(worst < 1e-5 * scale);
}
