//! Simulation of the bogie and recording of the Poincaré sections of Eqs.(14)-(15):
//! sigma_wi (the flange surfaces y_wi = +eta with ydot_wi > 0, a right-side impact, and
//! y_wi = -eta with ydot_wi < 0, a left-side impact; the impact velocity is ydot_wi there) and
//! sigma_t (y_t = 0 with ydot_t > 0). The flange surfaces are the integrator's switching
//! surfaces, so each impact is located exactly where the step is cut.
//!
//! Also recorded: the falling crossings of y_t = 0 (their mirror images are sigma_t points of
//! a symmetric orbit), the local extrema of y_wi (ydot_wi = 0, for max |y_wi| and grazing),
//! and optionally the largest Lyapunov exponent from the variational equation of one tangent
//! vector, renormalised every `lyapunov_renorm` seconds. The exponent is the growth rate of
//! the tangent between the first and the last sigma_t crossing: on a periodic orbit both lie
//! at the same phase, so the variation of |v| along the orbit (large at flange contacts)
//! cancels instead of biasing a finite-time estimate.

use crate::error::ScanError;
pub use crate::recording::{Impact, Outcome, Recording, SectionPoint, Side, STEP_LIMIT};
use huntmap_model::state::*;
use huntmap_model::Bogie;
use huntmap_ode::{Direction, Dop853, OdeError, Section, Settings, StopReason, Tangent};
use huntmap_system::VectorField;
use serde::Serialize;

/// Tolerances and lengths of one simulation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimSettings {
    /// Time integrated and discarded before recording [s].
    pub transient: f64,
    /// Time recorded [s].
    pub record: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    pub atol: f64,
    /// Compute the largest Lyapunov exponent during the record.
    pub lyapunov: bool,
    /// Renormalisation interval of the Lyapunov tangent vector [s].
    pub lyapunov_renorm: f64,
    /// |y_wi| beyond which the bogie has left the track (a `diverged` outcome) [m].
    pub derail: f64,
    /// Sampling interval of the recorded trajectory (0: none) [s].
    pub sample_dt: f64,
    /// Stop early on a periodic attractor (off by default; ignored with `lyapunov`).
    pub early_stop: Option<EarlyStop>,
}

/// Early recognition of a periodic attractor: the transient ends as soon as the sigma_t points
/// repeat (to `tol`, scaled as in the classification, with period n <= `n_max`), and the record
/// ends once it holds enough repeating points for the classification (n + max(n, 3) + 1).
/// `tol` should be well below the classification's `period_tol`, so that a cell stopped early
/// is classified as the full record would be.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EarlyStop {
    pub tol: f64,
    pub n_max: usize,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            transient: 40.0,
            record: 20.0,
            rtol: 1e-8,
            atol: 1e-10,
            lyapunov: true,
            lyapunov_renorm: 0.5,
            derail: 0.1,
            sample_dt: 0.0,
            early_stop: None,
        }
    }
}

/// The longest transient or record [s]: at 1e5 s a cell costs minutes of CPU and runs into
/// the integrator's step limit; longer ones would only come out `unresolved`.
pub const MAX_SIMULATED: f64 = 1e5;

fn bad(field: &'static str, value: f64, reason: &'static str) -> ScanError {
    ScanError::InvalidSetting {
        field,
        value,
        reason,
    }
}

