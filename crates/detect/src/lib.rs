//! Special points along branches: test functions (`spectrum`), their location by bisection on
//! the branch (`locate`), and the detectors that walk a branch (`equilibria`, `orbits`), and the directions of
//! the branches born at a bifurcation (`switching`); two-parameter curves of special points
//! (`codim2`, one kind per file: `codim2::hopf`, `codim2::grazing`, and `codim2::minaug`, the
//! minimally augmented fold / period-doubling / pitchfork / Neimark-Sacker curves). Their
//! parameter derivatives are the central differences of `huntmap_continuation::central_difference`.

pub mod codim2;
pub mod equilibria;
pub mod locate;
pub mod orbits;
pub mod special;
pub mod spectrum;
pub mod switching;

pub use special::{Kind, SpecialPoint};
