//! Curves of singular fixed points of a map (folds, period doublings, pitchforks,
//! Neimark-Sacker points): minimally augmented systems, the fixed-point equations plus one
//! bordered test function of a [`Singularity`]'s test matrix (F_u + sigma I for a real
//! multiplier 1 - sigma, the bialternate product DM ⊙ DM - I for a pair with product 1).

use super::walk::{in_box, walk_curve};
use crate::spectrum::eigenvalues;
use huntmap_continuation::{
    Bordered, ContError, ContSettings, End, Linearization, Palc, Problem, TestFunction,
};
use serde::Serialize;

/// A point of a curve of singular points (fold, period doubling, pitchfork, Neimark-Sacker).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SingularCurvePoint {
    pub p1: f64,
    pub p2: f64,
    /// The fixed point's unknowns (section coordinates).
    pub u: Vec<f64>,
    /// Neimark-Sacker curves: kappa = Re(mu + mu') / 2 of the critical pair mu, mu' of DM (the
    /// two multipliers whose product is nearest 1): cos theta of the pair e^{±i theta} on the
    /// curve, |kappa| > 1 where the pair is real (a neutral saddle lambda, 1/lambda). None for the
    /// other kinds.
    pub kappa: Option<f64>,
    /// Neimark-Sacker curves: the critical pair's argument theta in [0, pi] [rad] (per iterate
    /// of the map the curve is traced on: for the half-period map H of a symmetric orbit, the
    /// full orbit's pair is e^{±2i theta}). None for the other kinds.
    pub theta: Option<f64>,
}

/// A traced curve of singular points and why it ended.
#[derive(Clone, Debug, Serialize)]
pub struct SingularCurve {
    pub points: Vec<SingularCurvePoint>,
    pub end: End,
}

/// The singularity a curve of fixed points of a map M keeps: which test matrix the
/// minimally augmented system makes singular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Singularity {
    /// DM has the real multiplier 1 - sigma: F_u + sigma I is singular (sigma = 0: fold, a
    /// multiplier +1 of P or of H; sigma = 2: period doubling of P, pitchfork of H, a
    /// multiplier -1).
    Multiplier(f64),
    /// DM has two multipliers with product 1, the Neimark-Sacker pair e^{±i theta}: A ⊙ A - I is
    /// singular, A ⊙ A the bialternate product (second compound matrix) of A = DM on the index
    /// pairs i > j, of dimension m(m-1)/2, whose eigenvalues are the products mu_i mu_j
    /// (Govaerts, Numerical Methods for Bifurcations of Dynamical Equilibria, 2000; MatCont).
    /// A real pair lambda, 1/lambda (a neutral saddle) makes it singular too: the curve ends
    /// where its pair turns real.
    NeimarkSacker,
}

impl Singularity {
    /// The test matrix of F_u (m×m row-major) and its dimension.
    fn test_matrix(self, fu: &[f64], m: usize) -> (Vec<f64>, usize) {
        match self {
            Singularity::Multiplier(sigma) => {
                let mut t = fu.to_vec();
                for i in 0..m {
                    t[i * m + i] += sigma;
                }
                (t, m)
            }
            Singularity::NeimarkSacker => {
                // (A ⊙ A)_{(p,q),(r,s)} = a_pr a_qs - a_ps a_qr (the 2×2 minors), A = F_u + I.
                let a = |r: usize, c: usize| fu[r * m + c] + if r == c { 1.0 } else { 0.0 };
                let pairs: Vec<(usize, usize)> =
                    (1..m).flat_map(|p| (0..p).map(move |q| (p, q))).collect();
                let k = pairs.len();
                let mut t = vec![0.0; k * k];
                for (i, &(p, q)) in pairs.iter().enumerate() {
                    for (j, &(r, s)) in pairs.iter().enumerate() {
                        let minor = a(p, r) * a(q, s) - a(p, s) * a(q, r);
                        t[i * k + j] = minor - if i == j { 1.0 } else { 0.0 };
                    }
                }
                (t, k)
            }
        }
    }
}

