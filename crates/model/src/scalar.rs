//! Scalars the equations of motion are written over: `f64` for the right-hand side and
//! forward-mode dual numbers [`Dual<N>`] for the exact Jacobian (J·V for N tangent directions).
//!
//! Branches in the equations (flange piece, creep saturation law) are taken on the real part,
//! so the derivative is the exact derivative of the smooth piece that is active.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// What the equations of motion need of a number.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (zero derivative).
    fn cst(v: f64) -> Self;
    /// The real part.
    fn re(self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    /// (sin, cos) together.
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// (sin, cos) of an angle `sum` = a + b, given also (sin, cos) of a and of b: by angle
    /// addition (default: four products, no sine), or directly from `sum` where that is
    /// cheaper (dual numbers: one `sin_cos` and the chain rule against four dual products).
    #[inline(always)]
    fn sin_cos_of_sum(sum: Self, (sa, ca): (Self, Self), (sb, cb): (Self, Self)) -> (Self, Self) {
        let _ = sum;
        (sa * cb + ca * sb, ca * cb - sa * sb)
    }
    /// Square root; at exactly zero the derivative is taken as zero (a subgradient), which is
    /// exact wherever the root is multiplied by a quantity that vanishes there.
    fn sqrt(self) -> Self;
    fn recip(self) -> Self {
        Self::cst(1.0) / self
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sin_cos_f64(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

/// Largest |x| for which [`sin_cos_f64`] uses its Taylor polynomials.
pub const SMALL_ANGLE: f64 = 0.5;

/// Largest |x| for which [`sin_cos_f64`] uses the shorter polynomials (yaw, roll and
/// contact-angle increments of the model are below this but in derailment).
pub const TINY_ANGLE: f64 = 1.0 / 64.0;

/// sin and cos of x: inline Taylor polynomials to x^13 / x^14 for |x| <= [`SMALL_ANGLE`]
/// (truncation below 1e-16 relative there, so within an ulp or two of libm; the contact and yaw
/// angles of the model are a few hundredths of a radian), libm's `sin_cos` beyond.
#[inline(always)]
pub fn sin_cos_f64(x: f64) -> (f64, f64) {
    if x.abs() > SMALL_ANGLE {
        return x.sin_cos();
    }
    let z = x * x;
    if x.abs() <= TINY_ANGLE {
        // Truncated after x^7 / x^6: the next terms, z^4/9! and z^4/8! relative, are below
        // 1e-19 for |x| <= 1/64.
        let s = 1.0 - z * (1.0 / 6.0) * (1.0 - z * (1.0 / 20.0) * (1.0 - z * (1.0 / 42.0)));
        let c = 1.0 - z * 0.5 * (1.0 - z * (1.0 / 12.0) * (1.0 - z * (1.0 / 30.0)));
        return (x * s, c);
    }
    // sin x = x (1 - z/3! (1 - z/(4*5) (1 - z/(6*7) (...)))), likewise cos; the reciprocals
    // are constants folded at compile time.
    let s = 1.0
        - z * (1.0 / 6.0)
            * (1.0
                - z * (1.0 / 20.0)
                    * (1.0
                        - z * (1.0 / 42.0)
                            * (1.0
                                - z * (1.0 / 72.0)
                                    * (1.0 - z * (1.0 / 110.0) * (1.0 - z * (1.0 / 156.0))))));
    let c = 1.0
        - z * 0.5
            * (1.0
                - z * (1.0 / 12.0)
                    * (1.0
                        - z * (1.0 / 30.0)
                            * (1.0
                                - z * (1.0 / 56.0)
                                    * (1.0
                                        - z * (1.0 / 90.0)
                                            * (1.0
                                                - z * (1.0 / 132.0)
                                                    * (1.0 - z * (1.0 / 182.0)))))));
    (x * s, c)
}

/// A forward-mode dual number a + Σ b_k ε_k with N independent infinitesimals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    pub re: f64,
    pub du: [f64; N],
}

impl<const N: usize> Dual<N> {
    #[inline(always)]
    pub fn new(re: f64, du: [f64; N]) -> Self {
        Dual { re, du }
    }
    #[inline(always)]
    fn chain(self, f: f64, df: f64) -> Self {
        let mut du = self.du;
        for d in du.iter_mut() {
            *d *= df;
        }
        Dual { re: f, du }
    }
}

/// Dual ± Dual and Dual ± f64: componentwise on the value and the infinitesimals.
macro_rules! additive {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for Dual<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut du = self.du;
                #[allow(clippy::needless_range_loop)] // indexed: as fast as the old `+=` loops
                for k in 0..N {
                    du[k] = du[k] $op o.du[k];
                }
                Dual {
                    re: self.re $op o.re,
                    du,
                }
            }
        }
        impl<const N: usize> $tr<f64> for Dual<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: f64) -> Self {
                Dual {
                    re: self.re $op o,
                    du: self.du,
                }
            }
        }
    };
}
additive!(Add, add, +);
additive!(Sub, sub, -);

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut du = [0.0; N];
        for k in 0..N {
            du[k] = self.du[k] * o.re + self.re * o.du[k];
        }
        Dual {
            re: self.re * o.re,
            du,
        }
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let q = self.re * inv;
        let mut du = [0.0; N];
        for k in 0..N {
            du[k] = (self.du[k] - q * o.du[k]) * inv;
        }
        Dual { re: q, du }
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut du = self.du;
        for d in du.iter_mut() {
            *d = -*d;
        }
        Dual { re: -self.re, du }
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        let mut du = self.du;
        for d in du.iter_mut() {
            *d *= o;
        }
        Dual {
            re: self.re * o,
            du,
        }
    }
}
impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        self * (1.0 / o)
    }
}

