//! Test problems with known answers: the textbook systems come from `huntmap-testkit`; the
//! ones only the integrator's tests need are here.
#![allow(dead_code)]

use huntmap_system::{Mode, VectorField};
#[allow(unused_imports)]
pub use huntmap_testkit::{DeadBand, DeadBandExact, Harmonic, VanDerPol};

/// Harmonic oscillator with a switching function that changes nothing: g = x − level.
/// Tests the switch location by itself (the crossing times are acos-known).
#[derive(Debug, Clone, Copy)]
pub struct HarmonicWithSurface {
    pub level: f64,
}

impl VectorField for HarmonicWithSurface {
    fn dim(&self) -> usize {
        Harmonic.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], m: Mode, out: &mut [f64]) {
        Harmonic.rhs(t, x, m, out);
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

    /// The dead-band spring on q1: its force and stiffness are the contact's, its switching
    /// functions the chain's.
    fn band(&self) -> DeadBand {
        DeadBand {
            k: self.kc,
            e: self.e,
        }
    }

    /// Contact force and stiffness on q1.
    fn contact(&self, q1: f64, mode: Mode) -> (f64, f64) {
        self.band().force(q1, mode)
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
        self.band().n_switch()
    }
    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        self.band().switch_fn(k, x)
    }
}

impl DeadBandChain {
    /// J·V on the piece `mode`, for `Linearize`.
    fn jv(&self, x: &[f64], mode: Mode, v: &[f64], m: usize, jv: &mut [f64]) {
        let dfc = self.contact(x[0], mode).1;
        let c = self.c;
        for j in 0..m {
            let vq = [v[j], v[m + j], v[2 * m + j]];
            let vp = [v[3 * m + j], v[4 * m + j], v[5 * m + j]];
            jv[j] = vp[0];
            jv[m + j] = vp[1];
            jv[2 * m + j] = vp[2];
            jv[3 * m + j] = -(2.0 + dfc) * vq[0] + vq[1] - c * vp[0];
            jv[4 * m + j] = vq[0] - 2.0 * vq[1] + vq[2] - c * vp[1];
            jv[5 * m + j] = vq[1] - 2.0 * vq[2] - c * vp[2];
        }
    }
}
huntmap_testkit::linearize_from_jac!(DeadBandChain, jv);

/// Steps `ode` until it is done, handing every stop before that (plain steps too) to
/// `on_stop`.
pub fn step_to_end<F: VectorField>(
    ode: &mut huntmap_ode::Dop853<F>,
    mut on_stop: impl FnMut(huntmap_ode::StopReason),
) {
    loop {
        match ode.step().unwrap() {
            huntmap_ode::StopReason::Done => break,
            r => on_stop(r),
        }
    }
}
