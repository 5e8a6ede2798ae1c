//! Periodic orbits as continuation problems on a Poincaré section x_k = c.
//!
//! - [`PeriodicProblem`]: fixed points of the n-th return map P^n,
//!   F(u, p) = reduce(P^n(embed(u); p)) - u on the n - 1 free coordinates u of the section;
//!   F_u = DP^n restricted to the section minus I, with DP^n from the monodromy (exact across
//!   switching surfaces, the field being continuous). The eigenvalues of F_u + I are the
//!   non-trivial Floquet multipliers.
//! - [`HalfPeriodProblem`]: symmetric orbits x(t + T/2) = S x(t) as fixed points of the
//!   half-period map H = S ∘ P_half.
//!
//! Both evaluate the residual with the plain flow (n equations) and integrate the variational
//! equations (n + n^2) only for F_u; F_p is a central difference of plain flows.

use crate::error::ContError;
use crate::problem::{central_difference, Linearization, Problem};
use huntmap_ode::{Dop853, Section, Settings, StopReason};
use huntmap_shooting::{PoincareSection, Return, ReturnMap};
use huntmap_system::{Lens, Linearize, Symmetric};

/// The n-th crossing of `section` from x0 with the plain flow: (state, time).
fn plain_return<F: Linearize + Clone>(
    field: &F,
    x0: &[f64],
    section: &PoincareSection,
    n_returns: usize,
    s: &Settings,
    t_max: f64,
    p: f64,
) -> Result<(Vec<f64>, f64), ContError> {
    let err = |reason: String| ContError::Evaluation { p, reason };
    let ode = |source| ContError::Integration { p, source };
    let mut st = Dop853::new(field.clone(), 0.0, x0, t_max, *s)
        .and_then(|st| {
            st.with_sections(vec![Section::terminal(
                section.index,
                section.value,
                section.direction,
            )])
        })
        .map_err(ode)?;
    let mut hits = 0;
    loop {
        match st.step().map_err(ode)? {
            StopReason::Event { section: 0, .. } => {
                hits += 1;
                if hits == n_returns {
                    return Ok((st.state().to_vec(), st.t()));
                }
            }
            StopReason::Done => {
                return Err(err(format!("no return to the section within {t_max} s")))
            }
            _ => {}
        }
    }
}

/// What both problems share: the variational return map of one section, the parameter lens,
/// the plain-flow settings and a cache of the last two variational evaluations, keyed on the state,
/// the parameter and the lens' context (a codim-2 problem's second parameter).
struct Core<F: Linearize, S> {
    map: ReturnMap<F>,
    set: S,
    n_returns: usize,
    dp_rel: f64,
    plain: Settings,
    t_max: f64,
    /// The last two variational returns, the newer first: a special point's location
    /// ends on its best trial, not always its last.
    cache: [Option<Cached>; 2],
}

/// A cached variational return: the state, parameter and lens context it was taken at.
type Cached = (Vec<f64>, f64, f64, Return);

impl<F: Linearize + Clone, S: Lens<F>> Core<F, S> {
    fn new(map: ReturnMap<F>, set: S, n_returns: usize) -> Self {
        Core {
            map,
            set,
            n_returns,
            dp_rel: 1e-6,
            plain: Settings {
                rtol: 1e-11,
                atol: 1e-12,
                max_steps: 10_000_000,
                ..Settings::default()
            },
            t_max: 1e4,
            cache: [None, None],
        }
    }

    fn at(&mut self, p: f64) -> Result<(), ContError> {
        self.set
            .set(self.map.flow_mut().field_mut(), p)
            .map_err(|reason| ContError::Evaluation { p, reason })
    }

    /// The cached variational return when it was taken from x0 at p in the lens' present
    /// context.
    fn cached(&self, x0: &[f64], p: f64) -> Option<&Return> {
        self.slot(x0, p)
            .and_then(|k| self.cache[k].as_ref())
            .map(|c| &c.3)
    }

    /// The cache slot holding the variational return from x0 at p in the lens' present context.
    fn slot(&self, x0: &[f64], p: f64) -> Option<usize> {
        let context = self.set.context();
        self.cache.iter().position(|c| {
            matches!(c, Some((cx, cp, cc, _)) if cx.as_slice() == x0 && *cp == p && *cc == context)
        })
    }

    /// Variational return from x0 at p (cached for the last two (x0, p, context)).
    fn variational(&mut self, x0: &[f64], p: f64) -> Result<&Return, ContError> {
        let hit = self.slot(x0, p);
        // The field is set to p on a hit too: callers read `field()` after this.
        self.at(p)?;
        let k = match hit {
            Some(k) => k,
            None => {
                let r = self
                    .map
                    .eval(x0, self.n_returns)
                    .map_err(|source| ContError::Shooting { p, source })?;
                self.cache.swap(0, 1);
                self.cache[0] = Some((x0.to_vec(), p, self.set.context(), r));
                0
            }
        };
        Ok(&self.cache[k].as_ref().expect("cached").3)
    }

