//! Switching surfaces: the stepper lands on each crossing, flips the mode and keeps its
//! order; the dead-band oscillator is checked against its closed form over many contacts.

mod common;

use common::{step_to_end, DeadBand, DeadBandBlind, DeadBandExact, HarmonicWithSurface};
use huntmap_ode::{Dop853, Settings, StopReason};

const K: f64 = 4.0;
const E: f64 = 0.5;
const V0: f64 = 1.0;

fn exact() -> DeadBandExact {
    DeadBandExact { k: K, e: E, v0: V0 }
}

#[test]
fn dead_band_matches_closed_form_over_many_contacts() {
    let ex = exact();
    let periods = 25.0;
    // End inside the free flight, away from a switch.
    let t_end = periods * ex.period() + 0.3;
    let s = Settings::with_tol(1e-11, 1e-12);
    let mut ode = Dop853::new(DeadBand { k: K, e: E }, 0.0, &[0.0, V0], t_end, s).unwrap();
    let expected = ex.switches(t_end);
    let mut got = Vec::new();
    let mut worst_state = 0.0f64;
    loop {
        match ode.step().unwrap() {
            StopReason::Switch { t, index, rising } => {
                got.push((t, index, rising));
                // On the surface, and the mode says the new side.
                let x = ode.state();
                let g = if index == 0 { x[0] - E } else { -x[0] - E };
                assert!(g.abs() < 1e-11, "g = {g} at switch {}", got.len());
                assert_eq!(ode.mode() & (1 << index) != 0, rising);
                let xe = ex.state(t);
                worst_state = worst_state.max((x[1] - xe[1]).abs());
            }
            StopReason::Done => break,
            StopReason::Step => {}
            r => panic!("{r:?}"),
        }
    }
    let entries = got.iter().filter(|s| s.2).count();
    assert!(entries >= 50, "{entries} contact entries");
    assert_eq!(got.len(), expected.len());
    let mut worst_t = 0.0f64;
    for (g, e) in got.iter().zip(&expected) {
        assert_eq!((g.1, g.2), (e.1, e.2));
        worst_t = worst_t.max((g.0 - e.0).abs());
    }
    let x = ode.state();
    let xe = ex.state(t_end);
    let err = (x[0] - xe[0]).abs().max((x[1] - xe[1]).abs());
    println!(
        "{} switches ({entries} entries): worst switch-time error {worst_t:e}, worst velocity \
         error at switches {worst_state:e}, final state error {err:e}, stats {:?}",
        got.len(),
        ode.stats()
    );
    assert!(worst_t < 1e-9, "switch times off by {worst_t}");
    assert!(err < 1e-8, "final state off by {err}");
    // One redo of the crossing step per switch: its start is located on the dense output,
    // and a residual too large for event_tol is closed by an Euler step, not another redo.
    assert!(ode.stats().redos <= got.len() as u64, "{:?}", ode.stats());
}

/// Final-state error and evaluations of the dead band integrated with the given settings,
/// with switching surfaces (`switched`) or blindly across the kink.
fn dead_band_error(switched: bool, s: Settings, t_end: f64) -> (f64, u64) {
    let ex = exact();
    let x0 = [0.0, V0];
    let (x, evals) = if switched {
        let mut ode = Dop853::new(DeadBand { k: K, e: E }, 0.0, &x0, t_end, s).unwrap();
        ode.run_to_end().unwrap();
        (ode.state().to_vec(), ode.stats().rhs_evals)
    } else {
        let mut ode = Dop853::new(DeadBandBlind { k: K, e: E }, 0.0, &x0, t_end, s).unwrap();
        ode.run_to_end().unwrap();
        (ode.state().to_vec(), ode.stats().rhs_evals)
    };
    let xe = ex.state(t_end);
    ((x[0] - xe[0]).abs().max((x[1] - xe[1]).abs()), evals)
}