impl<const N: usize> Scalar for Dual<N> {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Dual {
            re: v,
            du: [0.0; N],
        }
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn sin(self) -> Self {
        self.chain(self.re.sin(), self.re.cos())
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.chain(self.re.cos(), -self.re.sin())
    }
    #[inline(always)]
    fn tan(self) -> Self {
        let t = self.re.tan();
        self.chain(t, 1.0 + t * t)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = sin_cos_f64(self.re);
        (self.chain(s, c), self.chain(c, -s))
    }
    /// Four dual products cost about 4N multiplications against one `sin_cos` and 2N for the
    /// chain rule: angle addition for few infinitesimals, `sin_cos` for many (the crossover
    /// measured with `model/benches/rhs.rs`: N = 1 faster by addition, N = 18 by `sin_cos`).
    #[inline(always)]
    fn sin_cos_of_sum(sum: Self, (sa, ca): (Self, Self), (sb, cb): (Self, Self)) -> (Self, Self) {
        if N <= 4 {
            (sa * cb + ca * sb, ca * cb - sa * sb)
        } else {
            sum.sin_cos()
        }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        if s == 0.0 {
            Dual::cst(0.0)
        } else {
            self.chain(s, 0.5 / s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_angle_sin_cos_is_libm_to_two_ulps() {
        let mut worst: f64 = 0.0;
        for i in -3000..=3000 {
            let x = i as f64 * (0.6 / 3000.0) + 1e-7;
            let (s, c) = sin_cos_f64(x);
            worst = worst
                .max((s - x.sin()).abs() / x.sin().abs())
                .max((c - x.cos()).abs() / x.cos());
        }
        assert!(worst < 2.5 * f64::EPSILON, "relative error {worst:e}");
        // The short polynomials, up to TINY_ANGLE and just past it.
        let mut worst: f64 = 0.0;
        for i in 1..=4000 {
            let x = i as f64 * (1.1 * TINY_ANGLE / 4000.0);
            let (s, c) = sin_cos_f64(x);
            worst = worst
                .max((s - x.sin()).abs() / x.sin())
                .max((c - x.cos()).abs() / x.cos());
        }
        assert!(
            worst < 2.5 * f64::EPSILON,
            "tiny angles: relative error {worst:e}"
        );
        // The dual version carries the derivatives (cos, -sin).
        let (s, c) = Dual::<1>::new(0.3, [2.0]).sin_cos();
        assert!((s.du[0] - 2.0 * 0.3f64.cos()).abs() < 1e-15);
        assert!((c.du[0] + 2.0 * 0.3f64.sin()).abs() < 1e-15);
    }

    /// Both ways of `sin_cos_of_sum` (angle addition for few infinitesimals, `sin_cos` for
    /// many) give the same values and derivatives.
    #[test]
    fn sin_cos_of_sum_agrees_for_few_and_many_infinitesimals() {
        fn check<const N: usize>() {
            let mut da = [0.0; N];
            let mut db = [0.0; N];
            for k in 0..N {
                da[k] = 0.3 + k as f64;
                db[k] = -1.1 + 0.5 * k as f64;
            }
            let (a, b) = (Dual::<N>::new(0.04, da), Dual::<N>::new(-0.013, db));
            let (s, c) = Dual::sin_cos_of_sum(a + b, a.sin_cos(), b.sin_cos());
            let (se, ce) = (a + b).sin_cos();
            assert!(
                (s.re - se.re).abs() < 4.0 * f64::EPSILON
                    && (c.re - ce.re).abs() < 4.0 * f64::EPSILON,
                "N = {N}: {} vs {}, {} vs {}",
                s.re,
                se.re,
                c.re,
                ce.re
            );
            for k in 0..N {
                assert!((s.du[k] - se.du[k]).abs() < 1e-14, "N = {N}, k = {k}");
                assert!((c.du[k] - ce.du[k]).abs() < 1e-14, "N = {N}, k = {k}");
            }
        }
        check::<1>();
        check::<18>();
    }

    #[test]
    fn dual_derivatives_match_closed_form() {
        // f(x) = sin(x) * sqrt(x) / (1 + tan(x)^2) + cos(2x); f'(x) by hand.
        let x0 = 0.7;
        let x = Dual::<1>::new(x0, [1.0]);
        let f = x.sin() * x.sqrt() / (x.tan() * x.tan() + 1.0) + (x * 2.0).cos();
        let df = {
            let (s, c, r) = (x0.sin(), x0.cos(), x0.sqrt());
            // sin x sqrt x cos^2 x + cos 2x
            let g = s * r * c * c;
            let dg = c * r * c * c + s * 0.5 / r * c * c + s * r * 2.0 * c * (-s);
            let _ = g;
            dg - 2.0 * (2.0 * x0).sin()
        };
        assert!((f.du[0] - df).abs() < 1e-14, "{} vs {}", f.du[0], df);
    }
}
