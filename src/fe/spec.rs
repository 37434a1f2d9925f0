//! What the FE stage is given: where a mesh comes from, its element type, the material, and
//! selections of boundary faces. Scenes use these types as they are (their TOML shape is
//! these types' serde form).

use super::AxialRefinement;
use serde::{Deserialize, Serialize};

/// Where the mesh comes from. Generated bars lie along the body x axis from x = 0 to
/// x = length, centred on the axis; they provide the face sets `end0` (x = 0), `end1`
/// (x = length) and `lateral` (the side surface).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MeshSource {
    /// A rectangular bar of structured hexahedra (or tetrahedra split from them).
    BoxBar {
        length: f64,
        width: f64,
        height: f64,
        /// Element counts along x, y, z.
        divisions: [usize; 3],
        #[serde(default)]
        element: ElementKind,
        /// Layers along x graded towards stations (default: uniform).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        refine: Option<AxialRefinement>,
    },
    /// A round bar: structured O-grid of hexahedra in the cross-section, extruded along x.
    RoundBar {
        length: f64,
        radius: f64,
        /// Element layers along the axis.
        axial_divisions: usize,
        /// Cross-section refinement (the O-grid has 12·n² quadrilaterals for n = this).
        #[serde(default = "default_section_divisions")]
        section_divisions: usize,
        #[serde(default)]
        element: ElementKind,
        /// Layers along x graded towards stations (default: uniform).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        refine: Option<AxialRefinement>,
    },
    /// A Gmsh 4.1 ASCII `.msh` file (binary ones are refused); physical groups name face
    /// and node sets.
    /// A relative path is relative to the scene file.
    Gmsh { path: String },
}

fn default_section_divisions() -> usize {
    1
}

impl MeshSource {
    /// For a Gmsh mesh, its file path resolved against `base` (for a scene, its file's
    /// directory); `None` for generated meshes.
    pub fn gmsh_path(&self, base: &std::path::Path) -> Option<std::path::PathBuf> {
        match self {
            MeshSource::Gmsh { path } => {
                let p = std::path::Path::new(path);
                Some(if p.is_absolute() { p.to_path_buf() } else { base.join(p) })
            }
            _ => None,
        }
    }
}

/// Solid element types.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    Hex8,
    #[default]
    Hex20,
    Tet4,
    Tet10,
}

/// How the heat capacity matrix is formed. The consistent matrix of quadratic elements
/// has negative off-diagonal couplings that let a temperature front thinner than an element
/// pull its neighbours below the surrounding temperature; the lumped (HRZ) one is a positive
/// diagonal and keeps the transient within its bounds far better (docs/accuracy.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeatCapacity {
    #[default]
    Consistent,
    Lumped,
}

/// Linear isotropic thermoelastic material.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Thermal conductivity k, W/(m K).
    pub conductivity: f64,
    /// Specific heat capacity c, J/(kg K).
    pub specific_heat: f64,
    /// Linear thermal expansion coefficient α, 1/K.
    pub expansion: f64,
    /// Reference (stress-free) temperature T_ref, K.
    pub reference_temperature: f64,
}

impl Material {
    /// Structural steel as in the default scene.
    pub fn steel() -> Self {
        Material {
            youngs_modulus: 200e9,
            poisson_ratio: 0.3,
            density: 7870.0,
            conductivity: 45.0,
            specific_heat: 460.0,
            expansion: 1.2e-5,
            reference_temperature: 293.15,
        }
    }
}

/// A set of boundary faces: a named face set of the mesh, optionally restricted to the
/// faces whose centroid lies inside an axis-aligned box (body frame, m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaceSelection {
    /// Name of a face set (`end0`, `end1`, `lateral` for generated bars; a physical group
    /// for Gmsh meshes).
    pub set: String,
    /// Keep only faces whose centroid has `min <= x <= max` component-wise.
    #[serde(default)]
    pub within: Option<BoxRegion>,
}

/// Axis-aligned box, body frame, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxRegion {
    pub min: [f64; 3],
    pub max: [f64; 3],
}