#[test]
fn switching_beats_stepping_blindly_across_the_kink() {
    let t_end = 25.0 * exact().period() + 0.3;
    // Same tolerance: stepping blindly over the kink (the third derivative jumps) costs ~3x the
    // evaluations in rejected and shortened steps and still ends 10-100x less accurate (the
    // blind error depends on where the steps fall against the kinks: at rtol 1e-8 it went
    // from 1.7e-4 to 3.0e-5 when the error norm's rounding changed by an ulp).
    for rtol in [1e-8, 1e-10, 1e-12] {
        let s = Settings::with_tol(rtol, rtol);
        let (e_sw, n_sw) = dead_band_error(true, s, t_end);
        let (e_bl, n_bl) = dead_band_error(false, s, t_end);
        println!(
            "rtol {rtol:e}: switched error {e_sw:.2e} ({n_sw} evals), \
             blind error {e_bl:.2e} ({n_bl} evals)"
        );
        assert!(e_bl > 10.0 * e_sw, "blind {e_bl} vs switched {e_sw}");
        assert!(
            n_bl > 2 * n_sw,
            "blind {n_bl} vs switched {n_sw} evaluations"
        );
    }
    // Same fixed step: switching keeps the 8th order, stepping blindly drops to the kink's.
    let s = Settings::fixed(0.05);
    let (e_sw, _) = dead_band_error(true, s, t_end);
    let (e_bl, _) = dead_band_error(false, s, t_end);
    println!("fixed h = 0.05: switched error {e_sw:.2e}, blind error {e_bl:.2e}");
    assert!(e_sw < 1e-10, "{e_sw}");
    assert!(e_bl > 1e-4, "{e_bl}");
}

#[test]
fn grazing_excursion_within_one_step_is_caught() {
    // x = cos(t − 0.5) exceeds 0.9 on 0.5 ± acos(0.9) = [0.049, 0.951]: inside one fixed step
    // of size 1, invisible at both step ends; the interior dense points see it.
    let level = 0.9;
    let x0 = [(-0.5f64).cos(), (0.5f64).sin()];
    let s = Settings {
        h_init: 1.0,
        fixed_step: true,
        ..Settings::default()
    };
    let mut ode = Dop853::new(HarmonicWithSurface { level }, 0.0, &x0, 1.0, s).unwrap();
    let mut got = Vec::new();
    step_to_end(&mut ode, |r| {
        if let StopReason::Switch { t, index, rising } = r {
            got.push((t, index, rising));
        }
    });
    let a = level.acos();
    assert_eq!(got.len(), 2, "{got:?}");
    assert!(got[0].2 && !got[1].2);
    // A fixed step of ~1 is only ~1e-6 accurate; the crossings are pinned on the step's own
    // solution, so they are as good as the step.
    assert!((got[0].0 - (0.5 - a)).abs() < 1e-6, "{got:?}");
    assert!((got[1].0 - (0.5 + a)).abs() < 1e-6, "{got:?}");
    assert_eq!(ode.mode(), 0);
}

#[test]
fn switch_times_of_dummy_surface_are_exact() {
    // g = x − 0.3 on x = cos t: crossings at ±acos(0.3) + 2πk, the field unchanged.
    use std::f64::consts::PI;
    let level = 0.3;
    let s = Settings::with_tol(1e-12, 1e-13);
    let mut ode = Dop853::new(
        HarmonicWithSurface { level },
        0.0,
        &[1.0, 0.0],
        20.0 * PI,
        s,
    )
    .unwrap();
    let a = f64::acos(level);
    let mut i = 0;
    let mut worst = 0.0f64;
    loop {
        match ode.step().unwrap() {
            StopReason::Switch { t, rising, .. } => {
                let k = (i / 2) as f64;
                let expect = if i % 2 == 0 {
                    a + 2.0 * PI * k
                } else {
                    2.0 * PI * (k + 1.0) - a
                };
                assert_eq!(rising, i % 2 == 1);
                worst = worst.max((t - expect).abs());
                i += 1;
            }
            StopReason::Done => break,
            _ => {}
        }
    }
    println!("dummy surface: {i} switches, worst time error {worst:e}");
    assert_eq!(i, 20);
    assert!(worst < 1e-10);
}

#[test]
fn start_on_surface_takes_side_of_flow() {
    // x = e exactly, moving outward: contact mode from the start.
    let f = DeadBand { k: K, e: E };
    let ode = Dop853::new(f, 0.0, &[E, 1.0], 1.0, Settings::default()).unwrap();
    assert_eq!(ode.mode(), 1);
    let ode = Dop853::new(f, 0.0, &[E, -1.0], 1.0, Settings::default()).unwrap();
    assert_eq!(ode.mode(), 0);
    // Starting on the surface moving outward: the exit comes after π/ω.
    let mut ode = Dop853::new(f, 0.0, &[E, 1.0], 10.0, Settings::with_tol(1e-12, 1e-12)).unwrap();
    loop {
        if let StopReason::Switch { t, index, rising } = ode.step().unwrap() {
            assert_eq!((index, rising), (0, false));
            assert!((t - std::f64::consts::PI / 2.0).abs() < 1e-10, "{t}");
            break;
        }
    }
}

