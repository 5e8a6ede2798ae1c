//! Test problems with known answers.
#![allow(dead_code)]

use huntmap_system::{Linearize, Mode, VectorField};
use std::f64::consts::PI;

/// x'' = −x as (x, v); from (1, 0): x = cos t, v = −sin t.
#[derive(Debug, Clone, Copy)]
pub struct Harmonic;

impl Harmonic {
    pub fn exact(t: f64) -> [f64; 2] {
        [t.cos(), -t.sin()]
    }
}

impl VectorField for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -x[0];
    }
}

/// Harmonic oscillator with a switching function that changes nothing: g = x − level.
/// Tests the switch location by itself (the crossing times are acos-known).
#[derive(Debug, Clone, Copy)]
pub struct HarmonicWithSurface {
    pub level: f64,
}

impl VectorField for HarmonicWithSurface {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -x[0];
    }
    fn n_switch(&self) -> usize {
        1
    }
    fn switch_fn(&self, _k: usize, x: &[f64]) -> f64 {
        x[0] - self.level
    }
}

/// y' = y cos t; from y(0) = 1: y = exp(sin t).
#[derive(Debug, Clone, Copy)]
pub struct CosGrowth;

impl VectorField for CosGrowth {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = x[0] * t.cos();
    }
}

/// Van der Pol: x' = v, v' = μ(1 − x²)v − x.
#[derive(Debug, Clone, Copy)]
pub struct VanDerPol {
    pub mu: f64,
}

impl VectorField for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
}

impl Linearize for VanDerPol {
    fn rhs_and_jv(
        &self,
        t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f_out: &mut [f64],
        jv_out: &mut [f64],
    ) {
        self.rhs(t, x, mode, f_out);
        let j10 = -2.0 * self.mu * x[0] * x[1] - 1.0;
        let j11 = self.mu * (1.0 - x[0] * x[0]);
        for j in 0..m {
            jv_out[j] = v[m + j];
            jv_out[m + j] = j10 * v[j] + j11 * v[m + j];
        }
    }
}

/// Undamped dead-band oscillator x'' = −F(x), F = k(x − e) for x > e, 0 in the band,
/// k(x + e) for x < −e. Switching functions g0 = x − e (right contact), g1 = −x − e (left).
#[derive(Debug, Clone, Copy)]
pub struct DeadBand {
    pub k: f64,
    pub e: f64,
}

impl DeadBand {
    fn force(&self, x: f64, mode: Mode) -> (f64, f64) {
        let mut f = 0.0;
        let mut df = 0.0;
        if mode & 1 != 0 {
            f += self.k * (x - self.e);
            df += self.k;
        }
        if mode & 2 != 0 {
            f += self.k * (x + self.e);
            df += self.k;
        }
        (f, df)
    }
}

impl VectorField for DeadBand {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], mode: Mode, out: &mut [f64]) {
        out[0] = x[1];
        out[1] = -self.force(x[0], mode).0;
    }
    fn n_switch(&self) -> usize {
        2
    }
    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        if k == 0 {
            x[0] - self.e
        } else {
            -x[0] - self.e
        }
    }
}

impl Linearize for DeadBand {
    fn rhs_and_jv(
        &self,
        _t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f_out: &mut [f64],
        jv_out: &mut [f64],
    ) {
        let (f, df) = self.force(x[0], mode);
        f_out[0] = x[1];
        f_out[1] = -f;
        for j in 0..m {
            jv_out[j] = v[m + j];
            jv_out[m + j] = -df * v[j];
        }
    }
}

/// The same dead-band oscillator without switching surfaces: the kink is evaluated on the fly
/// by the sign of the actual argument, so the integrator steps across it blindly.
#[derive(Debug, Clone, Copy)]
pub struct DeadBandBlind {
    pub k: f64,
    pub e: f64,
}

impl VectorField for DeadBandBlind {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _mode: Mode, out: &mut [f64]) {
        let f = if x[0] > self.e {
            self.k * (x[0] - self.e)
        } else if x[0] < -self.e {
            self.k * (x[0] + self.e)
        } else {
            0.0
        };
        out[0] = x[1];
        out[1] = -f;
    }
}

/// The closed-form motion of [`DeadBand`] from x = 0, v = v0 > 0 at t = 0: free flight to e,
/// a half oscillation of duration π/ω in contact, flight back across the band, and so on.
#[derive(Debug, Clone, Copy)]
pub struct DeadBandExact {
    pub k: f64,
    pub e: f64,
    pub v0: f64,
}

