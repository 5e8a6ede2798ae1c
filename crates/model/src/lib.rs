//! The three-axle locomotive bogie of "Hunting patterns and bifurcation characteristics of a
//! three-axle locomotive bogie system in the presence of the flange contact nonlinearity":
//! 9 degrees of freedom (frame lateral/yaw/roll, three wheelsets lateral/yaw), Kalker creep with
//! Shen-Hedrick-Elkins saturation, piecewise-linear flange force with a dead band.
//!
//! - `params`: the parameters (serde/TOML), presets `new` and `worn`;
//! - `contact`: Eqs.(1)-(9), one function per equation;
//! - `bogie`: Eqs.(10)-(12), the vector field, its exact Jacobian (dual numbers), the symmetry S,
//!   and the flange-contact surfaces y_wi = ±eta the grazing detectors watch (`flange_surfaces`).
//!   Eq.(10) is assembled once (`assemble`) from the contact forces of each wheelset; the
//!   variational equations' J·V differentiates those contact forces with four infinitesimals
//!   per wheelset (they depend on its y, ydot, psi, psidot alone) and carries only the linear
//!   rest with all columns, 2.3 times cheaper than the whole field over 18 infinitesimals,
//!   which the full Jacobian of the linear analysis still uses;
//! - `linear`: the linearisation about the centred equilibrium and the linear critical speed.
//!
//! Sign conventions: left/right follow Eq.(1) (the left wheel at +y); the impact classification
//! elsewhere follows Eq.(14) (y_wi = +eta is called a right-side impact).

pub mod bogie;
pub mod contact;
pub mod error;
pub mod linear;
pub mod params;
pub mod scalar;
pub mod state;

pub use bogie::{flange_surfaces, Bogie, Equations, FlangeSurface};
pub use error::ModelError;
pub use params::{Param, Params, Preset};
pub use state::DIM;
