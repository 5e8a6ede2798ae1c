//! One cell of a parameter plane, evaluated from one start: simulate, classify, and make the
//! answer true to the centred equilibrium's stability.
//!
//! - A start that ends near the centre line (SHM, or a tiny motion still growing) while the
//!   centred equilibrium x = 0 is unstable (its least stable eigenvalue, one 18x18
//!   eigenproblem, has a positive real part) is not SHM: the motion is integrated on, from the
//!   end state or, if that has decayed below [`KICK`], from a perturbation of [`KICK`] along
//!   the unstable mode, in chunks until it leaves the centre line (|y_wi| > [`LEFT_CENTRE`]) or
//!   the scan's `centre_cap` is spent. Having left, it is classified after the first-cell
//!   transient; otherwise the cell is an `unstable equilibrium` with its growth rate.
//! - A cell whose period detector has not converged (no period, and not the step limit) while
//!   its section points are still settling (a period-m mismatch shrinking steadily over the
//!   record) gets its record extended in chunks, up to the scan's `extend_cap`, before the
//!   Lyapunov exponent splits the gray class: a transient is not called chaotic.
//!
//! Every loop here is bounded by a cap in seconds of simulated time and a count of chunks that
//! no input can raise above [`MAX_CHUNKS`].

use crate::classify::{classify, Attractor, Kind};
use crate::error::ScanError;
use crate::period::settling;
use crate::scanfile::ScanSpec;
use crate::simulate::{simulate, Outcome, SimSettings};
use huntmap_model::linear::least_stable_mode;
use huntmap_model::state::{y_w, DIM};
use huntmap_model::{Bogie, Params};
use serde::{Deserialize, Serialize};

/// Below this largest |y_wi| the motion is still at the centre line [m].
pub const LEFT_CENTRE: f64 = 1e-3;
/// Size of the perturbation along the unstable mode, in max |y_wi| [m].
pub const KICK: f64 = 1e-4;
/// Chunks of the centre and extension loops, at most, whatever the caps.
pub const MAX_CHUNKS: usize = 200;

/// One evaluated cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The ramped parameter's value.
    pub value: f64,
    pub attractor: Attractor,
    /// The state at the end of the cell's simulation (the warm start of the next one).
    pub end_state: [f64; DIM],
    /// Simulated time spent on the cell, transient and extensions included [s].
    pub simulated: f64,
    /// The kind the first simulation gave, before the centre check and the extension.
    pub first_kind: Kind,
    /// Simulated time spent on the centre check and the extension [s].
    pub extended: f64,
}

/// The parameters of the line at `line_value` with the ramped parameter at `value`.
pub fn params_at(spec: &ScanSpec, line_value: f64, value: f64) -> Result<Params, ScanError> {
    let (ramp, line) = spec.axes();
    let mut p = spec.params.clone();
    p.set(line.param, line_value)?;
    p.set(ramp.param, value)?;
    Ok(p)
}

/// The warm start a cell hands to the next: its end state, unless it diverged.
pub fn warm_start(c: &Cell) -> Option<&[f64; DIM]> {
    (c.attractor.kind != Kind::Diverged).then_some(&c.end_state)
}

fn end_of(out: &Outcome) -> ([f64; DIM], f64, f64) {
    match out {
        Outcome::Finished(rec) => (rec.final_state, rec.t1, rec.t1 - rec.t0),
        Outcome::Diverged { t, partial, .. } => (partial.final_state, *t, *t - partial.t0),
    }
}

/// Largest |y_wi| of a state [m].
fn amplitude(x: &[f64; DIM]) -> f64 {
    (0..3).fold(0.0, |m: f64, i| m.max(x[y_w(i)].abs()))
}

/// Simulation and classification without the Lyapunov split (the caller decides when the
/// exponent is needed); returns the attractor, the outcome and the time simulated.
fn run(
    bogie: &Bogie,
    x0: &[f64; DIM],
    sim: &SimSettings,
    spec: &ScanSpec,
) -> Result<(Attractor, Outcome, f64), ScanError> {
    let out = simulate(bogie, x0, sim)?;
    let a = classify(&out, &spec.cls);
    let t = end_of(&out).1;
    Ok((a, out, t))
}

