//! The `[sweep]` table (the ramped axis and the direction of the ramps) and the `[refine]`
//! table (the tolerance of the class boundaries along the ramped axis).

use super::error::{key_err, SpecError, MIN_RELATIVE_SPACING};
use super::spec::{Axis, Which};
use super::table::Table;
use huntmap_model::error::{cut, short};

/// `[sweep]`: the ramped axis, and whether the primary ramp goes up (`up`) and each line is
/// also ramped back down (`both`).
pub(super) fn sweep(t: &mut Table) -> Result<(Which, bool, bool), SpecError> {
    let mut sw = t.table("sweep", false)?;
    let ramp = match sw.string("axis", Some("x"))?.as_str() {
        "x" => Which::X,
        "y" => Which::Y,
        other => {
            return Err(key_err(
                "sweep.axis",
                format!("{:?} must be \"x\" or \"y\"", cut(other)),
            ))
        }
    };
    let (up, both) = match sw.string("direction", Some("both"))?.as_str() {
        "up" => (true, false),
        "down" => (false, false),
        "both" => (true, true),
        other => {
            return Err(key_err(
                "sweep.direction",
                format!("{:?} must be \"up\", \"down\" or \"both\"", cut(other)),
            ))
        }
    };
    sw.done()?;
    Ok((ramp, up, both))
}

/// `[refine]`: the boundary tolerance along `ramp_axis` (0: no refinement).
pub(super) fn tolerance(t: &mut Table, ramp_axis: &Axis) -> Result<f64, SpecError> {
    let mut r = t.table("refine", false)?;
    let refine_tol = r.nonneg("tolerance", 0.0)?;
    r.done()?;
    if refine_tol > 0.0 && refine_tol >= ramp_axis.spacing() {
        return Err(key_err(
            "refine.tolerance",
            format!(
                "{} must be below the ramped axis' spacing {} (or 0 for off)",
                short(refine_tol),
                short(ramp_axis.spacing())
            ),
        ));
    }
    let finest = MIN_RELATIVE_SPACING * ramp_axis.from.abs().max(ramp_axis.to.abs());
    if refine_tol > 0.0 && refine_tol < finest {
        return Err(key_err(
            "refine.tolerance",
            format!(
                "{} is below what the ramped axis can resolve (at least {}, or 0 for off)",
                short(refine_tol),
                short(finest)
            ),
        ));
    }
    Ok(refine_tol)
}
