//! Failures come back as `OdeError` values with their numbers, never as panics.

mod common;

use common::{Harmonic, SqrtSink, Square};
use huntmap_ode::{
    DimensionMismatch, Direction, Dop853, InvalidSetting, OdeError, Section, Settings, StopReason,
};

#[test]
fn invalid_settings_are_named() {
    let s = Settings {
        rtol: -1.0,
        ..Settings::default()
    };
    match Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 1.0, s) {
        Err(e @ OdeError::InvalidSetting(InvalidSetting { field: "rtol", .. })) => {
            assert_eq!(
                e.to_string(),
                "invalid setting rtol = -1: must be positive and finite"
            )
        }
        other => panic!("{:?}", other.err()),
    }
    let s = Settings {
        event_tol: 0.0,
        ..Settings::default()
    };
    assert!(matches!(
        Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 1.0, s),
        Err(OdeError::InvalidSetting(InvalidSetting {
            field: "event_tol",
            ..
        }))
    ));
    assert!(matches!(
        Dop853::new(Harmonic, 0.0, &[1.0, 0.0], f64::NAN, Settings::default()),
        Err(OdeError::InvalidSetting(InvalidSetting {
            field: "t_end",
            ..
        }))
    ));
    let ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 1.0, Settings::default()).unwrap();
    assert!(matches!(
        ode.with_sections(vec![Section::new(2, 0.0, Direction::Both)]),
        Err(OdeError::InvalidSetting(InvalidSetting {
            field: "section.index",
            value,
            ..
        })) if value == 2.0
    ));
}

#[test]
fn dimension_mismatch() {
    assert_eq!(
        Dop853::new(Harmonic, 0.0, &[1.0], 1.0, Settings::default()).err(),
        Some(OdeError::DimensionMismatch(DimensionMismatch {
            expected: 2,
            found: 1
        }))
    );
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 1.0, Settings::default()).unwrap();
    assert!(matches!(
        ode.reset(0.0, &[1.0, 2.0, 3.0]),
        Err(OdeError::DimensionMismatch(DimensionMismatch {
            expected: 2,
            found: 3
        }))
    ));
}

#[test]
fn blow_up_is_reported() {
    // x' = x², x(0) = 1: x = 1/(1 − t) passes 1e6 at t = 1 − 1e-6.
    let mut ode = Dop853::new(Square, 0.0, &[1.0], 2.0, Settings::default()).unwrap();
    let err = loop {
        match ode.step() {
            Ok(StopReason::Done) => panic!("integrated through a singularity"),
            Ok(_) => {}
            Err(e) => break e,
        }
    };
    match err {
        OdeError::BlowUp { t, index, value } => {
            assert_eq!(index, 0);
            assert!(value > 1e6);
            assert!(t < 1.0 && t > 0.999, "{t}");
            // The last good state is kept.
            assert!(ode.state()[0] <= 1e6 && ode.t() < t);
        }
        e => panic!("{e:?}"),
    }
    // Non-finite initial state.
    assert!(matches!(
        Dop853::new(Square, 0.0, &[f64::NAN], 1.0, Settings::default()),
        Err(OdeError::BlowUp { index: 0, .. })
    ));
}

#[test]
fn step_size_underflow_is_reported() {
    // x = sqrt(1 − t) stays bounded but its slope is infinite at t = 1.
    let s = Settings {
        h_min: 1e-10,
        ..Settings::default()
    };
    let mut ode = Dop853::new(SqrtSink, 0.0, &[1.0], 2.0, s).unwrap();
    match ode.run_to_end() {
        Err(OdeError::StepSizeUnderflow { t, h }) => {
            assert!((t - 1.0).abs() < 1e-6, "t = {t}");
            assert!(h.abs() < 1e-10);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn max_steps_is_reported() {
    let s = Settings {
        max_steps: 10,
        h_max: 0.01,
        ..Settings::default()
    };
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 1.0, s).unwrap();
    match ode.run_to_end() {
        Err(OdeError::MaxSteps { t, steps }) => {
            assert_eq!(steps, 10);
            assert!(t > 0.05 && t <= 0.1 + 1e-12, "{t}");
        }
        other => panic!("{other:?}"),
    }
    // The budget is renewed by set_t_end.
    ode.set_t_end(0.15).unwrap();
    ode.run_to_end().unwrap();
    assert_eq!(ode.t(), 0.15);
}

#[test]
fn done_is_sticky_and_t_end_exact() {
    let mut ode = Dop853::new(Harmonic, 0.0, &[1.0, 0.0], 1.3, Settings::default()).unwrap();
    ode.run_to_end().unwrap();
    assert_eq!(ode.t(), 1.3);
    assert_eq!(ode.step().unwrap(), StopReason::Done);
    ode.set_t_end(2.0).unwrap();
    assert_eq!(ode.step().unwrap(), StopReason::Step);
    ode.run_to_end().unwrap();
    assert_eq!(ode.t(), 2.0);
    assert!((ode.state()[0] - 2.0f64.cos()).abs() < 1e-8);
}
