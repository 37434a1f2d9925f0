//! Build script: regenerate the C header include/thermoflex.h from the crate's C ABI with
//! cbindgen (over the ABI source files listed in `ABI_SOURCES`), writing it only when its
//! content changes (so the build does not loop). tests/fmi_header.rs includes this file as a
//! module and checks that the committed header is current.

use std::path::PathBuf;

/// The source files that hold the crate's C ABI (add a C-library module here).
pub const ABI_SOURCES: &[&str] = &["src/fmi/fmi2.rs", "src/fmi/fmi3.rs"];

fn main() {
    for src in ABI_SOURCES {
        println!("cargo:rerun-if-changed={src}");
    }
    println!("cargo:rerun-if-changed=cbindgen.toml");
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let text = match generate_header(&dir) {
        Ok(t) => t,
        Err(e) => {
            // A half-edited source must not fail the build here; the compiler reports it.
            println!("cargo:warning={e}");
            return;
        }
    };
    let header = dir.join("include").join("thermoflex.h");
    if std::fs::read(&header).ok().as_deref() != Some(text.as_slice()) {
        if let Err(e) = std::fs::create_dir_all(dir.join("include")).and_then(|_| std::fs::write(&header, &text)) {
            println!("cargo:warning={}: {e}", header.display());
        }
    }
}

/// The header text cbindgen generates from `ABI_SOURCES` with `cbindgen.toml` (also called by
/// tests/fmi_header.rs).
pub fn generate_header(dir: &std::path::Path) -> Result<Vec<u8>, String> {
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
