//! Where a continued period-1 branch begins (`huntmap continue`): the attractor found by
//! simulation, the orbit born at the Hopf point of the centred equilibrium, a point of an
//! earlier branch, or the branch born at one of its period doublings or pitchforks. The
//! numerical choices (the Hopf tolerance, the settling time, which formulation, which special
//! point) are made here, behind a typed request; the CLI only parses it.

use crate::branches::{section_point, start_orbit, with_param, Begin, Formulation};
use crate::error::AnalysisError;
use crate::switching::{doubling_begin, hopf_begin, hopf_point, pitchfork_begin};
use huntmap_detect::orbits::OrbitBranch;
use huntmap_detect::Kind;
use huntmap_model::state::hunting_start;
use huntmap_model::{Bogie, Param, Params};

/// Simulated time before the first return to sigma_t is taken as the start orbit's guess [s]:
/// hunting above the critical speed settles within it (the paper's transients are 40 s).
pub const SETTLE_S: f64 = 60.0;

/// The Hopf point is located to this fraction of the parameter (or absolutely below 1).
pub const HOPF_REL_TOL: f64 = 1e-9;

/// The default size of the first orbit of a switched branch (see [`StartRequest`]).
pub const SWITCH_SIZE: f64 = 2e-4;

/// Where the branch comes from.
#[derive(Clone, Debug)]
pub enum StartRequest {
    /// The attractor at `from`, simulated from y_w1 = 5 mm ([`hunting_start`]).
    Simulate { from: f64 },
    /// Branch switching at the Hopf point of the centred equilibrium between `from` and `to`;
    /// `size` is max |x| on sigma_t of the first orbit [m, rad, m/s].
    Hopf { from: f64, to: f64, size: f64 },
    /// The earlier branch's point nearest `from`, shot again at its parameter.
    Point { branch: OrbitBranch, from: f64 },
    /// The branch born at the earlier branch's special point of `kind` (period doubling or
    /// pitchfork) nearest `from`; `size` is the step relative to the orbit there.
    Switch {
        branch: OrbitBranch,
        kind: Kind,
        from: f64,
        size: f64,
    },
}

/// Which map the branch is continued on: `Auto` takes the half-period map when the start
/// orbit is symmetric (through its pitchfork), the full return map otherwise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FormulationChoice {
    #[default]
    Auto,
    Symmetric,
    Full,
}

impl FormulationChoice {
    /// `auto`, `symmetric` or `full`.
    pub fn parse(text: &str) -> Result<Self, AnalysisError> {
        match text {
            "auto" => Ok(Self::Auto),
            "symmetric" => Ok(Self::Symmetric),
            "full" => Ok(Self::Full),
            other => {
                Err(format!("--formulation {other:?}: expected auto, symmetric or full").into())
            }
        }
    }
}

/// The beginning of a branch: where, on which map, with how many returns to sigma_t (2 for
/// the doubled orbit), and a phrase saying where it starts.
#[derive(Clone, Debug)]
pub struct BranchStart {
    pub begin: Begin,
    pub formulation: Formulation,
    pub returns: usize,
    pub origin: String,
}

/// The beginning of the branch `request` asks for, continued in `axis` over `base`.
pub fn branch_start(
    base: &Params,
    axis: Param,
    request: &StartRequest,
    formulation: FormulationChoice,
) -> Result<BranchStart, AnalysisError> {
    let name = axis.name();
    let (from, guess) = match request {
        StartRequest::Hopf { from, to, size } => {
            let p_h = hopf_point(base, axis, *from, *to, HOPF_REL_TOL * from.abs().max(1.0))?;
            let begin = hopf_begin(base, axis, p_h, *size)?;
            // The orbit born at the Hopf point of the centred (symmetric) equilibrium is
            // symmetric.
            let formulation = match formulation {
                FormulationChoice::Auto | FormulationChoice::Symmetric => Formulation::Symmetric,
                FormulationChoice::Full => Formulation::Full,
            };
            return Ok(BranchStart {
                begin,
                formulation,
                returns: 1,
                origin: format!("the Hopf point {name} = {p_h:.6}"),
            });
        }
        StartRequest::Switch {
            branch,
            kind,
            from,
            size,
        } => {
            let sp = branch
                .special
                .iter()
                .filter(|s| s.kind == *kind)
                .min_by(|x, y| (x.param - from).abs().total_cmp(&(y.param - from).abs()))
                .ok_or_else(|| format!("the branch has no {} point", kind.name()))?;
            let (begin, mu, returns) = match kind {
                Kind::PeriodDoubling => {
                    let (b, mu) = doubling_begin(base, axis, sp, *size)?;
                    (b, mu, 2)
                }
                Kind::Pitchfork => {
                    let (b, mu) = pitchfork_begin(base, axis, sp, *size)?;
                    (b, mu, 1)
                }
                other => {
                    return Err(format!(
                        "a branch is switched at a period doubling or a pitchfork, not at a {}",
                        other.name()
                    )
                    .into())
                }
            };
            return Ok(BranchStart {
                begin,
                formulation: Formulation::Full,
                returns,
                origin: format!(
                    "the {} at {name} = {:.6} (multiplier {mu:.6})",
                    kind.name(),
                    sp.param
                ),
            });
        }
        StartRequest::Simulate { from } => {
            let p0 = with_param(base, axis, *from)?;
            let g = section_point(&Bogie::new(p0), &hunting_start(), SETTLE_S)
                .map_err(|e| format!("no hunting at {name} = {from}: {e}"))?;
            (*from, g)
        }
        StartRequest::Point { branch, from } => {
            let pt = branch
                .points
                .iter()
                .min_by(|x, y| (x.p - from).abs().total_cmp(&(y.p - from).abs()))
                .ok_or("the branch has no points")?;
            (pt.p, pt.x.clone())
        }
    };
    let b = Bogie::new(with_param(base, axis, from)?);
    let start = start_orbit(&b, &guess, from)?;
    let formulation = match formulation {
        FormulationChoice::Auto if start.symmetric => Formulation::Symmetric,
        FormulationChoice::Auto | FormulationChoice::Full => Formulation::Full,
        FormulationChoice::Symmetric if start.symmetric => Formulation::Symmetric,
        FormulationChoice::Symmetric => {
            return Err("--formulation symmetric: the start orbit is not symmetric".into())
        }
    };
    Ok(BranchStart {
        begin: Begin::At(start),
        formulation,
        returns: 1,
        origin: format!("{name} = {from}"),
    })
}
