//! Two-parameter curves of special points, by pseudo-arclength continuation in the plane,
//! one kind of curve per file (the layout of BifurcationKit's codim2 folder):
//!
//! * [`hopf`] — Hopf curves of an equilibrium that stays put in the parameter plane: the zero
//!   set of the real part of the critical eigenvalue pair;
//! * [`grazing`] — grazing curves of periodic orbits: the closed orbit and a local extremum of
//!   a switching coordinate at its level;
//! * [`minaug`] — curves of singular fixed points of a map (folds, period doublings,
//!   pitchforks, Neimark-Sacker points): minimally augmented systems, the fixed-point
//!   equations plus one bordered test function of a [`Singularity`]'s test matrix (F_u + sigma
//!   I for a real multiplier 1 - sigma, the bialternate product DM ⊙ DM - I for a pair with
//!   product 1).
//!
//! What they share, the walk along a curve and the box test, is the leaf `walk`; this file
//! only declares the parts and re-exports their curves.

pub mod grazing;
pub mod hopf;
pub mod minaug;
mod walk;

pub use grazing::{grazing_curve, GrazingCurve, GrazingCurvePoint};
pub use hopf::{hopf_curve, HopfCurve, HopfCurvePoint};
pub use minaug::{
    singular_curve, singular_curve_of, SingularCurve, SingularCurvePoint, Singularity,
};