#[test]
fn shooting_the_dead_band_to_its_section() {
    // From (0, v0) on the section x = 0 (rising), the return comes after one period, across
    // four contacts, to the same state.
    use huntmap_ode::{Direction, Section};
    let ex = exact();
    let s = Settings::with_tol(1e-12, 1e-13);
    let mut ode = Dop853::new(DeadBand { k: K, e: E }, 0.0, &[0.0, V0], f64::INFINITY, s)
        .unwrap()
        .with_sections(vec![Section::terminal(0, 0.0, Direction::Rising)])
        .unwrap();
    for p in 1..=5 {
        let mut switches = 0;
        let t = loop {
            match ode.step().unwrap() {
                StopReason::Switch { .. } => switches += 1,
                StopReason::Event { t, section: 0, .. } => break t,
                r => assert_eq!(r, StopReason::Step),
            }
        };
        assert_eq!(switches, 4);
        assert!((t - p as f64 * ex.period()).abs() < 1e-10, "{t}");
        assert!(ode.state()[0].abs() < 1e-12 && (ode.state()[1] - V0).abs() < 1e-10);
        assert_eq!(ode.mode(), 0);
    }
}

#[test]
fn changed_parameters_refresh_the_derivative() {
    use common::VanDerPol;
    // Fixed steps, so that a stale f would not be healed by rejections: the run must equal a
    // fresh start at t = 1 with the new parameter, step for step.
    let s = Settings::fixed(0.1);
    let mut ode = Dop853::new(VanDerPol { mu: 1.0 }, 0.0, &[2.0, 0.0], 1.0, s).unwrap();
    ode.run_to_end().unwrap();
    let mid = ode.state().to_vec();
    ode.field_mut().mu = 2.0;
    ode.set_t_end(2.0).unwrap();
    ode.run_to_end().unwrap();
    let reference = common::flow(VanDerPol { mu: 2.0 }, 1.0, &mid, 2.0, s);
    assert!((ode.state()[0] - reference[0]).abs() < 1e-13);
    assert!((ode.state()[1] - reference[1]).abs() < 1e-13);
}

#[test]
fn crossing_exactly_at_a_step_end() {
    // Fixed steps of 0.5 on x = cos t with g = x − cos(0.5 j): the crossing falls on a step
    // end, where the sign of g at the end is rounding noise. One switch, not zero or two.
    use common::HarmonicWithSurface;
    for j in 1..6 {
        let tc = 0.5 * j as f64;
        let s = Settings::fixed(0.5);
        let field = HarmonicWithSurface { level: tc.cos() };
        let mut ode = Dop853::new(field, 0.0, &[1.0, 0.0], 3.0, s).unwrap();
        let mut got = Vec::new();
        step_to_end(&mut ode, |r| {
            if let StopReason::Switch { t, rising, .. } = r {
                got.push((t, rising));
            }
        });
        assert_eq!(got.len(), 1, "j = {j}: {got:?}");
        assert!(
            (got[0].0 - tc).abs() < 1e-8 && !got[0].1,
            "j = {j}: {got:?}"
        );
        assert!(ode.stats().redos <= 3, "{:?}", ode.stats());
        assert!((ode.state()[0] - 3.0f64.cos()).abs() < 1e-8);
    }
}

#[test]
fn tangential_grazing_does_not_break_the_run() {
    // x = cos t touches (or barely passes) g = x − level = 0 at t = 2πk: the surface is met
    // tangentially. Whatever the stepper decides about such a touch, the run must go on, the
    // switches must pair up, and the solution must stay accurate.
    use common::HarmonicWithSurface;
    use std::f64::consts::PI;
    for level in [1.0, 1.0 - 1e-12, 1.0 - 1e-8, 1.0 - 1e-4, 1.0 - 1e-2] {
        let s = Settings::with_tol(1e-10, 1e-12);
        // Start away from the touch, at t = 1 on x = cos t.
        let (t0, t_end) = (1.0f64, 20.0 * PI + 2.0);
        let x0 = [t0.cos(), -t0.sin()];
        let mut ode = Dop853::new(HarmonicWithSurface { level }, t0, &x0, t_end, s).unwrap();
        let mut n = 0;
        step_to_end(&mut ode, |r| {
            if let StopReason::Switch { .. } = r {
                n += 1;
            }
        });
        println!(
            "level 1 - {:e}: {n} switches, {:?}",
            1.0 - level,
            ode.stats()
        );
        assert_eq!(ode.mode(), 0, "level {level}");
        assert_eq!(n % 2, 0);
        assert!((ode.state()[0] - t_end.cos()).abs() < 1e-8);
        if level <= 1.0 - 1e-2 {
            // An excursion of width 0.28, wider than the sample spacing: 10 in-and-out pairs.
            assert_eq!(n, 20, "level {level}");
        }
        if (1.0 - 1e-8..=1.0 - 1e-4).contains(&level) {
            // Excursions of width 2.8e-2 and 2.8e-4 (depth 1e-4, 1e-8), narrower than the
            // sample spacing, found by the minimisation between the samples. (Shallower ones
            // lie within the integration error: touches, counted or not.)
            assert_eq!(n, 20, "level {level}");
        }
    }
}

