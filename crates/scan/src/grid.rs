//! The grid scanner: a parameter plane as lines of the paper's ramp. Each line (one value of the
//! line axis) is swept along the ramped axis with warm starts, the attractor at one cell starting
//! the next; with `direction = "both"` the line is then swept back down from the hunting state
//! found at its top, and every extra start of the scan file is tried cold at every cell. Lines are
//! independent and run in parallel (rayon), so the result of a line, and of the scan, does not
//! depend on the number of threads or on which lines were resumed from a checkpoint. After its
//! sweeps a line's class changes are refined (`refine.rs`); each cell's coexisting attractors
//! are those its starts reached (`starts.rs`).

pub use crate::cell::Cell;
use crate::cell::{evaluate_warm, params_at};
use crate::classify::Kind;
use crate::error::ScanError;
use crate::objective::ScalarLine;
use crate::refine::{refine_line, Boundary};
use crate::scanfile::ScanSpec;
use crate::starts::{distinct, Found, Start};
use huntmap_model::state::DIM;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

pub use crate::label::region_label;

/// One line of a scan with a scalar objective, as the engine hands it to the objective's
/// evaluator (a [`LineObjective`]): the scan, the line axis' value, the ramped axis'
/// values, and a callback after each cell (the progress bar).
#[derive(Clone, Copy)]
pub struct ObjectiveLine<'a> {
    pub spec: &'a ScanSpec,
    pub line_value: f64,
    pub values: &'a [f64],
    pub cell_done: &'a (dyn Fn() + Sync),
}

impl ObjectiveLine<'_> {
    /// The error of the evaluator of objective `name` handed a scan of another objective.
    pub fn wrong_objective(&self, name: &str) -> ScanError {
        ScanError::Other(format!("scan_line: the scan's objective is not {name}"))
    }
}

/// Evaluates one line of a scalar objective.
pub type LineObjective = dyn Fn(&ObjectiveLine<'_>) -> Result<ScalarLine, ScanError> + Sync;

/// A finished line: its cells in the order of the ramped axis' values (ascending index, whatever
/// the sweep direction) and its refined boundaries, for the primary ramp, the down ramp (with
/// `direction = "both"`) and each extra start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineResult {
    pub index: usize,
    /// The line axis' value.
    pub value: f64,
    /// The primary ramp (up, or down for `direction = "down"`).
    pub cells: Vec<Cell>,
    pub boundaries: Vec<Boundary>,
    /// Cell evaluations spent on refinement (both ramps).
    pub refine_evals: usize,
    /// The down ramp of `direction = "both"` (empty otherwise).
    pub down: Vec<Cell>,
    pub down_boundaries: Vec<Boundary>,
    /// Per extra start of the scan file, its cell at every value.
    pub extra: Vec<Vec<Cell>>,
    /// A scalar objective's line (objective other than `classes`; the fields above are then
    /// empty).
    pub scalar: Option<ScalarLine>,
}

impl LineResult {
    /// Every start's cell at index `i`, in the order up (or the primary ramp), down, extras.
    pub fn reached(&self, i: usize, up: bool) -> Vec<(Start, &Cell)> {
        let first = if up { Start::Up } else { Start::Down };
        let mut v = vec![(first, &self.cells[i])];
        if let Some(c) = self.down.get(i) {
            v.push((Start::Down, c));
        }
        for (k, e) in self.extra.iter().enumerate() {
            if let Some(c) = e.get(i) {
                v.push((Start::Extra(k), c));
            }
        }
        v
    }
    /// The distinct attractors of cell `i` (mirror pairs folded).
    pub fn distinct(&self, i: usize, up: bool) -> Vec<Found<'_>> {
        distinct(
            self.reached(i, up)
                .into_iter()
                .map(|(s, c)| (s, &c.attractor)),
        )
    }
    /// Every cell of the line, all starts.
    pub fn all_cells(&self) -> impl Iterator<Item = &Cell> {
        self.cells
            .iter()
            .chain(&self.down)
            .chain(self.extra.iter().flatten())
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

/// Motion that the down ramp can start from: anything but the centred state or a
/// divergence.
fn hunting(c: &Cell) -> bool {
    !matches!(
        c.attractor.kind,
        Kind::Stationary | Kind::UnstableEquilibrium | Kind::Diverged
    )
}

/// One sweep of the line at `line_value` over `values`, up or down, warm-started from `first`
/// (or the scan's initial state). Cells come back in ascending index order.
fn sweep(
    spec: &ScanSpec,
    line_value: f64,
    values: &[f64],
    up: bool,
    first: Option<[f64; DIM]>,
    cell_done: &(dyn Fn() + Sync),
) -> Result<Vec<Cell>, ScanError> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    if !up {
        order.reverse();
    }
    let mut cells: Vec<Option<Cell>> = vec![None; values.len()];
    let mut warm = first;
    for &i in &order {
        let p = params_at(spec, line_value, values[i])?;
        let c = evaluate_warm(spec, &p, values[i], warm.as_ref())?;
        warm = crate::cell::warm_start(&c).copied();
        cells[i] = Some(c);
        cell_done();
    }
    Ok(cells.into_iter().flatten().collect())
}