    /// Plain return from x0 at p: (state, time).
    fn plain(&mut self, x0: &[f64], p: f64) -> Result<(Vec<f64>, f64), ContError> {
        self.at(p)?;
        if let Some(r) = self.cached(x0, p) {
            return Ok((r.point.x.clone(), r.point.t));
        }
        let field = self.map.flow().field().clone();
        let section = *self.map.section();
        plain_return(
            &field,
            x0,
            &section,
            self.n_returns,
            &self.plain,
            self.t_max,
            p,
        )
    }

    fn field(&self) -> &F {
        self.map.flow().field()
    }
}

/// The periodic-orbit problem of the n-th return map.
pub struct PeriodicProblem<F: Linearize, S> {
    core: Core<F, S>,
}

impl<F: Linearize + Clone, S: Lens<F>> PeriodicProblem<F, S> {
    pub fn new(map: ReturnMap<F>, set: S, n_returns: usize) -> Self {
        PeriodicProblem {
            core: Core::new(map, set, n_returns),
        }
    }

    /// Returns to the section per period.
    pub fn n_returns(&self) -> usize {
        self.core.n_returns
    }

    /// The section.
    pub fn section(&self) -> &PoincareSection {
        self.core.map.section()
    }

    /// The variational return (P^n, period, fundamental matrix, DP^n) from the section point
    /// with free coordinates u, at p.
    pub fn orbit(&mut self, u: &[f64], p: f64) -> Result<&Return, ContError> {
        let x0 = self.embed(u);
        self.core.variational(&x0, p)
    }

    /// The full section point of u.
    pub fn embed(&self, u: &[f64]) -> Vec<f64> {
        self.core.map.section().embed(u)
    }

    /// The shooting flow (for half-period maps and symmetry checks).
    pub fn flow_mut(&mut self) -> &mut huntmap_shooting::Flow<F> {
        self.core.map.flow_mut()
    }

    /// The field at the parameter last evaluated.
    pub fn field(&self) -> &F {
        self.core.field()
    }

    /// The parameter lens (a codim-2 problem moves its second parameter through it).
    pub fn lens_mut(&mut self) -> &mut S {
        &mut self.core.set
    }

    /// The period (of `n_returns` returns) of the orbit through u at p by the plain flow
    /// (the cached variational return where it has one for (u, p)).
    pub fn plain_period(&mut self, u: &[f64], p: f64) -> Result<f64, ContError> {
        let x0 = self.embed(u);
        Ok(self.core.plain(&x0, p)?.1)
    }

    fn image(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        let x0 = self.embed(u);
        let (x, _) = self.core.plain(&x0, p)?;
        Ok(self.core.map.section().reduce(&x))
    }
}

