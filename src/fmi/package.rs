//! Writes a standard `.fmu` archive, FMI 2.0 or FMI 3.0: `modelDescription.xml`, the library
//! (`binaries/linux64/thermoflex.so` for FMI 2, `binaries/x86_64-linux/thermoflex.so` for
//! FMI 3; the one library exports both function sets), `resources/` (the reduced body file)
//! and `documentation/index.html` ([`super::documentation`]).

use super::core::Model;
use super::description::{model_description, model_description_3};
use super::{FmiError, FmiVersion, MODEL_IDENTIFIER, documentation, resources};
use crate::reduction::{ReducedBody, file};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Package an FMU at `out` from the body file in `resources_dir` (and any other files
/// there) and the cdylib `library` (the `libthermoflex.so` built by cargo, see
/// [`find_library`]). `name` is the modelName. Returns the model description written.
pub fn package(
    resources_dir: &Path,
    library: &Path,
    name: &str,
    out: &Path,
    version: FmiVersion,
) -> Result<String, FmiError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| FmiError::Io { path, source }
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(resources_dir)
        .map_err(io(resources_dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    entries.sort();
    let mut res = Vec::new();
    for p in entries {
        let bytes = std::fs::read(&p).map_err(io(&p))?;
        res.push((p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(), bytes));
    }
    let body = resources::load_body(resources_dir).map_err(FmiError::Body)?;
    write_fmu(&body, &res, library, name, out, version)
}

/// Package an FMU at `out` for the reduced body `body` (stored as `resources/body.tfbody`);
/// see [`package`]. Returns the model description written.
pub fn package_body(
    body: &ReducedBody,
    library: &Path,
    name: &str,
    out: &Path,
    version: FmiVersion,
) -> Result<String, FmiError> {
    let res = vec![(resources::BODY_FILE.to_string(), file::to_bytes(body))];
    write_fmu(body, &res, library, name, out, version)
}

/// The `modelDescription.xml` of the FMU [`package_body`] writes for `body`.
pub fn model_description_of(body: &ReducedBody, name: &str, version: FmiVersion) -> Result<String, FmiError> {
    let res = vec![(resources::BODY_FILE.to_string(), file::to_bytes(body))];
    Ok(describe(body, &res, name, version)?.0)
}

/// Model description and documentation for `body` with resources `res`.
fn describe(
    body: &ReducedBody,
    res: &[(String, Vec<u8>)],
    name: &str,
    version: FmiVersion,
) -> Result<(String, String), FmiError> {
    let model = Model::new(body).map_err(FmiError::Body)?;
    let guid = resources::guid_of(res);
    let l = model.layout();
    let summary = format!(
        "thermoflex body {name}: {} structural coordinates, {} thermal states, {} interfaces, {} thermal patches, {} continuous states",
        l.n_f,
        l.n_z,
        l.n_markers,
        l.n_patches,
        l.n_x()
    );
    let xml = match version {
        FmiVersion::V2 => model_description(&model, &guid, name, &summary),
        FmiVersion::V3 => model_description_3(&model, &guid, name, &summary),
    };
    let doc = documentation::documentation(&model, body, name, &summary, version).map_err(FmiError::Body)?;
    Ok((xml, doc))
}

/// The `documentation/index.html` of the FMU [`package_body`] writes for `body`.
pub fn documentation_of(body: &ReducedBody, name: &str, version: FmiVersion) -> Result<String, FmiError> {
    let res = vec![(resources::BODY_FILE.to_string(), file::to_bytes(body))];
    Ok(describe(body, &res, name, version)?.1)
}

fn write_fmu(
    body: &ReducedBody,
    res: &[(String, Vec<u8>)],
    library: &Path,
    name: &str,
    out: &Path,
    version: FmiVersion,
) -> Result<String, FmiError> {
    let (xml, doc) = describe(body, res, name, version)?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| FmiError::Io { path, source }
    };
    let zerr = |source| FmiError::Zip { path: out.to_path_buf(), source };
    let lib = std::fs::read(library).map_err(io(library))?;
    let mut files: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{}/{MODEL_IDENTIFIER}.so", version.platform()), &lib),
    ];
    files.push(("documentation/index.html".into(), doc.as_bytes()));
    for (file, bytes) in res {
        files.push((format!("resources/{file}"), bytes));
    }
    let f = std::fs::File::create(out).map_err(io(out))?;
    let mut zip = zip::ZipWriter::new(f);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (path, bytes) in &files {
        zip.start_file(path.as_str(), opts).map_err(zerr)?;
        zip.write_all(bytes).map_err(io(out))?;
    }
    zip.finish().map_err(zerr)?;
    Ok(xml)
}

/// The cdylib to package, `libthermoflex.so`, found relative to the running executable (see
/// [`library_candidates`]); `None` when there is none ([`library_not_found`] says where it
/// looked).
pub fn find_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    newest(library_candidates(&exe))
}

/// Where cargo leaves `libthermoflex.so` relative to an executable `exe` in
/// `target/<profile>/`: next to it when the library was asked for (`cargo build`), else only
/// in `deps/` (`cargo run -- …` builds the binary, and the cdylib with it, but puts the
/// library only there); for test and example binaries (in `target/<profile>/deps` and
/// `…/examples`) the same two places one folder up. In search order.
pub fn library_candidates(exe: &Path) -> Vec<PathBuf> {
    let file = format!("lib{MODEL_IDENTIFIER}.so");
    let mut out: Vec<PathBuf> = Vec::new();
    for dir in exe.ancestors().skip(1).take(2) {
        for p in [dir.join(&file), dir.join("deps").join(&file)] {
            if !out.contains(&p) {
                out.push(p);
            }
        }
    }
    out
}

/// The most recently modified of the existing `paths`, the first on a tie: a library left
/// next to the executable by an earlier `cargo build` is older than the one a later
/// `cargo run` rebuilt in `deps/`, and packaging it would ship stale code.
fn newest(paths: Vec<PathBuf>) -> Option<PathBuf> {
    let mut best: Option<(std::time::SystemTime, PathBuf)> = None;
    for p in paths {
        let Ok(modified) = std::fs::metadata(&p).and_then(|m| m.modified()) else { continue };
        if best.as_ref().is_none_or(|(t, _)| modified > *t) {
            best = Some((modified, p));
        }
    }
    best.map(|(_, p)| p)
}

/// Why [`find_library`] found nothing, and what to do: the places searched, how to build the
/// library, and `alternative` (the caller's way around, e.g. an option naming the library).
pub fn library_not_found(alternative: &str) -> String {
    let searched = match std::env::current_exe() {
        Ok(exe) => library_candidates(&exe).iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "),
        Err(e) => format!("(the executable's path is unknown: {e})"),
    };
    format!(
        "lib{MODEL_IDENTIFIER}.so (the FMU's library) was not found; looked for {searched}. Build it with \
         `cargo build --release` (`cargo build` for a debug executable), or {alternative}"
    )
}
