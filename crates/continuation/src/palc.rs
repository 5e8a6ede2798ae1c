//! Pseudo-arclength continuation (Keller): follow F(u, p) = 0 through folds by taking the
//! arclength s as the parameter. Predictor: the unit tangent tau of the branch, the null vector of
//! [F_u F_p] oriented like the previous one; corrector: Newton on the bordered system
//! [F(w) = 0; tau·(w - w_0) - ds = 0]; step control by the number of Newton iterations. The
//! continuation is a stepper: `step()` returns the next point or why the branch ended.
//!
//! Unknowns and parameter are continued in scaled form w = (u / u_scale, p / p_scale), so that
//! the arclength weighs them comparably.

use crate::error::ContError;
use crate::linalg::{dot, norm, solve};
use crate::problem::{Linearization, Problem};
use crate::settings::ContSettings;
use serde::{Deserialize, Serialize};

/// A converged point of a branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub p: f64,
    pub u: Vec<f64>,
    /// Unit tangent in scaled coordinates (n + 1 components, the last is the parameter's).
    pub tangent: Vec<f64>,
    /// The step that reached it.
    pub ds: f64,
    /// Newton iterations of its corrector.
    pub iterations: usize,
    /// The scaled Jacobian [F_u F_p] at the point (n×(n+1) row-major), kept for chord
    /// (simplified) Newton from it; not stored with branches.
    #[serde(skip)]
    pub jac: Vec<f64>,
    /// Whether the corrector that reached it was chord Newton (linear convergence: its
    /// iteration count means less than a full Newton's).
    #[serde(skip)]
    pub chord: bool,
}

/// Why a branch ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EndReason {
    /// p left [p_min, p_max].
    ParameterBound,
    /// max_steps points.
    MaxSteps,
}

/// What `step()` did.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    Point(Point),
    Done(EndReason),
}

/// The continuation stepper.
pub struct Palc<P: Problem> {
    pub problem: P,
    settings: ContSettings,
    u_scale: Vec<f64>,
    current: Point,
    ds: f64,
    steps: usize,
    done: Option<EndReason>,
    /// `correct_from` tries chord Newton only (set by `step()` for its first attempts).
    chord_only: bool,
}

/// Where a branch begins.
#[derive(Clone, Copy, Debug)]
pub enum Start<'a> {
    /// At (u0, p0), corrected at fixed p0 ([`Palc::new`]).
    At { u0: &'a [f64], p0: f64 },
    /// Leaving the point (u_b, p_b) of another branch in the unscaled direction `dir` of the
    /// unknowns, the first step `eps` a scaled arclength ([`Palc::switch`]).
    Switch {
        u_b: &'a [f64],
        p_b: f64,
        dir: &'a [f64],
        eps: f64,
    },
}

impl<P: Problem> Palc<P> {
    /// The branch from `start`: [`Palc::new`] or [`Palc::switch`].
    pub fn begin(
        problem: P,
        start: Start<'_>,
        u_scale: &[f64],
        settings: ContSettings,
    ) -> Result<Self, ContError> {
        match start {
            Start::At { u0, p0 } => Palc::new(problem, u0, p0, u_scale, settings),
            Start::Switch { u_b, p_b, dir, eps } => {
                Palc::switch(problem, u_b, p_b, dir, eps, u_scale, settings)
            }
        }
    }

    /// Corrects (u0, p0) at fixed p0 and starts the branch there; `u_scale` (length n, or empty
    /// for ones) scales the unknowns in the arclength.
    pub fn new(
        mut problem: P,
        u0: &[f64],
        p0: f64,
        u_scale: &[f64],
        settings: ContSettings,
    ) -> Result<Self, ContError> {
        let (n, u_scale) = checked_scales(&problem, u_scale, &settings, "u0/u_scale", &[u0])?;
        let (u, iterations) = newton_fixed_p(&mut problem, u0, p0, &settings)?;
        let mut seed = vec![0.0; n + 1];
        seed[n] = settings.direction;
        let (tangent, jac) = tangent(&mut problem, &u, p0, &u_scale, settings.p_scale, &seed)?;
        let current = Point {
            p: p0,
            u,
            tangent,
            ds: 0.0,
            iterations,
            jac,
            chord: false,
        };
        Ok(Palc::starting_at(problem, settings, u_scale, current))
    }

