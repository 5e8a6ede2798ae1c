//! A problem bordered by one scalar test function: the extended systems of two-parameter
//! curves. The inner problem F(u, p1; p2) = 0 (n equations in u, continued in p1, with a
//! second parameter p2 that can be set) and a test g(u, p1; p2) = 0 make a problem of
//! dimension n + 1 in the unknowns w = (u, p1), continued in p2. A grazing curve is one (g:
//! the orbit's extremum beyond a switching level), a fold, period-doubling or Neimark-Sacker
//! curve another (g: a minimally augmented test of F_u).
//!
//! F_u and F_p1 are the inner problem's own; F_p2 and g's gradient in (u, p1, p2) are central
//! differences ([`central_difference`]).

use crate::error::ContError;
use crate::problem::{central_difference, Linearization, Problem};

/// A scalar test function g(w) of an inner problem `P` at the p2 set on it, w = (u, p1) the
/// bordered problem's unknowns.
pub trait TestFunction<P: Problem> {
    /// g at w = (u, p1).
    fn g(&mut self, inner: &mut P, w: &[f64]) -> Result<f64, ContError>;

    /// g, with F(u, p1) written into `f`. By default the inner residual, then [`TestFunction::g`]; a
    /// test that computes F on its way (from the inner Jacobian) overrides it.
    fn g_with_f(&mut self, inner: &mut P, w: &[f64], f: &mut [f64]) -> Result<f64, ContError> {
        let m = w.len() - 1;
        inner.residual(&w[..m], w[m], f)?;
        self.g(inner, w)
    }
}

/// The problem [F(u, p1; p2); g(u, p1; p2)] = 0 in w = (u, p1), continued in p2, where
/// `set2(inner, p2)` sets the second parameter (e.g. the `p2` of a
/// [`huntmap_system::Plane`] lens, which keys the inner problem's cache).
pub struct Bordered<P, T, S2> {
    pub inner: P,
    pub test: T,
    set2: S2,
    /// Relative step of the central differences.
    pub h: f64,
    /// The inner problem's Jacobian, reused.
    lin: Linearization,
}

impl<P: Problem, T: TestFunction<P>, S2: FnMut(&mut P, f64)> Bordered<P, T, S2> {
    /// The bordered problem of `inner` and `test`, with relative difference step `h`.
    pub fn new(inner: P, test: T, set2: S2, h: f64) -> Self {
        let lin = Linearization::new(inner.dim());
        Bordered {
            inner,
            test,
            set2,
            h,
            lin,
        }
    }

    /// Sets p2 on the inner problem.
    pub fn at_p2(&mut self, p2: f64) {
        (self.set2)(&mut self.inner, p2)
    }

    /// The inner problem's Jacobian at w = (u, p1) and p2.
    pub fn inner_jacobian(&mut self, w: &[f64], p2: f64) -> Result<&Linearization, ContError> {
        let m = w.len() - 1;
        self.at_p2(p2);
        self.inner.jacobian(&w[..m], w[m], &mut self.lin)?;
        Ok(&self.lin)
    }
}

impl<P: Problem, T: TestFunction<P>, S2: FnMut(&mut P, f64)> Problem for Bordered<P, T, S2> {
    fn dim(&self) -> usize {
        self.inner.dim() + 1
    }

    fn residual(&mut self, w: &[f64], p2: f64, f: &mut [f64]) -> Result<(), ContError> {
        let m = w.len() - 1;
        self.at_p2(p2);
        f[m] = self.test.g_with_f(&mut self.inner, w, &mut f[..m])?;
        Ok(())
    }