/// What both section problems provide: the image of u on the section (plain flow) and the
/// derivative of that map on the section (variational flow). The zero problem
/// F(u, p) = image(u, p) - u and its Jacobians are built from them once, in `fixed_point_*`.
trait SectionMap {
    fn image(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError>;
    /// D(image)/du on the section, (n-1)×(n-1) row-major.
    fn reduced_derivative(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError>;
    fn dp_rel(&self) -> f64;
}

fn fixed_point_residual<T: SectionMap>(
    t: &mut T,
    u: &[f64],
    p: f64,
    f: &mut [f64],
) -> Result<(), ContError> {
    let img = t.image(u, p)?;
    for i in 0..u.len() {
        f[i] = img[i] - u[i];
    }
    Ok(())
}

/// F, F_u = D(image) - I and F_p by a central difference of plain flows.
fn fixed_point_jacobian<T: SectionMap>(
    t: &mut T,
    u: &[f64],
    p: f64,
    out: &mut Linearization,
) -> Result<(), ContError> {
    let m = u.len();
    let rel = t.dp_rel();
    central_difference(p, rel, &mut out.jp[..m], |q, image| {
        image.copy_from_slice(&t.image(u, q)?);
        Ok(())
    })?;
    let dmap = t.reduced_derivative(u, p)?;
    let img = t.image(u, p)?;
    for i in 0..m {
        out.f[i] = img[i] - u[i];
        for j in 0..m {
            out.ju[i * m + j] = dmap[i * m + j] - if i == j { 1.0 } else { 0.0 };
        }
    }
    Ok(())
}

impl<F: Linearize + Clone, S: Lens<F>> SectionMap for PeriodicProblem<F, S> {
    fn image(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        PeriodicProblem::image(self, u, p)
    }
    fn reduced_derivative(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        let n = self.core.map.dim();
        let jac = self.orbit(u, p)?.jacobian.clone();
        Ok(self.core.map.section().reduce_matrix(&jac, n))
    }
    fn dp_rel(&self) -> f64 {
        self.core.dp_rel
    }
}

/// The zero problem F(u, p) = image(u, p) - u of a [`SectionMap`] on its n-1 section
/// coordinates (one impl for both section problems; `$bounds` are the field's).
macro_rules! fixed_point_problem {
    ($problem:ident, $($bounds:tt)+) => {
        impl<F: $($bounds)+, S: Lens<F>> Problem for $problem<F, S> {
            fn dim(&self) -> usize {
                self.core.map.dim() - 1
            }
            fn residual(&mut self, u: &[f64], p: f64, f: &mut [f64]) -> Result<(), ContError> {
                fixed_point_residual(self, u, p, f)
            }
            fn jacobian(&mut self, u: &[f64], p: f64, out: &mut Linearization) -> Result<(), ContError> {
                fixed_point_jacobian(self, u, p, out)
            }
        }
    };
}

fixed_point_problem!(PeriodicProblem, Linearize + Clone);

/// Symmetric periodic orbits, x(t + T/2) = S x(t), as fixed points of the half-period map
/// H = S ∘ P_half, where P_half takes a point of the section x_k = c (crossed in one direction)
/// to the next crossing of the same plane in the opposite direction (S = -I, c = 0).
/// F(u, p) = reduce(H(embed(u))) - u.
///
/// H is regular where the full return map is not: at a symmetry-breaking pitchfork an
/// eigenvalue of DH passes -1 (the full map's +1), so this formulation continues the symmetric
/// branch straight through it; its eigenvalues squared are the full map's multipliers.
pub struct HalfPeriodProblem<F: Linearize, S> {
    /// The variational map of the opposite-direction section.
    core: Core<F, S>,
    /// The section u lives on.
    pub section: PoincareSection,
}

impl<F: Linearize + Symmetric + Clone, S: Lens<F>> HalfPeriodProblem<F, S> {
    /// `map` must be the return map of the opposite-direction section; `section` the one u lives on.
    pub fn new(map: ReturnMap<F>, set: S, section: PoincareSection) -> Self {
        HalfPeriodProblem {
            core: Core::new(map, set, 1),
            section,
        }
    }

    fn mirror(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        self.core.field().apply_symmetry(x, &mut out);
        out
    }

    /// S applied to each column of an n×n row-major matrix.
    fn mirror_columns(&self, m: &[f64], n: usize) -> Vec<f64> {
        let mut out = vec![0.0; n * n];
        for j in 0..n {
            let col: Vec<f64> = (0..n).map(|i| m[i * n + j]).collect();
            for (i, v) in self.mirror(&col).into_iter().enumerate() {
                out[i * n + j] = v;
            }
        }
        out
    }

    /// H(x0) (on the section of u), DH (n×n row-major), the half period, and S·Phi(T/2)
    /// (n×n row-major, whose eigenvalue nearest +1 is the trivial one).
    pub fn half_map(
        &mut self,
        u: &[f64],
        p: f64,
    ) -> Result<(Vec<f64>, Vec<f64>, f64, Vec<f64>), ContError> {
        let x0 = self.section.embed(u);
        let n = x0.len();
        let r = self.core.variational(&x0, p)?.clone();
        Ok((
            self.mirror(&r.point.x),
            self.mirror_columns(&r.jacobian, n),
            r.point.t,
            self.mirror_columns(&r.point.fundamental, n),
        ))
    }

    /// The field at the parameter last evaluated.
    pub fn field(&self) -> &F {
        self.core.field()
    }

    /// The parameter lens (see [`PeriodicProblem::lens_mut`]).
    pub fn lens_mut(&mut self) -> &mut S {
        &mut self.core.set
    }

    /// The full section point of u.
    pub fn embed(&self, u: &[f64]) -> Vec<f64> {
        self.section.embed(u)
    }

    /// The period of the symmetric orbit through u at p, twice the half-period map's time by
    /// the plain flow (the cached variational return where it has one for (u, p)).
    pub fn plain_period(&mut self, u: &[f64], p: f64) -> Result<f64, ContError> {
        let x0 = self.section.embed(u);
        Ok(2.0 * self.core.plain(&x0, p)?.1)
    }

    fn image(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        let x0 = self.section.embed(u);
        let (x, _) = self.core.plain(&x0, p)?;
        Ok(self.section.reduce(&self.mirror(&x)))
    }
}

impl<F: Linearize + Symmetric + Clone, S: Lens<F>> SectionMap for HalfPeriodProblem<F, S> {
    fn image(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        HalfPeriodProblem::image(self, u, p)
    }
    fn reduced_derivative(&mut self, u: &[f64], p: f64) -> Result<Vec<f64>, ContError> {
        let (_, dh, _, _) = self.half_map(u, p)?;
        let n = self.core.map.dim();
        Ok(self.section.reduce_matrix(&dh, n))
    }
    fn dp_rel(&self) -> f64 {
        self.core.dp_rel
    }
}

fixed_point_problem!(HalfPeriodProblem, Linearize + Symmetric + Clone);
