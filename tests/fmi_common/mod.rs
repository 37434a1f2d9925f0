//! What the FMI tests share: the reduced rod of the built-in default scene (reduced once
//! per test binary, a few seconds) and its resources directory.
#![allow(dead_code)]

use std::path::Path;
use std::sync::OnceLock;
use thermoflex::reduction::{self, ReducedBody};

/// The reduced body of the built-in default scene (the heated slider-crank rod).
pub fn default_body() -> &'static ReducedBody {
    static BODY: OnceLock<ReducedBody> = OnceLock::new();
    BODY.get_or_init(|| {
        let scene = thermoflex::scene::default_scene();
        reduction::reduce(&scene.body_input(), Path::new("."), &mut |_| {}).expect("the default scene reduces").0
    })
}

/// Write the default body into `dir` as an FMU resources directory.
pub fn write_default_resources(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    thermoflex::fmi::resources::write_body(dir, default_body()).unwrap();
}
