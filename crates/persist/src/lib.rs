//! Atomic, checksummed, versioned files, so that nothing learned is lost.
//!
//! Three layers, each usable alone:
//!
//! - [`seal`] / [`open`]: a pure byte envelope (magic, kind, format version,
//!   length, CRC-32) around any payload. A torn, truncated or corrupt file is
//!   detected, and a file of another kind or version is refused with an error
//!   that says so.
//! - [`write_atomic`] / [`read_file`]: write to a temporary file beside the
//!   target, flush it to disk, then rename it over the target, so a reader
//!   sees either the old file or the new one, never half of one.
//! - [`CheckpointStore`]: numbered checkpoints in a directory, the newest few
//!   kept; loading takes the newest one whose envelope verifies, so a
//!   checkpoint torn by a crash falls back to the previous good one.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// First bytes of every sealed file.
pub const MAGIC: &[u8; 8] = b"SNNNAV\x00\x01";

/// Longest kind tag accepted in an envelope.
const MAX_KIND_LEN: usize = 64;

/// Why sealed bytes could not be opened.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum EnvelopeError {
    /// The bytes do not start with [`MAGIC`]: not one of our files.
    #[error("not an snn-nav file (bad magic bytes)")]
    BadMagic,
    /// The bytes end before the header or the payload does.
    #[error("truncated: {needed} bytes needed, {got} present")]
    Truncated {
        /// Bytes the header announced.
        needed: usize,
        /// Bytes actually present.
        got: usize,
    },
    /// The kind tag is not the one expected.
    #[error("this is a {found:?} file, expected {expected:?}")]
    WrongKind {
        /// The kind the caller expected.
        expected: String,
        /// The kind found in the file.
        found: String,
    },
    /// The format version is not one the caller can read.
    #[error(
        "{kind:?} format version {found} is not supported (this build reads version {supported})"
    )]
    UnsupportedVersion {
        /// The file's kind.
        kind: String,
        /// The version found in the file.
        found: u32,
        /// The version this build reads.
        supported: u32,
    },
    /// The payload's checksum does not match: the file is corrupt.
    #[error("checksum mismatch: stored {stored:#010x}, computed {computed:#010x} (corrupt file)")]
    Checksum {
        /// CRC-32 stored in the header.
        stored: u32,
        /// CRC-32 of the payload as read.
        computed: u32,
    },
    /// The header itself is malformed.
    #[error("malformed header: {0}")]
    Malformed(&'static str),
    /// Bytes follow the payload.
    #[error("{0} unexpected bytes after the payload")]
    TrailingBytes(usize),
}

/// Wraps `payload` in an envelope of the given `kind` and format `version`.
///
/// Layout (little endian): magic (8) · kind length (u16) · kind (UTF-8) ·
/// version (u32) · payload length (u64) · CRC-32 of payload (u32) · payload.
///
/// # Panics
/// If `kind` is longer than 64 bytes (a programming error: kinds are
/// constants).
pub fn seal(kind: &str, version: u32, payload: &[u8]) -> Vec<u8> {
    assert!(kind.len() <= MAX_KIND_LEN, "envelope kind too long");
    let mut out = Vec::with_capacity(8 + 2 + kind.len() + 4 + 8 + 4 + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(kind.len() as u16).to_le_bytes());
    out.extend_from_slice(kind.as_bytes());
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// Opens an envelope made by [`seal`], checking magic, kind, version,
/// length and checksum, and returns the payload.
pub fn open<'a>(bytes: &'a [u8], kind: &str, version: u32) -> Result<&'a [u8], EnvelopeError> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take(8)? != MAGIC {
        return Err(EnvelopeError::BadMagic);
    }
    let kind_len = u16::from_le_bytes(r.array()?) as usize;
    if kind_len > MAX_KIND_LEN {
        return Err(EnvelopeError::Malformed("kind tag too long"));
    }
    let found_kind = std::str::from_utf8(r.take(kind_len)?)
        .map_err(|_| EnvelopeError::Malformed("kind tag is not UTF-8"))?;
    if found_kind != kind {
        return Err(EnvelopeError::WrongKind {
            expected: kind.to_owned(),
            found: found_kind.to_owned(),
        });
    }
    let found_version = u32::from_le_bytes(r.array()?);
    if found_version != version {
        return Err(EnvelopeError::UnsupportedVersion {
            kind: kind.to_owned(),
            found: found_version,
            supported: version,
        });
    }
    let len = u64::from_le_bytes(r.array()?);
    let stored = u32::from_le_bytes(r.array()?);
    let len = usize::try_from(len).map_err(|_| EnvelopeError::Malformed("length overflows"))?;
    let payload = r.take(len)?;
    let computed = crc32fast::hash(payload);
    if computed != stored {
        return Err(EnvelopeError::Checksum { stored, computed });
    }
    match bytes.len() - r.pos {
        0 => Ok(payload),
        n => Err(EnvelopeError::TrailingBytes(n)),
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], EnvelopeError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(EnvelopeError::Truncated {
                needed: self.pos.saturating_add(n),
                got: self.bytes.len(),
            });
        };
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], EnvelopeError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

