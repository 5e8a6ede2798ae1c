//! Shards of a scan, for clusters: shard `i` of `n` owns the lines `j` with `j % n == i` (whole
//! warm-started lines, so a line's result is the same whichever process computes it). A shard's
//! results and checkpoint are one file, `shard-<i>-of-<n>.bin` in the results directory, in the
//! container of `store.rs` with its own magic; [`merge`] checks a set of shards and combines them
//! into the [`StoredMap`] an unsharded scan writes, and the critical curves each finished shard
//! stores for its lines into those of the whole scan.

use crate::critical::StoredCurves;
use crate::store::{self, StoreError, StoredMap};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Version 3: a finished shard holds the critical curves of its lines, and a scalar
/// objective's cells every speed the study located.
const SHARD_MAGIC: &[u8; 8] = b"HUNTSHD\x03";

/// The huntmap version written into (and required of) every shard.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// `I/N` of `--shard I/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardId {
    pub index: usize,
    pub count: usize,
}

impl ShardId {
    /// Parses `I/N` with `0 <= I < N`.
    pub fn parse(s: &str) -> Result<ShardId, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("--shard {s}: expected I/N, e.g. 0/4"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: I is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: N is not a whole number"))?;
        if count == 0 {
            return Err(format!("--shard {s}: N must be at least 1"));
        }
        if index >= count {
            return Err(format!("--shard {s}: I must be below N (0..{})", count - 1));
        }
        Ok(ShardId { index, count })
    }
    /// Whether line `j` belongs to this shard.
    pub fn owns(&self, j: usize) -> bool {
        j % self.count == self.index
    }
    pub fn file_name(&self) -> String {
        format!("shard-{}-of-{}.bin", self.index, self.count)
    }
}

impl std::fmt::Display for ShardId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A shard's file: who made it, and the lines it owns (the others are `None`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardFile {
    pub version: String,
    pub shard: ShardId,
    /// The scan file's path as given to `huntmap scan`.
    pub scan_file: String,
    pub map: StoredMap,
    /// The critical curves of its lines, once they are all done (a scan of classes; `None`
    /// before, and for a scalar objective).
    pub curves: Option<StoredCurves>,
}

impl ShardFile {
    pub fn complete(&self) -> bool {
        self.map
            .lines
            .iter()
            .enumerate()
            .all(|(j, l)| !self.shard.owns(j) || l.is_some())
    }
}

pub fn encode(s: &ShardFile) -> Vec<u8> {
    store::encode_with(SHARD_MAGIC, s)
}

pub fn decode(bytes: &[u8]) -> Result<ShardFile, String> {
    store::decode_with(SHARD_MAGIC, bytes)
}

/// Reads a shard file; `Ok(None)` when there is none, `Corrupt` when it fails its checksum.
pub fn load(path: &Path) -> Result<Option<ShardFile>, StoreError> {
    match store::read_bytes(path)? {
        None => Ok(None),
        Some(b) => decode(&b).map(Some).map_err(|reason| StoreError::Corrupt {
            path: path.to_path_buf(),
            reason,
        }),
    }
}

/// Writes a shard file atomically.
pub fn save(path: &Path, s: &ShardFile) -> Result<(), StoreError> {
    store::write_bytes(path, &encode(s))
}

/// The shard files in `dir` (`shard-*-of-*.bin`), sorted by name.
pub fn shard_paths(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let rd = std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("shard-") && n.ends_with(".bin"))
        })
        .collect();
    v.sort();
    Ok(v)
}

/// A scan combined from its shards.
#[derive(Clone, Debug, PartialEq)]
pub struct Merged {
    /// The map an unsharded scan stores.
    pub map: StoredMap,
    /// The scan file's path recorded in the shards.
    pub scan_file: String,
    /// How many shards.
    pub shards: usize,
    /// The critical curves of the shards that hold them, combined.
    pub curves: Option<StoredCurves>,
    /// The first shard without critical curves, if any.
    pub without_curves: Option<PathBuf>,
}