/// x'' = 2a on g = x > 0 (mode bit 0 set), x'' = 2a + extra in contact (x < 0). From
/// x(0) = a tc² − depth, x'(0) = −2a tc: the parabola x = a(t − tc)² − depth, whose minimum
/// −depth at tc dips across g = 0 for |t − tc| < δ = sqrt(depth/a) when depth > 0 (and misses
/// it by −depth when depth < 0). In contact the acceleration is 2a + extra: the exit comes at
/// t1 + 4aδ/(2a + extra), t1 = tc − δ the entry.
#[derive(Debug, Clone, Copy)]
struct Parabola {
    a: f64,
    tc: f64,
    depth: f64,
    extra: f64,
}

impl Parabola {
    fn x0(&self) -> [f64; 2] {
        [
            self.a * self.tc * self.tc - self.depth,
            -2.0 * self.a * self.tc,
        ]
    }
    /// Entry and exit times, when the parabola crosses.
    fn switches(&self) -> Option<(f64, f64)> {
        (self.depth > 0.0).then(|| {
            let d = (self.depth / self.a).sqrt();
            let t1 = self.tc - d;
            (t1, t1 + 4.0 * self.a * d / (2.0 * self.a + self.extra))
        })
    }
    /// The state at a time after the excursion.
    fn state_after(&self, t: f64) -> [f64; 2] {
        match self.switches() {
            None => [
                self.a * (t - self.tc).powi(2) - self.depth,
                2.0 * self.a * (t - self.tc),
            ],
            Some((t1, t2)) => {
                let v2 = 2.0 * self.a * (self.tc - t1);
                let u = t - t2;
                [v2 * u + self.a * u * u, v2 + 2.0 * self.a * u]
            }
        }
    }
}

impl huntmap_system::VectorField for Parabola {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], mode: huntmap_system::Mode, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = if mode & 1 != 0 {
            2.0 * self.a
        } else {
            2.0 * self.a + self.extra
        };
    }
    fn n_switch(&self) -> usize {
        1
    }
    fn switch_fn(&self, _k: usize, x: &[f64]) -> f64 {
        x[0]
    }
}

/// The switches (t, rising) of a run of `p` from 0 to t_end, and the final state.
fn run_parabola(p: Parabola, t_end: f64, s: Settings) -> (Vec<(f64, bool)>, Vec<f64>) {
    let mut ode = Dop853::new(p, 0.0, &p.x0(), t_end, s).unwrap();
    assert_eq!(ode.mode(), 1);
    let mut got = Vec::new();
    step_to_end(&mut ode, |r| {
        if let StopReason::Switch { t, rising, .. } = r {
            got.push((t, rising));
        }
    });
    (got, ode.state().to_vec())
}

