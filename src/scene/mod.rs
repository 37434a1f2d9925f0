//! The scene: what a user declares in `scene.toml` — the flexible body (mesh source,
//! material, structural interfaces, thermal patches), the mechanism, the loads, the
//! effects, and the reduction, solver and output settings.
//!
//! The TOML file is a serialisation of these public types, so a Rust user can build the
//! same scene in code. SI units throughout (m, kg, s, K, W, Pa). Temperatures in scene
//! files are absolute (K); internally the FE and reduced models use the temperature rise
//! `ϑ = T − T_ref`.

use serde::{Deserialize, Serialize};

pub use crate::fe::{BoxRegion, ElementKind, FaceSelection, Material, MeshSource};
pub use crate::reduction::{FrameSpec, InterfaceSpec, ReductionSettings};

mod effects;
mod load;
mod overrides;
mod system;
mod validate;

pub use effects::{Effect, EffectOrigin, EffectStatus, Effects};
pub use load::{
    DEFAULT_SCENE, SceneError, SceneFile, any_from_toml_str, default_scene, from_toml_str, load, load_any,
    load_with_dir, system_from_toml_str, to_toml_string, validate, validate_system,
};
pub use overrides::{Override, load_with_overrides};
pub use system::{
    AxisRef, BodyItem, BodyKindName, Component, DriverItem, DriverKindName, ForceItem, ForceKindName, GroundSpec,
    JointItem, JointKindName, LoadAxes, MarkerItem, Orientation, ProbeItem, ProbeKindName, SYSTEM_FORMAT, SystemScene,
    body_key, split_marker_ref,
};

impl Scene {
    /// What the reduction reads of this scene: the body section with its patches' kinds
    /// (not their signals), the reduction settings and the resolved effects.
    pub fn body_input(&self) -> crate::reduction::BodyInput {
        use crate::reduction::{PatchInput, PatchKind};
        let b = &self.body;
        crate::reduction::BodyInput {
            name: self.name.clone(),
            mesh: b.graded_mesh(),
            material: b.material,
            interfaces: b.interfaces.clone(),
            patches: b
                .patches
                .iter()
                .map(|p| {
                    let (kind, film_coefficient) = match &p.load {
                        PatchLoad::Temperature { .. } => (PatchKind::Temperature, 0.0),
                        PatchLoad::HeatFlux { .. } => (PatchKind::HeatFlux, 0.0),
                        PatchLoad::Convection { film_coefficient, .. } => (PatchKind::Convection, *film_coefficient),
                    };
                    PatchInput { name: p.name.clone(), faces: p.faces.clone(), kind, film_coefficient, nodal: p.nodal }
                })
                .collect(),
            frame: b.frame,
            rigid: b.rigid,
            settings: ReductionSettings {
                thermal_time_scales: Some(self.thermal_time_scales().0),
                ..self.reduction.clone()
            },
            effects: Effects::resolve(self),
        }
    }
}

