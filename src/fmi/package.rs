//! Writes a standard FMI 2.0 `.fmu` archive: `modelDescription.xml`,
//! `binaries/linux64/thermoflex.so`, `resources/` (the body file) and a short
//! `documentation/index.html`.

use super::core::Model;
use super::description::{escape, model_description};
use super::{FmiError, MODEL_IDENTIFIER, resources};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Package an FMU at `out` from the body files in `resources_dir` and the cdylib `library`
/// (the `libthermoflex.so` built by cargo, see [`find_library`]). `name` is the modelName.
pub fn package(resources_dir: &Path, library: &Path, name: &str, out: &Path) -> Result<(), FmiError> {
    let body = resources::load_body(resources_dir).map_err(FmiError::Body)?;
    let model = Model::new(body).map_err(FmiError::Body)?;
    let guid = resources::guid(resources_dir).map_err(FmiError::Body)?;
    let l = model.layout();
    let summary = format!(
        "thermoflex body {name}: {} structural coordinates, {} markers, {} continuous states",
        l.n_f,
        l.n_markers,
        l.n_x()
    );
    let xml = model_description(&model, &guid, name, &summary);
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| FmiError::Io { path, source }
    };
    let zerr = |source| FmiError::Zip { path: out.to_path_buf(), source };
    let lib = std::fs::read(library).map_err(io(library))?;
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), xml.into_bytes()),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), lib),
        ("documentation/index.html".into(), documentation(name, &summary).into_bytes()),
    ];
    let mut entries: Vec<PathBuf> = std::fs::read_dir(resources_dir)
        .map_err(io(resources_dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    entries.sort();
    for p in entries {
        let bytes = std::fs::read(&p).map_err(io(&p))?;
        let file = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        files.push((format!("resources/{file}"), bytes));
    }
    let f = std::fs::File::create(out).map_err(io(out))?;
    let mut zip = zip::ZipWriter::new(f);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
    for (path, bytes) in &files {
        zip.start_file(path.as_str(), opts).map_err(zerr)?;
        zip.write_all(bytes).map_err(io(out))?;
    }
    zip.finish().map_err(zerr)?;
    Ok(())
}

/// The cdylib to package: `libthermoflex.so` next to the running executable or in its
/// parent (cargo puts test and example binaries in `target/<profile>/{deps,examples}`).
pub fn find_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let file = format!("lib{MODEL_IDENTIFIER}.so");
    exe.ancestors().skip(1).take(3).map(|d| d.join(&file)).find(|p| p.is_file())
}

fn documentation(name: &str, summary: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{n}</title></head><body>\n<h1>{n}</h1>\n<p>{s}.</p>\n\
<p>A thermoflex FMU (FMI 2.0, Model Exchange and Co-Simulation): a free body in the floating frame of reference. \
States: frame position <code>R</code>, Euler parameters <code>theta</code>, structural coordinates <code>p_f</code> and their velocities. \
Inputs: force and moment (global axes) at each marker. Outputs: position, velocity, rotation matrix and angular velocity of each marker; \
they depend on the states only (no direct feedthrough). Parameters: initial state (<code>R0</code>, <code>theta0</code>, …), gravity <code>g</code>, \
and the Co-Simulation internal step <code>solver.step</code> (2-stage L-stable SDIRK, the last internal step shortened to land on the communication point).</p>\n\
</body></html>\n",
        n = escape(name),
        s = escape(summary)
    )
}
