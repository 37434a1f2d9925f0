//! Writes the FMU of the default scene's rod (reduced here, a few seconds) so that the
//! Python and C tests have an FMU to load:
//!
//!     cargo run --example make_test_fmu -- OUT.fmu [LIBRARY.so] [--unpack DIR] [--fmi3 OUT3.fmu]
//!
//! With `--fmi3 OUT3.fmu` the FMI 3.0 FMU of the same body is written too (one reduction).
//! LIBRARY defaults to the libthermoflex.so cargo built next to this example. With
//! `--unpack DIR` the archive is also extracted into DIR (for hosts that want a directory).
//! The same FMU as `thermoflex fmu -o OUT.fmu`.

use std::path::{Path, PathBuf};
use thermoflex::fmi::FmiVersion;
use thermoflex::fmi::package::find_library;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let mut unpack = None;
    let mut fmi3 = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--unpack" {
            unpack = it.next().map(PathBuf::from);
        } else if a == "--fmi3" {
            fmi3 = it.next().map(PathBuf::from);
        } else {
            positional.push(PathBuf::from(a));
        }
    }
    let Some(out) = positional.first() else {
        eprintln!("usage: make_test_fmu OUT.fmu [LIBRARY.so] [--unpack DIR] [--fmi3 OUT3.fmu]");
        std::process::exit(2);
    };
    let library = match positional.get(1).cloned().or_else(find_library) {
        Some(l) => l,
        None => {
            eprintln!(
                "make_test_fmu: libthermoflex.so not found next to the executable; pass it as the second argument"
            );
            std::process::exit(2);
        }
    };
    let run = || -> Result<(), String> {
        let scene = thermoflex::scene::default_scene();
        let (body, _) = thermoflex::reduction::reduce(&scene.body_input(), Path::new("."), &mut |_| {})
            .map_err(|e| e.to_string())?;
        thermoflex::fmi::package_body(&body, &library, &scene.name, out, FmiVersion::V2).map_err(|e| e.to_string())?;
        if let Some(out3) = &fmi3 {
            thermoflex::fmi::package_body(&body, &library, &scene.name, out3, FmiVersion::V3)
                .map_err(|e| e.to_string())?;
        }
        if let Some(dir) = &unpack {
            let f = std::fs::File::open(out).map_err(|e| format!("{}: {e}", out.display()))?;
            let mut z = zip::ZipArchive::new(f).map_err(|e| e.to_string())?;
            z.extract(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        Ok(())
    };
    if let Err(e) = run() {
        eprintln!("make_test_fmu: {e}");
        std::process::exit(1);
    }
    println!("{}", out.display());
}
