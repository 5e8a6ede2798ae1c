//! The paper's n-p-q classification of a recorded attractor, per wheelset (DESIGN.md):
//! n = number of distinct sigma_t points in one period; p = impacts at y_wi = -eta (left side
//! in the sense of Eq.(14)), q = impacts at y_wi = +eta (right side), in that period.
//! SHM: decays to the centre line. n-0-0: periodic without flange contact. S/AS: the orbit is
//! (not) its own mirror image, x(t + T/2) = S x(t). The paper's gray class is split into
//! quasi-periodic and chaotic by the largest Lyapunov exponent; `unresolved` when neither a
//! period nor an exponent can be had; `diverged` when the bogie left the track.
//!
//! Left/right: Eq.(1) puts the left wheel at +y while Eq.(14) calls y_wi = +eta the right side;
//! the classification follows Eq.(14).

use crate::error::ScanError;
use crate::period::{detect_period, distance, scales};
use crate::recording::{Impact, Outcome, Recording, SectionPoint, Side, STEP_LIMIT};
use huntmap_model::state::*;
use serde::{Deserialize, Serialize};

/// Tolerances of the classification.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClassifySettings {
    /// Largest period (number of sigma_t points) recognised.
    pub n_max: usize,
    /// Two sigma_t points are the same when their scaled distance is below this.
    pub period_tol: f64,
    /// max |y_wi| below this over the whole record is stationary (SHM) [m].
    pub stationary_amplitude: f64,
    /// A largest Lyapunov exponent above this is chaos [1/s].
    pub chaos_threshold: f64,
}

impl Default for ClassifySettings {
    fn default() -> Self {
        ClassifySettings {
            n_max: 16,
            period_tol: 1e-4,
            stationary_amplitude: 1e-6,
            chaos_threshold: 0.1,
        }
    }
}

impl ClassifySettings {
    pub fn validate(&self) -> Result<(), ScanError> {
        let bad = |field, value, reason| {
            Err(ScanError::InvalidSetting {
                field,
                value,
                reason,
            })
        };
        if self.n_max == 0 || self.n_max > 1000 {
            return bad("n_max", self.n_max as f64, "must be between 1 and 1000");
        }
        if !(self.period_tol > 0.0 && self.period_tol < 1.0) {
            return bad("period_tol", self.period_tol, "must lie in (0, 1)");
        }
        if !(self.stationary_amplitude > 0.0 && self.stationary_amplitude.is_finite()) {
            return bad(
                "stationary_amplitude",
                self.stationary_amplitude,
                "must be a positive number",
            );
        }
        if !(self.chaos_threshold >= 0.0 && self.chaos_threshold.is_finite()) {
            return bad(
                "chaos_threshold",
                self.chaos_threshold,
                "must be a number >= 0",
            );
        }
        Ok(())
    }
}

/// The kind of attractor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// Stationary hunting motion: decays to the centre line.
    Stationary,
    /// Periodic with period n (n sigma_t points).
    Periodic,
    QuasiPeriodic,
    Chaotic,
    Unresolved,
    Diverged,
    /// Still near the centre line when the time allowed for leaving it ran out, while the
    /// centred equilibrium is unstable (growth rate in [`Attractor::growth`]): not SHM.
    UnstableEquilibrium,
}

/// One wheelset's class.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WheelsetClass {
    /// "1-2-2", "SHM", "1-0-0", "quasi-periodic", "chaotic", "unresolved", "diverged".
    pub symbol: String,
    /// Left-side impacts per period (y_wi = -eta).
    pub p: Option<usize>,
    /// Right-side impacts per period (y_wi = +eta).
    pub q: Option<usize>,
    /// The whole orbit is symmetric (x(t+T/2) = S x(t)); None where it has no meaning.
    pub symmetric: Option<bool>,
    /// ydot_wi at the right-side impacts of one period, largest magnitude first [m/s].
    pub impact_velocities_right: Vec<f64>,
    /// ydot_wi at the left-side impacts of one period, largest magnitude first [m/s].
    pub impact_velocities_left: Vec<f64>,
    /// max |y_wi| over the record [m].
    pub max_abs_y: f64,
}

