//! The grid scanner: a parameter plane as lines of the paper's ramp. Each line (one value of the
//! line axis) is swept along the ramped axis with warm starts, the attractor at one cell starting
//! the next; lines are independent and run in parallel (rayon), so the result of a line, and of
//! the scan, does not depend on the number of threads or on which lines were resumed from a
//! checkpoint. After its sweep a line's class changes are refined (`refine.rs`).

use crate::classify::{Attractor, Kind};
use crate::diagram::attractor_at;
use crate::error::ScanError;
use crate::refine::{refine_line, Boundary};
use crate::scanfile::ScanSpec;
use crate::simulate::{Outcome, SimSettings};
use huntmap_model::state::DIM;
use huntmap_model::{Bogie, Params};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// One evaluated cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The ramped parameter's value.
    pub value: f64,
    pub attractor: Attractor,
    /// The state at the end of the cell's simulation (the warm start of the next one).
    pub end_state: [f64; DIM],
    /// Simulated time spent on the cell, transient included [s].
    pub simulated: f64,
}

/// A finished line: its cells in the order of the ramped axis' values (ascending index, whatever
/// the sweep direction) and its refined boundaries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineResult {
    pub index: usize,
    /// The line axis' value.
    pub value: f64,
    pub cells: Vec<Cell>,
    pub boundaries: Vec<Boundary>,
    /// Cell evaluations spent on refinement.
    pub refine_evals: usize,
}

/// The label a cell gets in a region map, per wheelset, as the paper draws them: "SHM and
/// 1-0-0" for motion without flange contact, "n-p-q" (with " AS" for an asymmetric orbit whose
/// p = q), "quasi-periodic", "chaotic", "unresolved", "diverged".
pub fn region_label(a: &Attractor, wheelset: usize) -> String {
    match a.kind {
        Kind::Stationary => "SHM and 1-0-0".into(),
        Kind::Periodic => {
            let w = &a.wheelsets[wheelset];
            match (a.n, w.p, w.q) {
                (Some(1), Some(0), Some(0)) => "SHM and 1-0-0".into(),
                (_, Some(p), Some(q)) if p == q && a.symmetric == Some(false) => {
                    format!("{} AS", w.symbol)
                }
                _ => w.symbol.clone(),
            }
        }
        Kind::QuasiPeriodic => "quasi-periodic".into(),
        Kind::Chaotic => "chaotic".into(),
        Kind::Unresolved => "unresolved".into(),
        Kind::Diverged => "diverged".into(),
    }
}

/// Stops a scan between lines: a flag (set from outside, e.g. on a signal) and an optional
/// budget of lines to compute in this run (to test resumption). A line that has started always
/// finishes; a stop never changes a finished line.
#[derive(Debug, Default)]
pub struct Control {
    pub stop: AtomicBool,
    budget: Option<AtomicUsize>,
}

impl Control {
    pub fn with_budget(lines: usize) -> Self {
        Control {
            stop: AtomicBool::new(false),
            budget: Some(AtomicUsize::new(lines)),
        }
    }
    fn may_start(&self) -> bool {
        if self.stop.load(Ordering::SeqCst) {
            return false;
        }
        match &self.budget {
            None => true,
            Some(b) => b
                .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| n.checked_sub(1))
                .is_ok(),
        }
    }
}

/// Evaluates one cell at `params` from `x0`; a diverged start state (or none) restarts from the
/// scan's initial state with the first-cell transient.
pub(crate) fn evaluate(
    spec: &ScanSpec,
    params: &Params,
    value: f64,
    warm: Option<&[f64; DIM]>,
) -> Result<Cell, ScanError> {
    let (x0, transient) = match warm {
        Some(x) => (x, spec.sim.transient),
        None => (&spec.init, spec.first_transient),
    };
    let sim = SimSettings {
        transient,
        ..spec.sim.clone()
    };
    let bogie = Bogie::new(params.clone());
    let (attractor, outcome) = attractor_at(&bogie, x0, &sim, &spec.cls)?;
    let (end_state, simulated) = match &outcome {
        Outcome::Finished(rec) => (rec.final_state, rec.t1),
        Outcome::Diverged { t, partial, .. } => (partial.final_state, *t),
    };
    Ok(Cell {
        value,
        attractor,
        end_state,
        simulated,
    })
}

/// The warm start a cell hands to the next: its end state, unless it diverged.
pub(crate) fn warm_start(c: &Cell) -> Option<&[f64; DIM]> {
    (c.attractor.kind != Kind::Diverged).then_some(&c.end_state)
}

