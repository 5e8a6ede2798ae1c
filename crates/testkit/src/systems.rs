//! Textbook systems whose solutions, periodic orbits and multipliers are known, each with its
//! answer beside it.

use huntmap_system::{Mode, Symmetric, VectorField};
use std::f64::consts::PI;

/// jv = J v for a dense n×n row-major J and an n×m row-major block v.
pub fn apply(j: &[f64], n: usize, v: &[f64], m: usize, jv: &mut [f64]) {
    for i in 0..n {
        for c in 0..m {
            let mut acc = 0.0;
            for l in 0..n {
                acc += j[i * n + l] * v[l * m + c];
            }
            jv[i * m + c] = acc;
        }
    }
}

/// Implements [`Linearize`](huntmap_system::Linearize) for a type from one of its inherent
/// methods, f coming from `rhs` first:
///
/// * `linearize_from_jac!(T, n)`: from a dense `jac(&self, x, mode) -> [f64; n * n]`
///   (row-major), applied to the block V by [`apply`];
/// * `linearize_from_jac!(T, jv)`: from `jv(&self, x, mode, v, m, jv)`, which writes J·V itself.
#[macro_export]
macro_rules! linearize_from_jac {
    ($t:ty, jv) => {
        $crate::linearize_from_jac!(@with $t, |this, x, mode, v, m, jv| this.jv(x, mode, v, m, jv));
    };
    ($t:ty, $n:expr) => {
        $crate::linearize_from_jac!(@with $t, |this, x, mode, v, m, jv| {
            $crate::apply(&this.jac(x, mode), $n, v, m, jv)
        });
    };
    (@with $t:ty, |$this:ident, $x:ident, $mode:ident, $v:ident, $m:ident, $jv:ident| $body:expr) => {
        impl $crate::__system::Linearize for $t {
            fn rhs_and_jv(
                &self,
                t: f64,
                $x: &[f64],
                $mode: $crate::__system::Mode,
                $v: &[f64],
                $m: usize,
                f: &mut [f64],
                $jv: &mut [f64],
            ) {
                $crate::__system::VectorField::rhs(self, t, $x, $mode, f);
                let $this = self;
                $body
            }
        }
    };
}

/// The switching functions of the dead band |x| ≤ e whose modes have bit 0 for x > e and bit 1
/// for x > −e: g0 = x − e, g1 = x + e.
pub fn band_edge(k: usize, x: f64, e: f64) -> f64 {
    if k == 0 {
        x - e
    } else {
        x + e
    }
}

/// x'' = −x as (x, v): every orbit has period 2π and monodromy I; from (1, 0): x = cos t,
/// v = −sin t.
#[derive(Debug, Clone, Copy)]
pub struct Harmonic;

impl Harmonic {
    /// The solution from (1, 0) at t.
    pub fn exact(t: f64) -> [f64; 2] {
        [t.cos(), -t.sin()]
    }
    fn jac(&self, _x: &[f64], _mode: Mode) -> [f64; 4] {
        [0.0, 1.0, -1.0, 0.0]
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
linearize_from_jac!(Harmonic, 2);

/// The fold (saddle-node) normal form x' = mu − x²: the equilibria x = ±√mu meet at the fold
/// mu = 0, x = 0; on the upper branch x = 0.5 at mu = 0.25.
#[derive(Debug, Clone, Copy)]
pub struct SaddleNode {
    pub mu: f64,
}

impl SaddleNode {
    fn jac(&self, x: &[f64], _mode: Mode) -> [f64; 1] {
        [-2.0 * x[0]]
    }
}

impl VectorField for SaddleNode {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        out[0] = self.mu - x[0] * x[0];
    }
}
linearize_from_jac!(SaddleNode, 1);

/// x' = (a − b²) x − y, y' = x + (a − b²) y: the equilibrium 0 has the eigenvalues a − b² ± i,
/// its Hopf curve in the (b, a) plane is the parabola a = b², with frequency 1.
#[derive(Debug, Clone, Copy)]
pub struct Focus {
    pub a: f64,
    pub b: f64,
}

impl Focus {
    fn jac(&self, _x: &[f64], _mode: Mode) -> [f64; 4] {
        let r = self.a - self.b * self.b;
        [r, -1.0, 1.0, r]
    }
}

impl VectorField for Focus {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
        let r = self.a - self.b * self.b;
        out[0] = r * x[0] - x[1];
        out[1] = x[0] + r * x[1];
    }
}
linearize_from_jac!(Focus, 2);

/// Van der Pol: x' = v, v' = μ(1 − x²)v − x. Odd: f(−x) = −f(x).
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