/// Of the multipliers, the pair whose product is nearest 1 (the Neimark-Sacker pair):
/// (kappa, theta) as in [`SingularCurvePoint`].
fn critical_pair(mults: &[(f64, f64)]) -> Option<(f64, f64)> {
    type Pair = ((f64, f64), (f64, f64));
    let gap = |(a, b): &Pair| (a.0 * b.0 - a.1 * b.1 - 1.0).hypot(a.0 * b.1 + a.1 * b.0);
    let (a, b) = mults
        .iter()
        .enumerate()
        .flat_map(|(i, &a)| mults[i + 1..].iter().map(move |&b| (a, b)))
        .min_by(|x, y| gap(x).total_cmp(&gap(y)))?;
    let kappa = 0.5 * (a.0 + b.0);
    Some((kappa, (0.5 * (a.1.abs() + b.1.abs())).atan2(kappa)))
}

/// The test of the minimally augmented system of a singular fixed point of a map M,
/// F(u, p1) = M(u) - u = 0 and g = 0 (a [`Bordered`] problem): g is the last component of the
/// solution of the bordered system [T, b; c^T, 0] (v, g) = (0, 1) with T the [`Singularity`]'s
/// test matrix: g vanishes where T is singular. Unknowns (u, p1), parameter p2.
///
/// g's scale is arbitrary (it depends on the bordering vectors and the test matrix's size: the
/// bialternate product's entries are products of DM's); it is divided by the largest
/// component of its gradient in (u, p1) at the seed, so that g measures a distance from the
/// singular set in the unknowns' units and Newton's tolerance means on it what it means on F.
struct MinAug {
    singularity: Singularity,
    b: Vec<f64>,
    c: Vec<f64>,
    g_scale: f64,
}

/// The minimally augmented system: the fixed-point problem bordered by the test g.
type SingularProblem<P, S2> = Bordered<P, MinAug, S2>;

impl<P: Problem> TestFunction<P> for MinAug {
    fn g(&mut self, inner: &mut P, w: &[f64]) -> Result<f64, ContError> {
        let mut scratch = vec![0.0; w.len() - 1];
        self.g_with_f(inner, w, &mut scratch)
    }

    /// g at w = (u, p1) (p2 already set), with F from the same inner Jacobian.
    fn g_with_f(&mut self, inner: &mut P, w: &[f64], f: &mut [f64]) -> Result<f64, ContError> {
        let m = w.len() - 1;
        let p1 = w[m];
        let mut lin = Linearization::new(m);
        inner.jacobian(&w[..m], p1, &mut lin)?;
        f.copy_from_slice(&lin.f);
        let (t, k) = self.singularity.test_matrix(&lin.ju, m);
        let n = k + 1;
        let mut a = vec![0.0; n * n];
        for r in 0..k {
            a[r * n..r * n + k].copy_from_slice(&t[r * k..(r + 1) * k]);
            a[r * n + k] = self.b[r];
            a[k * n + r] = self.c[r];
        }
        let mut rhs = vec![0.0; n];
        rhs[k] = 1.0;
        let sol =
            huntmap_continuation::linalg::solve(&a, &rhs).ok_or(ContError::Singular { p: p1 })?;
        Ok(sol[k] * self.g_scale)
    }
}

/// The critical pair (kappa, theta) of DM at w = (u, p1), p2.
fn critical_pair_at<P: Problem, S2: FnMut(&mut P, f64)>(
    pr: &mut SingularProblem<P, S2>,
    w: &[f64],
    p2: f64,
) -> Result<(f64, f64), ContError> {
    let m = w.len() - 1;
    let mut dm = pr.inner_jacobian(w, p2)?.ju.clone();
    for i in 0..m {
        dm[i * m + i] += 1.0;
    }
    eigenvalues(&dm, m)
        .and_then(|ev| critical_pair(&ev))
        .ok_or(ContError::Evaluation {
            p: w[m],
            reason: "the multipliers of DM failed".into(),
        })
}

/// Traces a curve of singular fixed points of `inner` (F(u, p1) = M(u) - u, continued in p1)
/// in (p1, p2): `sigma` = 0 for folds (DM has +1), 2 for period doublings / pitchforks (DM has
/// -1). See [`singular_curve_of`].
#[allow(clippy::too_many_arguments)]
pub fn singular_curve<P: Problem, S2: FnMut(&mut P, f64)>(
    inner: P,
    set2: S2,
    sigma: f64,
    seed: (&[f64], f64, f64),
    p1_range: (f64, f64),
    scales: (&[f64], f64),
    settings: ContSettings,
) -> Result<SingularCurve, ContError> {
    let s = Singularity::Multiplier(sigma);
    singular_curve_of(inner, set2, s, seed, p1_range, scales, settings)
}

