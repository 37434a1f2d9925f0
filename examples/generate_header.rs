//! Writes the C header `include/thermoflex.h` from the crate's C ABI with cbindgen.
//!
//! The header is committed; the build never writes into the source tree. After changing the
//! C ABI (src/fmi/fmi2.rs, src/fmi/fmi3.rs), regenerate it with
//!
//!     cargo run --example generate_header
//!
//! and commit the result; tests/fmi_header.rs fails while the committed header is stale.

#[path = "../tests/header_gen/mod.rs"]
mod header_gen;

fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = match header_gen::generate_header(dir) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let path = dir.join("include").join("thermoflex.h");
    if let Err(e) = std::fs::create_dir_all(dir.join("include")).and_then(|_| std::fs::write(&path, &text)) {
        eprintln!("error: {}: {e}", path.display());
        std::process::exit(1);
    }
    println!("wrote {}", path.display());
}
