//! Special points along branches: test functions (`spectrum`), their location by bisection on
//! the branch (`locate`), and the detectors that walk a branch (`equilibria`, `orbits`), and the directions of
//! the branches born at a bifurcation (`switching`).

pub mod codim2;
pub mod equilibria;
pub mod locate;
pub mod orbits;
pub mod special;
pub mod spectrum;
pub mod switching;

pub use special::{Kind, SpecialPoint};