/// Traces a curve of fixed points of `inner` (F(u, p1) = M(u) - u, continued in p1) with the
/// `singularity` in (p1, p2). `set2(inner, p2)` sets the second parameter (e.g. the `p2` of
/// the inner orbit problem's [`huntmap_continuation::Plane`] lens, which keys its cache).
/// Seed: a located singular point (u0, p1) at p2 (Palc corrects it at fixed p2); the
/// bordering vectors are the right and left null vectors of the test matrix there. p2 runs in `settings`' range and direction, p1 must stay in
/// `p1_range`; u and p1 are scaled by `u_scale` (empty: ones) and `p1_scale`.
///
/// A Neimark-Sacker curve reports the critical pair (kappa, theta) at each point and ends
/// where the pair turns real (kappa = ±1, the 1:1 or 1:2 resonance; past it the system
/// follows a neutral saddle): at the first point with |kappa| >= 1 the resonance is located
/// on the curve by bisection (it becomes the last point) and `end` says "neutral saddle".
#[allow(clippy::too_many_arguments)]
pub fn singular_curve_of<P: Problem, S2: FnMut(&mut P, f64)>(
    mut inner: P,
    mut set2: S2,
    singularity: Singularity,
    (u0, p1, p2): (&[f64], f64, f64),
    p1_range: (f64, f64),
    (u_scale, p1_scale): (&[f64], f64),
    settings: ContSettings,
) -> Result<SingularCurve, ContError> {
    let m = u0.len();
    let fail = |what: String| ContError::Evaluation {
        p: p1,
        reason: what,
    };
    set2(&mut inner, p2);
    let mut lin = Linearization::new(m);
    inner.jacobian(u0, p1, &mut lin)?;
    // Bordering vectors: the right and left eigenvectors of the test matrix for the eigenvalue
    // nearest 0 at the seed.
    let (t, k) = singularity.test_matrix(&lin.ju, m);
    if k == 0 {
        return Err(fail(format!(
            "a {singularity:?} curve needs at least two unknowns, not {m}"
        )));
    }
    let tt: Vec<f64> = (0..k * k).map(|i| t[(i % k) * k + i / k]).collect();
    let null = |a: &[f64], what: &str| {
        crate::spectrum::real_eigenvector_near(a, k, 0.0)
            .map(|(_, v)| v)
            .ok_or(fail(format!("{what} of the seed's test matrix failed")))
    };
    let (b, c) = (
        null(&t, "right null vector")?,
        null(&tt, "left null vector")?,
    );
    let test = MinAug {
        singularity,
        b,
        c,
        g_scale: 1.0,
    };
    let mut pr = Bordered::new(inner, test, set2, 1e-6);
    let mut w0 = u0.to_vec();
    w0.push(p1);
    let n = m + 1;
    let mut lin = Linearization::new(n);
    pr.jacobian(&w0, p2, &mut lin)?;
    let grad = lin.ju[m * n..].iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    if grad.is_finite() && grad > 0.0 {
        pr.test.g_scale = 1.0 / grad;
    }
    let ns = singularity == Singularity::NeimarkSacker;
    if ns {
        let (kappa, _) = critical_pair_at(&mut pr, &w0, p2)?;
        if kappa.abs() >= 1.0 {
            return Err(fail(format!(
                "the seed's critical pair is real (kappa = {kappa}): a neutral saddle, not a \
                 Neimark-Sacker point"
            )));
        }
    }
    let mut scale = if u_scale.is_empty() {
        vec![1.0; m]
    } else {
        u_scale.to_vec()
    };
    scale.push(p1_scale);
    let mut palc = Palc::new(pr, &w0, p2, &scale, settings)?;
    let point = |pr: &mut SingularProblem<P, S2>, pt: &huntmap_continuation::Point| {
        let pair = if ns {
            Some(critical_pair_at(pr, &pt.u, pt.p)?)
        } else {
            None
        };
        Ok::<_, ContError>(SingularCurvePoint {
            p1: pt.u[m],
            p2: pt.p,
            u: pt.u[..m].to_vec(),
            kappa: pair.map(|q| q.0),
            theta: pair.map(|q| q.1),
        })
    };
    let mut prev = palc.current().clone();
    let mut curve = SingularCurve {
        points: vec![point(&mut palc.problem, &prev)?],
        end: End::Open,
    };
    let mut resonance = None;
    curve.end = walk_curve(&mut palc, &mut curve.points, |palc, pt| {
        in_box(pt.u[m], p1_range)?;
        let q = point(&mut palc.problem, pt).map_err(End::from)?;
        match q.kappa {
            Some(kappa) if kappa.abs() >= 1.0 => {
                let (end, located) = locate_resonance(palc, &prev, pt);
                resonance = located.map(|x| point(&mut palc.problem, &x));
                Err(End::Degenerate { why: end })
            }
            _ => {
                prev = pt.clone();
                Ok(q)
            }
        }
    });
    match resonance {
        Some(Ok(q)) => curve.points.push(q),
        Some(Err(e)) => {
            if let End::Degenerate { why } = &mut curve.end {
                why.push_str(&format!(" (the resonance point failed: {e})"));
            }
        }
        None => {}
    }
    Ok(curve)
}

