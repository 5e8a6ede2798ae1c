//! The stepper's work counters ([`Stats`]) and their hand-over to the process-wide counters
//! of [`crate::work`].

use super::Dop853;
use huntmap_system::VectorField;

pub use crate::work::Stats;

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