/// The classified attractor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Attractor {
    pub kind: Kind,
    /// Period in sigma_t points, for periodic attractors.
    pub n: Option<usize>,
    /// Period [s].
    pub period: Option<f64>,
    /// Symmetric (S) or asymmetric (AS), for periodic attractors.
    pub symmetric: Option<bool>,
    pub wheelsets: Vec<WheelsetClass>,
    /// Largest Lyapunov exponent [1/s].
    pub lyapunov: Option<f64>,
    /// ydot_t at the sigma_t points of one period (all recorded ones if not periodic) [m/s].
    pub sigma_t: Vec<f64>,
    /// Why the run diverged.
    pub diverged: Option<String>,
    /// Growth rate of the centred equilibrium's least stable mode [1/s], where it was
    /// computed (for motion ending near the centre line).
    pub growth: Option<f64>,
}

impl Attractor {
    /// The attractor "unstable equilibrium": the motion stayed near the centre line for the
    /// time allowed although the centred equilibrium grows at `growth` [1/s].
    pub fn unstable_equilibrium(growth: f64, max_abs_y: [f64; 3]) -> Attractor {
        Attractor {
            kind: Kind::UnstableEquilibrium,
            n: None,
            period: None,
            symmetric: None,
            wheelsets: (0..3)
                .map(|i| WheelsetClass {
                    symbol: "unstable equilibrium".into(),
                    p: None,
                    q: None,
                    symmetric: None,
                    impact_velocities_right: vec![],
                    impact_velocities_left: vec![],
                    max_abs_y: max_abs_y[i],
                })
                .collect(),
            lyapunov: None,
            sigma_t: vec![],
            diverged: None,
            growth: Some(growth),
        }
    }
    /// Largest max |y_wi| of the three wheelsets [m].
    pub fn amplitude(&self) -> f64 {
        self.wheelsets.iter().fold(0.0, |m, w| m.max(w.max_abs_y))
    }
}

fn sorted_by_magnitude(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(|a, b| b.abs().total_cmp(&a.abs()));
    v
}

/// True when the sigma_t amplitudes shrink steadily (a slowly decaying oscillation).
fn decaying(points: &[SectionPoint]) -> bool {
    let a: Vec<f64> = points.iter().map(|p| p.x[VY_T].abs()).collect();
    a.len() >= 4 && a.windows(2).all(|w| w[1] < w[0]) && a[a.len() - 1] < 0.9 * a[0]
}

/// Extrema of y_w1 below this [m] are the integrator's round-off, not motion: a decayed
/// record sits there (sigma_t values of 1e-13) with the default atol of 1e-10, and their
/// growth over the record says nothing (a scan tells an unstable centred state by its
/// eigenvalues instead).
pub const NOISE_FLOOR: f64 = 1e-9;

/// True when the leading wheelset's extrema grow over the record (by more than 5 %) and end
/// above the round-off level [`NOISE_FLOOR`].
fn growing(rec: &Recording) -> bool {
    let e: Vec<f64> = rec
        .extrema
        .iter()
        .filter(|(_, i, _)| *i == 0)
        .map(|(_, _, y)| y.abs())
        .collect();
    if e.len() < 8 {
        return false;
    }
    let k = e.len() / 4;
    let first = e[..k].iter().sum::<f64>() / k as f64;
    let last = e[e.len() - k..].iter().sum::<f64>() / k as f64;
    last > 1.05 * first && last > NOISE_FLOOR
}

/// Fewer sigma_t points than this in a record that shows no period cannot tell an aperiodic
/// attractor from a slow approach to a periodic one (it tests periods up to 4 only on 3 pairs),
/// nor give an exponent worth splitting the gray class on: the record is too short, and the
/// attractor `unresolved`.
pub const MIN_POINTS_TO_DECIDE: usize = 8;

/// Classifies a simulation outcome.
pub fn classify(outcome: &Outcome, c: &ClassifySettings) -> Attractor {
    match outcome {
        Outcome::Diverged {
            reason, partial, ..
        } if reason.starts_with(STEP_LIMIT) => uniform(Kind::Unresolved, "unresolved", partial),
        Outcome::Diverged {
            reason, partial, ..
        } => {
            let mut a = uniform(Kind::Diverged, "diverged", partial);
            a.diverged = Some(reason.clone());
            a
        }
        Outcome::Finished(rec) => classify_recording(rec, c),
    }
}

