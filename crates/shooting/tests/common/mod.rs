//! Test fixtures: small systems whose periodic orbits are known, each returned with its
//! answer (period, point, multipliers), from `huntmap-testkit`; here only the Poincaré
//! section each is shot on.
#![allow(dead_code)]

use huntmap_shooting::PoincareSection;
#[allow(unused_imports)]
pub use huntmap_testkit::{
    apply, max_abs_diff, AttractingDeadBand as DeadBand, Drift, Harmonic, StuartLandau, TwinCycles,
    VanDerPol, VanDerPolDivergence, VDP1_PERIOD,
};

/// The Poincaré section a fixture's known orbit is shot on.
pub trait KnownSection {
    fn section() -> PoincareSection;
}

/// x = 0 crossed upwards.
impl KnownSection for VanDerPol {
    fn section() -> PoincareSection {
        PoincareSection::rising(0, 0.0)
    }
}

/// y = 0 crossed upwards (at x = √mu > 0).
impl KnownSection for StuartLandau {
    fn section() -> PoincareSection {
        PoincareSection::rising(1, 0.0)
    }
}

/// x = 0 crossed upwards (in the band, v = V).
impl KnownSection for DeadBand {
    fn section() -> PoincareSection {
        PoincareSection::rising(0, 0.0)
    }
}
