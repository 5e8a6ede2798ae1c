//! The stored map and checkpoint of a scan (`map.bin`): one file, written to a temporary name and
//! renamed, so that a stopped scan never leaves half a file. Layout:
//!
//! `b"HUNTMAP\x03"` | payload length (u64 LE) | FNV-1a 64 of the payload (u64 LE) | payload,
//!
//! where the payload is the bincode 2 (serde, standard configuration) encoding of [`StoredMap`].
//! A truncated or corrupted file fails the length or checksum test and is reported, not trusted.
//! bincode is used only here.

use crate::checksum::fnv1a64;
use crate::grid::LineResult;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Version 3: a scalar objective's cells hold every speed the study located (version 2: lines
/// may hold a scalar objective's cells).
const MAGIC: &[u8; 8] = b"HUNTMAP\x03";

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
    if payload.len() < len {
        return Err(format!(
            "truncated: {} payload bytes, expected {len}",
            payload.len()
        ));
    }
    if payload.len() > len {
        return Err(format!(
            "trailing bytes: {} payload bytes, longer than the {len} its header says",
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

const JOURNAL_MAGIC: &[u8; 8] = b"HUNTJRN\x03";

/// One finished line, as appended to a checkpoint's journal.
#[derive(Deserialize)]
struct JournalEntry {
    /// The fingerprint of the scan that made the line.
    fingerprint: u64,
    line: LineResult,
}

/// [`JournalEntry`] as written (serde encodes a reference as the value).
#[derive(Serialize)]
struct JournalEntryRef<'a> {
    fingerprint: u64,
    line: &'a LineResult,
}

/// The journal of checkpoint file `map_path` (`map.bin` → `map.journal`).
pub fn journal_path(map_path: &Path) -> PathBuf {
    map_path.with_extension("journal")
}

/// The lines finished since a checkpoint file was last written whole, appended one frame each
/// (the container of [`encode_with`], own magic) and synced. Rewriting the whole checkpoint
/// after every line would cost time and disk writes quadratic in the number of lines; the
/// journal is folded into the checkpoint now and then (see the caller) and at the end.
/// A frame cut short by a crash fails its length or checksum test and is dropped on replay
/// with everything after it (those lines are recomputed).
pub struct Journal {
    path: PathBuf,
    /// Opened at the first append.
    file: Option<std::fs::File>,
    bytes: u64,
}

impl Journal {
    /// An empty journal for `map_path`. An existing journal file is removed; the new one is
    /// created at the first append (a run that finishes no line leaves none).
    pub fn create(map_path: &Path) -> Result<Journal, StoreError> {
        let path = journal_path(map_path);
        remove_journal_file(&path)?;
        Ok(Journal {
            path,
            file: None,
            bytes: 0,
        })
    }

    /// Appends a finished line and syncs it to disk. On failure the journal is cut back to
    /// the lines before (no partial frame is left behind; no file, if it held none).
    pub fn append(&mut self, fingerprint: u64, line: &LineResult) -> Result<(), StoreError> {
        let frame = encode_with(JOURNAL_MAGIC, &JournalEntryRef { fingerprint, line });
        let fail = |e: std::io::Error| StoreError::Write {
            path: self.path.clone(),
            reason: e.to_string(),
        };
        if self.file.is_none() {
            self.file = Some(std::fs::File::create(&self.path).map_err(fail)?);
        }
        let file = self.file.as_mut().expect("opened above");
        if let Err(e) = file.write_all(&frame).and_then(|_| file.sync_data()) {
            if self.bytes == 0 {
                self.file = None;
                let _ = std::fs::remove_file(&self.path);
            } else {
                let _ = file.set_len(self.bytes);
            }
            return Err(fail(e));
        }
        self.bytes += frame.len() as u64;
        Ok(())
    }

    /// Bytes in the journal.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// Removes the journal (its lines are in the checkpoint now).
    pub fn remove(self) -> Result<(), StoreError> {
        drop(self.file);
        remove_journal_file(&self.path)
    }
}

fn remove_journal_file(path: &Path) -> Result<(), StoreError> {
    match std::fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(StoreError::Write {
            path: path.to_path_buf(),
            reason: e.to_string(),
        }),
    }
}

/// What [`replay`] found in a journal.
#[derive(Debug, Default, PartialEq)]
pub struct Replayed {
    /// Lines put into the map (entries of this scan, with an index in range).
    pub applied: usize,
    /// Entries of another scan (another fingerprint), skipped.
    pub foreign: usize,
    /// Why the rest of the journal was dropped, if it was (a frame cut short by a crash).
    pub damaged: Option<String>,
}

/// Puts the lines of the journal of `map_path` that the scan with `fingerprint` made into
/// `lines` (later entries win). No journal: nothing applied.
pub fn replay(
    map_path: &Path,
    fingerprint: u64,
    lines: &mut [Option<LineResult>],
) -> Result<Replayed, StoreError> {
    let path = journal_path(map_path);
    let Some(bytes) = read_bytes(&path)? else {
        return Ok(Replayed::default());
    };
    let mut r = Replayed::default();
    let mut at = 0;
    while at < bytes.len() {
        let rest = &bytes[at..];
        let len = rest
            .get(8..16)
            .and_then(|b| b.try_into().ok())
            .map(u64::from_le_bytes)
            .and_then(|l| usize::try_from(l).ok())
            .and_then(|l| l.checked_add(24))
            .filter(|&l| l <= rest.len());
        let decoded = match len {
            Some(l) => decode_with::<JournalEntry>(JOURNAL_MAGIC, &rest[..l]).map(|e| (e, l)),
            None => Err(format!("frame at byte {at} cut short")),
        };
        match decoded {
            Ok((e, l)) => {
                if e.fingerprint != fingerprint {
                    r.foreign += 1;
                } else if let Some(slot) = lines.get_mut(e.line.index) {
                    *slot = Some(e.line);
                    r.applied += 1;
                }
                at += l;
            }
            Err(reason) => {
                r.damaged = Some(format!("{}: {reason}", path.display()));
                break;
            }
        }
    }
    Ok(r)
}

/// Removes the journal of `map_path`, if any.
pub fn remove_journal(map_path: &Path) -> Result<(), StoreError> {
    remove_journal_file(&journal_path(map_path))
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
        let mut longer = b.clone();
        longer.extend_from_slice(b"garbage");
        let e = decode(&longer).unwrap_err();
        assert!(
            e.starts_with("trailing bytes") && !e.contains("truncated"),
            "{e}"
        );
        let mut c = b.clone();
        let last = c.len() - 1;
        c[last] ^= 1;
        assert!(decode(&c).unwrap_err().contains("checksum"));
        assert!(decode(b"hello").is_err());
    }

    fn line(index: usize) -> LineResult {
        LineResult {
            index,
            value: index as f64 * 0.5,
            cells: Vec::new(),
            boundaries: Vec::new(),
            refine_evals: index,
            down: Vec::new(),
            down_boundaries: Vec::new(),
            extra: Vec::new(),
            scalar: None,
        }
    }

    #[test]
    fn journal_replays_its_lines_and_drops_a_cut_tail() {
        let dir = std::env::temp_dir().join(format!("huntmap-journal-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let map_path = dir.join("map.bin");
        let mut j = Journal::create(&map_path).unwrap();
        j.append(7, &line(2)).unwrap();
        j.append(8, &line(0)).unwrap(); // another scan's
        j.append(7, &line(1)).unwrap();
        j.append(7, &line(9)).unwrap(); // out of range: ignored
        let len = j.bytes();
        drop(j);
        let mut lines = vec![None; 3];
        let r = replay(&map_path, 7, &mut lines).unwrap();
        assert_eq!((r.applied, r.foreign, r.damaged), (2, 1, None));
        assert_eq!(lines, vec![None, Some(line(1)), Some(line(2))]);
        // A crash in the middle of the last frame: the frames before it are kept.
        let path = journal_path(&map_path);
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes.len() as u64, len);
        std::fs::write(&path, &bytes[..bytes.len() - 5]).unwrap();
        let mut lines = vec![None; 3];
        let r = replay(&map_path, 7, &mut lines).unwrap();
        assert_eq!((r.applied, r.foreign), (2, 1));
        assert!(r.damaged.unwrap().contains("cut short"));
        // No journal: nothing.
        remove_journal(&map_path).unwrap();
        let r = replay(&map_path, 7, &mut lines).unwrap();
        assert_eq!(r, Replayed::default());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