/// Sweeps line `j` (and refines its boundaries). `cell_done` is called after each cell of each
/// start.
pub fn run_line(
    spec: &ScanSpec,
    j: usize,
    cell_done: &(dyn Fn() + Sync),
) -> Result<LineResult, ScanError> {
    run_line_with(spec, j, None, cell_done)
}

/// [`run_line`] with the evaluator of a scalar objective (required unless the objective is
/// `classes`).
pub fn run_line_with(
    spec: &ScanSpec,
    j: usize,
    objective: Option<&LineObjective>,
    cell_done: &(dyn Fn() + Sync),
) -> Result<LineResult, ScanError> {
    let (ramp, line) = spec.axes();
    let line_value = line.values()[j];
    let values = ramp.values();
    if !spec.objective.is_classes() {
        let f = objective.ok_or_else(|| {
            ScanError::Other(format!(
                "objective = {:?} needs its evaluator (run the scan with the huntmap command)",
                spec.objective.name()
            ))
        })?;
        let scalar = f(&ObjectiveLine {
            spec,
            line_value,
            values: &values,
            cell_done,
        })?;
        return Ok(LineResult {
            index: j,
            value: line_value,
            cells: vec![],
            boundaries: vec![],
            refine_evals: 0,
            down: vec![],
            down_boundaries: vec![],
            extra: vec![],
            scalar: Some(scalar),
        });
    }
    let cells = sweep(spec, line_value, &values, spec.up, None, cell_done)?;
    let (boundaries, mut refine_evals) = refine_line(spec, line_value, &cells, spec.up)?;
    let (down, down_boundaries) = if spec.both {
        // The paper's down ramp: from the hunting state found at the top of the line.
        let top = cells.last().filter(|c| hunting(c)).map(|c| c.end_state);
        let down = sweep(spec, line_value, &values, false, top, cell_done)?;
        let (b, e) = refine_line(spec, line_value, &down, false)?;
        refine_evals += e;
        (down, b)
    } else {
        (vec![], vec![])
    };
    let mut extra = Vec::with_capacity(spec.starts.len());
    for x0 in &spec.starts {
        let mut cs = Vec::with_capacity(values.len());
        for &v in &values {
            let p = params_at(spec, line_value, v)?;
            cs.push(crate::cell::evaluate(
                spec,
                &p,
                v,
                x0,
                spec.first_transient,
            )?);
            cell_done();
        }
        extra.push(cs);
    }
    Ok(LineResult {
        index: j,
        value: line_value,
        cells,
        boundaries,
        refine_evals,
        down,
        down_boundaries,
        extra,
        scalar: None,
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
    done: Vec<Option<LineResult>>,
    wanted: &(dyn Fn(usize) -> bool + Sync),
    control: &Control,
    cell_done: &(dyn Fn() + Sync),
    line_done: &(dyn Fn(&LineResult) -> Result<(), ScanError> + Sync),
) -> Result<Vec<Option<LineResult>>, ScanError> {
    run_lines_with(spec, done, wanted, None, control, cell_done, line_done)
}

/// [`run_lines`] with the evaluator of a scalar objective.
pub fn run_lines_with(
    spec: &ScanSpec,
    mut done: Vec<Option<LineResult>>,
    wanted: &(dyn Fn(usize) -> bool + Sync),
    objective: Option<&LineObjective>,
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
            let l = run_line_with(spec, j, objective, cell_done)?;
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
    let grid_cells = lines.iter().flatten().map(|l| l.all_cells().count()).sum();
    let refine_evals = lines.iter().flatten().map(|l| l.refine_evals).sum();
    let per_line = if spec.refine_tol > 0.0 {
        ((ramp.to - ramp.from) / spec.refine_tol).ceil() as usize + 1
    } else {
        ramp.points
    };
    let ramps = 1 + usize::from(spec.both);
    Evaluations {
        grid_cells,
        refine_evals,
        uniform_equivalent: per_line * line.points * ramps
            + spec.starts.len() * ramp.points * line.points,
    }
}
