//! The thermomechanical Craig-Bampton reduction (seed eqs. 1–2; docs/theory.md, "Reduction") and the
//! reduced body it produces.
//!
//! * [`budget`] — the memory a reduction will need, checked before it starts,
//! * [`eigen`] — the project's shift-invert block Lanczos eigensolver on a sparse Cholesky,
//! * [`invariants`] — the inertia invariants the FFRF body needs,
//! * [`file`] — the versioned, checked reduced-body file,
//! * `craig_bampton` — the basis, the reduced matrices and [`reduce`].
//!
//! The online stages (body, mechanism, FMI) read only [`ReducedBody`].

pub mod budget;
mod craig_bampton;
pub mod eigen;
pub mod file;
mod input;
pub mod invariants;
pub mod linalg;

pub use craig_bampton::{ReductionError, ReductionReport, Stage, reduce, reduce_with_progress};
pub use input::{BodyInput, Coupling, FrameSpec, InterfaceSpec, PatchInput, ReductionSettings};

use crate::fe::Material;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

pub use invariants::Invariants;

/// What a reduced body was built from: the scene its reduction read (TOML) and a content key
/// of it. The reduction stage stores it as given; the model layer writes and reads it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodySource {
    pub scene: String,
    /// Hex SHA-256 of what the reduction reads.
    pub key: String,
}

/// The physical effects a body is reduced and run with (a scene resolves them from what it
/// declares and what it forces; docs/scenes.md, `[effects]`). An effect that is off adds no
/// coordinates and no terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Effects {
    pub elasticity: bool,
    pub heat_conduction: bool,
    pub thermal_expansion: bool,
    pub thermal_inertia_coupling: bool,
    pub thermoelastic_heating: bool,
    pub structural_damping: bool,
    pub gravity: bool,
}

/// A reduced thermomechanical body: everything the online stage needs, nothing per FE node
/// except the optional field rows used for pictures and summaries.
///
/// Coordinates. `p_f` (length `n_f`) = [fixed-interface modal coordinates (`n_f_modes`),
/// structural interface coordinates]; `p_T` (length `n_t`) = [thermal modal coordinates
/// (`n_t_modes`), free patch coordinates, prescribed patch coordinates (the last
/// `n_t_inputs`, which are inputs, not states)]. The body-frame displacement of node `a` is
/// `Φ_a p` with `p = (p_f, p_T)` and `Φ = [B_ff B_fT]` (seed eq. 1); its temperature rise is
/// `B_TT,a p_T`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReducedBody {
    pub name: String,
    /// What it was reduced from and its content key (`None` for a body reduced from a
    /// [`BodyInput`] alone; a scene's bodies record their scene, see `model::source`).
    #[serde(default)]
    pub source: Option<BodySource>,
    /// The effects this body was reduced for.
    pub effects: Effects,
    pub material: Material,
    /// Number of structural coordinates p_f.
    pub n_f: usize,
    /// How many of them are fixed-interface modal coordinates (the rest are interface ones).
    pub n_f_modes: usize,
    /// Number of thermal coordinates p_T (modal, free patch, prescribed patch).
    pub n_t: usize,
    /// How many of them are thermal modal coordinates: the fixed-interface eigenmodes (as
    /// many as `time_constants_s`), then the shifted thermal constraint modes.
    pub n_t_modes: usize,
    /// How many trailing thermal coordinates are prescribed patch temperatures (inputs).
    pub n_t_inputs: usize,
    /// Structural fixed-interface eigenfrequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Thermal fixed-interface time constants C/λ, s.
    pub time_constants_s: Vec<f64>,
    /// Inertia invariants over Φ = [B_ff B_fT] (n_p = n_f + n_t columns).
    pub invariants: Invariants,
    /// K̄_ff = B_ffᵀ K B_ff (n_f×n_f).
    #[serde(deserialize_with = "file::matrix")]
    pub k_ff: DMatrix<f64>,
    /// D̄_ff, modal damping (n_f×n_f); zero when structural damping is off.
    #[serde(deserialize_with = "file::matrix")]
    pub d_ff: DMatrix<f64>,
    /// K̄_fT = B_ffᵀ (K B_fT − K_uT B_TT) (n_f×n_t).
    #[serde(deserialize_with = "file::matrix")]
    pub k_ft: DMatrix<f64>,
    /// The p_T block of the strain energy (n_t×n_t; zero without thermal expansion):
    /// B_fTᵀ K B_fT − B_fTᵀ K_uT B_TT − B_TTᵀ K_uTᵀ B_fT + B_TTᵀ K_θθ B_TT. With K̄_ff and
    /// K̄_fT it gives the strain energy ½ ∫ (ε − ε_θ)ᵀ D (ε − ε_θ) dV of any reduced state.
    #[serde(deserialize_with = "file::matrix")]
    pub k_tt_strain: DMatrix<f64>,
    /// C̄_TT = B_TTᵀ C B_TT (n_t×n_t).
    #[serde(deserialize_with = "file::matrix")]
    pub c_tt: DMatrix<f64>,
    /// K̄_TT = B_TTᵀ (K_T + H) B_TT (n_t×n_t), conduction plus convection.
    #[serde(deserialize_with = "file::matrix")]
    pub k_tt: DMatrix<f64>,
    /// Structural interfaces (joint attachment points), in scene order.
    pub interfaces: Vec<InterfaceRows>,
    /// Thermal patches, in scene order.
    pub patches: Vec<PatchRows>,
    /// Nodal rows for pictures and temperature summaries.
    pub field: FieldRows,
}