/// Checks the shards (same scan file and fingerprint, same huntmap version, the same N, every
/// shard present once and complete) and combines them into the map an unsharded scan stores,
/// and their critical curves into the scan's.
pub fn merge(dir: &Path) -> Result<Merged, String> {
    let paths = shard_paths(dir)?;
    if paths.is_empty() {
        return Err(format!(
            "no shard files (shard-I-of-N.bin) in {}",
            dir.display()
        ));
    }
    let mut shards: Vec<(PathBuf, ShardFile)> = Vec::new();
    for p in &paths {
        match load(p) {
            Ok(Some(s)) => shards.push((p.clone(), s)),
            Ok(None) => return Err(format!("{} vanished while merging", p.display())),
            Err(e) => {
                return Err(format!(
                    "{e}; rerun its task (huntmap scan ... --shard I/N) to recompute it"
                ))
            }
        }
    }
    let (p0, first) = &shards[0];
    for (p, s) in &shards {
        if s.version != VERSION {
            return Err(format!(
                "{} was written by huntmap {}, this is huntmap {VERSION}; rerun that shard",
                p.display(),
                s.version
            ));
        }
        if s.map.fingerprint != first.map.fingerprint || s.map.spec_text != first.map.spec_text {
            return Err(format!(
                "{} is from another scan file than {} (foreign shard); remove one of them",
                p.display(),
                p0.display()
            ));
        }
        if s.shard.count != first.shard.count {
            return Err(format!(
                "{} is shard {} but {} is shard {}: shards of different splits (foreign shard)",
                p.display(),
                s.shard,
                p0.display(),
                first.shard
            ));
        }
        if p.file_name().and_then(|n| n.to_str()) != Some(s.shard.file_name().as_str()) {
            return Err(format!(
                "{} holds shard {} (renamed file?)",
                p.display(),
                s.shard
            ));
        }
    }
    let n = first.shard.count;
    let n_lines = first.map.lines.len();
    for i in 0..n {
        let id = ShardId { index: i, count: n };
        let Some((_, s)) = shards.iter().find(|(_, s)| s.shard == id) else {
            return Err(format!(
                "shard {id} is missing: no {} in {}",
                id.file_name(),
                dir.display()
            ));
        };
        if s.map.lines.len() != n_lines {
            return Err(format!(
                "shard {id} has {} lines, not {n_lines}",
                s.map.lines.len()
            ));
        }
    }
    let mut lines = vec![None; n_lines];
    for j in 0..n_lines {
        let mut holders = shards.iter().filter(|(_, s)| s.map.lines[j].is_some());
        let Some((p, s)) = holders.next() else {
            let id = ShardId {
                index: j % n,
                count: n,
            };
            return Err(format!(
                "line {j} is missing: shard {id} ({}) is incomplete; rerun its task to finish it",
                id.file_name()
            ));
        };
        if let Some((q, _)) = holders.next() {
            return Err(format!(
                "line {j} is present in both {} and {}",
                p.display(),
                q.display()
            ));
        }
        if !s.shard.owns(j) || s.map.lines[j].as_ref().map(|l| l.index) != Some(j) {
            return Err(format!(
                "{} holds line {j}, which is not its own",
                p.display()
            ));
        }
        lines[j] = s.map.lines[j].clone();
    }
    let map = StoredMap {
        spec_text: first.map.spec_text.clone(),
        fingerprint: first.map.fingerprint,
        lines,
    };
    let mut by_index: Vec<&(PathBuf, ShardFile)> = shards.iter().collect();
    by_index.sort_by_key(|(_, s)| s.shard.index);
    Ok(Merged {
        map,
        scan_file: first.scan_file.clone(),
        shards: paths.len(),
        curves: StoredCurves::combine(by_index.iter().filter_map(|(_, s)| s.curves.as_ref())),
        without_curves: by_index
            .iter()
            .find(|(_, s)| s.curves.is_none())
            .map(|(p, _)| p.clone()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_ownership() {
        let s = ShardId::parse("1/3").unwrap();
        assert_eq!(s, ShardId { index: 1, count: 3 });
        assert!(s.owns(1) && s.owns(4) && !s.owns(0));
        assert_eq!(s.file_name(), "shard-1-of-3.bin");
        for bad in ["3/3", "1/0", "a/2", "1", "-1/2", "1/2/3"] {
            assert!(ShardId::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn round_trip_and_damage() {
        let f = ShardFile {
            version: VERSION.into(),
            shard: ShardId { index: 0, count: 2 },
            scan_file: "x.toml".into(),
            map: StoredMap {
                spec_text: "name = \"x\"".into(),
                fingerprint: 7,
                lines: vec![None; 3],
            },
            curves: None,
        };
        let b = encode(&f);
        assert_eq!(decode(&b).unwrap(), f);
        assert!(decode(&b[..b.len() - 2]).unwrap_err().contains("truncated"));
        let mut c = b.clone();
        c[30] ^= 0x10;
        assert!(decode(&c).unwrap_err().contains("checksum"));
        // A map file is not a shard.
        assert!(decode(&crate::store::encode(&f.map)).is_err());
    }
}
