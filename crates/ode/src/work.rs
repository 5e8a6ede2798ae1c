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

/// Defines a struct of `u64` counts (all fields public) and its `since`, the counts made
/// since an earlier reading, field by field.
macro_rules! counters {
    (
        $(#[$meta:meta])*
        struct $name:ident, $vis:vis fn since (#[doc = $since_doc:literal]) {
            $($(#[$field_meta:meta])* $field:ident,)*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $($(#[$field_meta])* pub $field: u64,)*
        }

        impl $name {
            #[doc = $since_doc]
            $vis fn since(self, earlier: $name) -> $name {
                $name {
                    $($field: self.$field - earlier.$field,)*
                }
            }
        }
    };
}

counters! {
    /// Right-hand-side evaluations so far.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
    struct Work, pub fn since (#[doc = "The work done since `earlier`."]) {
        /// Of plain fields (one evaluation of f).
        plain,
        /// Of tangent fields (one evaluation of f and J·V).
        tangent,
        /// Tangent columns carried, summed over the tangent evaluations (J·v products).
        tangent_columns,
        /// Accepted steps, of either kind of field.
        steps,
        /// Rejected step attempts.
        rejected,
        /// Steps redone to land on a switching surface or a terminal section.
        redos,
        /// Steps with the 7th-order dense output (3 of the evaluations each).
        dense,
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

counters! {
    /// Work counters, cumulative over the stepper's life (see `Dop853::reset_stats`).
    #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
    struct Stats, pub(crate) fn since (#[doc = "The counts since `earlier`."]) {
        /// Accepted steps (including those cut at a switch or a terminal section).
        accepted,
        /// Rejected step attempts.
        rejected,
        /// Evaluations of the right-hand side.
        rhs_evals,
        /// Steps redone to land on a switching surface or a terminal section.
        redos,
        /// Steps whose 7th-order dense output was computed (3 evaluations each).
        dense,
        /// Steps put onto a switching surface by an Euler step instead of a further redo.
        euler,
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
