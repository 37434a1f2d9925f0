//! cbindgen over the crate's C ABI: the one generator of include/thermoflex.h, shared by
//! examples/generate_header.rs (which writes it) and tests/fmi_header.rs (which checks it).

use std::path::Path;

/// The source files that hold the crate's C ABI (add a C-library module here).
pub const ABI_SOURCES: &[&str] = &["src/fmi/fmi2.rs", "src/fmi/fmi3.rs"];

/// The header text cbindgen generates from `ABI_SOURCES` with `cbindgen.toml` under `dir`.
pub fn generate_header(dir: &Path) -> Result<Vec<u8>, String> {
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).map_err(|e| format!("cbindgen.toml: {e}"))?;
    let mut builder = cbindgen::Builder::new().with_config(config);
    for src in ABI_SOURCES {
        builder = builder.with_src(dir.join(src));
    }
    let bindings = builder.generate().map_err(|e| format!("cbindgen could not generate the header: {e}"))?;
    let mut text = Vec::new();
    bindings.write(&mut text);
    Ok(text)
}
