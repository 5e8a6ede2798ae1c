//! The stepper's work counters ([`Stats`]) and their hand-over to the process-wide counters
//! of [`crate::work`].

use super::Dop853;
use huntmap_system::VectorField;

/// Work counters, cumulative over the stepper's life (see [`Dop853::reset_stats`]).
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

/// A stepper's [`Stats`] and the part of them already added to the process-wide counters
/// ([`crate::work`]). They are added when the stepper is dropped (or its stats reset), not on
/// every step: one shared atomic per step would be contended between scan threads.
#[derive(Debug)]
pub(super) struct Tally {
    /// The field's tangent columns.
    pub(super) columns: usize,
    pub(super) stats: Stats,
    pub(super) flushed: Stats,
}

impl Stats {
    /// The counts since `earlier`.
    fn since(self, earlier: Stats) -> Stats {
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

impl Tally {
    pub(super) fn flush(&mut self) {
        crate::work::add(&self.stats.since(self.flushed), self.columns);
        self.flushed = self.stats;
    }
}

/// A clone of a stepper adds only the work it does itself.
impl Clone for Tally {
    fn clone(&self) -> Self {
        Tally {
            columns: self.columns,
            stats: self.stats,
            flushed: self.stats,
        }
    }
}

impl Drop for Tally {
    fn drop(&mut self) {
        self.flush();
    }
}

impl<F: VectorField> Dop853<F> {
    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.tally.stats
    }

    /// Zeroes the work counters.
    pub fn reset_stats(&mut self) {
        self.tally.flush();
        self.tally.stats = Stats::default();
        self.tally.flushed = Stats::default();
    }
}