/// Why a file could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum PersistError {
    /// An I/O operation failed; names the path and the operation.
    #[error("{op} {path}: {source}")]
    Io {
        /// What was being done (`"writing"`, `"renaming to"`, ...).
        op: &'static str,
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
    /// The file was read but its envelope is bad.
    #[error("{path}: {source}")]
    Envelope {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong with it.
        source: EnvelopeError,
    },
    /// No checkpoint in the store verifies.
    #[error("no valid checkpoint in {dir} ({tried} tried)")]
    NoValidCheckpoint {
        /// The store's directory.
        dir: PathBuf,
        /// How many candidate files were rejected.
        tried: usize,
    },
}

fn io_err<'a>(op: &'static str, path: &'a Path) -> impl FnOnce(io::Error) -> PersistError + 'a {
    move |source| PersistError::Io {
        op,
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// directory is written and synced, then renamed over `path`, then the
/// directory is synced. Readers see the old content or the new, never a mix.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PersistError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    fs::create_dir_all(dir).map_err(io_err("creating directory", dir))?;
    let name = path
        .file_name()
        .ok_or_else(|| PersistError::Io {
            op: "writing",
            path: path.to_path_buf(),
            source: io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"),
        })?
        .to_string_lossy();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)
            .map_err(io_err("creating", &tmp))?;
        f.write_all(bytes).map_err(io_err("writing", &tmp))?;
        f.sync_all().map_err(io_err("syncing", &tmp))?;
        drop(f);
        fs::rename(&tmp, path).map_err(io_err("renaming to", path))?;
        // Make the rename itself durable.
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Reads a whole file; a missing file is an error that names it.
pub fn read_file(path: &Path) -> Result<Vec<u8>, PersistError> {
    fs::read(path).map_err(io_err("reading", path))
}

/// Seals `payload` and writes it atomically to `path`.
pub fn save(path: &Path, kind: &str, version: u32, payload: &[u8]) -> Result<(), PersistError> {
    write_atomic(path, &seal(kind, version, payload))
}

/// Reads `path` and opens its envelope, returning the payload.
pub fn load(path: &Path, kind: &str, version: u32) -> Result<Vec<u8>, PersistError> {
    let bytes = read_file(path)?;
    open(&bytes, kind, version)
        .map(<[u8]>::to_vec)
        .map_err(|source| PersistError::Envelope {
            path: path.to_path_buf(),
            source,
        })
}

/// Numbered checkpoints `<stem>.<000000123>.ckpt` in one directory.
///
/// [`CheckpointStore::save`] writes the next number atomically and removes
/// all but the newest `keep`; [`CheckpointStore::load_latest`] returns the
/// newest checkpoint whose envelope verifies, skipping torn or corrupt ones
/// (each skip is reported back so the caller can log it).
#[derive(Debug, Clone)]
pub struct CheckpointStore {
    dir: PathBuf,
    stem: String,
    kind: String,
    version: u32,
    keep: usize,
}

/// A checkpoint found by [`CheckpointStore::load_latest`].
#[derive(Debug)]
pub struct Loaded {
    /// The checkpoint's sequence number.
    pub sequence: u64,
    /// Its file.
    pub path: PathBuf,
    /// The verified payload.
    pub payload: Vec<u8>,
    /// Newer checkpoints that were skipped, with the reason.
    pub skipped: Vec<(PathBuf, PersistError)>,
}

impl CheckpointStore {
    /// A store in `dir` for files `<stem>.<n>.ckpt` of the given envelope
    /// kind and version, keeping the newest `keep` (at least 2, so that a
    /// torn newest one always has a predecessor).
    pub fn new(dir: impl Into<PathBuf>, stem: &str, kind: &str, version: u32, keep: usize) -> Self {
        Self {
            dir: dir.into(),
            stem: stem.to_owned(),
            kind: kind.to_owned(),
            version,
            keep: keep.max(2),
        }
    }

    /// The store's directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path_of(&self, seq: u64) -> PathBuf {
        self.dir.join(format!("{}.{seq:09}.ckpt", self.stem))
    }

    /// Sequence numbers present on disk, oldest first.
    pub fn list(&self) -> Result<Vec<u64>, PersistError> {
        let entries = match fs::read_dir(&self.dir) {
            Ok(e) => e,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(e) => return Err(io_err("listing", &self.dir)(e)),
        };
        let prefix = format!("{}.", self.stem);
        let mut seqs: Vec<u64> = entries
            .filter_map(Result::ok)
            .filter_map(|e| {
                let name = e.file_name().into_string().ok()?;
                let mid = name.strip_prefix(&prefix)?.strip_suffix(".ckpt")?;
                mid.parse().ok()
            })
            .collect();
        seqs.sort_unstable();
        Ok(seqs)
    }

    /// Writes `payload` as the next checkpoint and prunes old ones. Returns
    /// the new checkpoint's path.
    pub fn save(&self, payload: &[u8]) -> Result<PathBuf, PersistError> {
        let seqs = self.list()?;
        let next = seqs.last().map_or(0, |s| s + 1);
        let path = self.path_of(next);
        save(&path, &self.kind, self.version, payload)?;
        let all = self.list()?;
        if all.len() > self.keep {
            for &old in &all[..all.len() - self.keep] {
                let p = self.path_of(old);
                fs::remove_file(&p).map_err(io_err("removing", &p))?;
            }
        }
        Ok(path)
    }

    /// The newest checkpoint that verifies, or `Ok(None)` when the store is
    /// empty. Errors when checkpoints exist but none verifies.
    pub fn load_latest(&self) -> Result<Option<Loaded>, PersistError> {
        let seqs = self.list()?;
        if seqs.is_empty() {
            return Ok(None);
        }
        let mut skipped = Vec::new();
        for &seq in seqs.iter().rev() {
            let path = self.path_of(seq);
            match load(&path, &self.kind, self.version) {
                Ok(payload) => {
                    return Ok(Some(Loaded {
                        sequence: seq,
                        path,
                        payload,
                        skipped,
                    }));
                }
                Err(e) => skipped.push((path, e)),
            }
        }
        Err(PersistError::NoValidCheckpoint {
            dir: self.dir.clone(),
            tried: skipped.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seal_open_round_trip() {
        let sealed = seal("network-state", 3, b"hello");
        assert_eq!(open(&sealed, "network-state", 3).unwrap(), b"hello");
    }

    #[test]
    fn every_truncation_is_detected() {
        let sealed = seal("k", 1, &[7u8; 100]);
        for n in 0..sealed.len() {
            let err = open(&sealed[..n], "k", 1).unwrap_err();
            assert!(
                matches!(
                    err,
                    EnvelopeError::Truncated { .. } | EnvelopeError::BadMagic
                ),
                "length {n}: {err:?}"
            );
        }
    }

    #[test]
    fn every_single_bit_flip_in_the_payload_is_detected() {
        let sealed = seal("k", 1, &[0x5au8; 64]);
        let start = sealed.len() - 64;
        for i in start..sealed.len() {
            for bit in 0..8 {
                let mut b = sealed.clone();
                b[i] ^= 1 << bit;
                assert!(matches!(
                    open(&b, "k", 1),
                    Err(EnvelopeError::Checksum { .. })
                ));
            }
        }
    }

    #[test]
    fn wrong_kind_version_and_trailing_bytes_are_named() {
        let sealed = seal("network-state", 2, b"x");
        assert_eq!(
            open(&sealed, "results", 2).unwrap_err().to_string(),
            "this is a \"network-state\" file, expected \"results\""
        );
        assert!(matches!(
            open(&sealed, "network-state", 3),
            Err(EnvelopeError::UnsupportedVersion {
                found: 2,
                supported: 3,
                ..
            })
        ));
        let mut longer = sealed.clone();
        longer.push(0);
        assert_eq!(
            open(&longer, "network-state", 2),
            Err(EnvelopeError::TrailingBytes(1))
        );
        assert_eq!(
            open(b"garbage!garbage!", "k", 1),
            Err(EnvelopeError::BadMagic)
        );
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temp_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/results.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = fs::read_dir(p.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("results.json")]);
    }

    #[test]
    fn missing_file_error_names_the_path() {
        let err = read_file(Path::new("/nonexistent/dir/state.bin")).unwrap_err();
        assert!(
            err.to_string().contains("/nonexistent/dir/state.bin"),
            "{err}"
        );
    }

    #[test]
    fn checkpoint_store_keeps_newest_and_falls_back_past_a_torn_one() {
        let dir = tempfile::tempdir().unwrap();
        let store = CheckpointStore::new(dir.path(), "brain", "network-state", 1, 3);
        assert!(store.load_latest().unwrap().is_none());
        for i in 0..5u8 {
            store.save(&[i; 10]).unwrap();
        }
        assert_eq!(store.list().unwrap(), vec![2, 3, 4]);
        let latest = store.load_latest().unwrap().unwrap();
        assert_eq!((latest.sequence, latest.payload[0]), (4, 4));

        // Tear the newest: cut it in half, as a crash mid-write without the
        // atomic rename could.
        let newest = store.path_of(4);
        let bytes = fs::read(&newest).unwrap();
        fs::write(&newest, &bytes[..bytes.len() / 2]).unwrap();
        let loaded = store.load_latest().unwrap().unwrap();
        assert_eq!((loaded.sequence, loaded.payload[0]), (3, 3));
        assert_eq!(loaded.skipped.len(), 1);
        assert!(loaded.skipped[0].1.to_string().contains("truncated"));

        // Corrupt every remaining one: a clear error, not a silent default.
        for seq in [2, 3] {
            let p = store.path_of(seq);
            let mut b = fs::read(&p).unwrap();
            let last = b.len() - 1;
            b[last] ^= 0xff;
            fs::write(&p, b).unwrap();
        }
        let err = store.load_latest().unwrap_err();
        assert!(err.to_string().contains("no valid checkpoint"), "{err}");
    }
}