/// The parameters of line `j` with the ramped parameter at `value`.
pub fn params_at(spec: &ScanSpec, line_value: f64, value: f64) -> Result<Params, ScanError> {
    let (ramp, line) = spec.axes();
    let mut p = spec.params.clone();
    p.set(line.param, line_value)?;
    p.set(ramp.param, value)?;
    Ok(p)
}

/// Sweeps line `j` (and refines its boundaries). `cell_done` is called after each grid cell.
pub fn run_line(
    spec: &ScanSpec,
    j: usize,
    cell_done: &(dyn Fn() + Sync),
) -> Result<LineResult, ScanError> {
    let (ramp, line) = spec.axes();
    let line_value = line.values()[j];
    let values = ramp.values();
    let mut order: Vec<usize> = (0..values.len()).collect();
    if !spec.up {
        order.reverse();
    }
    let mut cells: Vec<Option<Cell>> = vec![None; values.len()];
    let mut warm: Option<[f64; DIM]> = None;
    for &i in &order {
        let p = params_at(spec, line_value, values[i])?;
        let c = evaluate(spec, &p, values[i], warm.as_ref())?;
        warm = warm_start(&c).copied();
        cells[i] = Some(c);
        cell_done();
    }
    let cells: Vec<Cell> = cells.into_iter().flatten().collect();
    let (boundaries, refine_evals) = refine_line(spec, line_value, &cells)?;
    Ok(LineResult {
        index: j,
        value: line_value,
        cells,
        boundaries,
        refine_evals,
    })
}

/// Runs every line not in `done` (parallel over lines, in the current rayon pool) and calls
/// `line_done` with each finished line (from the worker thread; e.g. to write a checkpoint).
/// Returns all lines, `None` for those left out by `control`.
pub fn run_scan(
    spec: &ScanSpec,
    done: Vec<Option<LineResult>>,
    control: &Control,
    cell_done: &(dyn Fn() + Sync),
    line_done: &(dyn Fn(&LineResult) -> Result<(), ScanError> + Sync),
) -> Result<Vec<Option<LineResult>>, ScanError> {
    run_lines(spec, done, &|_| true, control, cell_done, line_done)
}

/// [`run_scan`] restricted to the lines `j` with `wanted(j)` (a shard's lines); the others stay
/// as they are in `done`.
pub fn run_lines(
    spec: &ScanSpec,
    mut done: Vec<Option<LineResult>>,
    wanted: &(dyn Fn(usize) -> bool + Sync),
    control: &Control,
    cell_done: &(dyn Fn() + Sync),
    line_done: &(dyn Fn(&LineResult) -> Result<(), ScanError> + Sync),
) -> Result<Vec<Option<LineResult>>, ScanError> {
    let n_lines = spec.axes().1.points;
    done.resize(n_lines, None);
    let pending: Vec<usize> = (0..n_lines)
        .filter(|&j| wanted(j) && done[j].is_none())
        .collect();
    let fresh: Vec<Option<LineResult>> = pending
        .par_iter()
        .with_max_len(1)
        .map(|&j| {
            if !control.may_start() {
                return Ok(None);
            }
            let l = run_line(spec, j, cell_done)?;
            line_done(&l)?;
            Ok(Some(l))
        })
        .collect::<Result<_, ScanError>>()?;
    for (j, l) in pending.into_iter().zip(fresh) {
        done[j] = l;
    }
    Ok(done)
}

/// Counts of a finished scan: grid cells, refinement evaluations, and the uniform grid that
/// would locate the boundaries to the same tolerance along the ramped axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Evaluations {
    pub grid_cells: usize,
    pub refine_evals: usize,
    pub uniform_equivalent: usize,
}

pub fn evaluations(spec: &ScanSpec, lines: &[Option<LineResult>]) -> Evaluations {
    let (ramp, line) = spec.axes();
    let grid_cells = lines.iter().flatten().map(|l| l.cells.len()).sum();
    let refine_evals = lines.iter().flatten().map(|l| l.refine_evals).sum();
    let per_line = if spec.refine_tol > 0.0 {
        ((ramp.to - ramp.from) / spec.refine_tol).ceil() as usize + 1
    } else {
        ramp.points
    };
    Evaluations {
        grid_cells,
        refine_evals,
        uniform_equivalent: per_line * line.points,
    }
}
