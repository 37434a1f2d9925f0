//! Gmsh 4.1 import.
use super::{FeError, Mesh};
pub fn read(path: &std::path::Path) -> Result<Mesh, FeError> {
    Err(FeError::File { path: path.display().to_string(), message: "todo".into() })
}
