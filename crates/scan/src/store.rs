//! The stored map and checkpoint of a scan (`map.bin`): one file, written to a temporary name and
//! renamed, so that a stopped scan never leaves half a file. Layout:
//!
//! `b"HUNTMAP\x01"` | payload length (u64 LE) | FNV-1a 64 of the payload (u64 LE) | payload,
//!
//! where the payload is the bincode 2 (serde, standard configuration) encoding of [`StoredMap`].
//! A truncated or corrupted file fails the length or checksum test and is reported, not trusted.
//! bincode is used only here.

use crate::grid::LineResult;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

const MAGIC: &[u8; 8] = b"HUNTMAP\x01";

/// FNV-1a, 64 bits.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// A scan's results so far: the scan file, its fingerprint and the finished lines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredMap {
    /// The scan file's text.
    pub spec_text: String,
    /// [`crate::ScanSpec::fingerprint`] of the scan that made the lines.
    pub fingerprint: u64,
    /// One entry per line of the grid; `None` for lines not computed yet.
    pub lines: Vec<Option<LineResult>>,
}

impl StoredMap {
    pub fn complete(&self) -> bool {
        self.lines.iter().all(Option::is_some)
    }
}

#[derive(Debug, Error)]
pub enum StoreError {
    #[error("cannot read {}: {reason}", path.display())]
    Read { path: PathBuf, reason: String },
    #[error("cannot write {}: {reason}", path.display())]
    Write { path: PathBuf, reason: String },
    #[error("{} is damaged ({reason})", path.display())]
    Corrupt { path: PathBuf, reason: String },
}

/// Encodes a map into the file's bytes.
pub fn encode(map: &StoredMap) -> Vec<u8> {
    encode_with(MAGIC, map)
}

/// Decodes the file's bytes; the error says what is wrong.
pub fn decode(bytes: &[u8]) -> Result<StoredMap, String> {
    decode_with(MAGIC, bytes)
}

/// The container of every huntmap binary file: `magic` | length | FNV-1a 64 | bincode payload.
pub fn encode_with<T: Serialize>(magic: &[u8; 8], value: &T) -> Vec<u8> {
    let payload = bincode::serde::encode_to_vec(value, bincode::config::standard())
        .expect("a stored value always encodes");
    let mut out = Vec::with_capacity(payload.len() + 24);
    out.extend_from_slice(magic);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a64(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
}

/// Decodes a container written by [`encode_with`] with the same `magic`.
pub fn decode_with<T: serde::de::DeserializeOwned>(
    magic: &[u8; 8],
    bytes: &[u8],
) -> Result<T, String> {
    if bytes.len() < 24 || &bytes[..8] != magic {
        return Err("not a huntmap file of this kind".into());
    }
    let len = u64::from_le_bytes(bytes[8..16].try_into().unwrap_or_default()) as usize;
    let sum = u64::from_le_bytes(bytes[16..24].try_into().unwrap_or_default());
    let payload = &bytes[24..];
    if payload.len() != len {
        return Err(format!(
            "truncated: {} payload bytes, expected {len}",
            payload.len()
        ));
    }
    if fnv1a64(payload) != sum {
        return Err("checksum mismatch".into());
    }
    let (value, used): (T, usize) =
        bincode::serde::decode_from_slice(payload, bincode::config::standard())
            .map_err(|e| format!("undecodable: {e}"))?;
    if used != len {
        return Err("trailing bytes".into());
    }
    Ok(value)
}

/// Reads a file of raw bytes; `Ok(None)` when there is none.
pub fn read_bytes(path: &Path) -> Result<Option<Vec<u8>>, StoreError> {
    match std::fs::read(path) {
        Ok(b) => Ok(Some(b)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(StoreError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        }),
    }
}

/// Writes bytes atomically (temporary file next to `path`, sync, rename). On any failure (a
/// full disk, typically) the temporary file is removed and `path` keeps its previous contents.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    let tmp = path.with_extension("bin.tmp");
    let fail = |p: &Path, e: std::io::Error| {
        let _ = std::fs::remove_file(&tmp);
        StoreError::Write {
            path: p.to_path_buf(),
            reason: e.to_string(),
        }
    };
    let mut f = std::fs::File::create(&tmp).map_err(|e| fail(&tmp, e))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(|e| fail(&tmp, e))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| fail(path, e))
}

/// Reads a map file; `Ok(None)` when there is none.
pub fn load(path: &Path) -> Result<Option<StoredMap>, StoreError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(StoreError::Read {
                path: path.to_path_buf(),
                reason: e.to_string(),
            })
        }
    };
    decode(&bytes)
        .map(Some)
        .map_err(|reason| StoreError::Corrupt {
            path: path.to_path_buf(),
            reason,
        })
}

/// Writes a map file atomically (temporary file, sync, rename).
pub fn save(path: &Path, map: &StoredMap) -> Result<(), StoreError> {
    write_bytes(path, &encode(map))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_damage() {
        let m = StoredMap {
            spec_text: "name = \"x\"".into(),
            fingerprint: 42,
            lines: vec![None, None],
        };
        let b = encode(&m);
        assert_eq!(decode(&b).unwrap(), m);
        assert!(decode(&b[..b.len() - 1]).unwrap_err().contains("truncated"));
        let mut c = b.clone();
        let last = c.len() - 1;
        c[last] ^= 1;
        assert!(decode(&c).unwrap_err().contains("checksum"));
        assert!(decode(b"hello").is_err());
    }

    #[test]
    fn fnv_known_value() {
        // FNV-1a 64 of "a" (reference value of the algorithm).
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