impl SimSettings {
    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), ScanError> {
        let pos = |f: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(f, v, "must be a positive number"))
            }
        };
        let nonneg = |f: &'static str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(bad(f, v, "must be a number >= 0"))
            }
        };
        nonneg("transient", self.transient)?;
        pos("record", self.record)?;
        for (f, v) in [("transient", self.transient), ("record", self.record)] {
            if v > MAX_SIMULATED {
                return Err(bad(f, v, "must be at most 1e5 s of simulated time"));
            }
        }
        pos("rtol", self.rtol)?;
        pos("atol", self.atol)?;
        pos("lyapunov_renorm", self.lyapunov_renorm)?;
        pos("derail", self.derail)?;
        nonneg("sample_dt", self.sample_dt)?;
        if let Some(e) = &self.early_stop {
            if !(e.tol.is_finite() && e.tol > 0.0 && e.tol < 1.0) {
                return Err(bad("early_stop.tol", e.tol, "must lie in (0, 1)"));
            }
            if e.n_max == 0 || e.n_max > 1000 {
                return Err(bad(
                    "early_stop.n_max",
                    e.n_max as f64,
                    "must be between 1 and 1000",
                ));
            }
        }
        if self.rtol >= 1e-2 {
            return Err(bad("rtol", self.rtol, "must be below 1e-2"));
        }
        // The integrator's own floor, said here with the value in short form.
        if self.rtol < 1e-15 {
            return Err(bad("rtol", self.rtol, "must be at least 1e-15"));
        }
        if self.sample_dt > 0.0 && self.record / self.sample_dt > 5e6 {
            return Err(bad(
                "sample_dt",
                self.sample_dt,
                "gives more than 5e6 samples",
            ));
        }
        Ok(())
    }

    fn ode(&self) -> Settings {
        Settings {
            rtol: self.rtol,
            atol: self.atol,
            blowup_dim: DIM,
            // A cell that chatters on a switching surface ends as `unresolved`, not forever.
            max_steps: 2_000_000,
            // Trajectory samples interpolate at arbitrary times.
            dense_output: self.sample_dt > 0.0,
            ..Settings::default()
        }
    }
}

const SEC_YT: usize = 0;
const SEC_EXTREMUM: usize = 1; // 1..=3: ydot_wi = 0

fn sections() -> Vec<Section> {
    let mut s = vec![Section::new(Y_T, 0.0, Direction::Both)];
    for i in 0..3 {
        s.push(Section::new(vy_w(i), 0.0, Direction::Both));
    }
    s
}

fn to_array(x: &[f64]) -> [f64; DIM] {
    let mut a = [0.0; DIM];
    a.copy_from_slice(&x[..DIM]);
    a
}

fn divergence(e: OdeError) -> Option<(f64, String)> {
    match e {
        OdeError::BlowUp { t, .. } | OdeError::StepSizeUnderflow { t, .. } => {
            Some((t, e.to_string()))
        }
        OdeError::MaxSteps { t, .. } => Some((t, format!("{STEP_LIMIT}: {e}"))),
        _ => None,
    }
}

