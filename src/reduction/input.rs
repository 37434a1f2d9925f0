//! What the reduction is given: the body (mesh, material, interfaces, thermal patches and
//! how its frame is attached), the reduction settings and the effects to reduce it for.
//! Scenes use [`InterfaceSpec`], [`FrameSpec`] and [`ReductionSettings`] as they are and
//! build a [`BodyInput`] from their body section (`scene::Scene::body_input`).

use super::{Effects, PatchKind};
use crate::fe::{FaceSelection, HeatCapacity, Material, MeshSource};
use serde::{Deserialize, Serialize};

/// A structural interface: a face set coupled to a 6-dof master node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterfaceSpec {
    pub name: String,
    pub faces: FaceSelection,
    /// Master node position (body frame, m); default: the centroid of the face set's nodes.
    #[serde(default)]
    pub master: Option<[f64; 3]>,
    /// How the face follows the master (default: rigidly).
    #[serde(default, skip_serializing_if = "Coupling::is_rigid")]
    pub coupling: Coupling,
}

/// How an interface's face nodes are tied to its master.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coupling {
    /// RBE2-like: every face node moves with the master as a rigid body; the face cannot
    /// deform (nor expand when heated).
    #[default]
    Rigid,
    /// RBE3-like: the master's motion is the least-squares rigid fit of the face nodes'
    /// motion (equal weights); the face deforms freely.
    Distributing,
}

impl Coupling {
    fn is_rigid(&self) -> bool {
        *self == Coupling::Rigid
    }
}

/// How the body frame is attached to the body.
///
/// `Chord` (default): the frame origin follows the first interface's master translation,
/// its x axis points at the second interface's master (the chord), and its roll follows the
/// first interface's rotation about x — the reference conditions of a simply supported beam.
/// `FirstInterface`: all six coordinates of the first interface's master are the reference
/// conditions (a cantilever frame).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameSpec {
    #[default]
    Chord,
    FirstInterface,
}

/// Reduction settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReductionSettings {
    /// Number of structural fixed-interface normal modes Φ_ff.
    #[serde(default = "default_structural_modes")]
    pub structural_modes: usize,
    /// Number of thermal fixed-interface modes Φ_TT.
    #[serde(default = "default_thermal_modes")]
    pub thermal_modes: usize,
    /// Thermal constraint modes Ψ_TT (one per patch coordinate). Unset (the default):
    /// prescribed-temperature patches get them (their temperature is a coordinate, so they
    /// need them) and heat-flux patches are loads, whose responses at the thermal time scales
    /// keep the peak under a torch (a uniform patch coordinate would hold the patch
    /// isothermal). `true`: heat-flux patches are coordinates too; `false`: none (no
    /// prescribed-temperature patch is then possible).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_constraint_modes: Option<bool>,
    /// Keep the thermally induced deformation modes Φ_fT, Ψ_fT.
    #[serde(default = "yes")]
    pub thermally_induced_modes: bool,
    /// Time scales τ (s) the thermal basis must follow: for each, the response shapes of the
    /// body's interior to its thermal interface coordinates (and free heat-flux loads) varying
    /// as e^{t/τ} are added to the thermal basis (shifted thermal constraint modes; docs/theory.md
    /// "Shifted thermal constraint modes"). Empty (the default): the static constraint modes
    /// only, which follow inputs slower than the slowest kept thermal mode. Unset (`None`):
    /// the reduction takes none; a scene infers them from its inputs and run
    /// (`scene::Scene::thermal_time_scales`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_time_scales: Option<Vec<f64>>,
    /// Modal damping ratio ζ of every structural mode (structural damping effect).
    #[serde(default = "default_damping_ratio")]
    pub damping_ratio: f64,
    /// The heat capacity matrix the thermal basis is built on: `lumped` (default) or
    /// `consistent`.
    #[serde(default)]
    pub heat_capacity: HeatCapacity,
}

fn default_structural_modes() -> usize {
    8
}
fn default_thermal_modes() -> usize {
    6
}
fn default_damping_ratio() -> f64 {
    0.01
}
fn yes() -> bool {
    true
}

impl Default for ReductionSettings {
    fn default() -> Self {
        ReductionSettings {
            structural_modes: default_structural_modes(),
            thermal_modes: default_thermal_modes(),
            thermal_constraint_modes: None,
            thermally_induced_modes: true,
            thermal_time_scales: None,
            damping_ratio: default_damping_ratio(),
            heat_capacity: HeatCapacity::default(),
        }
    }
}

/// A thermal patch as the reduction sees it: its faces and what it does (the signal it
/// follows is an online input, not the reduction's).
#[derive(Clone, Debug, PartialEq)]
pub struct PatchInput {
    pub name: String,
    pub faces: FaceSelection,
    pub kind: PatchKind,
    /// Film coefficient h of a convection patch, W/(m² K) (unused otherwise).
    pub film_coefficient: f64,
    /// Every patch node its own thermal interface coordinate.
    pub nodal: bool,
}

/// Everything [`super::reduce`] reads.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInput {
    /// The body's name (the reduced body's).
    pub name: String,
    pub mesh: MeshSource,
    pub material: Material,
    pub interfaces: Vec<InterfaceSpec>,
    pub patches: Vec<PatchInput>,
    pub frame: FrameSpec,
    /// No structural coordinates, whatever the effects say.
    pub rigid: bool,
    pub settings: ReductionSettings,
    /// The effects to reduce for.
    pub effects: Effects,
}
