//! The finite element model: meshes (built-in bar generators, Gmsh import), 3D solid
//! elements (Hex8, Hex20, Tet4, Tet10) for linear elasticity and heat conduction, and the
//! assembly of the body-frame matrices:
//!
//! * `mass` — the scalar consistent mass pattern `m_ab = ∫ ρ N_a N_b dV` (N×N); the
//!   structural mass matrix is `M = m ⊗ I₃`,
//! * `stiffness` K (3N×3N), `thermal_stress` K_uT (3N×N, virtual work of the thermal stress
//!   `D α (1,1,1,0,0,0) ϑ`, so that equilibrium reads `K u − K_uT ϑ = f`),
//! * `capacity` C (N×N) and `conductivity` K_T (N×N),
//! * surface terms: convection H and its load, heat-flux load.
//!
//! Submodules: [`shape`] (reference elements), [`quadrature`] (Gauss rules), `element`
//! (element kernels), `assembly`, `mesh` (generators, face selection), `gmsh` (import),
//! `surface` (convection and flux terms).
//!
//! Degree-of-freedom numbering: node `a` has displacement dofs `3a, 3a+1, 3a+2` and
//! temperature dof `a`. Nodal temperatures are rises `ϑ = T − T_ref`.

mod assembly;
mod element;
mod gmsh;
mod grading;
pub mod locate;
mod mesh;
pub mod quadrature;
pub mod shape;
mod spec;
mod surface;

pub use assembly::{MassProperties, assemble, mass_properties, validate_material};
pub use grading::{AxialRefinement, MAX_LAYERS, axial_layer_count, axial_stations};
pub use mesh::{boundary_faces, build_mesh, element_components, face_centroid, face_nodes, select_faces};
pub use shape::vtk_cell;
pub use spec::{BoxRegion, ElementKind, FaceSelection, HeatCapacity, Material, MeshSource};
pub use surface::{convection, face_area, surface_load};

/// Sparse matrix type used throughout the FE and reduction stages.
pub type Sparse = faer::sparse::SparseColMat<usize, f64>;

/// A solid element: its type and its node indices in Gmsh order.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    pub kind: ElementKind,
    pub nodes: Vec<usize>,
}

/// Boundary face types (the faces of the solid elements).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FaceKind {
    Tri3,
    Tri6,
    Quad4,
    Quad8,
}

/// A boundary face: its type and node indices in Gmsh order (outward normal by the
/// right-hand rule).
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    pub kind: FaceKind,
    pub nodes: Vec<usize>,
}

/// A mesh with named face sets and node sets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Node coordinates, body frame, m.
    pub nodes: Vec<[f64; 3]>,
    pub elements: Vec<Element>,
    /// Named sets of boundary faces.
    pub face_sets: std::collections::BTreeMap<String, Vec<Face>>,
    /// Named sets of nodes.
    pub node_sets: std::collections::BTreeMap<String, Vec<usize>>,
    /// Where each element came from, for messages (a Gmsh file's element tag and line);
    /// empty for a generated mesh, whose elements are named by their index.
    pub element_origins: Vec<String>,
}

/// The assembled FE model of one body.
#[derive(Clone, Debug)]
pub struct FeModel {
    /// Scalar consistent mass pattern m_ab = ∫ρ N_a N_b dV (N×N), kg.
    pub mass: Sparse,
    /// Stiffness K (3N×3N), N/m.
    pub stiffness: Sparse,
    /// Thermal stress coupling K_uT (3N×N), N/K.
    pub thermal_stress: Sparse,
    /// Consistent heat capacity C = ρc ∫ N Nᵀ dV (N×N), J/K.
    pub capacity: Sparse,
    /// The diagonal of the lumped heat capacity (N), J/K: per element, the diagonal of the
    /// consistent matrix scaled to the element's capacity (HRZ lumping), summed over the
    /// elements. Every entry is positive, for quadratic elements too.
    pub lumped_capacity: Vec<f64>,
    /// Conductivity K_T (N×N), W/K.
    pub conductivity: Sparse,
}

impl FeModel {
    /// The heat capacity matrix in the form asked for: the consistent one, or the lumped
    /// diagonal on the same sparsity pattern (off-diagonal entries zero).
    pub fn capacity_matrix(&self, form: HeatCapacity) -> Sparse {
        match form {
            HeatCapacity::Consistent => self.capacity.clone(),
            HeatCapacity::Lumped => {
                let mut c = self.capacity.clone();
                let (cp, ri) = (c.symbolic().col_ptr().to_vec(), c.symbolic().row_idx().to_vec());
                let val = c.val_mut();
                for j in 0..cp.len() - 1 {
                    for k in cp[j]..cp[j + 1] {
                        val[k] = if ri[k] == j { self.lumped_capacity[j] } else { 0.0 };
                    }
                }
                c
            }
        }
    }
}

/// Why a mesh or an FE model could not be built.
#[derive(Debug, thiserror::Error)]
pub enum FeError {
    #[error("{0}")]
    Mesh(String),
    /// `element` is the index in [`Mesh::elements`]; `name` how the user knows it (the
    /// index for a generated mesh, the file's tag and line for a Gmsh one).
    #[error("element {name}: {message}")]
    Element { element: usize, name: String, message: String },
    #[error("cannot read mesh file {path}: {message}")]
    File { path: String, message: String },
}
