//! Process-wide work counters: evaluations of the right-hand side by every integrator, plain
//! fields and tangent (variational) fields apart. Deterministic for a given computation, so
//! that the cost of a command can be compared between versions on a machine whose timings are
//! noisy; `huntmap simulate`/`instability --json` report them.

use std::sync::atomic::{AtomicU64, Ordering};

static PLAIN: AtomicU64 = AtomicU64::new(0);
static TANGENT: AtomicU64 = AtomicU64::new(0);
static TANGENT_COLUMNS: AtomicU64 = AtomicU64::new(0);

/// Right-hand-side evaluations so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Work {
    /// Of plain fields (one evaluation of f).
    pub plain: u64,
    /// Of tangent fields (one evaluation of f and J·V).
    pub tangent: u64,
    /// Tangent columns carried, summed over the tangent evaluations (J·v products).
    pub tangent_columns: u64,
}

impl Work {
    /// The work done since `earlier`.
    pub fn since(self, earlier: Work) -> Work {
        Work {
            plain: self.plain - earlier.plain,
            tangent: self.tangent - earlier.tangent,
            tangent_columns: self.tangent_columns - earlier.tangent_columns,
        }
    }
}

/// The counters now (summed over all threads).
pub fn work() -> Work {
    Work {
        plain: PLAIN.load(Ordering::Relaxed),
        tangent: TANGENT.load(Ordering::Relaxed),
        tangent_columns: TANGENT_COLUMNS.load(Ordering::Relaxed),
    }
}

/// Records `k` evaluations of a field with `columns` tangent columns (0: plain).
#[inline]
pub(crate) fn add(k: u64, columns: usize) {
    if columns == 0 {
        PLAIN.fetch_add(k, Ordering::Relaxed);
    } else {
        TANGENT.fetch_add(k, Ordering::Relaxed);
        TANGENT_COLUMNS.fetch_add(k * columns as u64, Ordering::Relaxed);
    }
}
