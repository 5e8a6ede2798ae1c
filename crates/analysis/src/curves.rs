//! Two-parameter curves on the bogie: the Hopf curve of the centred equilibrium, v_L as a
//! function of a second parameter, traced by pseudo-arclength continuation in the plane
//! (`huntmap trace --kind hopf`).

use crate::switching::hopf_point;
use huntmap_continuation::ContSettings;
use huntmap_detect::codim2::{hopf_curve, HopfCurve};
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Param, Params};

/// The Hopf curve (axis, v) of the centred equilibrium for `axis` in [from, to], seeded at
/// `from` by the Hopf point in v within `v_range`.
pub fn bogie_hopf_curve(
    base: &Params,
    axis: Param,
    (from, to): (f64, f64),
    v_range: (f64, f64),
) -> Result<HopfCurve, String> {
    if axis == Param::v {
        return Err(
            "--axis: the Hopf curve is traced in (axis, v); choose an axis other than v".into(),
        );
    }
    let mut seed = base.clone();
    seed.set(axis, from).map_err(|e| e.to_string())?;
    let v0 = hopf_point(&seed, Param::v, v_range.0, v_range.1, 1e-6)?;
    let set = move |b: &mut Bogie, a: f64, v: f64| -> Result<(), String> {
        b.params.set(axis, a).map_err(|e| e.to_string())?;
        b.params.set(Param::v, v).map_err(|e| e.to_string())
    };
    let s = ContSettings {
        ds0: 0.01,
        ds_min: 1e-9,
        ds_max: 0.05,
        p_min: from.min(to),
        p_max: from.max(to),
        p_scale: from.abs().max(to.abs()).max(1e-12),
        newton_tol: 1e-9,
        direction: if to >= from { 1.0 } else { -1.0 },
        max_steps: 5000,
        ..ContSettings::default()
    };
    hopf_curve(
        Bogie::new(seed),
        set,
        &[0.0; DIM],
        (from, v0),
        v_range,
        v0.abs().max(1.0),
        s,
    )
    .map_err(|e| e.to_string())
}
