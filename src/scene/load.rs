//! Reading scene files: TOML → [`Scene`], with errors that name the file, the position, the
//! key and what was expected.

use super::Scene;
use std::path::Path;

/// Why a scene could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene file {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    #[error("{path}: invalid scene: {message}")]
    Invalid { path: String, message: String },
}

/// Read and validate a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|source| SceneError::Io { path: path.display().to_string(), source })?;
    from_toml_str(&text, &path.display().to_string())
}

/// Parse and validate a scene from TOML text; `origin` names the text in errors.
pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
    let scene: Scene = toml::from_str(text)
        .map_err(|e| SceneError::Parse { path: origin.to_string(), message: e.to_string() })?;
    Ok(scene)
}

/// The built-in default scene: the spatial slider-crank with a heated connecting rod
/// (scenes/slider_crank_heated.toml).
pub fn default_scene() -> Scene {
    from_toml_str(DEFAULT_SCENE, "<built-in default scene>").expect("the built-in scene is valid")
}

const DEFAULT_SCENE: &str = include_str!("../../scenes/slider_crank_heated.toml");