/// Integrates from `x0` for `transient + record` seconds and records the sections.
pub fn simulate(bogie: &Bogie, x0: &[f64; DIM], s: &SimSettings) -> Result<Outcome, ScanError> {
    s.validate()?;
    bogie.params.validate()?;
    let mut rec = Recording {
        t0: s.transient,
        t1: s.transient + s.record,
        ..Default::default()
    };
    // Transient: the plain field.
    let mut x = *x0;
    let early = if s.lyapunov { None } else { s.early_stop };
    let mut t_start = s.transient;
    if s.transient > 0.0 {
        let mut st = Dop853::new(bogie.clone(), 0.0, x0, s.transient, s.ode())?;
        if early.is_some() {
            st.set_sections(vec![Section::new(Y_T, 0.0, Direction::Rising)])?;
        }
        let mut crossings: Vec<SectionPoint> = Vec::new();
        let mut settled: Option<SectionPoint> = None;
        loop {
            match st.step() {
                Ok(StopReason::Done) => break,
                Ok(r) => {
                    if let (Some(e), StopReason::Event { t, .. }) = (early, r) {
                        crossings.push(SectionPoint {
                            t,
                            x: to_array(st.event_state()),
                        });
                        if repeating(&crossings, &e).is_some() {
                            settled = crossings.last().copied();
                            break;
                        }
                    }
                    if let Some(i) = derailed(st.state(), s.derail) {
                        rec.final_state = to_array(st.state());
                        return Ok(Outcome::Diverged {
                            t: st.t(),
                            reason: format!("|y_w{}| > {} m", i + 1, s.derail),
                            partial: rec,
                        });
                    }
                }
                Err(e) => {
                    let stats = st.stats();
                    rec.steps = stats.accepted;
                    rec.rhs_evals = stats.rhs_evals;
                    return match divergence(e.clone()) {
                        Some((t, reason)) => Ok(Outcome::Diverged {
                            t,
                            reason,
                            partial: rec,
                        }),
                        None => Err(e.into()),
                    };
                }
            }
        }
        x = to_array(st.state());
        if let Some(p) = settled {
            // Periodic already: the record starts at the last sigma_t crossing.
            x = p.x;
            t_start = p.t;
            rec.t0 = p.t;
            rec.t1 = p.t + s.record;
        }
        let stats = st.stats();
        rec.steps = stats.accepted;
        rec.rhs_evals = stats.rhs_evals;
    }
    let result = if s.lyapunov {
        let tangent = Tangent::new(bogie.clone(), 1);
        let mut v0 = [0.0; DIM];
        // A fixed, generic initial tangent direction (deterministic).
        for (k, v) in v0.iter_mut().enumerate() {
            *v = 1.0 / (1.0 + k as f64);
        }
        let norm = v0.iter().map(|v| v * v).sum::<f64>().sqrt();
        v0.iter_mut().for_each(|v| *v /= norm);
        let z0 = tangent.state_with(&x, &v0)?;
        let st = Dop853::new(tangent, t_start, &z0, t_start + s.record, s.ode())?
            .with_sections(sections())?;
        record(st, s, None, &mut rec)
    } else {
        let st = Dop853::new(bogie.clone(), t_start, &x, t_start + s.record, s.ode())?
            .with_sections(sections())?;
        record(st, s, early, &mut rec)
    };
    match result {
        Ok(None) => Ok(Outcome::Finished(rec)),
        Ok(Some((t, reason))) => Ok(Outcome::Diverged {
            t,
            reason,
            partial: rec,
        }),
        Err(e) => Err(e),
    }
}

/// The period n when the last sigma_t points repeat to the early-stop tolerance, judged on the
/// last few periods only (the scales then come from the settled part of the orbit).
fn repeating(points: &[SectionPoint], e: &EarlyStop) -> Option<usize> {
    let window = 2 * e.n_max + 4;
    let recent = &points[points.len().saturating_sub(window)..];
    crate::period::detect_period(recent, e.n_max, e.tol)
}

fn derailed(x: &[f64], limit: f64) -> Option<usize> {
    (0..3).find(|&i| x[y_w(i)].abs() > limit || !x[y_w(i)].is_finite())
}