impl VanDerPol {
    fn jac(&self, x: &[f64], _mode: Mode) -> [f64; 4] {
        [
            0.0,
            1.0,
            -2.0 * self.mu * x[0] * x[1] - 1.0,
            self.mu * (1.0 - x[0] * x[0]),
        ]
    }
}
linearize_from_jac!(VanDerPol, 2);

impl Symmetric for VanDerPol {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(x) {
            *o = -v;
        }
    }
}

/// Van der Pol with the divergence integral q' = div f = mu (1 − x²) appended, for the
/// non-trivial multiplier exp(∮ div f dt) by quadrature along the orbit.
pub struct VanDerPolDivergence {
    pub mu: f64,
}

impl VectorField for VanDerPolDivergence {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, t: f64, x: &[f64], mode: Mode, f: &mut [f64]) {
        VanDerPol { mu: self.mu }.rhs(t, x, mode, f);
        f[2] = self.mu * (1.0 - x[0] * x[0]);
    }
}

/// Van der Pol mu = 1: period 6.663286859323130 (Strogatz; many sources, 16 digits).
pub const VDP1_PERIOD: f64 = 6.663_286_859_323_13;

/// Stuart–Landau (Hopf normal form), r' = r(mu − r²), θ' = ω, in Cartesian form. Limit cycle
/// r = √mu, period 2π/ω, multipliers {1, exp(−2 mu · 2π/ω)}.
#[derive(Clone, Debug)]
pub struct StuartLandau {
    pub mu: f64,
    pub omega: f64,
}

impl StuartLandau {
    fn jac(&self, x: &[f64], _mode: Mode) -> [f64; 4] {
        let r2 = x[0] * x[0] + x[1] * x[1];
        [
            self.mu - r2 - 2.0 * x[0] * x[0],
            -self.omega - 2.0 * x[0] * x[1],
            self.omega - 2.0 * x[0] * x[1],
            self.mu - r2 - 2.0 * x[1] * x[1],
        ]
    }
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }
    pub fn multiplier(&self) -> f64 {
        (-2.0 * self.mu * self.period()).exp()
    }
}

impl VectorField for StuartLandau {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], _mode: Mode, f: &mut [f64]) {
        let g = self.mu - x[0] * x[0] - x[1] * x[1];
        f[0] = g * x[0] - self.omega * x[1];
        f[1] = self.omega * x[0] + g * x[1];
    }
}
linearize_from_jac!(StuartLandau, 2);

/// Undamped dead-band oscillator x'' = −F(x), F = k(x − e) for x > e, 0 in the band,
/// k(x + e) for x < −e. Switching functions g0 = x − e (right contact), g1 = −x − e (left).
#[derive(Debug, Clone, Copy)]
pub struct DeadBand {
    pub k: f64,
    pub e: f64,
}

