//! The stepper's work counters ([`Stats`]) and their hand-over to the process-wide counters
//! of [`crate::work`].

pub use crate::work::Stats;

/// A stepper's [`Stats`] and the part of them already added to the process-wide counters
/// ([`crate::work`]). They are added when the stepper is dropped (or its stats reset), not on
/// every step: one shared atomic per step would be contended between scan threads.
#[derive(Debug)]
pub(super) struct Tally {
    /// The field's tangent columns.
    columns: usize,
    pub(super) stats: Stats,
    flushed: Stats,
}

impl Tally {
    /// Zero counters for a field with `columns` tangent columns.
    #[inline]
    pub(super) fn new(columns: usize) -> Self {
        Tally {
            columns,
            stats: Stats::default(),
            flushed: Stats::default(),
        }
    }

    /// Adds the counts not yet added to the process-wide counters and zeroes them.
    #[inline]
    pub(super) fn reset(&mut self) {
        self.flush();
        self.stats = Stats::default();
        self.flushed = Stats::default();
    }

    fn flush(&mut self) {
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
