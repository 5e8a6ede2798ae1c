//! Process-wide work counters: evaluations of the right-hand side by every integrator, plain
//! fields and tangent (variational) fields apart, and the integrators' steps. Deterministic for
//! a given computation, so that the cost of a command can be compared between versions on a
//! machine whose timings are noisy; `huntmap simulate`/`instability --json` report them. A
//! stepper adds its counts when it is dropped (or its stats are reset).

use std::sync::atomic::{AtomicU64, Ordering};

static PLAIN: AtomicU64 = AtomicU64::new(0);
static TANGENT: AtomicU64 = AtomicU64::new(0);
static TANGENT_COLUMNS: AtomicU64 = AtomicU64::new(0);
static STEPS: AtomicU64 = AtomicU64::new(0);
static REJECTED: AtomicU64 = AtomicU64::new(0);
static REDOS: AtomicU64 = AtomicU64::new(0);
static DENSE: AtomicU64 = AtomicU64::new(0);

/// Right-hand-side evaluations so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Work {
    /// Of plain fields (one evaluation of f).
    pub plain: u64,
    /// Of tangent fields (one evaluation of f and J·V).
    pub tangent: u64,
    /// Tangent columns carried, summed over the tangent evaluations (J·v products).
    pub tangent_columns: u64,
    /// Accepted steps, of either kind of field.
    pub steps: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Steps redone to land on a switching surface or a terminal section.
    pub redos: u64,
    /// Steps with the 7th-order dense output (3 of the evaluations each).
    pub dense: u64,
}

impl Work {
    /// The work done since `earlier`.
    pub fn since(self, earlier: Work) -> Work {
        Work {
            plain: self.plain - earlier.plain,
            tangent: self.tangent - earlier.tangent,
            tangent_columns: self.tangent_columns - earlier.tangent_columns,
            steps: self.steps - earlier.steps,
            rejected: self.rejected - earlier.rejected,
            redos: self.redos - earlier.redos,
            dense: self.dense - earlier.dense,
        }
    }
}

/// The counters now (summed over all threads).
pub fn work() -> Work {
    Work {
        plain: PLAIN.load(Ordering::Relaxed),
        tangent: TANGENT.load(Ordering::Relaxed),
        tangent_columns: TANGENT_COLUMNS.load(Ordering::Relaxed),
        steps: STEPS.load(Ordering::Relaxed),
        rejected: REJECTED.load(Ordering::Relaxed),
        redos: REDOS.load(Ordering::Relaxed),
        dense: DENSE.load(Ordering::Relaxed),
    }
}

/// Work counters, cumulative over the stepper's life (see `Dop853::reset_stats`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (including those cut at a switch or a terminal section).
    pub accepted: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
    /// Steps redone to land on a switching surface or a terminal section.
    pub redos: u64,
    /// Steps whose 7th-order dense output was computed (3 evaluations each).
    pub dense: u64,
    /// Steps put onto a switching surface by an Euler step instead of a further redo.
    pub euler: u64,
}

impl Stats {
    /// The counts since `earlier`.
    pub(crate) fn since(self, earlier: Stats) -> Stats {
        Stats {
            accepted: self.accepted - earlier.accepted,
            rejected: self.rejected - earlier.rejected,
            rhs_evals: self.rhs_evals - earlier.rhs_evals,
            redos: self.redos - earlier.redos,
            dense: self.dense - earlier.dense,
            euler: self.euler - earlier.euler,
        }
    }
}

/// Records a stepper's counts `d` (of a field with `columns` tangent columns, 0: plain).
pub(crate) fn add(d: &Stats, columns: usize) {
    STEPS.fetch_add(d.accepted, Ordering::Relaxed);
    REJECTED.fetch_add(d.rejected, Ordering::Relaxed);
    REDOS.fetch_add(d.redos, Ordering::Relaxed);
    DENSE.fetch_add(d.dense, Ordering::Relaxed);
    let k = d.rhs_evals;
    if columns == 0 {
        PLAIN.fetch_add(k, Ordering::Relaxed);
    } else {
        TANGENT.fetch_add(k, Ordering::Relaxed);
        TANGENT_COLUMNS.fetch_add(k * columns as u64, Ordering::Relaxed);
    }
}