    /// A branch at `current`, no step taken yet: the next step is `ds0` long.
    fn starting_at(problem: P, settings: ContSettings, u_scale: Vec<f64>, current: Point) -> Self {
        let ds = settings.ds0;
        Palc {
            problem,
            settings,
            u_scale,
            current,
            ds,
            steps: 0,
            done: None,
            chord_only: false,
        }
    }

    /// Branch switching: starts the branch that leaves the point (u_b, p_b) of another branch
    /// (a Hopf point, a period doubling, a pitchfork) in the unscaled direction `dir` of the
    /// unknowns. The first point is predicted at u_b + eps·dir (eps is a scaled arclength) and
    /// corrected on the hyperplane through the prediction normal to dir, with p free; the
    /// branch then goes on away from (u_b, p_b). Newton never evaluates the problem at u_b
    /// itself (where the new branch's problem may be singular, e.g. an orbit of zero amplitude).
    pub fn switch(
        problem: P,
        u_b: &[f64],
        p_b: f64,
        dir: &[f64],
        eps: f64,
        u_scale: &[f64],
        settings: ContSettings,
    ) -> Result<Self, ContError> {
        let (n, u_scale) =
            checked_scales(&problem, u_scale, &settings, "u_b/dir/u_scale", &[dir, u_b])?;
        let mut tau: Vec<f64> = (0..n).map(|i| dir[i] / u_scale[i]).collect();
        tau.push(0.0);
        let len = norm(&tau);
        if !(len.is_finite() && len > 0.0) || !(eps.is_finite() && eps > 0.0) {
            return Err(ContError::InvalidSetting {
                field: "dir/eps",
                value: eps,
                reason: "the switching direction must be finite and non-zero, eps > 0",
            });
        }
        tau.iter_mut().for_each(|v| *v /= len);
        let from = Point {
            p: p_b,
            u: u_b.to_vec(),
            tangent: tau,
            ds: 0.0,
            iterations: 0,
            jac: vec![],
            chord: false,
        };
        let mut palc = Palc::starting_at(problem, settings, u_scale, from.clone());
        let first = palc.correct_from(&from, eps)?;
        // The first point must lie near the prediction (not on some other branch far away).
        let moved = palc.correction(&first);
        if moved > eps {
            return Err(ContError::Evaluation {
                p: first.p,
                reason: format!(
                    "the switched branch's first point landed {moved:.3e} (scaled) from its prediction, farther than the step {eps:.3e}: another branch"
                ),
            });
        }
        palc.current = first;
        Ok(palc)
    }

    /// The scaled arclength from `from` to `to` measured along `from`'s tangent: the step
    /// with which `correct_from(from, ·)` reaches `to` again.
    pub fn arclength_along(&self, from: &Point, to: &Point) -> f64 {
        let n = self.problem.dim();
        let sp = self.settings.p_scale;
        (0..n)
            .map(|i| from.tangent[i] * (to.u[i] - from.u[i]) / self.u_scale[i])
            .sum::<f64>()
            + from.tangent[n] * (to.p - from.p) / sp
    }

    /// The last converged point.
    pub fn current(&self) -> &Point {
        &self.current
    }

    pub fn settings(&self) -> &ContSettings {
        &self.settings
    }