/// The record phase over any field whose first DIM components are the bogie's state (the
/// bogie itself, or the bogie with one tangent vector for the Lyapunov exponent).
fn record<F: VectorField>(
    mut st: Dop853<F>,
    s: &SimSettings,
    early: Option<EarlyStop>,
    rec: &mut Recording,
) -> Result<Option<(f64, String)>, ScanError> {
    let with_tangent = st.field().dim() == 2 * DIM;
    let start_stats = st.stats();
    let mut next_sample = rec.t0;
    let mut next_renorm = rec.t0 + s.lyapunov_renorm;
    let mut log_growth = 0.0;
    // (t, cumulative log |v|) at the first and the last sigma_t crossing.
    let mut first_cross: Option<(f64, f64)> = None;
    let mut last_cross: Option<(f64, f64)> = None;
    let mut buf = vec![0.0; st.field().dim()];
    for i in 0..3 {
        rec.max_abs_y[i] = st.state()[y_w(i)].abs();
    }
    if with_tangent {
        st.set_t_end(next_renorm.min(rec.t1))?;
    }
    loop {
        let r = match st.step() {
            Ok(r) => r,
            Err(e) => {
                return match divergence(e.clone()) {
                    Some(d) => {
                        rec.final_state = to_array(st.state());
                        Ok(Some(d))
                    }
                    None => Err(e.into()),
                }
            }
        };
        match r {
            StopReason::Switch { t, index, rising } => {
                let i = index / 2;
                let side = match (index % 2, rising) {
                    (0, true) => Some(Side::Right),
                    (1, false) => Some(Side::Left),
                    _ => None,
                };
                if let Some(side) = side {
                    rec.impacts.push(Impact {
                        t,
                        wheelset: i,
                        side,
                        velocity: st.event_state()[vy_w(i)],
                    });
                }
            }
            StopReason::Event { t, section, rising } => {
                let x = st.event_state();
                if section == SEC_YT {
                    let p = SectionPoint { t, x: to_array(x) };
                    if rising && with_tangent {
                        let l =
                            log_growth + x[DIM..].iter().map(|v| v * v).sum::<f64>().sqrt().ln();
                        first_cross.get_or_insert((t, l));
                        last_cross = Some((t, l));
                    }
                    if rising {
                        rec.sigma_t.push(p);
                        if let Some(e) = early {
                            let k = rec.sigma_t.len();
                            if let Some(n) = repeating(&rec.sigma_t, &e) {
                                if k > n + n.max(3) {
                                    rec.t1 = t;
                                    rec.final_state = p.x;
                                    let stats = st.stats();
                                    rec.steps += stats.accepted - start_stats.accepted;
                                    rec.rhs_evals += stats.rhs_evals - start_stats.rhs_evals;
                                    return Ok(None);
                                }
                            }
                        }
                    } else {
                        rec.sigma_t_falling.push(p);
                    }
                } else {
                    let i = section - SEC_EXTREMUM;
                    let y = x[y_w(i)];
                    rec.extrema.push((t, i, y));
                    rec.max_abs_y[i] = rec.max_abs_y[i].max(y.abs());
                }
            }
            StopReason::Step => {}
            StopReason::Done => {
                if with_tangent && st.t() < rec.t1 {
                    // Renormalise the tangent vector and go on.
                    buf.copy_from_slice(st.state());
                    let norm = buf[DIM..].iter().map(|v| v * v).sum::<f64>().sqrt();
                    if !(norm.is_finite() && norm > 0.0) {
                        return Ok(Some((st.t(), "tangent vector degenerated".into())));
                    }
                    log_growth += norm.ln();
                    buf[DIM..].iter_mut().for_each(|v| *v /= norm);
                    let t = st.t();
                    st.reset(t, &buf)?;
                    next_renorm += s.lyapunov_renorm;
                    st.set_t_end(next_renorm.min(rec.t1))?;
                    continue;
                }
                break;
            }
        }
        if let Some(i) = derailed(st.state(), s.derail) {
            rec.final_state = to_array(st.state());
            return Ok(Some((st.t(), format!("|y_w{}| > {} m", i + 1, s.derail))));
        }
        if s.sample_dt > 0.0 {
            while next_sample <= st.t() {
                st.interpolate(next_sample, &mut buf);
                rec.samples.push((next_sample, to_array(&buf)));
                next_sample += s.sample_dt;
            }
        }
    }
    if with_tangent {
        let norm = st.state()[DIM..].iter().map(|v| v * v).sum::<f64>().sqrt();
        log_growth += norm.ln();
        rec.lyapunov = Some(match (first_cross, last_cross) {
            (Some((t0, l0)), Some((t1, l1))) if t1 - t0 > 0.25 * (rec.t1 - rec.t0) => {
                (l1 - l0) / (t1 - t0)
            }
            _ => log_growth / (rec.t1 - rec.t0),
        });
    }
    rec.final_state = to_array(st.state());
    let stats = st.stats();
    rec.steps += stats.accepted - start_stats.accepted;
    rec.rhs_evals += stats.rhs_evals - start_stats.rhs_evals;
    Ok(None)
}
