//! Special points along branches: test functions (`spectrum`), their location by bisection on
//! the branch (`locate`), and the detectors that walk a branch (`equilibria`).

pub mod equilibria;
pub mod locate;
pub mod orbits;
pub mod special;
pub mod spectrum;

pub use special::{Kind, SpecialPoint};