    /// Next point of the branch.
    pub fn step(&mut self) -> Result<Step, ContError> {
        if let Some(r) = self.done {
            return Ok(Step::Done(r));
        }
        if self.steps >= self.settings.max_steps {
            self.done = Some(EndReason::MaxSteps);
            return Ok(Step::Done(EndReason::MaxSteps));
        }
        // The first two attempts of a step try chord Newton only: when it fails the step is
        // too long, and halving it is cheaper than full Newton (a variational integration
        // per iteration); from the third attempt on full Newton backs the chord up.
        let mut attempt = 0;
        loop {
            self.chord_only = attempt < 2;
            attempt += 1;
            // The point first, its tangent (a variational integration) only once the point
            // is kept: None for a corrector that went farther from the prediction than the
            // step is long, which has left the branch (jumped to another solution).
            let r = self
                .correct(&self.current.clone(), self.ds, false)
                .and_then(|pt| {
                    if self.correction(&pt) > self.ds.abs().max(1e-12) {
                        Ok(None)
                    } else {
                        self.with_tangent(pt).map(Some)
                    }
                });
            self.chord_only = false;
            match r {
                // A jump: a shorter step instead.
                Ok(None) => {
                    self.ds *= 0.5;
                    if self.ds < self.settings.ds_min {
                        return Err(ContError::StepTooSmall {
                            p: self.current.p,
                            ds_min: self.settings.ds_min,
                        });
                    }
                }
                Ok(Some(pt)) => {
                    self.steps += 1;
                    // Grow the step when Newton was quick, shrink when it was slow.
                    let (quick, fair) = if pt.chord { (5, 9) } else { (2, 4) };
                    let f = if pt.iterations <= quick {
                        1.5
                    } else if pt.iterations <= fair {
                        1.0
                    } else {
                        0.6
                    };
                    self.ds = (self.ds * f).clamp(self.settings.ds_min, self.settings.ds_max);
                    if pt.p < self.settings.p_min || pt.p > self.settings.p_max {
                        // Past a bound: land on it instead (so that the last stretch is still
                        // searched for special points), then end the branch.
                        self.done = Some(EndReason::ParameterBound);
                        let bound = if pt.p > self.settings.p_max {
                            self.settings.p_max
                        } else {
                            self.settings.p_min
                        };
                        let from = self.current.clone();
                        let frac = (bound - from.p) / (pt.p - from.p);
                        if frac > 1e-9 && frac < 1.0 {
                            if let Ok(last) = self.land(&from, &pt, frac, bound) {
                                self.current = last.clone();
                                return Ok(Step::Point(last));
                            }
                        }
                        return Ok(Step::Done(EndReason::ParameterBound));
                    }
                    self.current = pt.clone();
                    return Ok(Step::Point(pt));
                }
                Err(e) => {
                    self.ds *= 0.5;
                    if self.ds < self.settings.ds_min {
                        return Err(step_failure(e, self.current.p, self.settings.ds_min));
                    }
                }
            }
        }
    }

    /// Predicts from `from` along its tangent by `ds` and corrects on the hyperplane
    /// tau·(w - w_pred) = 0. Used by `step()` and by special-point location.
    ///
    /// The corrector first runs chord Newton with the Jacobian kept at `from` (one residual, no
    /// variational integration, per iteration); only if that stalls does it fall back to full
    /// Newton, re-evaluating the Jacobian at every iterate.
    pub fn correct_from(&mut self, from: &Point, ds: f64) -> Result<Point, ContError> {
        self.correct(from, ds, true)
    }

    /// [`Palc::correct_from`] without the tangent at the corrected point: its `tangent` is
    /// `from`'s and its `jac` is empty, which saves the Jacobian there (a variational
    /// integration and the parameter derivative). For test-function evaluations that need the
    /// point alone; a point from here must not be stepped from.
    pub fn correct_point_from(&mut self, from: &Point, ds: f64) -> Result<Point, ContError> {
        self.correct(from, ds, false)
    }

    /// [`Palc::correct_from`] (`with_tangent`) or [`Palc::correct_point_from`] at `ds`, with
    /// Newton started from the interpolation, at `ds`, of two points of the branch that lie
    /// on the hyperplanes of `from` at `lo.1` and `hi.1` (points corrected from `from`, or
    /// `from` itself at 0): the interpolation lies on the hyperplane at `ds`, and near it the
    /// corrector needs fewer iterations than from the tangent's prediction (a special point's
    /// location, where the bracket narrows). The point reached is the same.
    pub fn correct_between(
        &mut self,
        from: &Point,
        ds: f64,
        lo: (&Point, f64),
        hi: (&Point, f64),
        with_tangent: bool,
    ) -> Result<Point, ContError> {
        let t = if hi.1 != lo.1 {
            (ds - lo.1) / (hi.1 - lo.1)
        } else {
            0.0
        };
        let (a, b) = (self.scaled(lo.0), self.scaled(hi.0));
        let start: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
        self.correct_starting(from, ds, with_tangent, Some(&start))
    }

    fn correct(&mut self, from: &Point, ds: f64, with_tangent: bool) -> Result<Point, ContError> {
        self.correct_starting(from, ds, with_tangent, None)
    }