/// The rows of the basis at a structural interface master node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InterfaceRows {
    pub name: String,
    /// Undeformed master position x̄ (body frame), m.
    pub position: [f64; 3],
    /// Translation rows (3 × n_p): master displacement = `translation · p`.
    #[serde(deserialize_with = "file::matrix")]
    pub translation: DMatrix<f64>,
    /// Rotation rows (3 × n_p): small master rotation vector = `rotation · p`.
    #[serde(deserialize_with = "file::matrix")]
    pub rotation: DMatrix<f64>,
}

/// What a thermal patch does in the reduced model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PatchKind {
    /// Prescribed temperature: its coordinate(s) are inputs.
    Temperature,
    /// Heat flux: `load` maps a flux (W/m²) to reduced heat loads.
    HeatFlux,
    /// Convection: `load` maps an ambient temperature rise (K) to reduced heat loads; its
    /// film term is inside `k_tt`.
    Convection,
}

/// A thermal patch in the reduced model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PatchRows {
    pub name: String,
    pub kind: PatchKind,
    /// Indices into p_T of this patch's interface coordinates (empty when the patch is not
    /// an interface: convection, or a flux patch without constraint modes).
    pub coordinates: Vec<usize>,
    /// Reduced load per unit patch value (n_t): flux W/m² or ambient rise K.
    pub load: DVector<f64>,
    /// Patch area, m².
    pub area: f64,
}

/// Nodal rows of the basis, for pictures (VTK) and temperature summaries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldRows {
    /// Undeformed node positions (body frame), m.
    pub nodes: Vec<[f64; 3]>,
    /// Element connectivity (VTK cell type code per element, node indices in VTK order).
    pub cells: Vec<(u8, Vec<usize>)>,
    /// Φ rows (3N × n_p): node a's displacement is rows 3a..3a+3 times p.
    #[serde(deserialize_with = "file::matrix")]
    pub displacement: DMatrix<f64>,
    /// B_TT rows (N × n_t): node temperature rises.
    #[serde(deserialize_with = "file::matrix")]
    pub temperature: DMatrix<f64>,
    /// Capacity-weighted mean temperature rise = `mean_temperature · p_T`.
    pub mean_temperature: DVector<f64>,
    /// Boundary faces as polygons of node indices in cyclic order (quadratic faces list
    /// corner and mid-side nodes around the boundary), for contour pictures.
    pub surface: Vec<Vec<usize>>,
}