impl DeadBand {
    /// The spring force F(x) on the piece `mode` and its derivative.
    pub fn force(&self, x: f64, mode: Mode) -> (f64, f64) {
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

impl DeadBand {
    fn jac(&self, x: &[f64], mode: Mode) -> [f64; 4] {
        [0.0, 1.0, -self.force(x[0], mode).1, 0.0]
    }
}
linearize_from_jac!(DeadBand, 2);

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

/// A dead-band oscillator whose energy level is made attracting, with a slaved linear mode:
///
/// x' = v + a D x,  v' = −k dz(x) + a D v,  z' = −c z + x,
///
/// dz(x) = x − e (x > e), 0 (|x| ≤ e), x + e (x < −e), E = v²/2 + U(x) with U' = k dz,
/// D = E0 − E. Then E' = a D (k x dz + v²), so E = E0 is invariant and attracting, and on it
/// the motion is the undamped dead-band oscillator x'' = −k dz(x) with |v| = V = √(2 E0) in
/// the band: period T = 4e/V + 2π/√k. The field is continuous and piecewise smooth (its
/// Jacobian jumps on |x| = e, crossed four times a period). Multipliers: 1,
/// exp(−a ∮(k x dz + v²) dt) = exp(−a (8 e V + 2π V²/√k)) and exp(−c T).
#[derive(Clone, Debug)]
pub struct AttractingDeadBand {
    pub k: f64,
    pub e: f64,
    pub e0: f64,
    pub a: f64,
    pub c: f64,
}

impl Default for AttractingDeadBand {
    fn default() -> Self {
        Self::new()
    }
}

impl AttractingDeadBand {
    /// k = 4, e = 0.5, E0 = 0.5, a = 0.2, c = 0.5.
    pub fn new() -> Self {
        AttractingDeadBand {
            k: 4.0,
            e: 0.5,
            e0: 0.5,
            a: 0.2,
            c: 0.5,
        }
    }
    /// (dz, dz', U) on the piece `mode`.
    fn piece(&self, x: f64, mode: Mode) -> (f64, f64, f64) {
        let (k, e) = (self.k, self.e);
        if mode & 1 != 0 {
            (x - e, 1.0, 0.5 * k * (x - e) * (x - e))
        } else if mode & 2 == 0 {
            (x + e, 1.0, 0.5 * k * (x + e) * (x + e))
        } else {
            (0.0, 0.0, 0.0)
        }
    }
    fn jac(&self, x: &[f64], mode: Mode) -> [f64; 9] {
        let (a, k) = (self.a, self.k);
        let (d, s, u) = self.piece(x[0], mode);
        let dd = self.e0 - (0.5 * x[1] * x[1] + u);
        let (ex, ev) = (k * d, x[1]); // ∂E/∂x, ∂E/∂v
        [
            a * dd - a * x[0] * ex,
            1.0 - a * x[0] * ev,
            0.0,
            -k * s - a * x[1] * ex,
            a * dd - a * x[1] * ev,
            0.0,
            1.0,
            0.0,
            -self.c,
        ]
    }
    pub fn band_speed(&self) -> f64 {
        (2.0 * self.e0).sqrt()
    }
    pub fn period(&self) -> f64 {
        4.0 * self.e / self.band_speed() + 2.0 * PI / self.k.sqrt()
    }
    /// The non-trivial multipliers, largest first.
    pub fn multipliers(&self) -> [f64; 2] {
        let v = self.band_speed();
        let m1 = (-self.a * (8.0 * self.e * v + 2.0 * PI * v * v / self.k.sqrt())).exp();
        let m2 = (-self.c * self.period()).exp();
        if m1 > m2 {
            [m1, m2]
        } else {
            [m2, m1]
        }
    }
}

impl VectorField for AttractingDeadBand {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], mode: Mode, f: &mut [f64]) {
        let (d, _, u) = self.piece(x[0], mode);
        let dd = self.e0 - (0.5 * x[1] * x[1] + u);
        f[0] = x[1] + self.a * dd * x[0];
        f[1] = -self.k * d + self.a * dd * x[1];
        f[2] = -self.c * x[2] + x[0];
    }
    fn n_switch(&self) -> usize {
        2
    }
    fn switch_fn(&self, k: usize, x: &[f64]) -> f64 {
        band_edge(k, x[0], self.e)
    }
}
linearize_from_jac!(AttractingDeadBand, 3);

/// An odd system (S = −I) whose limit cycles are not symmetric: a Stuart–Landau cycle of
/// radius √mu round (w, 0) in (x, y), with w' = w − w³ bistable (w = ±1); S maps the cycle
/// round w = 1 onto the one round w = −1. Period 2π/ω, multipliers {1, exp(−2 mu T), exp(−2T)}.
#[derive(Clone, Debug)]
pub struct TwinCycles {
    pub mu: f64,
    pub omega: f64,
}

impl TwinCycles {
    fn jac(&self, x: &[f64], _mode: Mode) -> [f64; 9] {
        let (p, y) = (x[0] - x[2], x[1]);
        let r2 = p * p + y * y;
        let (a, b, c, d) = (
            self.mu - r2 - 2.0 * p * p,
            -self.omega - 2.0 * p * y,
            self.omega - 2.0 * p * y,
            self.mu - r2 - 2.0 * y * y,
        );
        [a, b, -a, c, d, -c, 0.0, 0.0, 1.0 - 3.0 * x[2] * x[2]]
    }
}

impl VectorField for TwinCycles {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], _mode: Mode, f: &mut [f64]) {
        let (p, y) = (x[0] - x[2], x[1]);
        let g = self.mu - p * p - y * y;
        f[0] = g * p - self.omega * y;
        f[1] = self.omega * p + g * y;
        f[2] = x[2] - x[2] * x[2] * x[2];
    }
}
linearize_from_jac!(TwinCycles, 3);

impl Symmetric for TwinCycles {
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(x) {
            *o = -v;
        }
    }
}

/// x' = 1, y' = 0: never comes back to x = 0.
#[derive(Clone, Debug)]
pub struct Drift;

impl Drift {
    fn jac(&self, _x: &[f64], _mode: Mode) -> [f64; 4] {
        [0.0; 4]
    }
}

impl VectorField for Drift {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, _x: &[f64], _mode: Mode, f: &mut [f64]) {
        f[0] = 1.0;
        f[1] = 0.0;
    }
}
linearize_from_jac!(Drift, 2);
