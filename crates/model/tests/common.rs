//! Shared fixtures: a seeded generator and random bogie states.
#![allow(dead_code)]

use huntmap_model::state::*;

/// SplitMix64: a small seeded generator so that every test is reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn sym(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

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
