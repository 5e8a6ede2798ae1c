//! `huntmap-testkit`: the fixtures the crates' tests share, in one place (a dev-dependency
//! only; nothing in it is part of a numerical crate's API).
//!
//! * [`systems`] — textbook systems with known answers, in the manner of diffsol's
//!   `test_models`: the harmonic oscillator ([`Harmonic`]), Van der Pol ([`VanDerPol`], with
//!   its period at mu = 1), the Hopf normal form ([`StuartLandau`]), a focus whose Hopf curve is a
//!   parabola ([`Focus`]), the dead-band oscillator
//!   ([`DeadBand`] with its closed-form motion [`DeadBandExact`], and the variant with an
//!   attracting energy level, [`AttractingDeadBand`]), an odd system with a pair of
//!   non-symmetric cycles ([`TwinCycles`]) and a flow that never returns ([`Drift`]);
//! * [`rng`] — small seeded generators, so that every randomised test sees the same cases;
//! * [`alloc`] — a counting global allocator for the tests that a hot path does not allocate;
//! * [`check`] — what assertions share: the largest difference of two vectors, the distance
//!   to the nearest of several, a caught panic's message.

#[doc(hidden)]
pub use huntmap_system as __system;

pub mod alloc;
pub mod check;
pub mod rng;
pub mod systems;

pub use alloc::{allocations, Counting};
pub use check::{distance_to_nearest, max_abs_diff, panic_message};
pub use rng::{SplitMix64, XorShift};
pub use systems::{
    apply, band_edge, AttractingDeadBand, DeadBand, DeadBandExact, Drift, Focus, Harmonic,
    SaddleNode, StuartLandau, TwinCycles, VanDerPol, VanDerPolDivergence, VDP1_PERIOD,
};
