//! The critical disturbance amplitude: at one design and speed, the smallest amplitude A_min of
//! a disturbance x0 = A·d (d a named direction in state space: the leading wheelset displaced
//! laterally, all wheelsets displaced, a lateral velocity kick, or any state vector) from which
//! the bogie goes on to sustained hunting instead of returning to the centred state.
//!
//! Between the fold of the period-1 family (the nonlinear critical speed v_N) and the Hopf point
//! of the centred equilibrium (the linear critical speed v_L) the centred state and hunting
//! coexist; the boundary of the centred state's basin is the stable manifold of the unstable
//! period-1 orbit on the branch born at the Hopf point (subcritical, it runs down from v_L to
//! the fold and turns back up as the stable hunting). So:
//! - above v_L the centred state is unstable: A_min = 0, nothing is simulated;
//! - below v_N there is no period-1 hunting to reach: A_min does not exist (one simulation
//!   from the largest amplitude allowed says where that disturbance ends);
//! - in between, the unstable orbit (the separatrix) is computed by continuation from the Hopf
//!   point and shooting at v, and its extent in the disturbed coordinate (max over the orbit
//!   of the coefficient of d) is the first amplitude tried. From there a walk in ratios of
//!   `ratio` brackets the first amplitude that hunts, and bisection on a log scale narrows the
//!   bracket to `rel_tol`; at most `max_simulations` simulations in all.
//!
//! # The fate of one simulation
//! The motion from A·d is integrated in chunks of `chunk` seconds; m_k is the largest |y_wi|
//! of chunk k, U the largest |y_wi| on the unstable orbit, H that of the period-1 hunting at v.
//! From the second chunk on (the first one holds the kick's fast transient):
//! - **centred** when m_k < U/2 and m_k < m_(k-1): the fast modes have died out, so the motion
//!   is near the plane of the weakly damped hunting mode, where the basin boundary is the
//!   unstable orbit itself; at half its size and shrinking, the motion is inside;
//! - **hunting** when m_k and m_(k-1) are both above (U + H)/2, nearer the hunting than the
//!   separatrix, and m_k >= 0.99·m_(k-1) (not decaying);
//! - **derailed** when |y_wi| exceeds the derailment limit (an unsafe outcome, like hunting);
//! - **undecided** when `cap` seconds pass without either (the motion lingers on the
//!   separatrix: the amplitude is A_min to within the bracket).
//!
//! The basin need not be a star about the centre along d: a larger disturbance may return to
//! the centre again (at 95 m/s the leading-wheelset kicks of 15 mm hunt and of 20 mm do not).
//! A_min is the smallest hunting amplitude the walk meets; a hunting window narrower than one
//! `ratio` step below it can be missed (a smaller `ratio` finds it).

//!
//! One file a step: the settings with their defaults and ranges (`settings`), the family of the
//! disturbance (`family`), the band (`band`), the separatrix at one speed (`separatrix`), the
//! fate of one simulation (`fate`), the orbit check (`orbit_check`), the answer with its notes
//! (`outcome`), the walk and bisection (`search`), a curve along v (`curve`), the trajectories
//! of the basin pictures (`trajectories`) and a scan's line (`scan_line`). Each imports only the
//! steps before it.

mod band;
mod curve;
mod family;
mod fate;
mod orbit_check;
mod outcome;
mod scan_line;
mod search;
mod separatrix;
mod settings;
mod trajectories;

pub use band::{band, Band};
pub use curve::{disturbance_curve, DisturbanceCurve, DisturbanceCurveRequest};
pub use family::{Family, FamilyError};
pub use fate::{fate, Fate};
pub use orbit_check::OrbitCheck;
pub use outcome::{Disturbance, Note, Trial};
pub use scan_line::{from_objective, scan_line};
pub use search::{disturbance, disturbance_at};
pub use separatrix::{separatrix, Separatrix};
pub use settings::*;
pub use trajectories::{basin_sides, trajectories, BasinSides, PICTURE_DT, PICTURE_T_END};
