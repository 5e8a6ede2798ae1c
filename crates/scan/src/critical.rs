//! The critical curves beside a scan, as stored: the linear critical speed v_L and the fold of
//! the period-1 family per line, beside the scan's own boundaries, and the Hopf curve over the
//! other axis. The analysis layer computes them (`huntmap_analysis::critical_curves`, by
//! bisection and continuation) once, when a scan's lines are all done; the engine stores them in
//! `critical.bin` beside `map.bin` (the container of `store.rs` with its own magic) and in each
//! finished shard's file, so that `huntmap merge` and `huntmap plot` read them instead of
//! computing them again.

use crate::store::{self, StoreError, StoredMap};
use serde::{Deserialize, Serialize};
use std::path::Path;

const MAGIC: &[u8; 8] = b"HUNTCRV\x01";

/// The file beside `map.bin`.
pub const FILE: &str = "critical.bin";

/// The curves on one line of the grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineCurves {
    /// The line axis' value.
    pub line_value: f64,
    /// v_L [m/s] (None: no Hopf point in (1, 500) m/s).
    pub v_linear: Option<f64>,
    /// The fold of the period-1 family [m/s].
    pub v_fold: Option<f64>,
    /// The scan's up-ramp boundary where the centred state gives way to motion [m/s].
    pub v_leave_scan: Option<f64>,
    /// The scan's down-ramp boundary where hunting gives way to the centred state [m/s].
    pub v_fold_scan: Option<f64>,
    /// Whether `v_fold_scan` is a refined boundary (else the lowest hunting cell).
    pub fold_scan_refined: bool,
}

/// The critical curves of a scan (or of a shard's lines).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredCurves {
    /// The fingerprint of the scan whose lines they were computed from.
    pub fingerprint: u64,
    /// One entry per line of the grid, `None` for a line not computed from (not done, or
    /// another shard's); `None` as a whole where v is not the ramped axis.
    pub lines: Option<Vec<Option<LineCurves>>>,
    /// The Hopf curve, (other axis' value, v_L; NaN where none), where v is an axis.
    pub hopf: Option<Vec<(f64, f64)>>,
}

impl StoredCurves {
    /// Whether these are the curves of `map` as it stands: the same scan, computed from
    /// exactly its finished lines.
    pub fn fits(&self, map: &StoredMap) -> bool {
        self.fingerprint == map.fingerprint
            && self.lines.as_ref().is_none_or(|c| {
                c.len() == map.lines.len()
                    && c.iter()
                        .zip(&map.lines)
                        .all(|(c, l)| c.is_some() == l.is_some())
            })
    }

    /// The per-line curves of the computed lines, in line order.
    pub fn per_line(&self) -> Option<Vec<&LineCurves>> {
        self.lines.as_ref().map(|c| c.iter().flatten().collect())
    }

    /// The curves of shards: line `j` from the part that holds it, the Hopf curve from the
    /// first part. `None` without parts.
    pub fn combine<'a>(parts: impl IntoIterator<Item = &'a StoredCurves>) -> Option<StoredCurves> {
        let mut parts = parts.into_iter();
        let mut all = parts.next()?.clone();
        for p in parts {
            if let (Some(all), Some(more)) = (all.lines.as_mut(), p.lines.as_ref()) {
                for (a, m) in all.iter_mut().zip(more) {
                    if a.is_none() {
                        a.clone_from(m);
                    }
                }
            }
        }
        Some(all)
    }
}

pub fn encode(c: &StoredCurves) -> Vec<u8> {
    store::encode_with(MAGIC, c)
}

pub fn decode(bytes: &[u8]) -> Result<StoredCurves, String> {
    store::decode_with(MAGIC, bytes)
}

/// Reads `critical.bin` of results directory `dir`; `Ok(None)` when there is none.
pub fn load(dir: &Path) -> Result<Option<StoredCurves>, StoreError> {
    let path = dir.join(FILE);
    match store::read_bytes(&path)? {
        None => Ok(None),
        Some(b) => decode(&b).map(Some).map_err(|reason| StoreError::Corrupt {
            path: path.clone(),
            reason,
        }),
    }
}

/// Writes `critical.bin` of results directory `dir` atomically.
pub fn save(dir: &Path, c: &StoredCurves) -> Result<(), StoreError> {
    store::write_bytes(&dir.join(FILE), &encode(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(v: f64) -> Option<LineCurves> {
        Some(LineCurves {
            line_value: v,
            v_linear: Some(1.0),
            v_fold: None,
            v_leave_scan: Some(f64::MIN_POSITIVE),
            v_fold_scan: None,
            fold_scan_refined: true,
        })
    }

    #[test]
    fn round_trip_fit_and_combine() {
        let a = StoredCurves {
            fingerprint: 7,
            lines: Some(vec![line(1.0), None, line(3.0)]),
            hopf: Some(vec![(1.0, f64::NAN), (2.0, 100.0)]),
        };
        let b = decode(&encode(&a)).unwrap();
        assert_eq!(b.lines, a.lines);
        assert!(b.hopf.unwrap()[0].1.is_nan());
        let shard = StoredCurves {
            lines: Some(vec![None, line(2.0), None]),
            hopf: None,
            ..a.clone()
        };
        let all = StoredCurves::combine([&a, &shard]).unwrap();
        assert_eq!(all.per_line().unwrap().len(), 3);
        assert_eq!(all.hopf.as_ref().map(Vec::len), Some(2));
        let map = |n: usize| StoredMap {
            spec_text: String::new(),
            fingerprint: 7,
            lines: vec![None; n],
        };
        assert!(!all.fits(&map(3)), "curves of lines the map lacks");
        assert!(!all.fits(&map(2)));
        let none = StoredCurves {
            lines: None,
            ..a.clone()
        };
        assert!(none.fits(&map(3)));
        assert!(
            decode(&store::encode(&map(1))).is_err(),
            "a map is not curves"
        );
    }
}
