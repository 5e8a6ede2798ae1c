//! `huntmap-shooting`: periodic orbits of a piecewise-smooth autonomous system x' = f(x) by
//! shooting on a Poincaré section, with their Floquet multipliers.
//!
//! A periodic orbit crossing the section Σ = {x_k = c} is a fixed point of the n-th return
//! map, P^n(x0) = x0, with period T = τ_n(x0). Newton solves it on the section's free
//! coordinates, with the Jacobian DP^n = (I − f e_kᵀ/f_k) Φ(T) from the fundamental matrix Φ
//! of the variational equations; the monodromy matrix M = Φ(T) gives the Floquet multipliers
//! (one trivially 1, the orbit stable when all others lie inside the unit circle).
//!
//! One module per step of the method:
//! * [`settings`] — [`ShootingSettings`] (tolerances, limits) and their validation;
//! * [`flow`] — [`Flow`]: φ_t(x) and Φ(t) by DOP853 on the variational system, over a fixed
//!   time or up to the n-th crossing of a section;
//! * [`section`] — [`PoincareSection`], the return map [`ReturnMap`] and its Jacobian;
//! * [`newton`] — [`SingleShooting`]: damped Newton for P^n(x) = x;
//! * [`multiple`] — [`MultipleShooting`]: m segments per period, for strongly unstable orbits;
//! * [`floquet`] — multipliers sorted by modulus, the trivial one, the half-period map
//!   H = S Φ(T/2) of symmetric orbits ([`huntmap_system::Symmetric`]);
//! * [`orbit`] — the result, [`PeriodicOrbit`] (serde);
//! * [`error`] — [`ShootingError`].
//!
//! The crate is generic over [`huntmap_system::Linearize`]: it knows nothing of the bogie.
//!
//! ```
//! use huntmap_shooting::{shoot, PoincareSection, ShootingSettings};
//! use huntmap_system::{Linearize, Mode, VectorField};
//!
//! /// Stuart–Landau: r' = r(μ − r²), θ' = ω (μ = 1, ω = 1), in Cartesian form.
//! struct Sl;
//! impl VectorField for Sl {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&self, _t: f64, x: &[f64], _m: Mode, f: &mut [f64]) {
//!         let g = 1.0 - x[0] * x[0] - x[1] * x[1];
//!         f[0] = g * x[0] - x[1];
//!         f[1] = x[0] + g * x[1];
//!     }
//! }
//! impl Linearize for Sl {
//!     fn rhs_and_jv(&self, t: f64, x: &[f64], m: Mode, v: &[f64], k: usize,
//!                   f: &mut [f64], jv: &mut [f64]) {
//!         self.rhs(t, x, m, f);
//!         let g = 1.0 - x[0] * x[0] - x[1] * x[1];
//!         let j = [g - 2.0 * x[0] * x[0], -1.0 - 2.0 * x[0] * x[1],
//!                  1.0 - 2.0 * x[0] * x[1], g - 2.0 * x[1] * x[1]];
//!         for c in 0..k {
//!             jv[c] = j[0] * v[c] + j[1] * v[k + c];
//!             jv[k + c] = j[2] * v[c] + j[3] * v[k + c];
//!         }
//!     }
//! }
//!
//! // The section y = 0 crossed upwards (x > 0 there); guess off the cycle.
//! let orbit = shoot(Sl, PoincareSection::rising(1, 0.0), &[0.6, 0.0], 1,
//!                   &ShootingSettings::default())?;
//! assert!((orbit.period - 2.0 * std::f64::consts::PI).abs() < 1e-9);
//! assert!((orbit.x0[0] - 1.0).abs() < 1e-9);
//! assert!(orbit.trivial_multiplier_error < 1e-8 && orbit.is_stable());
//! # Ok::<(), huntmap_shooting::ShootingError>(())
//! ```

pub mod error;
#[macro_use]
pub mod floquet;
pub mod flow;
pub mod multiple;
pub mod newton;
pub mod orbit;
pub mod plane;
pub mod section;
pub mod settings;
pub mod spectrum;

pub use error::ShootingError;
pub use flow::{Flow, FlowPoint};
pub use huntmap_ode::{DimensionMismatch, Direction, InvalidSetting};
pub use multiple::MultipleShooting;
pub use newton::SingleShooting;
pub use orbit::{HalfPeriod, PeriodicOrbit};
pub use plane::PoincareSection;
pub use section::{Return, ReturnMap};
pub use settings::ShootingSettings;
pub use spectrum::Complex;

use huntmap_system::Linearize;

/// The periodic orbit near `guess` through `section`, returning `n_returns` times per period:
/// single shooting when `settings.segments` is 1, multiple shooting otherwise. For repeated
/// solves (continuation) keep a [`SingleShooting`] or [`MultipleShooting`] instead.
pub fn shoot<F: Linearize>(
    field: F,
    section: PoincareSection,
    guess: &[f64],
    n_returns: usize,
    settings: &ShootingSettings,
) -> Result<PeriodicOrbit, ShootingError> {
    if settings.segments <= 1 {
        SingleShooting::new(field, section, *settings)?.solve(guess, n_returns)
    } else {
        MultipleShooting::new(field, section, *settings)?.solve(guess, n_returns)
    }
}