impl Scene {
    /// The thermal time scales the body's basis is built for, and why: the scene's
    /// `reduction.thermal_time_scales` when given; otherwise inferred from its inputs and its
    /// run. The shortest input time scale τ_in is the shortest interval over which a patch
    /// signal (temperature, flux or ambient table) changes, or the run's end time t_end if
    /// shorter or if no signal changes (then the start itself is the step the field
    /// follows). The scales are log-spaced from τ_in / 50 to 2.5 t_end, three per decade
    /// (2 to 12 of them): the fast end carries the thin front a ramp drives into the body, the
    /// slow end the field's spread over the run (docs/accuracy.md, "Bounded temperatures").
    /// A body without thermal patches gets none.
    pub fn thermal_time_scales(&self) -> (Vec<f64>, String) {
        if let Some(given) = &self.reduction.thermal_time_scales {
            return (given.clone(), "given by reduction.thermal_time_scales".into());
        }
        if self.body.patches.is_empty() {
            return (Vec::new(), "none: the body has no thermal patches".into());
        }
        let t_end = self.solver.end_time;
        let mut tau_in = t_end;
        let mut source = "the run's end time".to_string();
        for p in &self.body.patches {
            let signal = match &p.load {
                PatchLoad::Temperature { temperature } => temperature,
                PatchLoad::HeatFlux { flux } => flux,
                PatchLoad::Convection { ambient, .. } => ambient,
            };
            if let Signal::Table { time, value } = signal {
                for k in 1..time.len().min(value.len()) {
                    let dt = time[k] - time[k - 1];
                    if dt > 0.0 && value[k] != value[k - 1] && dt < tau_in {
                        tau_in = dt;
                        source = format!("patch `{}`'s signal, changing over {dt} s", p.name);
                    }
                }
            }
        }
        if !(tau_in.is_finite() && tau_in > 0.0) {
            return (Vec::new(), "none: the run's end time is not positive".into());
        }
        let (lo, hi) = (tau_in / 50.0, 2.5 * t_end);
        if !(lo.is_normal() && hi.is_finite()) {
            return (Vec::new(), format!("none: the run's end time {t_end} s is too short or too long to scale"));
        }
        // Clamped in floating point, before the cast: hi / lo may still be huge.
        let n = ((3.0 * (hi / lo).log10()).round().clamp(1.0, 11.0) as usize + 1).max(2);
        let scales = (0..n).map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64)).collect();
        let why = format!(
            "inferred: {n} scales from τ_in / 50 to 2.5 t_end, with τ_in = {tau_in} s ({source}) and t_end = {t_end} s"
        );
        (scales, why)
    }
}

impl BodySpec {
    /// The body's mesh source with the refinement a generated bar is given when the scene
    /// sets none: its layers graded towards the x where a heating patch (prescribed
    /// temperature or heat flux) selected by a box begins or ends, thinnest (a sixth of the
    /// cross-section's element size) there, growing by 1.25 per layer. A front that enters
    /// from such an edge in a short run is far thinner than a uniform layer, and quadratic
    /// elements that do not resolve it undershoot the ambient (docs/accuracy.md,
    /// "Bounded temperatures"). `refine = { at = [] }` keeps the layers uniform; a `refine` without `size`
    /// gets that size.
    pub fn graded_mesh(&self) -> MeshSource {
        let mut mesh = self.mesh.clone();
        let (length, element_size, refine) = match &mut mesh {
            MeshSource::RoundBar { length, radius, section_divisions, refine, .. } => {
                // In floating point: a hostile division count must not overflow.
                (*length, *radius / (2.0 * (*section_divisions).max(1) as f64), refine)
            }
            MeshSource::BoxBar { length, width, height, divisions, refine, .. } => {
                (*length, (*width / divisions[1].max(1) as f64).min(*height / divisions[2].max(1) as f64), refine)
            }
            MeshSource::Gmsh { .. } => return mesh,
        };
        let size = Some(element_size / 6.0).filter(|s| s.is_finite() && *s > 0.0);
        if let Some(r) = refine {
            r.size = r.size.or(size);
            return mesh;
        }
        let tol = 1e-9 * length;
        let mut at: Vec<f64> = Vec::new();
        for p in &self.patches {
            if matches!(p.load, PatchLoad::Convection { .. }) {
                continue;
            }
            let Some(region) = &p.faces.within else { continue };
            for x in [region.min[0], region.max[0]] {
                if x.is_finite() && x > tol && x < length - tol && at.iter().all(|a| (a - x).abs() > tol) {
                    at.push(x);
                }
            }
        }
        if !at.is_empty() && size.is_some() {
            at.sort_by(f64::total_cmp);
            *refine = Some(crate::fe::AxialRefinement { at, size, growth: 1.25 });
        }
        mesh
    }
}

/// A complete scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name, used for output folders and the FMU's model identifier.
    pub name: String,
    /// The flexible body (the heated connecting rod in the default scene).
    pub body: BodySpec,
    /// The mechanism the body runs in; `None` for a free body (FMU-only scenes).
    #[serde(default)]
    pub mechanism: Option<MechanismSpec>,
    /// Gravity and other global loads.
    #[serde(default)]
    pub loads: Loads,
    /// Effects forced on or off; unset effects are inferred from the scene.
    #[serde(default)]
    pub effects: EffectSwitches,
    /// Reduction settings (numbers of modes, which mode families).
    #[serde(default)]
    pub reduction: ReductionSettings,
    /// Time integration settings.
    #[serde(default)]
    pub solver: SolverSettings,
    /// What to write.
    #[serde(default)]
    pub output: OutputSettings,
}