#[test]
fn grazing_excursion_of_depth_1e9_within_one_step_is_caught() {
    // Depth 1e-9, a = 0.4: below g = 0 for 1e-4 (2.5e-5 with the stiffer contact piece),
    // within one fixed step of size 1, the dip's minimum anywhere in it: in the first and last
    // quarter (minimum of the samples at an end of the step), between the samples, and on a
    // sample.
    let s = Settings::fixed(1.0);
    let mut worst = 0.0f64;
    for extra in [0.0, 2.4] {
        for tc in [0.02, 0.1, 0.37, 0.5, 0.62, 0.9, 0.98] {
            let p = Parabola {
                a: 0.4,
                tc,
                depth: 1e-9,
                extra,
            };
            let (got, x) = run_parabola(p, 1.0, s);
            let (t1, t2) = p.switches().unwrap();
            assert_eq!(got.len(), 2, "tc = {tc}, extra = {extra}: {got:?}");
            assert!(!got[0].1 && got[1].1, "{got:?}");
            let err = (got[0].0 - t1).abs().max((got[1].0 - t2).abs());
            assert!(
                err < 1e-10,
                "tc = {tc}, extra = {extra}: {got:?} vs {t1}, {t2}"
            );
            // The time in contact is pinned to event_tol (1e-12): the velocity after it to
            // about extra · 1e-12.
            let xe = p.state_after(1.0);
            assert!(
                (x[0] - xe[0]).abs() < 1e-10 && (x[1] - xe[1]).abs() < 1e-10,
                "{x:?} vs {xe:?}"
            );
            worst = worst.max(err);
        }
    }
    println!("depth 1e-9 excursions: worst switch-time error {worst:e}");
    // Adaptive steps (the field is exact for DOP853: the steps grow to h_max).
    let p = Parabola {
        a: 0.4,
        tc: 1.3,
        depth: 1e-9,
        extra: 2.4,
    };
    let s = Settings {
        h_max: 1.0,
        ..Settings::default()
    };
    let (got, _) = run_parabola(p, 3.0, s);
    let (t1, t2) = p.switches().unwrap();
    assert_eq!(got.len(), 2, "{got:?}");
    assert!((got[0].0 - t1).abs() < 1e-10 && (got[1].0 - t2).abs() < 1e-10);
}

#[test]
fn grazing_near_miss_is_not_a_switch() {
    // The same parabolas, with the minimum at +1e-9: never across, never reported.
    for s in [
        Settings::fixed(1.0),
        Settings {
            h_max: 1.0,
            ..Settings::default()
        },
    ] {
        for tc in [0.02, 0.1, 0.37, 0.5, 0.62, 0.9, 0.98, 1.3] {
            let p = Parabola {
                a: 0.4,
                tc,
                depth: -1e-9,
                extra: 2.4,
            };
            let (got, x) = run_parabola(p, 2.0, s);
            assert!(got.is_empty(), "tc = {tc}: {got:?}");
            let xe = p.state_after(2.0);
            assert!((x[0] - xe[0]).abs() < 1e-12 && (x[1] - xe[1]).abs() < 1e-12);
        }
    }
}

#[test]
fn switch_dim_limits_what_switching_functions_see() {
    // The variational dead band with switch_dim = 2: the switching functions get x[..2] only
    // (checked by the wrapper), and the run matches the one with switch_dim = 0.
    use common::DeadBand;
    use huntmap_ode::Tangent;
    use huntmap_system::{Mode, VectorField};
    #[derive(Clone)]
    struct Checked(Tangent<DeadBand>, usize);
    impl VectorField for Checked {
        fn dim(&self) -> usize {
            self.0.dim()
        }
        fn rhs(&self, t: f64, x: &[f64], mode: Mode, out: &mut [f64]) {
            self.0.rhs(t, x, mode, out)
        }
        fn n_switch(&self) -> usize {
            2
        }
        fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
            assert_eq!(x.len(), self.1);
            self.0.switch_fn(k, x)
        }
    }
    let tan = Tangent::full(DeadBand { k: K, e: E });
    let z0 = tan.initial_state(&[0.0, V0]).unwrap();
    let t_end = 10.0 * exact().period() + 0.3;
    let mut runs = Vec::new();
    for (switch_dim, seen) in [(0, 6), (2, 2)] {
        let s = Settings {
            switch_dim,
            blowup_dim: 2,
            ..Settings::with_tol(1e-11, 1e-12)
        };
        let f = Checked(tan.clone(), seen);
        let mut ode = Dop853::new(f, 0.0, &z0, t_end, s).unwrap();
        let mut ts = Vec::new();
        step_to_end(&mut ode, |r| {
            if let StopReason::Switch { t, .. } = r {
                ts.push(t);
            }
        });
        runs.push((ts, ode.state().to_vec()));
    }
    let (a, b) = (&runs[0], &runs[1]);
    assert_eq!(a.0.len(), b.0.len());
    assert!(a.0.len() >= 40);
    for (ta, tb) in a.0.iter().zip(&b.0) {
        assert!((ta - tb).abs() < 1e-12, "{ta} vs {tb}");
    }
    for (xa, xb) in a.1.iter().zip(&b.1) {
        assert!((xa - xb).abs() < 1e-9 * (1.0 + xa.abs()), "{xa} vs {xb}");
    }
}
