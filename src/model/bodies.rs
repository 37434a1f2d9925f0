//! The reduced bodies of a general scene: each flexible body reduced once and cached by the
//! content of its section, or loaded from the body file the scene names (and refused when
//! that file was reduced from a different section).

use super::ModelError;
use super::cache::{BodyCache, Cached};
use super::source::{check_matches, recorded_scene};
use crate::reduction::eigen::EigenProgress;
use crate::reduction::{ReducedBody, Stage, file};
use crate::scene::{BodyKindName, SystemScene, validate_system};
use std::path::{Path, PathBuf};

/// A rigid body's mass, centre of mass and inertia about it.
type RigidMass = (f64, [f64; 3], [[f64; 3]; 3]);

/// Mass, centre of mass and inertia about it (body axes = mesh coordinates) of a rigid body
/// given by a mesh at uniform density.
fn mass_properties(mesh: &crate::fe::MeshSource, density: f64, base: &Path) -> Result<RigidMass, String> {
    let mesh = crate::fe::build_mesh(mesh, base).map_err(|e| e.to_string())?;
    let p = crate::fe::mass_properties(&mesh, density).map_err(|e| e.to_string())?;
    let (m, s, pi) = (p.mass, p.first_moment, p.second_moment);
    if !(m > 0.0) {
        return Err(format!("the mesh has no mass ({m} kg)"));
    }
    let c = s.map(|x| x / m);
    // Second moment about the centre, then I = tr(Π_c) 1 − Π_c.
    let pc: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| pi[i][j] - m * c[i] * c[j]));
    let tr = pc[0][0] + pc[1][1] + pc[2][2];
    let inertia = std::array::from_fn(|i| std::array::from_fn(|j| if i == j { tr - pc[i][j] } else { -pc[i][j] }));
    Ok((m, c, inertia))
}

/// Where a flexible body's reduced body came from.
#[derive(Debug)]
pub enum BodyOrigin {
    /// The scene's `body_file`.
    File(PathBuf),
    /// The body cache (loaded, or reduced now).
    Cache(Cached),
}

/// Progress of [`load_bodies`]: the body (index, name), then the reduction's stage and
/// eigensolver progress as in [`crate::reduction::reduce_with_progress`].
pub type BodyProgress<'a> = dyn FnMut(usize, &str, Stage, Option<EigenProgress>) + 'a;

/// The reduced body of every flexible body of `s` (named after it), in scene order, with
/// where each came from; a rigid body given by a mesh and a density gets its mass
/// properties from them (and becomes a rigid body of given mass and inertia). A body given only as a `body_file` gets its section from the scene
/// the file records, and the scene is validated again with it (so its markers are checked);
/// a body with both a section and a file must match the file.
pub fn load_bodies(
    s: &mut SystemScene,
    base: &Path,
    cache: &BodyCache,
    progress: &mut BodyProgress,
) -> Result<Vec<(ReducedBody, BodyOrigin)>, ModelError> {
    let mut out = Vec::new();
    let mut filled = false;
    for i in 0..s.bodies.len() {
        let b = &s.bodies[i];
        if b.kind == BodyKindName::Rigid {
            if let (Some(mesh), Some(density)) = (&b.mesh, b.density) {
                let key = format!("bodies[{i}]");
                let (mass, com, inertia) = mass_properties(mesh, density, base)
                    .map_err(|e| ModelError::Invalid(format!("{key}.mesh: {e}")))?;
                let b = &mut s.bodies[i];
                (b.mass, b.center_of_mass, b.inertia, b.mesh, b.density) = (Some(mass), com, Some(inertia), None, None);
            }
            continue;
        }
        let key = format!("bodies[{i}]");
        let name = b.name.clone();
        let (mut rb, origin) = match &b.body_file {
            Some(f) => {
                let path = if Path::new(f).is_absolute() { PathBuf::from(f) } else { base.join(f) };
                let rb = file::load(&path).map_err(|e| ModelError::Invalid(format!("{key}.body_file: {e}")))?;
                match s.body_scene(i) {
                    Some(section) => check_matches(&rb, &section)
                        .map_err(|m| ModelError::Invalid(format!("{key}.body_file {}: {m}", path.display())))?,
                    None => {
                        let recorded = rb.source.as_ref().ok_or_else(|| {
                            ModelError::Invalid(format!(
                                "{key}.body_file {}: the file does not record the body section it was reduced \
                                 from; give the section (mesh, material, interfaces, patches) in the scene",
                                path.display()
                            ))
                        })?;
                        let recorded = recorded_scene(recorded)
                            .map_err(|m| ModelError::Invalid(format!("{key}.body_file: {m}")))?;
                        s.bodies[i].fill_section(&recorded);
                        filled = true;
                    }
                }
                (rb, BodyOrigin::File(path))
            }
            None => {
                let section = s.body_scene(i).ok_or_else(|| ModelError::Invalid(format!("{key}: no body section")))?;
                let (rb, how) = cache
                    .get_or_reduce(&section, base, &mut |stage, p| progress(i, &name, stage, p))
                    .map_err(|e| ModelError::Invalid(format!("{key} `{name}`: {e}")))?;
                (rb, BodyOrigin::Cache(how))
            }
        };
        rb.name = name;
        out.push((rb, origin));
    }
    if filled {
        validate_system(s).map_err(|e| ModelError::Invalid(e.to_string()))?;
    }
    Ok(out)
}