impl DeadBandExact {
    pub fn omega(&self) -> f64 {
        self.k.sqrt()
    }
    /// Period 4e/v0 + 2π/ω.
    pub fn period(&self) -> f64 {
        4.0 * self.e / self.v0 + 2.0 * PI / self.omega()
    }
    /// Switch times within the first period: (t, index, rising).
    pub fn switches_in_period(&self) -> [(f64, usize, bool); 4] {
        let (e, v0, w) = (self.e, self.v0, self.omega());
        let t1 = e / v0;
        let t2 = t1 + PI / w;
        let t3 = t2 + 2.0 * e / v0;
        let t4 = t3 + PI / w;
        [(t1, 0, true), (t2, 0, false), (t3, 1, true), (t4, 1, false)]
    }
    /// All switches in [0, t_end).
    pub fn switches(&self, t_end: f64) -> Vec<(f64, usize, bool)> {
        let mut out = Vec::new();
        let mut p = 0;
        loop {
            for (t, i, r) in self.switches_in_period() {
                let t = t + p as f64 * self.period();
                if t >= t_end {
                    return out;
                }
                out.push((t, i, r));
            }
            p += 1;
        }
    }
    pub fn state(&self, t: f64) -> [f64; 2] {
        let (e, v0, w) = (self.e, self.v0, self.omega());
        let s = self.switches_in_period();
        let tau = t.rem_euclid(self.period());
        if tau < s[0].0 {
            [v0 * tau, v0]
        } else if tau < s[1].0 {
            let u = tau - s[0].0;
            [e + v0 / w * (w * u).sin(), v0 * (w * u).cos()]
        } else if tau < s[2].0 {
            [e - v0 * (tau - s[1].0), -v0]
        } else if tau < s[3].0 {
            let u = tau - s[2].0;
            [-e - v0 / w * (w * u).sin(), -v0 * (w * u).cos()]
        } else {
            [-e + v0 * (tau - s[3].0), v0]
        }
    }
}

/// x' = x², from 1: x = 1/(1 − t), blows up at t = 1.
#[derive(Debug, Clone, Copy)]
pub struct Square;

impl VectorField for Square {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = x[0] * x[0];
    }
}

/// x' = −1/(2x), from 1: x = sqrt(1 − t): bounded, but its slope is infinite at t = 1.
#[derive(Debug, Clone, Copy)]
pub struct SqrtSink;

impl VectorField for SqrtSink {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = -0.5 / x[0];
    }
}

/// Integrates `field` from (t0, x0) to t1 with a plain stepper, returning the end state.
pub fn flow<F: VectorField>(
    field: F,
    t0: f64,
    x0: &[f64],
    t1: f64,
    settings: huntmap_ode::Settings,
) -> Vec<f64> {
    let mut ode = huntmap_ode::Dop853::new(field, t0, x0, t1, settings).unwrap();
    ode.run_to_end().unwrap();
    ode.state().to_vec()
}

/// A damped, forced chain of three unit masses (state q1..q3, p1..p3) whose first mass hits a
/// dead-band spring: q'' = −L q − c q' − F(q1) e1 + A cos(ωt) e1, L the path Laplacian
/// (tridiagonal 2, −1), F = kc(q1 − e) for q1 > e, kc(q1 + e) for q1 < −e, 0 in the band.
/// Switching functions g0 = q1 − e, g1 = −q1 − e (read only x[..6]). Linear plus dead band, 6
/// dimensions: the benchmark of the variational equations with switches.
#[derive(Debug, Clone, Copy)]
pub struct DeadBandChain {
    pub c: f64,
    pub kc: f64,
    pub e: f64,
    pub amp: f64,
    pub omega: f64,
}

impl DeadBandChain {
    pub fn bench() -> Self {
        DeadBandChain {
            c: 0.05,
            kc: 50.0,
            e: 0.5,
            amp: 1.5,
            omega: 1.2,
        }
    }

    /// Contact force and stiffness on q1.
    fn contact(&self, q1: f64, mode: Mode) -> (f64, f64) {
        let (mut f, mut df) = (0.0, 0.0);
        if mode & 1 != 0 {
            f += self.kc * (q1 - self.e);
            df += self.kc;
        }
        if mode & 2 != 0 {
            f += self.kc * (q1 + self.e);
            df += self.kc;
        }
        (f, df)
    }
}

impl VectorField for DeadBandChain {
    fn dim(&self) -> usize {
        6
    }
    fn rhs(&self, t: f64, x: &[f64], mode: Mode, out: &mut [f64]) {
        let (q, p) = x.split_at(3);
        let fc = self.contact(q[0], mode).0;
        out[..3].copy_from_slice(p);
        out[3] = -2.0 * q[0] + q[1] - self.c * p[0] - fc + self.amp * (self.omega * t).cos();
        out[4] = q[0] - 2.0 * q[1] + q[2] - self.c * p[1];
        out[5] = q[1] - 2.0 * q[2] - self.c * p[2];
    }
    fn n_switch(&self) -> usize {
        2
    }
    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        if k == 0 {
            x[0] - self.e
        } else {
            -x[0] - self.e
        }
    }
}

impl Linearize for DeadBandChain {
    fn rhs_and_jv(
        &self,
        t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f_out: &mut [f64],
        jv_out: &mut [f64],
    ) {
        self.rhs(t, x, mode, f_out);
        let dfc = self.contact(x[0], mode).1;
        let c = self.c;
        for j in 0..m {
            let vq = [v[j], v[m + j], v[2 * m + j]];
            let vp = [v[3 * m + j], v[4 * m + j], v[5 * m + j]];
            jv_out[j] = vp[0];
            jv_out[m + j] = vp[1];
            jv_out[2 * m + j] = vp[2];
            jv_out[3 * m + j] = -(2.0 + dfc) * vq[0] + vq[1] - c * vp[0];
            jv_out[4 * m + j] = vq[0] - 2.0 * vq[1] + vq[2] - c * vp[1];
            jv_out[5 * m + j] = vq[1] - 2.0 * vq[2] - c * vp[2];
        }
    }
}
