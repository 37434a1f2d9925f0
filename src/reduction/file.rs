//! The reduced-body file: what the offline reduction saves and the online stages (FMU
//! instantiation, the monolithic solver) load, so a body is reduced once.
//!
//! Layout (little-endian):
//!
//! | bytes | content |
//! | --- | --- |
//! | 8 | magic `TFLXBODY` |
//! | 4 | u32 format version ([`FORMAT_VERSION`]) |
//! | 8 | u64 payload length |
//! | 4 | u32 CRC-32 (IEEE) of the payload |
//! | … | payload: the [`ReducedBody`] as MessagePack with field names (self-describing) |
//!
//! The header lets a load refuse, with a message naming the file, anything that is not a
//! body file, a file of another format version, a truncated file and a corrupted one,
//! before trying to decode the payload.

use super::ReducedBody;
use nalgebra::DMatrix;
use serde::{Deserialize, Deserializer};
use std::path::Path;

/// The file magic.
pub const MAGIC: [u8; 8] = *b"TFLXBODY";
/// The format version this build writes and reads. Bump it on any change to
/// [`ReducedBody`] that older readers could misread.
pub const FORMAT_VERSION: u32 = 4;
/// Header length: magic, version, payload length, CRC.
pub const HEADER_LEN: usize = 8 + 4 + 8 + 4;

/// Why a reduced-body file could not be written or read. `path` is the file (or
/// `<bytes>` for [`from_bytes`]).
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("cannot write reduced-body file {path}: {source}")]
    Write { path: String, source: std::io::Error },
    #[error("cannot read reduced-body file {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("{path} is not a thermoflex body file (it does not start with TFLXBODY)")]
    NotABodyFile { path: String },
    #[error("{path} was written by format version {found} but this build reads version {expected}")]
    Version { path: String, found: u32, expected: u32 },
    #[error("{path} is truncated (expected {expected} bytes, found {found})")]
    Truncated { path: String, expected: u64, found: u64 },
    #[error("{path} has {extra} unexpected bytes after the payload")]
    TrailingBytes { path: String, extra: u64 },
    #[error("{path} is corrupted (CRC mismatch: the header says {expected:08x}, the payload has {found:08x})")]
    Corrupted { path: String, expected: u32, found: u32 },
    #[error("{path} has an undecodable payload: {message}")]
    Payload { path: String, message: String },
    #[error("{path} holds an inconsistent body: {message}")]
    Inconsistent { path: String, message: String },
}

/// Serialise a body to the file format (header and payload).
pub fn to_bytes(body: &ReducedBody) -> Vec<u8> {
    // Serialising plain data (numbers, strings, vectors, nalgebra matrices) to an
    // in-memory MessagePack buffer cannot fail.
    let payload = rmp_serde::to_vec_named(body).expect("a ReducedBody always serialises");
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
}

/// Decode a body from the file format.
pub fn from_bytes(bytes: &[u8]) -> Result<ReducedBody, FileError> {
    decode(bytes, "<bytes>")
}

/// Write a body to `path` (through a temporary file renamed into place, so a crash never
/// leaves a half-written body under the final name).
pub fn save(body: &ReducedBody, path: &Path) -> Result<(), FileError> {
    let err = |source| FileError::Write { path: path.display().to_string(), source };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, to_bytes(body)).map_err(err)?;
    std::fs::rename(&tmp, path).map_err(err)
}

/// Read a body from `path`.
pub fn load(path: &Path) -> Result<ReducedBody, FileError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| FileError::Read { path: name.clone(), source })?;
    decode(&bytes, &name)
}

fn decode(bytes: &[u8], path: &str) -> Result<ReducedBody, FileError> {
    let path = || path.to_string();
    let found = bytes.len() as u64;
    let head = &bytes[..bytes.len().min(MAGIC.len())];
    if head != &MAGIC[..head.len()] || bytes.is_empty() {
        return Err(FileError::NotABodyFile { path: path() });
    }
    if bytes.len() < HEADER_LEN {
        return Err(FileError::Truncated { path: path(), expected: HEADER_LEN as u64, found });
    }
    let u32_at = |at: usize| u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let version = u32_at(8);
    if version != FORMAT_VERSION {
        return Err(FileError::Version { path: path(), found: version, expected: FORMAT_VERSION });
    }
    let mut len = [0u8; 8];
    len.copy_from_slice(&bytes[12..20]);
    let payload_len = u64::from_le_bytes(len);
    let expected = (HEADER_LEN as u64).saturating_add(payload_len);
    if found < expected {
        return Err(FileError::Truncated { path: path(), expected, found });
    }
    if found > expected {
        return Err(FileError::TrailingBytes { path: path(), extra: found - expected });
    }
    let payload = &bytes[HEADER_LEN..];
    let (stored, actual) = (u32_at(20), crc32fast::hash(payload));
    if stored != actual {
        return Err(FileError::Corrupted { path: path(), expected: stored, found: actual });
    }
    let body: ReducedBody =
        rmp_serde::from_slice(payload).map_err(|e| FileError::Payload { path: path(), message: e.to_string() })?;
    counts(&body).map_err(|message| FileError::Inconsistent { path: path(), message })?;
    Ok(body)
}

/// The body's coordinate counts against the data it holds: a count is only trusted once
/// it matches the invariants' columns, so that no user of the body sizes anything (or adds
/// counts, overflowing) by a number the file merely claims.
fn counts(b: &ReducedBody) -> Result<(), String> {
    let n_p = b.invariants.n_p();
    if b.n_f.checked_add(b.n_t) != Some(n_p) {
        return Err(format!(
            "n_f = {} and n_t = {} do not add up to the {n_p} columns of its invariants (n_f + n_t)",
            b.n_f, b.n_t
        ));
    }
    if b.n_f_modes > b.n_f {
        return Err(format!("n_f_modes = {} is more than n_f = {}", b.n_f_modes, b.n_f));
    }
    Ok(())
}

/// A body matrix as nalgebra writes it (data, rows, columns), with its dimensions checked
/// before it is built: nalgebra's own deserialiser multiplies the file's row and column
/// counts unchecked, so hostile counts overflow (a panic in debug builds; in release, a
/// matrix whose dimensions do not match its data).
pub(super) fn matrix<'de, D: Deserializer<'de>>(d: D) -> Result<DMatrix<f64>, D::Error> {
    let (data, rows, cols): (Vec<f64>, usize, usize) = Deserialize::deserialize(d)?;
    match rows.checked_mul(cols) {
        Some(n) if n == data.len() => Ok(DMatrix::from_vec(rows, cols, data)),
        _ => Err(serde::de::Error::custom(format!(
            "a matrix of {rows} × {cols} has {} entries (its dimensions do not match its data)",
            data.len()
        ))),
    }
}

/// A list of body matrices, each checked as [`matrix`] checks one.
pub(super) fn matrices<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<DMatrix<f64>>, D::Error> {
    struct Checked(DMatrix<f64>);
    impl<'de> Deserialize<'de> for Checked {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            matrix(d).map(Checked)
        }
    }
    Ok(Vec::<Checked>::deserialize(d)?.into_iter().map(|m| m.0).collect())
}
