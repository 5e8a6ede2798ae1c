//! `huntmap-ode`: the integrator under the bogie's shooting and continuation.
//!
//! * [`Dop853`] — Dormand–Prince 8(5,3) with Hairer's step-size control and 7th-order dense
//!   output, stepping on demand (no callbacks): each [`Dop853::step`] call takes one accepted
//!   step, or returns the next queued report ([`StopReason`]).
//! * Piecewise-smooth fields ([`huntmap_system::VectorField`] with switching functions): the
//!   stepper integrates each piece as its own smooth field, stops exactly on a switching
//!   surface (the step is redone, shortened to the crossing), flips the mode bit and restarts,
//!   so that it keeps its order across the kink. Grazing excursions across a surface within
//!   one step are caught (bracketed minimisation of g_k on the dense output).
//! * Poincaré sections ([`Section`], coordinate planes `x[i]` = c): crossings are located on the
//!   dense output to `event_tol` in t; a *terminal* section stops the integration on itself.
//! * [`Tangent`] — the variational equations (x, V)' = (f, J·V) as a vector field, for flow
//!   Jacobians and monodromy matrices.
//!
//! Failures are values ([`OdeError`]), never panics; `step()` never allocates.
//!
//! Modules, one per part of the method: [`tableau`] (coefficients), [`settings`], [`error`],
//! [`events`] (sections, crossing tests, root finder), [`dop853`] (the stepper, itself one
//! file per part, each with its own state beside a shared one: the Runge–Kutta core and
//! step-size control, dense output, the Hermite screen, switching surfaces, sections,
//! statistics), [`variational`], [`work`] (process-wide counters).
//!
//! # Shooting to a Poincaré section
//!
//! Integrate the augmented system to a terminal section with `t_end = ∞` (`max_steps` is the
//! guard); the state returned is on the section, with the flow Jacobian beside it:
//!
//! ```
//! use huntmap_ode::{Direction, Dop853, Section, Settings, Tangent};
//! use huntmap_system::{Linearize, Mode, VectorField};
//!
//! struct Osc; // x'' = -x
//! impl VectorField for Osc {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&self, _t: f64, x: &[f64], _m: Mode, out: &mut [f64]) {
//!         out[0] = x[1];
//!         out[1] = -x[0];
//!     }
//! }
//! impl Linearize for Osc {
//!     fn rhs_and_jv(&self, t: f64, x: &[f64], m: Mode, v: &[f64], k: usize,
//!                   f: &mut [f64], jv: &mut [f64]) {
//!         self.rhs(t, x, m, f);
//!         for j in 0..k {
//!             jv[j] = v[k + j];
//!             jv[k + j] = -v[j];
//!         }
//!     }
//! }
//!
//! let tan = Tangent::full(Osc);
//! let z0 = tan.initial_state(&[1.0, 0.0])?;          // [x0; I]
//! let settings = Settings { rtol: 1e-12, atol: 1e-12, blowup_dim: 2, ..Settings::default() };
//! let mut ode = Dop853::new(tan, 0.0, &z0, f64::INFINITY, settings)?
//!     // v = x[1] falling through 0: once per period (the start, on it, does not count).
//!     .with_sections(vec![Section::terminal(1, 0.0, Direction::Falling)])?;
//! let period = ode.step_to_event(0)?.expect("returns");
//! assert!((period - 2.0 * std::f64::consts::PI).abs() < 1e-10);
//! let (x, monodromy) = ode.field().split(ode.state());
//! assert!((x[0] - 1.0).abs() < 1e-10 && (monodromy[0] - 1.0).abs() < 1e-9);
//! // Shoot again from another point: reset() makes the run a function of (t, x) alone.
//! ode.reset(0.0, &z0)?;
//! # Ok::<(), huntmap_ode::OdeError>(())
//! ```
//!
//! Things to know:
//! * Non-terminal events are reported with the stepper already at the end of the step; their
//!   state is [`Dop853::event_state`] (dense output). After a terminal event or a switch the
//!   stepper's state *is* the event state.
//! * A section the state lies on at the start (or after landing on it) does not fire there.
//! * [`Settings::blowup`] applies to every component unless [`Settings::blowup_dim`] limits
//!   it (set it to n for [`Tangent`] states, whose V block may grow large).
//! * Switching functions may read only `x[..switch_dim]` when [`Settings::switch_dim`] is set
//!   (set it to n for [`Tangent`] states: the switch tests then interpolate n components of the
//!   dense output instead of n + n²).
//! * A switching surface crossed and recrossed within one step is found even when no sample
//!   point falls inside the excursion, down to excursions of about `event_tol` in t: where
//!   the samples of g_k come close to zero, g_k is minimised on the dense output. An exact
//!   tangency is decided by the computed solution: it may give a pair of switches at the
//!   touch, which then lies within the integration error of the surface.
//! * After changing parameters through [`Dop853::field_mut`], f is re-evaluated before the
//!   next step; call [`Dop853::reset`] to restart cleanly from a new state.

pub mod dop853;
pub mod error;
pub mod events;
pub mod settings;
pub mod tableau;
pub mod variational;
pub mod work;

pub use dop853::{Dop853, Stats, StopReason};
pub use error::{DimensionMismatch, InvalidSetting, OdeError};
pub use events::{Direction, Section};
pub use settings::Settings;
pub use variational::Tangent;
pub use work::{work, Work};