    /// Corrects on the hyperplane of `from` at `ds`; Newton starts at `start` (scaled, on
    /// that hyperplane), or at the tangent's prediction.
    fn correct_starting(
        &mut self,
        from: &Point,
        ds: f64,
        with_tangent: bool,
        start: Option<&[f64]>,
    ) -> Result<Point, ContError> {
        let n = self.problem.dim();
        let tau = from.tangent.clone();
        let mut w_pred = self.scaled(from);
        for (wi, ti) in w_pred.iter_mut().zip(&tau) {
            *wi += ds * ti;
        }
        let w0 = start.unwrap_or(&w_pred).to_vec();
        if from.jac.len() == n * (n + 1) {
            let mut a = from.jac.clone();
            a.extend_from_slice(&tau);
            match self.newton(&w_pred, &w0, &tau, ds, Some(&a), with_tangent) {
                Ok(Some(pt)) => return Ok(pt),
                Ok(None) if self.chord_only => {
                    let (u, p) = self.unscale(&w_pred);
                    return Err(ContError::NewtonDiverged {
                        p,
                        iterations: 2 * self.settings.max_newton,
                        residual: {
                            let mut f = vec![0.0; n];
                            let _ = self.problem.residual(&u, p, &mut f);
                            f.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
                        },
                    });
                }
                _ => {}
            }
        }
        match self.newton(&w_pred, &w0, &tau, ds, None, with_tangent)? {
            Some(pt) => Ok(pt),
            None => {
                let (u, p) = self.unscale(&w_pred);
                let mut f = vec![0.0; n];
                let residual = if self.problem.residual(&u, p, &mut f).is_ok() {
                    f.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
                } else {
                    f64::NAN
                };
                Err(ContError::NewtonDiverged {
                    p,
                    iterations: self.settings.max_newton,
                    residual,
                })
            }
        }
    }

    /// The point of the branch at p = bound, between `from` and `past` (beyond the bound):
    /// Newton at fixed p from the interpolation at `frac` of the way.
    fn land(
        &mut self,
        from: &Point,
        past: &Point,
        frac: f64,
        bound: f64,
    ) -> Result<Point, ContError> {
        let guess: Vec<f64> = from
            .u
            .iter()
            .zip(&past.u)
            .map(|(a, b)| a + frac * (b - a))
            .collect();
        let (u, iterations) = newton_fixed_p(&mut self.problem, &guess, bound, &self.settings)?;
        let (tangent, jac) = tangent(
            &mut self.problem,
            &u,
            bound,
            &self.u_scale,
            self.settings.p_scale,
            &from.tangent,
        )?;
        Ok(Point {
            p: bound,
            u,
            tangent,
            ds: past.ds * frac,
            iterations,
            jac,
            chord: false,
        })
    }

    /// A corrected point whose `tangent` is still the one it was corrected along (and `jac`
    /// empty, as [`Palc::correct_point_from`] gives it) with its own tangent and Jacobian,
    /// the tangent oriented along the old one.
    fn with_tangent(&mut self, pt: Point) -> Result<Point, ContError> {
        let sp = self.settings.p_scale;
        let (tangent, jac) = tangent(
            &mut self.problem,
            &pt.u,
            pt.p,
            &self.u_scale,
            sp,
            &pt.tangent,
        )?;
        Ok(Point { tangent, jac, ..pt })
    }

    /// Scaled distance of a point reached from `current` by its step from the prediction.
    fn correction(&self, pt: &Point) -> f64 {
        let c = &self.current;
        let (w, w0) = (self.scaled(pt), self.scaled(c));
        let d2: f64 = (0..w.len())
            .map(|i| {
                let d = w[i] - (w0[i] + pt.ds * c.tangent[i]);
                d * d
            })
            .sum();
        d2.sqrt()
    }

    /// A point's scaled unknowns and parameter, w = (u / u_scale, p / p_scale): the space of
    /// the arclength (the inverse of [`Palc::unscale`]).
    fn scaled(&self, pt: &Point) -> Vec<f64> {
        pt.u.iter()
            .zip(&self.u_scale)
            .map(|(u, s)| u / s)
            .chain(std::iter::once(pt.p / self.settings.p_scale))
            .collect()
    }

    fn unscale(&self, w: &[f64]) -> (Vec<f64>, f64) {
        let n = w.len() - 1;
        (
            (0..n).map(|i| w[i] * self.u_scale[i]).collect(),
            w[n] * self.settings.p_scale,
        )
    }