/// Evaluates one cell at `params` from `x0` with `transient` seconds discarded first.
pub fn evaluate(
    spec: &ScanSpec,
    params: &Params,
    value: f64,
    x0: &[f64; DIM],
    transient: f64,
) -> Result<Cell, ScanError> {
    let bogie = Bogie::new(params.clone());
    let sim = SimSettings {
        transient,
        ..spec.sim.clone()
    };
    let (mut a, mut out, mut simulated) = run(&bogie, x0, &sim, spec)?;
    let first_kind = a.kind;
    let mut extended = 0.0;
    let checks = std::time::Instant::now();
    let near_centre = matches!(out, Outcome::Finished(_))
        && (a.kind == Kind::Stationary
            || (a.kind == Kind::Unresolved && a.amplitude() < LEFT_CENTRE));
    let mut growth = None;
    if near_centre {
        let mode = least_stable_mode(params)?;
        growth = Some(mode.growth);
        if mode.growth > 0.0 {
            let (mut x, _, _) = end_of(&out);
            if amplitude(&x) < KICK {
                x = mode.direction.map(|d| d * KICK);
            }
            // Integrate on in chunks until the motion leaves the centre line.
            let chunk = spec.sim.transient.max(10.0);
            let mut left = false;
            let mut chunks = 0;
            while extended < spec.centre_cap && chunks < MAX_CHUNKS {
                chunks += 1;
                let dt = chunk.min(spec.centre_cap - extended);
                let plain = SimSettings {
                    transient: 0.0,
                    record: dt,
                    lyapunov: false,
                    early_stop: None,
                    ..spec.sim.clone()
                };
                let o = simulate(&bogie, &x, &plain)?;
                extended += dt;
                let (xe, _, _) = end_of(&o);
                x = xe;
                match &o {
                    Outcome::Finished(rec) => {
                        if rec.max_abs_y.iter().any(|y| *y >= LEFT_CENTRE) {
                            left = true;
                            break;
                        }
                    }
                    Outcome::Diverged { .. } => {
                        // Left the track (or the step limit) while leaving the centre.
                        a = classify(&o, &spec.cls);
                        out = o;
                        left = true;
                        break;
                    }
                }
            }
            if left && !matches!(out, Outcome::Diverged { .. }) {
                let settle = SimSettings {
                    transient: spec.first_transient,
                    ..spec.sim.clone()
                };
                let (a2, o2, t2) = run(&bogie, &x, &settle, spec)?;
                extended += t2;
                a = a2;
                out = o2;
            } else if !left {
                let mut max_abs_y = [0.0; 3];
                for (i, m) in max_abs_y.iter_mut().enumerate() {
                    *m = x[y_w(i)].abs();
                }
                simulated += extended;
                add_extension_time(checks);
                return Ok(Cell {
                    value,
                    attractor: Attractor::unstable_equilibrium(mode.growth, max_abs_y),
                    end_state: x,
                    simulated,
                    first_kind,
                    extended,
                });
            }
        }
    }
    // No period yet (and not chattering on a surface), but the section points are settling:
    // extend the record in chunks.
    let no_period = |a: &Attractor, out: &Outcome| {
        matches!(
            a.kind,
            Kind::Unresolved | Kind::QuasiPeriodic | Kind::Chaotic
        ) && a.amplitude() >= LEFT_CENTRE
            && matches!(out, Outcome::Finished(rec) if settling(&rec.sigma_t, spec.cls.n_max))
    };
    if no_period(&a, &out) && spec.extend_cap > 0.0 {
        let chunk = spec.sim.record.max(1.0);
        let mut used = 0.0;
        let mut chunks = 0;
        while used < spec.extend_cap && chunks < MAX_CHUNKS && no_period(&a, &out) {
            chunks += 1;
            let dt = chunk.min(spec.extend_cap - used);
            let more = SimSettings {
                transient: 0.0,
                record: dt,
                ..spec.sim.clone()
            };
            let (x, _, _) = end_of(&out);
            let (a2, o2, t2) = run(&bogie, &x, &more, spec)?;
            used += t2;
            a = a2;
            out = o2;
        }
        extended += used;
    }
    // Still no period: a second record from where the last ended, with the largest Lyapunov
    // exponent, splits the gray class (taken whether or not the scan computes the exponent
    // everywhere, so that the class does not depend on that setting).
    if matches!(
        a.kind,
        Kind::Unresolved | Kind::QuasiPeriodic | Kind::Chaotic
    ) {
        if let Outcome::Finished(rec) = &out {
            let again = SimSettings {
                transient: 0.0,
                lyapunov: true,
                ..spec.sim.clone()
            };
            let x = rec.final_state;
            let (a2, o2, t2) = run(&bogie, &x, &again, spec)?;
            simulated += t2;
            a = a2;
            out = o2;
        }
    }
    if a.kind == Kind::Stationary {
        a.growth = growth;
    }
    let (end_state, _, _) = end_of(&out);
    add_extension_time(checks);
    Ok(Cell {
        value,
        attractor: a,
        end_state,
        simulated: simulated + extended,
        first_kind,
        extended,
    })
}

/// [`evaluate`] from a warm start (with the scan's transient), or, without one, from the scan's
/// initial state with the first-cell transient.
pub fn evaluate_warm(
    spec: &ScanSpec,
    params: &Params,
    value: f64,
    warm: Option<&[f64; DIM]>,
) -> Result<Cell, ScanError> {
    match warm {
        Some(x) => evaluate(spec, params, value, x, spec.sim.transient),
        None => evaluate(spec, params, value, &spec.init, spec.first_transient),
    }
}

/// Thread nanoseconds (wall time per worker) spent after each cell's first simulation (centre checks, extensions and the
/// Lyapunov split), all threads, since the start.
static EXTENSION_NS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Thread seconds (summed over workers) spent after each cell's first simulation (centre checks, extensions, Lyapunov
/// split) by this process so far: a counter for reports; nothing in the results depends on it.
pub fn extension_cpu_s() -> f64 {
    EXTENSION_NS.load(std::sync::atomic::Ordering::Relaxed) as f64 * 1e-9
}

fn add_extension_time(since: std::time::Instant) {
    let ns = since.elapsed().as_nanos().min(u128::from(u64::MAX)) as u64;
    EXTENSION_NS.fetch_add(ns, std::sync::atomic::Ordering::Relaxed);
}
