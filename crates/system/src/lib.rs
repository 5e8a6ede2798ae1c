//! The traits through which `ode`, `shooting` and `continuation` see a dynamical system
//! dx/dt = f(t, x), piecewise smooth across switching surfaces g_k(x) = 0.
//!
//! The bogie of the paper implements them in `huntmap-model`; the numerical crates are tested
//! on small systems with known answers that implement them too. Each capability is its own
//! trait: [`VectorField`] (dimension, right-hand side, switching surfaces), [`Linearize`]
//! (Jacobian-times-matrix for variational equations), [`Symmetric`] (the reflection S).

/// Which smooth piece of a piecewise-smooth field is active: bit `k` is set when switching
/// function `g_k` is taken as positive. A field without switching surfaces ignores it.
///
/// Each piece is evaluated as its own smooth function, extended past its boundary, so that an
/// integrator that stops on the surface and flips the bit keeps its order across the kink.
pub type Mode = u64;

/// The most switching functions a [`Mode`] can hold.
pub const MAX_SWITCH: usize = 64;

/// A vector field f(t, x) on R^n, piecewise smooth with switching functions g_k(x).
pub trait VectorField {
    /// State dimension n.
    fn dim(&self) -> usize;

    /// Writes f(t, x) on the smooth piece `mode` into `out` (length `dim()`).
    /// Must not allocate: integrators call it millions of times.
    fn rhs(&self, t: f64, x: &[f64], mode: Mode, out: &mut [f64]);

    /// Number of switching functions (at most [`MAX_SWITCH`]).
    fn n_switch(&self) -> usize {
        0
    }

    /// Switching function g_k(x), k < `n_switch()`. The piece changes where g_k changes sign.
    fn switch_fn(&self, _k: usize, _x: &[f64]) -> f64 {
        0.0
    }

    /// The rate of g_k along the flow, ∇g_k(x)·f, when the field knows it exactly (`f` is
    /// the field at `x`); `None` (the default) lets the integrator take a difference quotient
    /// of `switch_fn` along f.
    fn switch_rate(&self, _k: usize, _x: &[f64], _f: &[f64]) -> Option<f64> {
        None
    }

    /// For a field that carries tangent (variational) columns along with the state: how many
    /// (0 for a plain field). Integrators count the work of the two kinds apart.
    fn tangent_columns(&self) -> usize {
        0
    }
}

/// The mode in which `x` lies: bit k set iff g_k(x) > 0.
pub fn mode_of<F: VectorField + ?Sized>(f: &F, x: &[f64]) -> Mode {
    let mut m: Mode = 0;
    for k in 0..f.n_switch() {
        if f.switch_fn(k, x) > 0.0 {
            m |= 1 << k;
        }
    }
    m
}

/// Fields that can give the exact Jacobian J = df/dx applied to a block of tangent vectors.
pub trait Linearize: VectorField {
    /// Writes f(t, x) into `f_out` and J(t, x)·V into `jv_out`, where V (`v`) is an n×m matrix
    /// stored row-major (`v[i*m + j]`), on the smooth piece `mode`. `jv_out` is n×m row-major.
    /// Must not allocate for the m the integrators use (1 and n).
    #[allow(clippy::too_many_arguments)]
    fn rhs_and_jv(
        &self,
        t: f64,
        x: &[f64],
        mode: Mode,
        v: &[f64],
        m: usize,
        f_out: &mut [f64],
        jv_out: &mut [f64],
    );

    /// The full Jacobian (n×n row-major) on piece `mode`; default: J·I.
    fn jacobian(&self, t: f64, x: &[f64], mode: Mode, jac: &mut [f64]) {
        let n = self.dim();
        let mut eye = vec![0.0; n * n];
        for i in 0..n {
            eye[i * n + i] = 1.0;
        }
        let mut f = vec![0.0; n];
        self.rhs_and_jv(t, x, mode, &eye, n, &mut f, jac);
    }
}

/// Fields equivariant under a linear involution S: f(Sx) = S f(x).
pub trait Symmetric: VectorField {
    /// Writes S x into `out`.
    fn apply_symmetry(&self, x: &[f64], out: &mut [f64]);
}

/// A parameter lens: how a continuation sets its parameter on a field `F`. A closure
/// `FnMut(&mut F, f64) -> Result<(), String>` is a lens; so is the bogie's `Param`
/// (huntmap-model).
///
/// [`Lens::context`] is the rest of the parameter point the lens holds fixed: a problem that
/// caches an evaluation at (x, p) reuses it only while the context is unchanged too, so a
/// codim-2 problem that moves its second parameter ([`Plane::p2`]) never reads a stale cache.
pub trait Lens<F> {
    /// Sets the parameter on `field`; an error says why `value` is refused.
    fn set(&mut self, field: &mut F, value: f64) -> Result<(), String>;

    /// The value of the parameters the lens fixes besides the one it sets (none: 0).
    fn context(&self) -> f64 {
        0.0
    }
}

impl<F, T: FnMut(&mut F, f64) -> Result<(), String>> Lens<F> for T {
    fn set(&mut self, field: &mut F, value: f64) -> Result<(), String> {
        self(field, value)
    }
}

/// Two lenses as one, for curves in a parameter plane (p1, p2): [`Lens::set`] sets `first` to
/// the value it is given (p1, the continued parameter of the inner problem) and then `second`
/// to `p2`, which the codim-2 problems move between evaluations; `p2` is the lens' context.
#[derive(Clone, Debug)]
pub struct Plane<L1, L2> {
    pub first: L1,
    pub second: L2,
    pub p2: f64,
}

impl<F, L1: Lens<F>, L2: Lens<F>> Lens<F> for Plane<L1, L2> {
    fn set(&mut self, field: &mut F, value: f64) -> Result<(), String> {
        self.first.set(field, value)?;
        self.second.set(field, self.p2)
    }

    fn context(&self) -> f64 {
        self.p2
    }
}
