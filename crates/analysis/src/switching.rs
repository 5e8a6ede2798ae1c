//! Branch switching on the bogie: the period-1 orbit born at the Hopf point of the centred
//! equilibrium, the doubled orbit born at a period doubling, the asymmetric pair born at a
//! symmetry-breaking pitchfork; each as a [`Begin::Switch`] for [`follow_from`].

use crate::branches::{sigma_t, with_param, Begin};
use crate::error::AnalysisError;
use huntmap_continuation::{HalfPeriodProblem, PeriodicProblem, Problem};
use huntmap_detect::switching::{branch_direction, hopf_direction};
use huntmap_detect::SpecialPoint;
use huntmap_model::linear::{hopf_root, linear_critical_speed, spectral_abscissa};
use huntmap_model::state::{y_w, DIM, Y_T};
use huntmap_model::{Bogie, Param, Params};
use huntmap_shooting::{PoincareSection, ReturnMap, ShootingSettings};

fn bogie_at(base: &Params, axis: Param, p: f64) -> Result<Bogie, AnalysisError> {
    Ok(Bogie::new(with_param(base, axis, p)?))
}

/// The first Hopf point of the centred equilibrium in `axis` going from `a` to `b`: the
/// spectral abscissa changes sign (scanned in 200 steps), then Newton on the Hopf condition
/// to `tol` ([`hopf_root`]). In v, where v_L lies in the range, v_L itself as every command
/// reports it ([`linear_critical_speed`]).
pub fn hopf_point(
    base: &Params,
    axis: Param,
    a: f64,
    b: f64,
    tol: f64,
) -> Result<f64, AnalysisError> {
    if axis == Param::v && a < b {
        if let Ok(c) = linear_critical_speed(base, b) {
            if c.v_linear >= a && c.v_linear <= b {
                return Ok(c.v_linear);
            }
        }
    }
    let abscissa = |p: f64| -> Result<f64, AnalysisError> {
        Ok(spectral_abscissa(&with_param(base, axis, p)?)?.0)
    };
    let steps = 200;
    let (mut lo, mut f_lo) = (a, abscissa(a)?);
    for k in 1..=steps {
        let hi = a + (b - a) * k as f64 / steps as f64;
        let f_hi = abscissa(hi)?;
        if f_lo.signum() != f_hi.signum() {
            return hopf_root(&mut |p| abscissa(p), (lo, f_lo), (hi, f_hi), tol);
        }
        (lo, f_lo) = (hi, f_hi);
    }
    Err(format!(
        "the centred equilibrium has no Hopf point for {} between {a} and {b} (it stays {})",
        axis.name(),
        if f_lo < 0.0 { "stable" } else { "unstable" }
    )
    .into())
}

/// Scale of the unknowns on a branch born at small amplitude.
const SMALL: f64 = 1e-3;

/// The start of the branch born at the Hopf point `p_h` of the centred equilibrium: its first
/// orbit crosses sigma_t with max |x| = `amplitude` (to first order).
pub fn hopf_begin(
    base: &Params,
    axis: Param,
    p_h: f64,
    amplitude: f64,
) -> Result<Begin, AnalysisError> {
    let b = bogie_at(base, axis, p_h)?;
    let sec = sigma_t();
    let seed = hopf_direction(&b, &[0.0; DIM], &sec)?;
    let dir = sec.reduce(&seed.direction);
    // Hunting grows to amplitudes of the order of the flange clearance eta: the unknowns are
    // scaled like the linear mode with y_w1 at eta (else the arclength steps stay tiny).
    let eta = base.eta.abs().max(SMALL);
    let y1 = seed.direction[y_w(0)].abs().max(1e-3);
    let scale: Vec<f64> = dir.iter().map(|v| eta * v.abs().max(0.1) / y1).collect();
    // The scaled step eps predicts u = eps·dir/|dir/scale|: max-norm `amplitude` (dir has
    // max-norm 1).
    let len = dir
        .iter()
        .zip(&scale)
        .map(|(v, s)| (v / s).powi(2))
        .sum::<f64>()
        .sqrt();
    Ok(Begin::Switch {
        p: p_h,
        x_b: vec![0.0; DIM],
        dir,
        eps: amplitude * len,
        scale,
    })
}

/// The start of a branch switched onto at a special point, and the multiplier found there.
pub type Switched = Result<(Begin, f64), AnalysisError>;

/// The start of the doubled branch at a period doubling `sp` of a period-1 branch (continued
/// with two returns on the full map); `eps` is the first step relative to the orbit's size.
pub fn doubling_begin(base: &Params, axis: Param, sp: &SpecialPoint, eps: f64) -> Switched {
    begin_at(base, axis, sp, eps, sigma_t(), |map| {
        PeriodicProblem::new(map, axis, 1)
    })
}

/// The start of the asymmetric branch at a pitchfork `sp` of a symmetric branch (continued on
/// the full map): the eigenvector of DH for -1.
pub fn pitchfork_begin(base: &Params, axis: Param, sp: &SpecialPoint, eps: f64) -> Switched {
    let section = PoincareSection::falling(Y_T, 0.0);
    begin_at(base, axis, sp, eps, section, |map| {
        HalfPeriodProblem::new(map, axis, sigma_t())
    })
}

/// The start of the branch born at `sp` where the problem that `problem` builds on the return
/// map to `section` has the multiplier -1: the eigenvector for -1, `eps` relative to the
/// orbit's size; with the multiplier found.
fn begin_at<P: Problem>(
    base: &Params,
    axis: Param,
    sp: &SpecialPoint,
    eps: f64,
    section: PoincareSection,
    problem: impl FnOnce(ReturnMap<Bogie>) -> P,
) -> Switched {
    let b = bogie_at(base, axis, sp.param)?;
    let scale = crate::branches::orbit_scale(&b, &sigma_t().embed(&sp.u))?;
    let map = ReturnMap::new(b, section, &ShootingSettings::default())?;
    let (mu, w) = branch_direction(&mut problem(map), &sp.u, sp.param, -1.0)?;
    Ok((switch_at(sp, w, eps, scale), mu))
}

fn switch_at(sp: &SpecialPoint, w: Vec<f64>, eps: f64, scale: Vec<f64>) -> Begin {
    Begin::Switch {
        p: sp.param,
        x_b: sigma_t().embed(&sp.u),
        dir: w,
        eps,
        scale,
    }
}