/// Where a Neimark-Sacker curve's pair turns real between its last point `from` (complex
/// pair) and `to` (real pair): kappa^2 - 1 = 0 located by bisection on the curve. Returns the
/// curve's end reason and the located point (None where the location failed).
fn locate_resonance<P: Problem, S2: FnMut(&mut P, f64)>(
    palc: &mut Palc<SingularProblem<P, S2>>,
    from: &huntmap_continuation::Point,
    to: &huntmap_continuation::Point,
) -> (String, Option<huntmap_continuation::Point>) {
    let m = to.u.len() - 1;
    let mut test = |pr: &mut SingularProblem<P, S2>, x: &huntmap_continuation::Point| {
        critical_pair_at(pr, &x.u, x.p).map(|(k, _)| k * k - 1.0)
    };
    let ends = test(&mut palc.problem, from).and_then(|a| Ok((a, test(&mut palc.problem, to)?)));
    let tol = 1e-8 * palc.settings().p_scale;
    let located = ends.and_then(|(a, b)| {
        crate::locate::locate(palc, from, to, a, b, &mut test, tol, false).map(|(x, _)| x)
    });
    let saddle = "past it the curve is a neutral saddle (real multipliers lambda, 1/lambda), \
                  not a Neimark-Sacker bifurcation";
    match located {
        Ok(x) => {
            let kappa = critical_pair_at(&mut palc.problem, &x.u, x.p).map_or(f64::NAN, |q| q.0);
            let which = if kappa > 0.0 { "1:1" } else { "1:2" };
            let end = format!(
                "the critical pair turns real at p2 = {}, p1 = {} (kappa = {kappa:.9}, the \
                 {which} resonance): {saddle}",
                x.p, x.u[m]
            );
            (end, Some(x))
        }
        Err(e) => {
            let end = format!(
                "the critical pair is real at p2 = {}, p1 = {} (past p2 = {}; not located: \
                 {e}): {saddle}",
                to.p, to.u[m], from.p
            );
            (end, None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bialternate test matrix's eigenvalues are mu_i mu_j - 1 over the pairs i > j of
    /// DM's eigenvalues mu (a 5×5 DM: 10 products).
    #[test]
    fn bialternate_test_matrix_has_the_products_of_pairs() {
        let m = 5;
        let dm: Vec<f64> = (0..m * m)
            .map(|k| ((k * 7 + 3) % 11) as f64 / 11.0 - 0.4)
            .collect();
        let mu = eigenvalues(&dm, m).unwrap();
        let mut fu = dm.clone();
        for i in 0..m {
            fu[i * m + i] -= 1.0;
        }
        let (t, k) = Singularity::NeimarkSacker.test_matrix(&fu, m);
        assert_eq!(k, 10);
        let ev = eigenvalues(&t, k).unwrap();
        for (i, a) in mu.iter().enumerate() {
            for b in &mu[i + 1..] {
                let z = (a.0 * b.0 - a.1 * b.1 - 1.0, a.0 * b.1 + a.1 * b.0);
                let d = ev
                    .iter()
                    .map(|e| (e.0 - z.0).hypot(e.1 - z.1))
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 1e-12, "{z:?} not among {ev:?}");
            }
        }
    }
}
