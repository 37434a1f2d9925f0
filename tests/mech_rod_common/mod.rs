//! Shared helpers of the tests on the real reduced connecting rod (tests/mech_rod_*.rs):
//! loading a scene file from scenes/, reducing it, building the monolithic model and
//! stepping it, plus the closed-form slider-crank kinematics (x_s = √(L² − e² − r² + 2 e r sin φ)).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use thermoflex::model::monolithic::{self, SceneModel};
use thermoflex::reduction::{self, ReducedBody};
use thermoflex::scene::{self, Scene};

/// Crank radius r and slider offset e of the default scenes, m.
pub const R: f64 = 0.15;
pub const E: f64 = 0.10;

/// The crate's scenes/ directory.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// Load `scenes/<name>.toml`.
pub fn load_scene(name: &str) -> Scene {
    let path = scenes_dir().join(format!("{name}.toml"));
    scene::load(&path).unwrap_or_else(|e| panic!("scene {}: {e}", path.display()))
}

/// Reduce a scene (its mesh is generated, so the base directory does not matter).
pub fn reduce(scene: &Scene) -> ReducedBody {
    reduction::reduce(&scene.body_input(), &scenes_dir(), &mut |_| {}).expect("reduction succeeds").0
}

/// Build the monolithic model of a scene around its reduced rod.
pub fn build(scene: &Scene, rb: &ReducedBody) -> SceneModel {
    monolithic::build(scene, rb).expect("scene model builds")
}

/// Closed-form slider position x_s(φ) = √(L² − e² − r² + 2 e r sin φ).
pub fn x_s(l: f64, phi: f64) -> f64 {
    (l * l - E * E - R * R + 2.0 * E * R * phi.sin()).sqrt()
}

/// True when every entry is finite.
pub fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}
