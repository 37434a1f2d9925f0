//! What an FMU carries in its `resources/` directory — the reduced body file
//! (`body.tfbody`, written by `reduction::file::save`) — and the GUID derived from it.

use crate::reduction::{self, ReducedBody};
use std::path::Path;

/// File name of the reduced body inside `resources/`.
pub const BODY_FILE: &str = "body.tfbody";

/// Version of the variable table layout; part of the GUID so that an FMU packaged by an
/// older layout is refused rather than misread.
const LAYOUT_VERSION: &str = "fmi-layout-2";

/// Load the reduced body from an FMU's resources directory.
pub fn load_body(resources: &Path) -> Result<ReducedBody, String> {
    let path = resources.join(BODY_FILE);
    reduction::file::load(&path).map_err(|e| e.to_string())
}

/// Write `body` as the body file into `dir` (which becomes the FMU's resources).
pub fn write_body(dir: &Path, body: &ReducedBody) -> Result<(), String> {
    let path = dir.join(BODY_FILE);
    reduction::file::save(body, &path).map_err(|e| e.to_string())
}

/// The GUID of an FMU: a 128-bit FNV-1a hash over the layout version and every file of the
/// resources directory (sorted names and contents), written as `{8-4-4-4-12}` hex.
pub fn guid(resources: &Path) -> Result<String, String> {
    let mut files = Vec::new();
    let rd = std::fs::read_dir(resources).map_err(|e| format!("{}: {e}", resources.display()))?;
    for entry in rd {
        let entry = entry.map_err(|e| format!("{}: {e}", resources.display()))?;
        if entry.file_type().map_err(|e| e.to_string())?.is_file() {
            let bytes = std::fs::read(entry.path()).map_err(|e| format!("{}: {e}", entry.path().display()))?;
            files.push((entry.file_name().to_string_lossy().into_owned(), bytes));
        }
    }
    Ok(guid_of(&files))
}

/// The GUID of resources given as (file name, contents) pairs (see [`guid`]).
pub fn guid_of(files: &[(String, Vec<u8>)]) -> String {
    let mut sorted: Vec<&(String, Vec<u8>)> = files.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    let mut h = Fnv128::new();
    h.update(LAYOUT_VERSION.as_bytes());
    for (name, bytes) in sorted {
        h.update(name.as_bytes());
        h.update(&[0]);
        h.update(&(bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    }
    let x = format!("{:032x}", h.0);
    format!("{{{}-{}-{}-{}-{}}}", &x[0..8], &x[8..12], &x[12..16], &x[16..20], &x[20..32])
}

/// FNV-1a, 128 bits (a stable content hash; not cryptographic, which a GUID need not be).
struct Fnv128(u128);

impl Fnv128 {
    fn new() -> Self {
        Fnv128(0x6c62272e07bb014262b821756295c58d)
    }
    fn update(&mut self, bytes: &[u8]) {
        const PRIME: u128 = 0x0000000001000000000000000000013b;
        for &b in bytes {
            self.0 ^= b as u128;
            self.0 = self.0.wrapping_mul(PRIME);
        }
    }
}
