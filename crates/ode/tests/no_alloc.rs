//! `step()` must not allocate: counted with a global allocator that tallies the allocations
//! made by the current thread.

mod common;

use common::{step_to_end, DeadBand, HarmonicWithSurface, VanDerPol};
use huntmap_ode::{Direction, Dop853, Section, Settings, StopReason, Tangent};

#[global_allocator]
static GLOBAL: huntmap_testkit::Counting = huntmap_testkit::Counting;

/// Allocations made by this thread so far.
fn allocs() -> u64 {
    huntmap_testkit::allocations()
}

#[test]
fn stepping_does_not_allocate() {
    // The counter is live.
    let b = allocs();
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(allocs() > b);
    drop(v);

    // Switches, non-terminal and terminal sections, variational equations, resets.
    let tan = Tangent::full(DeadBand { k: 4.0, e: 0.5 });
    let z0 = tan.initial_state(&[0.0, 1.0]).unwrap();
    let sections = vec![
        Section::new(0, 0.0, Direction::Both),
        Section::new(0, 0.7, Direction::Rising),
        Section::terminal(1, 0.0, Direction::Falling),
    ];
    let mut ode = Dop853::new(tan, 0.0, &z0, 200.0, Settings::with_tol(1e-10, 1e-12))
        .unwrap()
        .with_sections(sections)
        .unwrap();
    let mut buf = vec![0.0; z0.len()];
    let before = allocs();
    let (mut switches, mut events) = (0, 0);
    loop {
        match ode.step().unwrap() {
            StopReason::Switch { .. } => switches += 1,
            StopReason::Event { t, .. } => {
                events += 1;
                ode.interpolate(t, &mut buf);
            }
            StopReason::Done => break,
            StopReason::Step => {}
        }
        if events == 20 {
            ode.reset(ode.t(), &z0).unwrap();
            events += 1;
        }
    }
    let during = allocs() - before;
    assert!(
        switches > 50 && events > 50,
        "{switches} switches, {events} events"
    );
    assert_eq!(during, 0, "step() allocated {during} times");

    // Grazing touches (found by minimising g between the samples), and the switch tests of
    // a tangent state reading x[..2] only.
    let mut graze = Dop853::new(
        HarmonicWithSurface { level: 1.0 - 1e-8 },
        1.0,
        &[1f64.cos(), -1f64.sin()],
        60.0,
        Settings::with_tol(1e-10, 1e-12),
    )
    .unwrap();
    let tan = Tangent::full(DeadBand { k: 4.0, e: 0.5 });
    let s = Settings {
        switch_dim: 2,
        ..Settings::with_tol(1e-10, 1e-12)
    };
    let mut sliced = Dop853::new(tan, 0.0, &z0, 100.0, s).unwrap();
    let before = allocs();
    let mut grazes = 0;
    step_to_end(&mut graze, |r| {
        if let StopReason::Switch { .. } = r {
            grazes += 1;
        }
    });
    sliced.run_to_end().unwrap();
    assert_eq!(allocs() - before, 0);
    assert!(grazes >= 16, "{grazes} grazing switches");

    let mut vdp = Dop853::new(
        VanDerPol { mu: 1.0 },
        0.0,
        &[2.0, 0.0],
        50.0,
        Settings::default(),
    )
    .unwrap();
    let before = allocs();
    vdp.run_to_end().unwrap();
    assert_eq!(allocs() - before, 0);
}