fn uniform(kind: Kind, symbol: &str, rec: &Recording) -> Attractor {
    Attractor {
        kind,
        n: None,
        period: None,
        symmetric: None,
        wheelsets: (0..3)
            .map(|i| WheelsetClass {
                symbol: symbol.to_string(),
                p: None,
                q: None,
                symmetric: None,
                impact_velocities_right: vec![],
                impact_velocities_left: vec![],
                max_abs_y: rec.max_abs_y[i],
            })
            .collect(),
        lyapunov: rec.lyapunov,
        sigma_t: if kind == Kind::Stationary {
            // Round-off of a decayed motion, not section points of an attractor.
            vec![]
        } else {
            rec.sigma_t.iter().map(|p| p.x[VY_T]).collect()
        },
        diverged: None,
        growth: None,
    }
}

/// Classifies a finished recording.
pub fn classify_recording(rec: &Recording, c: &ClassifySettings) -> Attractor {
    let amplitude = rec.max_abs_y.iter().fold(0.0_f64, |m, v| m.max(*v));
    if amplitude < c.stationary_amplitude || (rec.sigma_t.len() < 2 && rec.impacts.is_empty()) {
        // A tiny motion that keeps growing is an unstable equilibrium being left, not SHM.
        if growing(rec) {
            return uniform(Kind::Unresolved, "unresolved", rec);
        }
        return uniform(Kind::Stationary, "SHM", rec);
    }
    let Some(n) = detect_period(&rec.sigma_t, c.n_max, c.period_tol) else {
        if decaying(&rec.sigma_t) && rec.impacts.is_empty() {
            return uniform(Kind::Stationary, "SHM", rec);
        }
        // Too few points to call it aperiodic: unresolved, whatever a short exponent says.
        if rec.sigma_t.len() < MIN_POINTS_TO_DECIDE {
            return uniform(Kind::Unresolved, "unresolved", rec);
        }
        return match rec.lyapunov {
            Some(l) if l > c.chaos_threshold => uniform(Kind::Chaotic, "chaotic", rec),
            Some(_) => uniform(Kind::QuasiPeriodic, "quasi-periodic", rec),
            None => uniform(Kind::Unresolved, "unresolved", rec),
        };
    };
    // The last complete period: between sigma_t points k-1-n and k-1.
    let k = rec.sigma_t.len();
    let (ta, tb) = (rec.sigma_t[k - 1 - n].t, rec.sigma_t[k - 1].t);
    let period: Vec<SectionPoint> = rec.sigma_t[k - n..].to_vec();
    // Symmetric: every sigma_t point of the period has its mirror image among the falling
    // crossings of y_t = 0 in the same period.
    let s = scales(&rec.sigma_t);
    let falling: Vec<&SectionPoint> = rec
        .sigma_t_falling
        .iter()
        .filter(|p| p.t >= ta && p.t < tb)
        .collect();
    let symmetric = falling.len() == n
        && period.iter().all(|p| {
            falling
                .iter()
                .any(|f| distance(&p.x, &f.x, &s, -1.0) < 10.0 * c.period_tol)
        });
    let wheelsets = (0..3)
        .map(|i| {
            let hits = rec
                .impacts
                .iter()
                .filter(|m| m.wheelset == i && m.t >= ta && m.t < tb);
            let (left, right): (Vec<&Impact>, Vec<_>) = hits.partition(|m| m.side == Side::Left);
            let (p, q) = (left.len(), right.len());
            WheelsetClass {
                symbol: format!("{n}-{p}-{q}"),
                p: Some(p),
                q: Some(q),
                symmetric: Some(symmetric),
                impact_velocities_right: sorted_by_magnitude(
                    right.iter().map(|m| m.velocity).collect(),
                ),
                impact_velocities_left: sorted_by_magnitude(
                    left.iter().map(|m| m.velocity).collect(),
                ),
                max_abs_y: rec.max_abs_y[i],
            }
        })
        .collect();
    Attractor {
        kind: Kind::Periodic,
        n: Some(n),
        period: Some(tb - ta),
        symmetric: Some(symmetric),
        wheelsets,
        lyapunov: rec.lyapunov,
        sigma_t: period.iter().map(|p| p.x[VY_T]).collect(),
        diverged: None,
        growth: None,
    }
}