    /// Newton on [F(w) = 0; tau·(w - w_pred) = 0] from w0: with the fixed bordered matrix
    /// `chord` when given, else with the Jacobian at each iterate. Ok(None) when it does not
    /// converge in `max_newton` iterations.
    #[allow(clippy::too_many_arguments)]
    fn newton(
        &mut self,
        w_pred: &[f64],
        w0: &[f64],
        tau: &[f64],
        ds: f64,
        chord: Option<&[f64]>,
        with_tangent: bool,
    ) -> Result<Option<Point>, ContError> {
        let n = self.problem.dim();
        let sp = self.settings.p_scale;
        let tol = self.settings.newton_tol;
        let mut w = w0.to_vec();
        let mut lin = Linearization::new(n);
        // Chord mode starts from the given bordered matrix and improves it by Broyden's (good)
        // rank-one update of its F rows after each iteration (the constraint row is exact).
        let mut a = match chord {
            Some(c) => c.to_vec(),
            None => vec![0.0; (n + 1) * (n + 1)],
        };
        let mut last: Option<(Vec<f64>, Vec<f64>)> = None; // (step taken, F before it)
                                                           // Chord iterations are cheap (no variational integration) but converge linearly.
        let max_it = if chord.is_some() {
            2 * self.settings.max_newton
        } else {
            self.settings.max_newton
        };
        let mut last_step = f64::INFINITY;
        let (mut best_fnorm, mut stalls) = (f64::INFINITY, 0);
        for it in 1..=max_it + 1 {
            let (u, p) = self.unscale(&w);
            match chord {
                Some(_) => {
                    self.problem.residual(&u, p, &mut lin.f)?;
                    if let Some((d, f_before)) = &last {
                        let dd: f64 = d.iter().map(|x| x * x).sum();
                        if dd > 0.0 {
                            for r in 0..n {
                                let row = &mut a[r * (n + 1)..(r + 1) * (n + 1)];
                                let ad: f64 = row.iter().zip(d).map(|(x, y)| x * y).sum();
                                let k = (lin.f[r] - f_before[r] - ad) / dd;
                                for (x, y) in row.iter_mut().zip(d) {
                                    *x += k * y;
                                }
                            }
                        }
                    }
                }
                None => {
                    self.problem.jacobian(&u, p, &mut lin)?;
                    for r in 0..n {
                        for c in 0..n {
                            a[r * (n + 1) + c] = lin.ju[r * n + c] * self.u_scale[c];
                        }
                        a[r * (n + 1) + n] = lin.jp[r] * sp;
                    }
                    a[n * (n + 1)..].copy_from_slice(tau);
                }
            }
            let fnorm = lin.f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let constraint: f64 = (0..=n).map(|i| tau[i] * (w[i] - w_pred[i])).sum();
            // Converged when F is below the tolerance on the hyperplane (near a branch point the
            // bordered matrix is nearly singular and a further step is only noise; near a
            // grazing the map is barely C^1 and Newton converges only linearly).
            // At the integrator's noise floor (a residual a little above the tolerance that the
            // last correction did not reduce, the correction itself negligible) the point is
            // converged as well: further iterations only chase noise.
            let at_noise_floor = fnorm <= 10.0 * tol && last_step <= NEGLIGIBLE_STEP;
            if (fnorm <= tol || at_noise_floor) && constraint.abs() <= tol {
                let pt = Point {
                    p,
                    u,
                    tangent: tau.to_vec(),
                    ds,
                    iterations: it - 1,
                    jac: vec![],
                    chord: chord.is_some(),
                };
                return if with_tangent {
                    self.with_tangent(pt).map(Some)
                } else {
                    Ok(Some(pt))
                };
            }
            if it > max_it {
                break;
            }
            // Give up early when the residual stops contracting (two iterations in a row
            // without a 10 % decrease below the least residual so far, so that a residual
            // oscillating between two levels counts too): the caller halves the step anyway,
            // and a full Newton iteration costs a variational integration.
            if it >= 3 && fnorm > 0.9 * best_fnorm {
                stalls += 1;
                if stalls >= 2 {
                    break;
                }
            } else {
                stalls = 0;
            }
            best_fnorm = best_fnorm.min(fnorm);
            let mut rhs: Vec<f64> = lin.f.iter().map(|v| -v).collect();
            rhs.push(-constraint);
            let delta = solve(&a, &rhs).ok_or(ContError::Singular { p })?;
            for (wi, d) in w.iter_mut().zip(&delta) {
                *wi += d;
            }
            if chord.is_some() {
                last = Some((delta.clone(), lin.f.clone()));
            }
            last_step = delta.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if !w.iter().all(|v| v.is_finite()) {
                break;
            }
        }
        Ok(None)
    }
}

