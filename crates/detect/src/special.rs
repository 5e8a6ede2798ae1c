//! Special points of a branch: their kinds and what is stored of them.

use serde::{Deserialize, Serialize};

/// The kinds of special points (a closed enum).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// A real multiplier through +1 (periodic orbit) or a real eigenvalue through 0 (equilibrium),
    /// where the branch turns back in the parameter.
    Fold,
    /// A real multiplier through -1.
    PeriodDoubling,
    /// A symmetric orbit loses its symmetry: a real multiplier of H = S·phi_{T/2} through -1.
    Pitchfork,
    /// A complex pair of multipliers through the unit circle.
    NeimarkSacker,
    /// A local extremum of y_wi on the orbit reaches |y_wi| = eta.
    Grazing,
    /// A complex pair of eigenvalues of an equilibrium through the imaginary axis.
    Hopf,
    /// A real multiplier through +1 where the branch does not turn back: a branch point (on the
    /// full map, a symmetric orbit's pitchfork), or, at a grazing, the multipliers jumping
    /// across +1 (the map is only C^1 there).
    BranchPoint,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fold => "fold",
            Kind::PeriodDoubling => "period-doubling",
            Kind::Pitchfork => "pitchfork",
            Kind::NeimarkSacker => "neimark-sacker",
            Kind::Grazing => "grazing",
            Kind::Hopf => "hopf",
            Kind::BranchPoint => "branch-point",
        }
    }
}

/// A located special point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpecialPoint {
    pub kind: Kind,
    /// The parameter value.
    pub param: f64,
    /// Width of the final bracket in the parameter.
    pub precision: f64,
    /// The unknowns of the problem at the point.
    pub u: Vec<f64>,
    /// Index of the branch point after which it lies.
    pub index: usize,
    /// Wheelset (0, 1, 2) for grazing.
    pub wheelset: Option<usize>,
    /// Eigenvalues or multipliers at the point, (re, im), largest modulus / real part first.
    pub spectrum: Vec<(f64, f64)>,
    /// The test function jumped across zero instead of passing through it: no multiplier is
    /// near the critical value at the located point (the multipliers leapt across it at a
    /// grazing, where the return map is only C^1). The point marks a discontinuous change of
    /// the spectrum, not a smooth bifurcation.
    #[serde(default)]
    pub jump: bool,
}