    fn jacobian(&mut self, w: &[f64], p2: f64, out: &mut Linearization) -> Result<(), ContError> {
        let m = w.len() - 1;
        let k = m + 1;
        let lin = self.inner_jacobian(w, p2)?;
        for r in 0..m {
            out.f[r] = lin.f[r];
            out.ju[r * k..r * k + m].copy_from_slice(&lin.ju[r * m..(r + 1) * m]);
            out.ju[r * k + m] = lin.jp[r];
        }
        out.f[m] = self.test.g(&mut self.inner, w)?;
        // g's gradient in (u, p1).
        let h = self.h;
        let mut v = w.to_vec();
        for c in 0..=m {
            let mut d = [0.0];
            central_difference(w[c], h, &mut d, |q, g| {
                v[c] = q;
                g[0] = self.test.g(&mut self.inner, &v)?;
                Ok(())
            })?;
            v[c] = w[c];
            out.ju[m * k + c] = d[0];
        }
        // F and g in p2.
        central_difference(p2, h, &mut out.jp[..k], |q2, fg| {
            (self.set2)(&mut self.inner, q2);
            let (f, g) = fg.split_at_mut(m);
            g[0] = self.test.g_with_f(&mut self.inner, w, f)?;
            Ok(())
        })?;
        self.at_p2(p2);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F(u, p1; p2) = u - p1 (u = p1 on the branch), g = u^2 + p2^2 - 1: the bordered problem
    /// in w = (u, p1) and p2 has the unit circle p1^2 + p2^2 = 1 as its solution set.
    struct Line {
        p2: f64,
    }
    impl Problem for Line {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
            f[0] = u[0] - p;
            Ok(())
        }
        fn jacobian(&mut self, u: &[f64], p: f64, j: &mut Linearization) -> Result<(), ContError> {
            self.residual(u, p, &mut j.f)?;
            j.ju[0] = 1.0;
            j.jp[0] = -1.0;
            Ok(())
        }
    }
    struct Circle;
    impl TestFunction<Line> for Circle {
        fn g(&mut self, inner: &mut Line, w: &[f64]) -> Result<f64, ContError> {
            Ok(w[0] * w[0] + inner.p2 * inner.p2 - 1.0)
        }
    }

    /// The bordered Jacobian against its exact value, and the residual's two blocks.
    #[test]
    fn bordered_jacobian_is_the_inner_one_bordered_by_the_test_gradient() {
        let mut b = Bordered::new(Line { p2: 0.0 }, Circle, |l: &mut Line, p2| l.p2 = p2, 1e-6);
        assert_eq!(b.dim(), 2);
        let (w, p2) = ([0.6, 0.5], 0.7);
        let mut f = [0.0; 2];
        b.residual(&w, p2, &mut f).unwrap();
        assert!((f[0] - 0.1).abs() < 1e-15 && (f[1] - (0.36 + 0.49 - 1.0)).abs() < 1e-15);
        let mut lin = Linearization::new(2);
        b.jacobian(&w, p2, &mut lin).unwrap();
        assert_eq!(lin.f, f.to_vec());
        // Rows: d(u - p1)/d(u, p1) = (1, -1); dg/d(u, p1) = (2u, 0); d/dp2 = (0, 2 p2).
        let exact = [1.0, -1.0, 1.2, 0.0];
        for (a, e) in lin.ju.iter().zip(exact) {
            assert!((a - e).abs() < 1e-8, "{:?}", lin.ju);
        }
        assert!(
            lin.jp[0].abs() < 1e-12 && (lin.jp[1] - 1.4).abs() < 1e-8,
            "{:?}",
            lin.jp
        );
        // p2 is restored after the differences.
        assert_eq!(b.inner.p2, p2);
    }

    /// Continued in p2, the bordered problem follows the circle through its folds in p2.
    #[test]
    fn bordered_problem_continues_along_its_zero_set() {
        use crate::{ContSettings, Palc, Step};
        let b = Bordered::new(Line { p2: 0.0 }, Circle, |l: &mut Line, p2| l.p2 = p2, 1e-6);
        let s = ContSettings {
            ds0: 0.05,
            ds_max: 0.1,
            p_min: -2.0,
            p_max: 2.0,
            max_steps: 100,
            ..ContSettings::default()
        };
        let mut palc = Palc::new(b, &[0.8, 0.8], 0.6, &[], s).unwrap();
        let mut n = 0;
        while let Ok(Step::Point(pt)) = palc.step() {
            let (u, p1, p2) = (pt.u[0], pt.u[1], pt.p);
            assert!(
                (u - p1).abs() < 1e-9 && (p1 * p1 + p2 * p2 - 1.0).abs() < 1e-9,
                "{pt:?}"
            );
            n += 1;
        }
        assert!(n > 20, "{n} points");
    }
}
