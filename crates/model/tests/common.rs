//! Shared fixtures: a seeded generator and random bogie states.
#![allow(dead_code)]

use huntmap_model::state::*;

/// SplitMix64, the workspace's seeded test generator.
pub use huntmap_testkit::SplitMix64 as Rng;

/// Typical magnitude of each state component on a hunting attractor.
pub fn scales() -> [f64; DIM] {
    let mut s = [0.0; DIM];
    for i in 0..3 {
        s[vy_w(i)] = 0.3;
        s[vpsi_w(i)] = 0.3;
        s[y_w(i)] = 0.014; // beyond eta = 9.1 mm about a third of the time
        s[psi_w(i)] = 0.01;
    }
    s[VY_T] = 0.1;
    s[VPSI_T] = 0.05;
    s[VPHI_T] = 0.05;
    s[Y_T] = 0.01;
    s[PSI_T] = 0.004;
    s[PHI_T] = 0.004;
    s
}

pub fn random_state(rng: &mut Rng, amplitude: f64) -> [f64; DIM] {
    let s = scales();
    let mut x = [0.0; DIM];
    for i in 0..DIM {
        x[i] = amplitude * s[i] * rng.sym();
    }
    x
}