/// The flexible body: mesh, material, interfaces and thermal patches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub mesh: MeshSource,
    pub material: Material,
    /// Structural interfaces (joint attachment points), in order. The body frame is built
    /// from the first two (see [`FrameSpec`]).
    pub interfaces: Vec<InterfaceSpec>,
    /// Thermal patches: faces whose temperature is prescribed, or that receive a heat flux,
    /// or that exchange heat by convection.
    #[serde(default)]
    pub patches: Vec<PatchSpec>,
    /// How the body frame is attached.
    #[serde(default)]
    pub frame: FrameSpec,
    /// When true the body is rigid (no structural coordinates), whatever the effects say.
    #[serde(default)]
    pub rigid: bool,
}

/// A thermal patch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatchSpec {
    pub name: String,
    pub faces: FaceSelection,
    pub load: PatchLoad,
    /// When true every patch node gets its own thermal interface coordinate instead of one
    /// uniform patch temperature.
    #[serde(default)]
    pub nodal: bool,
}

/// What a thermal patch does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PatchLoad {
    /// Prescribed surface temperature (absolute, K): an input of the reduced model.
    Temperature { temperature: Signal },
    /// Heat flux into the body, W/m².
    HeatFlux { flux: Signal },
    /// Convection to an ambient temperature (absolute, K) with film coefficient h, W/(m² K).
    Convection { film_coefficient: f64, ambient: Signal },
}

/// A scalar time history: a constant, or a piecewise-linear table (held constant outside
/// its time range). In TOML: a number, or `{ time = [...], value = [...] }`.
///
/// Deserialised by hand (not `untagged`) so that a wrong value says what was expected
/// instead of "did not match any variant".
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Signal {
    Constant(f64),
    Table { time: Vec<f64>, value: Vec<f64> },
}

impl Signal {
    /// Value at time `t` (linear interpolation in the table, held constant outside it;
    /// NaN for an empty table — [`validate`] rejects those).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Table { time, value } => {
                let n = time.len().min(value.len());
                if n == 0 {
                    return f64::NAN;
                }
                if t <= time[0] {
                    return value[0];
                }
                for k in 1..n {
                    if t <= time[k] {
                        let s = (t - time[k - 1]) / (time[k] - time[k - 1]);
                        return value[k - 1] + s * (value[k] - value[k - 1]);
                    }
                }
                value[n - 1]
            }
        }
    }
}

impl Signal {
    /// Rate dφ/dt at `t`: zero for a constant, the table's slope (right-hand at its points,
    /// zero outside its range).
    pub fn slope(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(_) => 0.0,
            Signal::Table { time, value } => {
                let n = time.len().min(value.len());
                for k in 1..n {
                    if t >= time[k - 1] && t < time[k] {
                        return (value[k] - value[k - 1]) / (time[k] - time[k - 1]);
                    }
                }
                0.0
            }
        }
    }
}

impl<'de> Deserialize<'de> for Signal {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(SignalVisitor)
    }
}

struct SignalVisitor;