/// The error of a step that failed at its shortest length: a corrector that diverged or met a
/// singular matrix is a step too small at `p`; any other error (an integration's) is itself.
fn step_failure(e: ContError, p: f64, ds_min: f64) -> ContError {
    match e {
        ContError::NewtonDiverged { .. } | ContError::Singular { .. } => {
            ContError::StepTooSmall { p, ds_min }
        }
        other => other,
    }
}

/// The settings checked, and the problem's dimension n with the unknowns' scales: `u_scale`,
/// or ones where it is empty. Each vector of `given` and the scales must have length n and
/// the scales must be positive, else an error names `field` (with the first given length).
fn checked_scales<P: Problem>(
    problem: &P,
    u_scale: &[f64],
    settings: &ContSettings,
    field: &'static str,
    given: &[&[f64]],
) -> Result<(usize, Vec<f64>), ContError> {
    settings.validate()?;
    let n = problem.dim();
    let scales = if u_scale.is_empty() {
        vec![1.0; n]
    } else {
        u_scale.to_vec()
    };
    if given.iter().any(|v| v.len() != n)
        || scales.len() != n
        || scales.iter().any(|s| !(s.is_finite() && *s > 0.0))
    {
        return Err(ContError::InvalidSetting {
            field,
            value: given.first().map_or(0, |v| v.len()) as f64,
            reason: "must have the problem's dimension and positive scales",
        });
    }
    Ok((n, scales))
}

/// A Newton correction below this (max-norm, scaled unknowns: a relative change) is
/// negligible.
const NEGLIGIBLE_STEP: f64 = 1e-9;

/// Newton on F(u, p0) = 0 at fixed p0.
fn newton_fixed_p<P: Problem>(
    problem: &mut P,
    u0: &[f64],
    p0: f64,
    s: &ContSettings,
) -> Result<(Vec<f64>, usize), ContError> {
    let n = problem.dim();
    let mut u = u0.to_vec();
    let mut lin = Linearization::new(n);
    let mut last_step = f64::INFINITY;
    for it in 1..=s.max_newton * 2 {
        problem.jacobian(&u, p0, &mut lin)?;
        // Converged by the corrector's rule (`Palc::newton`): F below the tolerance, or at the
        // integrator's noise floor; a Newton step that keeps jittering at the noise level
        // would otherwise never pass the step test below.
        let fnorm = lin.f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if fnorm <= s.newton_tol || (fnorm <= 10.0 * s.newton_tol && last_step <= NEGLIGIBLE_STEP) {
            return Ok((u, it - 1));
        }
        let rhs: Vec<f64> = lin.f.iter().map(|v| -v).collect();
        let delta = solve(&lin.ju, &rhs).ok_or(ContError::Singular { p: p0 })?;
        for (ui, d) in u.iter_mut().zip(&delta) {
            *ui += d;
        }
        let scale = 1.0 + u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        last_step = delta.iter().fold(0.0_f64, |m, v| m.max(v.abs())) / scale;
        if norm(&delta) <= s.newton_tol * (1.0 + norm(&u)) {
            return Ok((u, it));
        }
    }
    problem.residual(&u, p0, &mut lin.f)?;
    Err(ContError::NewtonDiverged {
        p: p0,
        iterations: s.max_newton * 2,
        residual: norm(&lin.f),
    })
}

