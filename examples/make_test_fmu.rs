//! Writes the FMU of the test body (a rigid body with two markers, centre of mass off the
//! frame origin) so that the Python and C tests have an FMU to load:
//!
//!     cargo run --example make_test_fmu -- OUT.fmu [LIBRARY.so] [--unpack DIR]
//!
//! LIBRARY defaults to the libthermoflex.so cargo built next to this example. With
//! `--unpack DIR` the archive is also extracted into DIR (for hosts that want a directory).

use std::path::PathBuf;
use thermoflex::fmi::package::find_library;
use thermoflex::fmi::resources::{MarkerSpec, RigidBodySpec, write_rigid_body};

/// The test body (its numbers are repeated in tests/python/conftest.py for the closed forms):
/// m = 2 kg, centre of mass c̄ = (0.1, 0, 0) m, inertia about it diag(0.01, 0.05, 0.05) kg m²;
/// marker 1 at the frame origin, marker 2 at (0.3, 0, 0) rotated +90° about x.
fn test_body() -> RigidBodySpec {
    let m = 2.0;
    let c = [0.1, 0.0, 0.0];
    let j_c = [0.01, 0.05, 0.05];
    let c2: f64 = c.iter().map(|v| v * v).sum();
    let mut inertia = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let d = if i == j { 1.0 } else { 0.0 };
            inertia[i][j] = d * j_c[i] + m * (c2 * d - c[i] * c[j]);
        }
    }
    RigidBodySpec {
        mass: m,
        first_moment: [m * c[0], m * c[1], m * c[2]],
        inertia,
        markers: vec![
            MarkerSpec { position: [0.0, 0.0, 0.0], orientation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] },
            MarkerSpec { position: [0.3, 0.0, 0.0], orientation: [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]] },
        ],
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let mut unpack = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--unpack" {
            unpack = it.next().map(PathBuf::from);
        } else {
            positional.push(PathBuf::from(a));
        }
    }
    let Some(out) = positional.first() else {
        eprintln!("usage: make_test_fmu OUT.fmu [LIBRARY.so] [--unpack DIR]");
        std::process::exit(2);
    };
    let library = match positional.get(1).cloned().or_else(find_library) {
        Some(l) => l,
        None => {
            eprintln!("make_test_fmu: libthermoflex.so not found next to the executable; pass it as the second argument");
            std::process::exit(2);
        }
    };
    let res = std::env::temp_dir().join(format!("thermoflex-test-body-{}", std::process::id()));
    let run = || -> Result<(), String> {
        std::fs::create_dir_all(&res).map_err(|e| format!("{}: {e}", res.display()))?;
        write_rigid_body(&res, &test_body())?;
        thermoflex::fmi::package(&res, &library, "thermoflex_test_body", out).map_err(|e| e.to_string())?;
        if let Some(dir) = &unpack {
            let f = std::fs::File::open(out).map_err(|e| format!("{}: {e}", out.display()))?;
            let mut z = zip::ZipArchive::new(f).map_err(|e| e.to_string())?;
            z.extract(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        Ok(())
    };
    let r = run();
    let _ = std::fs::remove_dir_all(&res);
    if let Err(e) = r {
        eprintln!("make_test_fmu: {e}");
        std::process::exit(1);
    }
    println!("{}", out.display());
}