impl<'de> serde::de::Visitor<'de> for SignalVisitor {
    type Value = Signal;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a number (a constant) or a table { time = [t0, t1, ...], value = [v0, v1, ...] }")
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Signal, E> {
        Ok(Signal::Constant(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Signal, E> {
        Ok(Signal::Constant(v as f64))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Signal, E> {
        Ok(Signal::Constant(v as f64))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Signal, A::Error> {
        use serde::de::Error;
        let (mut time, mut value): (Option<Vec<f64>>, Option<Vec<f64>>) = (None, None);
        while let Some(key) = map.next_key::<String>()? {
            let slot = match key.as_str() {
                "time" => &mut time,
                "value" => &mut value,
                other => return Err(A::Error::unknown_field(other, &["time", "value"])),
            };
            if slot.is_some() {
                return Err(A::Error::custom(format!("duplicate field `{key}`")));
            }
            *slot = Some(map.next_value()?);
        }
        Ok(Signal::Table {
            time: time.ok_or_else(|| A::Error::missing_field("time"))?,
            value: value.ok_or_else(|| A::Error::missing_field("value"))?,
        })
    }
}

/// The mechanism the flexible body runs in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MechanismSpec {
    /// The spatial slider-crank: a rigid crank about the global x axis
    /// through the origin (pin at (0, 0, r) at t = 0), the flexible body as connecting rod
    /// (its first interface at the crank pin through a spherical joint, its second at the
    /// slider through a universal joint), and a slider on a rail parallel to x at
    /// y = −offset, z = 0.
    SliderCrank {
        crank_length: f64,
        /// Crank angular speed, rad/s (prescribed by a rotational driver).
        crank_speed: f64,
        offset: f64,
        /// Slider mass, kg; default half the rod mass.
        #[serde(default)]
        slider_mass: Option<f64>,
        /// Crank mass, kg (it is driven, so it only matters for reaction torques).
        #[serde(default = "default_crank_mass")]
        crank_mass: f64,
    },
}

fn default_crank_mass() -> f64 {
    0.5
}

/// Global loads.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Loads {
    /// Gravitational acceleration, global frame, m/s²; none by default.
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
}

/// Effects forced on (`true`) or off (`false`); an absent effect is inferred.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectSwitches {
    pub elasticity: Option<bool>,
    pub heat_conduction: Option<bool>,
    pub thermal_expansion: Option<bool>,
    pub thermal_inertia_coupling: Option<bool>,
    pub thermoelastic_heating: Option<bool>,
    pub structural_damping: Option<bool>,
    pub gravity: Option<bool>,
}

fn yes() -> bool {
    true
}

/// Time integration settings (monolithic solver and FMU co-simulation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// End time, s.
    #[serde(default = "default_end_time")]
    pub end_time: f64,
    /// Fixed step size h, s.
    #[serde(default = "default_step")]
    pub step: f64,
    /// Spectral radius at infinity ρ∞ of generalized-α, in [0, 1].
    #[serde(default = "default_rho_inf")]
    pub rho_inf: f64,
    /// Newton tolerances: a step has converged when every component of the estimated
    /// remaining correction of Δq is within `newton_atol` + `newton_rtol` ‖Δq‖∞ (m, rad and
    /// p_f units; see `solver::SolverOptions`; docs/performance.md measures the Newton
    /// error they leave and what they cost). Unset: the solver's defaults (1e-9 and 1e-11).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub newton_rtol: Option<f64>,
    /// The absolute part of the Newton tolerance (see `newton_rtol`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub newton_atol: Option<f64>,
}

fn default_end_time() -> f64 {
    0.2
}
fn default_step() -> f64 {
    1e-4
}
fn default_rho_inf() -> f64 {
    0.8
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            end_time: default_end_time(),
            step: default_step(),
            rho_inf: default_rho_inf(),
            newton_rtol: None,
            newton_atol: None,
        }
    }
}

/// Output settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSettings {
    /// Write one history row every this many steps.
    #[serde(default = "default_every")]
    pub every: usize,
    /// Write the VTK series.
    #[serde(default = "yes")]
    pub vtk: bool,
    /// Number of VTK frames over the run.
    #[serde(default = "default_vtk_frames")]
    pub vtk_frames: usize,
    /// Write PNG plots.
    #[serde(default = "yes")]
    pub plots: bool,
    /// The coordinate plane the temperature contours show; unset: the plane normal to the
    /// global axis along which the heated body spreads least over the panels.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contour_plane: Option<Plane>,
}

/// A global coordinate plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    Xy,
    Xz,
    Yz,
}

fn default_every() -> usize {
    10
}
fn default_vtk_frames() -> usize {
    40
}

impl Default for OutputSettings {
    fn default() -> Self {
        OutputSettings {
            every: default_every(),
            vtk: true,
            vtk_frames: default_vtk_frames(),
            plots: true,
            contour_plane: None,
        }
    }
}