/// The unit null vector of the scaled [F_u F_p], oriented along `previous`.
fn tangent<P: Problem>(
    problem: &mut P,
    u: &[f64],
    p: f64,
    u_scale: &[f64],
    p_scale: f64,
    previous: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), ContError> {
    let n = problem.dim();
    let mut lin = Linearization::new(n);
    problem.jacobian(u, p, &mut lin)?;
    let mut a = vec![0.0; (n + 1) * (n + 1)];
    for r in 0..n {
        for c in 0..n {
            a[r * (n + 1) + c] = lin.ju[r * n + c] * u_scale[c];
        }
        a[r * (n + 1) + n] = lin.jp[r] * p_scale;
    }
    a[n * (n + 1)..].copy_from_slice(previous);
    let mut rhs = vec![0.0; n + 1];
    rhs[n] = 1.0;
    let mut t = solve(&a, &rhs).ok_or(ContError::Singular { p })?;
    let len = norm(&t);
    t.iter_mut().for_each(|v| *v /= len);
    if dot(&t, previous) < 0.0 {
        t.iter_mut().for_each(|v| *v = -*v);
    }
    a.truncate(n * (n + 1));
    Ok((t, a))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F(u, p) = u^2 + p^2 - 1: the unit circle, with folds at p = ±1.
    struct Circle;
    impl Problem for Circle {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
            f[0] = u[0] * u[0] + p * p - 1.0;
            Ok(())
        }
        fn jacobian(
            &mut self,
            u: &[f64],
            p: f64,
            out: &mut Linearization,
        ) -> Result<(), ContError> {
            self.residual(u, p, &mut out.f)?;
            out.ju[0] = 2.0 * u[0];
            out.jp[0] = 2.0 * p;
            Ok(())
        }
    }

    /// The branch of the circle through (u, p) = (0.9, 0), first step 0.05, steps of at most
    /// `ds_max`, 200 at most.
    fn on_circle(ds_max: f64) -> Palc<Circle> {
        let s = ContSettings {
            ds0: 0.05,
            ds_max,
            max_steps: 200,
            ..ContSettings::default()
        };
        Palc::new(Circle, &[0.9], 0.0, &[], s).unwrap()
    }

    #[test]
    fn goes_round_the_folds_of_a_circle() {
        let mut c = on_circle(0.1);
        let mut pts = vec![];
        while let Step::Point(pt) = c.step().unwrap() {
            assert!((pt.u[0].powi(2) + pt.p.powi(2) - 1.0).abs() < 1e-9);
            pts.push(pt);
        }
        // It passes p = 1 (the fold) and comes back: p rises to 1 then falls.
        let pmax = pts.iter().map(|p| p.p).fold(f64::MIN, f64::max);
        assert!((pmax - 1.0).abs() < 0.01, "{pmax}");
        assert!(pts.iter().any(|p| p.u[0] < -0.5), "turned the fold");
        // The tangent's parameter component changes sign exactly once per fold passed.
        let flips = pts
            .windows(2)
            .filter(|w| w[0].tangent[1] * w[1].tangent[1] < 0.0)
            .count();
        assert!(flips >= 1);
    }

    /// On the circle: the point `correct_between` reaches at arclength s from a branch point
    /// is the one `correct_from` reaches (the same hyperplane), in fewer iterations when the
    /// two points it interpolates between lie close on either side.
    #[test]
    fn correct_between_reaches_the_point_of_correct_from_sooner() {
        let mut c = on_circle(0.3);
        let from = c.current().clone();
        let (lo, hi) = (
            c.correct_from(&from, 0.19).unwrap(),
            c.correct_from(&from, 0.21).unwrap(),
        );
        let direct = c.correct_point_from(&from, 0.2).unwrap();
        let between = c
            .correct_between(&from, 0.2, (&lo, 0.19), (&hi, 0.21), false)
            .unwrap();
        assert!((direct.u[0] - between.u[0]).abs() < 1e-10 && (direct.p - between.p).abs() < 1e-10);
        assert!((between.u[0].powi(2) + between.p.powi(2) - 1.0).abs() < 1e-10);
        assert!(
            between.iterations < direct.iterations,
            "{} vs {}",
            between.iterations,
            direct.iterations
        );
        // With the tangent, as a fold's location needs it.
        let t = c
            .correct_between(&from, 0.2, (&from, 0.0), (&hi, 0.21), true)
            .unwrap();
        assert!((t.p - direct.p).abs() < 1e-10 && t.tangent.len() == 2);
    }

    #[test]
    fn bad_settings_are_named() {
        let refused = |s: ContSettings| Palc::new(Circle, &[0.9], 0.0, &[], s).err().unwrap();
        let e = refused(ContSettings {
            ds0: -1.0,
            ..ContSettings::default()
        });
        assert!(e.to_string().contains("ds0"));
        let e = refused(ContSettings {
            p_min: 2.0,
            p_max: 1.0,
            ..ContSettings::default()
        });
        assert!(e.to_string().contains("p_max"));
        // A switch checks its scales as a start does: lengths and positive values.
        let s = ContSettings::default();
        for (u_b, dir, scale) in [
            (&[0.9][..], &[1.0][..], &[0.0][..]),
            (&[0.9], &[1.0, 0.0], &[]),
        ] {
            let e = Palc::switch(Circle, u_b, 0.0, dir, 0.01, scale, s.clone())
                .err()
                .unwrap();
            assert!(e.to_string().contains("u_b/dir/u_scale"), "{e}");
        }
    }
}
