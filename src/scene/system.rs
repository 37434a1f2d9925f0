//! The general scene (`format = 2`): named bodies with markers and an initial placement,
//! ground points and axes, joints between two markers named `body.marker`, drivers, gravity
//! and named probes. docs/scenes.md ("General scenes") documents every key.
//!
//! These are plain serde types, like [`super::Scene`]; the model layer
//! (`crate::model::System`) resolves the names and builds the mechanism.

use super::{
    BodySpec, BoxRegion, EffectSwitches, FrameSpec, InterfaceSpec, Loads, Material, MeshSource, OutputSettings,
    PatchSpec, ReductionSettings, Scene, Signal, SolverSettings,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The scene format version this module reads.
pub const SYSTEM_FORMAT: u32 = 2;

/// A general scene: an interconnected multibody system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemScene {
    /// Scene format version: 2.
    pub format: u32,
    /// Short name, used for output folders.
    pub name: String,
    /// Named ground points and axes (besides the built-in `origin`, `x`, `y`, `z`).
    #[serde(default)]
    pub ground: GroundSpec,
    /// The bodies, each with a unique name.
    #[serde(default)]
    pub bodies: Vec<BodyItem>,
    /// Joints between two markers.
    #[serde(default)]
    pub joints: Vec<JointItem>,
    /// Prescribed motions of joints.
    #[serde(default)]
    pub drivers: Vec<DriverItem>,
    /// Applied force elements: spring-dampers and loads on markers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub forces: Vec<ForceItem>,
    /// Named output channels: one history column each (vector quantities: one per component).
    #[serde(default)]
    pub probes: Vec<ProbeItem>,
    /// Gravity.
    #[serde(default)]
    pub loads: Loads,
    /// Time integration settings.
    #[serde(default)]
    pub solver: SolverSettings,
    /// What to write.
    #[serde(default)]
    pub output: OutputSettings,
}

/// Named ground points (global, m) and axes (global directions, any length but zero).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    #[serde(default)]
    pub points: BTreeMap<String, [f64; 3]>,
    #[serde(default)]
    pub axes: BTreeMap<String, [f64; 3]>,
}

/// What a body is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyKindName {
    /// Mass, centre of mass, inertia and markers given directly.
    Rigid,
    /// A reduced thermomechanical body (its mesh, material, interfaces and patches).
    Flexible,
}

/// One body of a general scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyItem {
    pub name: String,
    pub kind: BodyKindName,
    /// Mass, kg (rigid bodies).
    #[serde(default)]
    pub mass: Option<f64>,
    /// Centre of mass in body axes, m.
    #[serde(default)]
    pub center_of_mass: [f64; 3],
    /// Inertia tensor about the centre of mass, body axes, kg m² (rows of a symmetric
    /// positive definite 3 × 3 matrix).
    #[serde(default)]
    pub inertia: Option<[[f64; 3]; 3]>,
    /// Named points of the body, body axes, m.
    #[serde(default)]
    pub markers: Vec<MarkerItem>,
    /// Initial position of the body frame origin, global, m.
    #[serde(default)]
    pub position: [f64; 3],
    /// Initial orientation of the body frame (body → global); identity when absent.
    #[serde(default)]
    pub orientation: Option<Orientation>,
    /// Initial velocity of the body frame origin, global, m/s (made consistent with the
    /// joints and drivers before the run).
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Initial angular velocity, global, rad/s (made consistent likewise).
    #[serde(default)]
    pub angular_velocity: [f64; 3],
    /// Flexible bodies: the mesh (its interfaces are the body's markers). Rigid bodies: a
    /// mesh whose mass properties, at `density`, replace `mass`, `center_of_mass` and
    /// `inertia` (body axes = mesh coordinates).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshSource>,
    /// Rigid bodies given by a mesh: the density, kg/m³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Flexible bodies: the material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<Material>,
    /// Flexible bodies: the structural interfaces, which are the body's markers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interfaces: Vec<InterfaceSpec>,
    /// Flexible bodies: the thermal patches.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub patches: Vec<PatchSpec>,
    /// Flexible bodies: how the body frame is attached (default `chord`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<FrameSpec>,
    /// Flexible bodies: the reduction settings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduction: Option<ReductionSettings>,
    /// Flexible bodies: effects forced on or off (unset ones are inferred).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effects: Option<EffectSwitches>,
    /// Flexible bodies: a reduced-body file (`thermoflex reduce`) to use instead of reducing,
    /// relative to the scene file. With a body section beside it, the two must agree.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_file: Option<String>,
}

impl BodyItem {
    /// True when the body declares a body section (`mesh`) rather than only a body file.
    pub fn has_body_section(&self) -> bool {
        self.mesh.is_some()
    }

    /// The names of the body's markers: a rigid body's `markers`, a flexible body's
    /// interfaces.
    pub fn marker_names(&self) -> Vec<&str> {
        match self.kind {
            BodyKindName::Rigid => self.markers.iter().map(|m| m.name.as_str()).collect(),
            BodyKindName::Flexible => self.interfaces.iter().map(|m| m.name.as_str()).collect(),
        }
    }

    /// The index of marker `name` (see [`BodyItem::marker_names`]).
    pub fn marker_index(&self, name: &str) -> Option<usize> {
        self.marker_names().iter().position(|m| *m == name)
    }
}

/// A named body point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerItem {
    pub name: String,
    /// Body axes, m.
    pub position: [f64; 3],
}

/// A rotation by `angle` (rad) about `axis` (global, any length but zero).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Orientation {
    pub axis: [f64; 3],
    pub angle: f64,
}

/// Kinds of joints (docs/theory.md, "Joints").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKindName {
    Spherical,
    Universal,
    Revolute,
    Cylindrical,
    Prismatic,
    Fixed,
}

impl JointKindName {
    /// The scene's name of the kind.
    pub fn as_str(&self) -> &'static str {
        match self {
            JointKindName::Spherical => "spherical",
            JointKindName::Universal => "universal",
            JointKindName::Revolute => "revolute",
            JointKindName::Cylindrical => "cylindrical",
            JointKindName::Prismatic => "prismatic",
            JointKindName::Fixed => "fixed",
        }
    }
}

/// A direction: a global vector, or the name of a ground axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AxisRef {
    Vector([f64; 3]),
    Named(String),
}

/// A joint between markers `a` and `b` (`body.marker`, or `ground.point`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointItem {
    pub name: String,
    pub kind: JointKindName,
    pub a: String,
    pub b: String,
    /// The joint axis at t = 0 (revolute: rotation axis; prismatic: sliding direction;
    /// cylindrical: both; fixed: optional, fixes the joint frame's z axis).
    #[serde(default)]
    pub axis: Option<AxisRef>,
    /// The universal joint's cross axes at t = 0: fixed to side a and to side b, perpendicular.
    #[serde(default)]
    pub axis_a: Option<AxisRef>,
    #[serde(default)]
    pub axis_b: Option<AxisRef>,
}

/// A prescribed motion of a joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriverItem {
    pub name: String,
    /// The joint whose relative motion is prescribed: a revolute joint to the ground
    /// (`rotation`) or a prismatic one (`translation`).
    pub joint: String,
    /// What is prescribed: `rotation` (the angle about the joint axis from its value at
    /// t = 0, rad) or `translation` (the displacement along the joint axis from its position
    /// at t = 0, m).
    pub kind: DriverKindName,
    /// Constant rate, rad/s or m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// Or a signal of the angle (rad) or displacement (m) over time, starting at 0: a
    /// piecewise-linear table is followed with its slope as the rate (a kink is a jump of
    /// the rate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signal: Option<Signal>,
}

/// What a driver prescribes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriverKindName {
    Rotation,
    Translation,
}

/// An applied force element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceItem {
    pub name: String,
    pub kind: ForceKindName,
    /// The spring-damper's ends (`body.marker` or `ground.point`).
    #[serde(default)]
    pub a: Option<String>,
    #[serde(default)]
    pub b: Option<String>,
    /// Spring stiffness k, N/m (≥ 0).
    #[serde(default)]
    pub stiffness: f64,
    /// Damping c, N s/m (≥ 0).
    #[serde(default)]
    pub damping: f64,
    /// Free length L₀, m; default: the ends' distance at t = 0.
    #[serde(default)]
    pub free_length: Option<f64>,
    /// The marker a load acts on.
    #[serde(default)]
    pub marker: Option<String>,
    /// The load's force, N, and torque, N m: three signals each (a number, or a table).
    #[serde(default)]
    pub force: Option<[Signal; 3]>,
    #[serde(default)]
    pub torque: Option<[Signal; 3]>,
    /// The axes the load is given in: `global` (default) or `marker` (turning with it).
    #[serde(default)]
    pub axes: LoadAxes,
}

/// Kinds of force elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceKindName {
    /// Point-to-point spring-damper: tension k (L − L₀) + c L̇.
    SpringDamper,
    /// A force and a torque on a marker.
    Load,
}

/// The axes a load's components are in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadAxes {
    #[default]
    Global,
    Marker,
}

/// A named output channel.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeItem {
    pub name: String,
    pub kind: ProbeKindName,
    /// The marker (`body.marker`) of `position` and `velocity`.
    #[serde(default)]
    pub marker: Option<String>,
    /// The markers of `direction_angle` (from → to) and `distance`.
    #[serde(default)]
    pub from: Option<String>,
    #[serde(default)]
    pub to: Option<String>,
    /// The axis a `direction_angle` is measured about (global; default `z`).
    #[serde(default)]
    pub axis: Option<AxisRef>,
    /// The direction a `direction_angle` is measured from (global; default the first of
    /// x, y perpendicular enough to the axis).
    #[serde(default)]
    pub reference: Option<AxisRef>,
    /// One component (`x`, `y` or `z`) of a vector probe; all three columns when absent.
    #[serde(default)]
    pub component: Option<Component>,
    /// The driver of `driver_angle`, `driver_torque` and `driver_power`.
    #[serde(default)]
    pub driver: Option<String>,
    /// The body of `kinetic_energy` (every body when absent) and of the flexible-body probes.
    #[serde(default)]
    pub body: Option<String>,
    /// A point of a flexible body, body axes, m (`temperature`, `chord_deflection`).
    #[serde(default)]
    pub point: Option<[f64; 3]>,
    /// The force element of `spring_tension` and `spring_energy`.
    #[serde(default)]
    pub force: Option<String>,
    /// The joint of `joint_force` and `joint_torque`.
    #[serde(default)]
    pub joint: Option<String>,
    /// The node set of `temperature_min`, `temperature_max`, `temperature_mean`: the nodes
    /// inside this box (body axes, m); the whole body when absent.
    #[serde(default)]
    pub region: Option<BoxRegion>,
}

/// A vector component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    X,
    Y,
    Z,
}

/// Kinds of probes (units in docs/scenes.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProbeKindName {
    /// Marker position, global, m.
    Position,
    /// Marker velocity, global, m/s.
    Velocity,
    /// Angle of the direction from marker `from` to marker `to`, about `axis` from
    /// `reference`, rad, continuous over turns.
    DirectionAngle,
    /// Distance between markers `from` and `to`, m.
    Distance,
    /// The angle a rotation driver prescribes (rad, from its value at t = 0).
    DriverAngle,
    /// The displacement a translation driver prescribes (m, from its position at t = 0).
    DriverPosition,
    /// Torque a rotation driver applies about its axis, N m.
    DriverTorque,
    /// Force a translation driver applies along its axis, N.
    DriverForce,
    /// Power a driver puts into the system, W.
    DriverPower,
    /// Kinetic energy of a body or of the system, J.
    KineticEnergy,
    /// Largest |Φ| of the position constraints (m or rad).
    ConstraintResidual,
    /// Largest |‖q‖ − 1| of the bodies' Euler parameters.
    EulerNormError,
    /// Displacement of a flexible body's point relative to the chord between two of its
    /// markers (`from`, `to`; default its first two), body axes, m.
    ChordDeflection,
    /// Change of the distance between two markers of a flexible body (`from`, `to`; default
    /// its first two), m.
    Elongation,
    /// Temperature at a point of a flexible body (interpolated in the element that
    /// contains it), K.
    Temperature,
    /// Lowest nodal temperature of a flexible body or of its nodes in `region`, K.
    TemperatureMin,
    /// Highest nodal temperature, K.
    TemperatureMax,
    /// Mean temperature (weighted by heat capacity; by node in a `region`), K.
    TemperatureMean,
    /// Strain energy ½ ∫ (ε − ε_θ)ᵀ D (ε − ε_θ) dV of a flexible body, J.
    StrainEnergy,
    /// Heat stored in a flexible body above its reference temperature, J.
    ThermalEnergy,
    /// Tension of a spring-damper (positive pulling its ends together), N.
    SpringTension,
    /// Energy stored in a spring-damper's spring, ½ k (L − L₀)², J.
    SpringEnergy,
    /// Orientation of a marker's frame: its Euler parameters (w, x, y, z), frame → global.
    Orientation,
    /// Rotation of a revolute or cylindrical joint's side b relative to side a about the
    /// joint axis, from t = 0, rad, continuous over turns.
    JointAngle,
    /// Translation of a prismatic or cylindrical joint's side b relative to side a along the
    /// joint axis, m.
    JointTranslation,
    /// Force the joint applies to its side-b body, global axes, N.
    JointForce,
    /// Torque the joint applies to its side-b body about the side-b marker, global axes, N m.
    JointTorque,
}

/// The ground's built-in points and axes, which a scene may use without declaring them.
pub const GROUND_POINTS: [(&str, [f64; 3]); 1] = [("origin", [0.0; 3])];
pub const GROUND_AXES: [(&str, [f64; 3]); 3] = [("x", [1.0, 0.0, 0.0]), ("y", [0.0, 1.0, 0.0]), ("z", [0.0, 0.0, 1.0])];

impl SystemScene {
    /// A ground point by name (declared or built in).
    pub fn ground_point(&self, name: &str) -> Option<[f64; 3]> {
        self.ground.points.get(name).copied().or_else(|| GROUND_POINTS.iter().find(|(n, _)| *n == name).map(|p| p.1))
    }

    /// A ground axis by name (declared or built in).
    pub fn ground_axis(&self, name: &str) -> Option<[f64; 3]> {
        self.ground.axes.get(name).copied().or_else(|| GROUND_AXES.iter().find(|(n, _)| *n == name).map(|p| p.1))
    }

    /// A direction: the vector itself, or the named ground axis.
    pub fn axis(&self, a: &AxisRef) -> Option<[f64; 3]> {
        match a {
            AxisRef::Vector(v) => Some(*v),
            AxisRef::Named(n) => self.ground_axis(n.strip_prefix("ground.").unwrap_or(n)),
        }
    }

    /// The body named `name`.
    pub fn body(&self, name: &str) -> Option<&BodyItem> {
        self.bodies.iter().find(|b| b.name == name)
    }
}

impl SystemScene {
    /// The format-1 scene of flexible body `i`'s section — what its reduction reads (mesh,
    /// material, interfaces, patches, frame, reduction, effects, gravity and the solver
    /// settings, whose end time inferred thermal time scales depend on; no mechanism);
    /// `None` for a rigid body or one given only as a body file.
    pub fn body_scene(&self, i: usize) -> Option<Scene> {
        let b = self.bodies.get(i)?;
        if b.kind != BodyKindName::Flexible {
            return None;
        }
        Some(Scene {
            name: b.name.clone(),
            body: BodySpec {
                mesh: b.mesh.clone()?,
                material: b.material?,
                interfaces: b.interfaces.clone(),
                patches: b.patches.clone(),
                frame: b.frame.unwrap_or_default(),
                rigid: false,
            },
            mechanism: None,
            loads: self.loads.clone(),
            effects: b.effects.unwrap_or_default(),
            reduction: b.reduction.clone().unwrap_or_default(),
            // The run's end time: inferred thermal time scales depend on it.
            solver: self.solver.clone(),
            output: OutputSettings::default(),
        })
    }
}

impl BodyItem {
    /// Fill the body section of a flexible body given only as a body file from the scene its
    /// file records (see [`SystemScene::body_scene`]).
    pub fn fill_section(&mut self, from: &Scene) {
        self.mesh = Some(from.body.mesh.clone());
        self.material = Some(from.body.material);
        self.interfaces = from.body.interfaces.clone();
        self.patches = from.body.patches.clone();
        self.frame = Some(from.body.frame);
        self.reduction = Some(from.reduction.clone());
        self.effects = Some(from.effects);
    }
}

/// The key path in a general scene of a key of body `i`'s format-1 scene
/// ([`SystemScene::body_scene`]): `body.mesh.radius` → `bodies[i].mesh.radius`,
/// `reduction.thermal_modes` → `bodies[i].reduction.thermal_modes`.
pub fn body_key(i: usize, key: &str) -> String {
    let rest = if key == "body" { "" } else { key.strip_prefix("body.").unwrap_or(key) };
    if rest.is_empty() { format!("bodies[{i}]") } else { format!("bodies[{i}].{rest}") }
}

/// Splits `body.marker` at its first dot.
pub fn split_marker_ref(r: &str) -> Option<(&str, &str)> {
    r.split_once('.').filter(|(b, m)| !b.is_empty() && !m.is_empty())
}

fn list(names: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = names.map(|n| format!("`{n}`")).collect();
    if v.is_empty() { "none".into() } else { v.join(", ") }
}

impl super::validate::Checker {
    /// Every issue of a general scene, references included.
    pub(super) fn system(&mut self, s: &SystemScene) {
        if s.format != SYSTEM_FORMAT {
            self.fail("format", format!("expected {SYSTEM_FORMAT} (the general scene format), got {}", s.format));
        }
        self.scene_name(&s.name);
        for (name, p) in &s.ground.points {
            self.vec3(&format!("ground.points.{name}"), p, "m");
        }
        for (name, a) in &s.ground.axes {
            self.direction(&format!("ground.axes.{name}"), a);
        }
        self.unique_names("bodies", s.bodies.iter().map(|b| b.name.as_str()));
        for (i, b) in s.bodies.iter().enumerate() {
            self.body_item(s, i, b);
        }
        self.unique_names("joints", s.joints.iter().map(|j| j.name.as_str()));
        for (i, j) in s.joints.iter().enumerate() {
            self.joint_item(s, &format!("joints[{i}]"), j);
        }
        self.unique_names("drivers", s.drivers.iter().map(|d| d.name.as_str()));
        for (i, d) in s.drivers.iter().enumerate() {
            self.driver_item(s, &format!("drivers[{i}]"), d);
        }
        self.unique_names("forces", s.forces.iter().map(|f| f.name.as_str()));
        for (i, f) in s.forces.iter().enumerate() {
            self.force_item(s, &format!("forces[{i}]"), f);
        }
        self.unique_names("probes", s.probes.iter().map(|p| p.name.as_str()));
        for (i, p) in s.probes.iter().enumerate() {
            self.probe_item(s, &format!("probes[{i}]"), p);
        }
        if let Some(g) = &s.loads.gravity {
            self.vec3("loads.gravity", g, "m/s²");
        }
        self.solver(&s.solver);
        self.output(&s.output);
    }

    fn direction(&mut self, key: &str, a: &[f64; 3]) {
        self.vec3(key, a, "a direction");
        if a.iter().all(|x| *x == 0.0) {
            self.fail(key, "expected a non-zero direction, got [0, 0, 0]");
        }
    }

    /// A name that can be referred to as `name.marker`.
    fn item_name(&mut self, key: &str, name: &str) {
        self.name(key, name);
        if name.contains('.') || name.contains(char::is_whitespace) {
            self.fail(key, format!("expected a name without `.` or spaces, got `{name}`"));
        }
        if name == "ground" {
            self.fail(key, "`ground` is the name of the ground; choose another");
        }
    }

    fn body_item(&mut self, s: &SystemScene, i: usize, b: &BodyItem) {
        let key = format!("bodies[{i}]");
        let key = key.as_str();
        self.item_name(&format!("{key}.name"), &b.name);
        self.vec3(&format!("{key}.position"), &b.position, "m");
        if let Some(o) = &b.orientation {
            self.direction(&format!("{key}.orientation.axis"), &o.axis);
            self.finite(&format!("{key}.orientation.angle"), o.angle, "rad");
        }
        self.vec3(&format!("{key}.velocity"), &b.velocity, "m/s");
        self.vec3(&format!("{key}.angular_velocity"), &b.angular_velocity, "rad/s");
        match b.kind {
            BodyKindName::Rigid => self.rigid_body(key, b),
            BodyKindName::Flexible => self.flexible_body(s, i, b),
        }
    }

    /// A flexible body: its section is checked as format 1 checks `[body]` (with the key
    /// paths of this scene), and the rigid body's keys are refused.
    fn flexible_body(&mut self, s: &SystemScene, i: usize, b: &BodyItem) {
        let key = format!("bodies[{i}]");
        let rigid_keys = [
            ("density", b.density.is_some()),
            ("mass", b.mass.is_some()),
            ("inertia", b.inertia.is_some()),
            ("center_of_mass", b.center_of_mass != [0.0; 3]),
            ("markers", !b.markers.is_empty()),
        ];
        for (name, given) in rigid_keys {
            if given {
                let why = if name == "markers" {
                    "a flexible body's markers are its interfaces (`interfaces`)"
                } else {
                    "a flexible body's mass properties come from its mesh and material"
                };
                self.fail(format!("{key}.{name}"), format!("a flexible body does not take `{name}`: {why}"));
            }
        }
        if b.body_file.as_deref().is_some_and(|f| f.trim().is_empty()) {
            self.fail(format!("{key}.body_file"), "expected the path of a reduced-body file, got an empty string");
        }
        let Some(scene) = s.body_scene(i) else {
            // Either a body file alone (its section is read from the file, then checked), or
            // a section without its mesh or material.
            if b.body_file.is_none() || b.material.is_some() || !b.interfaces.is_empty() || !b.patches.is_empty() {
                for (name, missing) in [("mesh", b.mesh.is_none()), ("material", b.material.is_none())] {
                    if missing {
                        self.fail(
                            format!("{key}.{name}"),
                            format!(
                                "a flexible body needs its `{name}` (with `interfaces` and `patches`), or only a \
                                 `body_file` to load"
                            ),
                        );
                    }
                }
            }
            return;
        };
        for issue in super::validate::issues(&scene) {
            // The scene-wide keys are checked once for the whole scene.
            let own =
                issue.key.starts_with("body") || issue.key.starts_with("reduction") || issue.key.starts_with("effects");
            if own {
                self.fail(body_key(i, &issue.key), issue.message.replace("body.", ""));
            }
        }
        if b.interfaces.is_empty() {
            self.fail(format!("{key}.interfaces"), "a flexible body needs at least one interface (its markers)");
        }
        if b.effects.and_then(|e| e.gravity) == Some(false)
            && s.loads.gravity.is_some_and(|g| g.iter().any(|x| *x != 0.0))
        {
            self.fail(
                format!("{key}.effects.gravity"),
                "gravity acts on every body of a general scene: remove this switch, or remove loads.gravity",
            );
        }
    }

    fn rigid_body(&mut self, key: &str, b: &BodyItem) {
        let flexible_keys = [
            ("material", b.material.is_some()),
            ("interfaces", !b.interfaces.is_empty()),
            ("patches", !b.patches.is_empty()),
            ("frame", b.frame.is_some()),
            ("reduction", b.reduction.is_some()),
            ("effects", b.effects.is_some()),
            ("body_file", b.body_file.is_some()),
        ];
        for (name, given) in flexible_keys {
            if given {
                self.fail(
                    format!("{key}.{name}"),
                    format!("a rigid body does not take `{name}` (only flexible bodies do; set kind = \"flexible\")"),
                );
            }
        }
        match (&b.mesh, b.density) {
            (Some(_), Some(rho)) => {
                self.positive(&format!("{key}.density"), rho, "density, kg/m³");
                for (name, given) in [
                    ("mass", b.mass.is_some()),
                    ("inertia", b.inertia.is_some()),
                    ("center_of_mass", b.center_of_mass != [0.0; 3]),
                ] {
                    if given {
                        self.fail(
                            format!("{key}.{name}"),
                            format!(
                                "a rigid body given by a mesh and a density gets its `{name}` from them: remove it"
                            ),
                        );
                    }
                }
            }
            (Some(_), None) => {
                self.fail(format!("{key}.density"), "a rigid body given by a mesh needs its density, kg/m³")
            }
            (None, Some(_)) => self.fail(format!("{key}.mesh"), "`density` goes with a `mesh` (the body's shape)"),
            (None, None) => {
                match b.mass {
                    None => {
                        self.fail(format!("{key}.mass"), "a rigid body needs its mass, kg (or a mesh and a density)")
                    }
                    Some(m) => self.positive(&format!("{key}.mass"), m, "mass, kg"),
                }
                self.vec3(&format!("{key}.center_of_mass"), &b.center_of_mass, "m");
                match &b.inertia {
                    None => self.fail(
                        format!("{key}.inertia"),
                        "a rigid body needs its inertia tensor about the centre of mass (or a mesh and a density)",
                    ),
                    Some(j) => self.inertia(&format!("{key}.inertia"), j),
                }
            }
        }
        self.unique_names(&format!("{key}.markers"), b.markers.iter().map(|m| m.name.as_str()));
        for (k, m) in b.markers.iter().enumerate() {
            self.item_name(&format!("{key}.markers[{k}].name"), &m.name);
            self.vec3(&format!("{key}.markers[{k}].position"), &m.position, "m");
        }
    }

    fn inertia(&mut self, key: &str, j: &[[f64; 3]; 3]) {
        for (r, row) in j.iter().enumerate() {
            self.vec3(&format!("{key}[{r}]"), row, "kg m²");
        }
        let m = nalgebra::Matrix3::from_fn(|r, c| j[r][c]);
        let scale = m.abs().max();
        if !(scale.is_finite()) {
            return;
        }
        if (m - m.transpose()).abs().max() > 1e-12 * scale {
            self.fail(key, "expected a symmetric inertia tensor");
        } else if m.symmetric_eigenvalues().min() <= 0.0 {
            self.fail(
                key,
                format!("expected a positive definite inertia tensor, its eigenvalues are {:?}", {
                    let e = m.symmetric_eigenvalues();
                    [e[0], e[1], e[2]]
                }),
            );
        }
    }

    /// `r` names a marker: `body.marker` or `ground.point`.
    fn marker_ref(&mut self, s: &SystemScene, key: &str, r: &str) -> bool {
        let bodies = || list(std::iter::once("ground".to_string()).chain(s.bodies.iter().map(|b| b.name.clone())));
        let Some((body, marker)) = split_marker_ref(r) else {
            self.fail(key, format!("expected `body.marker` (bodies: {}), got `{r}`", bodies()));
            return false;
        };
        if body == "ground" {
            if s.ground_point(marker).is_some() {
                return true;
            }
            let names = GROUND_POINTS.iter().map(|p| p.0.to_string()).chain(s.ground.points.keys().cloned());
            self.fail(key, format!("the ground has no point `{marker}` (its points: {})", list(names)));
            return false;
        }
        match s.body(body) {
            None => {
                self.fail(key, format!("no body `{body}` (bodies: {})", bodies()));
                false
            }
            // A body given only as a body file: its markers are checked once the file is read.
            Some(b) if b.kind == BodyKindName::Flexible && !b.has_body_section() => true,
            Some(b) if b.marker_index(marker).is_none() => {
                let names = b.marker_names().into_iter().map(String::from);
                self.fail(key, format!("body `{body}` has no marker `{marker}` (its markers: {})", list(names)));
                false
            }
            Some(_) => true,
        }
    }

    fn axis_ref(&mut self, s: &SystemScene, key: &str, a: &AxisRef) {
        match a {
            AxisRef::Vector(v) => self.direction(key, v),
            AxisRef::Named(n) if s.axis(a).is_none() => {
                let names = GROUND_AXES.iter().map(|p| p.0.to_string()).chain(s.ground.axes.keys().cloned());
                self.fail(key, format!("no ground axis `{n}` (axes: {})", list(names)));
            }
            AxisRef::Named(_) => {}
        }
    }

    fn joint_item(&mut self, s: &SystemScene, key: &str, j: &JointItem) {
        self.item_name(&format!("{key}.name"), &j.name);
        let a = self.marker_ref(s, &format!("{key}.a"), &j.a);
        let b = self.marker_ref(s, &format!("{key}.b"), &j.b);
        if a && b {
            let (ba, _) = split_marker_ref(&j.a).unwrap_or_default();
            let (bb, _) = split_marker_ref(&j.b).unwrap_or_default();
            if ba == bb {
                self.fail(format!("{key}.b"), format!("a joint connects two bodies, but both sides are on `{ba}`"));
            }
        }
        let kind = j.kind.as_str();
        let needs_axis =
            matches!(j.kind, JointKindName::Revolute | JointKindName::Prismatic | JointKindName::Cylindrical);
        let cross = j.kind == JointKindName::Universal;
        match (&j.axis, needs_axis) {
            (None, true) => {
                self.fail(format!("{key}.axis"), format!("a {kind} joint needs its axis (global, at t = 0)"))
            }
            (Some(_), false) if j.kind != JointKindName::Fixed => {
                self.fail(format!("{key}.axis"), format!("a {kind} joint has no single axis: remove `axis`"))
            }
            (Some(ax), _) => self.axis_ref(s, &format!("{key}.axis"), ax),
            (None, false) => {}
        }
        for (name, ax) in [("axis_a", &j.axis_a), ("axis_b", &j.axis_b)] {
            match (ax, cross) {
                (None, true) => self.fail(
                    format!("{key}.{name}"),
                    "a universal joint needs its two cross axes `axis_a` and `axis_b` (global, at t = 0)",
                ),
                (Some(_), false) => {
                    self.fail(format!("{key}.{name}"), format!("only a universal joint takes `{name}`"))
                }
                (Some(ax), true) => self.axis_ref(s, &format!("{key}.{name}"), ax),
                (None, false) => {}
            }
        }
        if let (true, Some(aa), Some(ab)) =
            (cross, j.axis_a.as_ref().and_then(|a| s.axis(a)), j.axis_b.as_ref().and_then(|a| s.axis(a)))
        {
            let (u, v) = (nalgebra::Vector3::from(aa), nalgebra::Vector3::from(ab));
            if u.norm() > 0.0 && v.norm() > 0.0 && u.dot(&v).abs() > 1e-9 * u.norm() * v.norm() {
                self.fail(format!("{key}.axis_b"), "expected axis_b perpendicular to axis_a at t = 0");
            }
        }
    }

    fn driver_item(&mut self, s: &SystemScene, key: &str, d: &DriverItem) {
        self.item_name(&format!("{key}.name"), &d.name);
        let unit = if d.kind == DriverKindName::Rotation { "rad/s" } else { "m/s" };
        match (d.speed, &d.signal) {
            (Some(v), None) => {
                self.finite(&format!("{key}.speed"), v, unit);
            }
            (None, Some(sig)) => {
                self.finite_signal(&format!("{key}.signal"), sig, if unit == "m/s" { "m" } else { "rad" });
                let v0 = sig.at(0.0);
                if v0.is_finite() && v0 != 0.0 {
                    self.fail(
                        format!("{key}.signal"),
                        format!("expected a signal starting at 0 (it is measured from the configuration at t = 0), got {v0} at t = 0"),
                    );
                }
            }
            (Some(_), Some(_)) => self.fail(format!("{key}.signal"), "give either `speed` or `signal`, not both"),
            (None, None) => self.fail(format!("{key}.speed"), "a driver needs `speed` (a constant rate) or `signal`"),
        }
        let (needed, name) = match d.kind {
            DriverKindName::Rotation => (JointKindName::Revolute, "rotation"),
            DriverKindName::Translation => (JointKindName::Prismatic, "translation"),
        };
        match s.joints.iter().find(|j| j.name == d.joint) {
            None => {
                let names = s.joints.iter().map(|j| j.name.clone());
                self.fail(format!("{key}.joint"), format!("no joint `{}` (joints: {})", d.joint, list(names)));
            }
            Some(j) if j.kind != needed => self.fail(
                format!("{key}.joint"),
                format!("a {name} driver needs a {} joint, but `{}` is {}", needed.as_str(), j.name, j.kind.as_str()),
            ),
            Some(j) if !j.a.starts_with("ground.") && !j.b.starts_with("ground.") => self.fail(
                format!("{key}.joint"),
                format!("a {name} driver needs a joint to the ground, but `{}` joins two bodies", j.name),
            ),
            Some(_) => {}
        }
    }

    fn probe_item(&mut self, s: &SystemScene, key: &str, p: &ProbeItem) {
        self.item_name(&format!("{key}.name"), &p.name);
        if p.name == "time" {
            self.fail(format!("{key}.name"), "`time` is the history's first column; choose another name");
        }
        use ProbeKindName as K;
        let need_point = |c: &mut Self, p: &ProbeItem| -> Option<[f64; 3]> {
            if p.point.is_none() {
                c.fail(format!("{key}.point"), format!("a `{}` probe needs `point` (body axes, m)", kind_name(p.kind)));
            }
            p.point
        };
        let need = |c: &mut Self, field: &str, v: &Option<String>| -> Option<String> {
            if v.is_none() {
                c.fail(format!("{key}.{field}"), format!("a `{}` probe needs `{field}`", kind_name(p.kind)));
            }
            v.clone()
        };
        let used: &[&str] = match p.kind {
            K::Position | K::Velocity => {
                if let Some(m) = need(self, "marker", &p.marker) {
                    self.marker_ref(s, &format!("{key}.marker"), &m);
                }
                &["marker", "component"]
            }
            K::Orientation => {
                if let Some(m) = need(self, "marker", &p.marker) {
                    if m.starts_with("ground.") {
                        self.fail(
                            format!("{key}.marker"),
                            "the ground's points have no moving frame: name a body's marker",
                        );
                    } else {
                        self.marker_ref(s, &format!("{key}.marker"), &m);
                    }
                }
                &["marker"]
            }
            K::JointAngle | K::JointTranslation => {
                if let Some(j) = need(self, "joint", &p.joint) {
                    let allowed: &[JointKindName] = if p.kind == K::JointAngle {
                        &[JointKindName::Revolute, JointKindName::Cylindrical]
                    } else {
                        &[JointKindName::Prismatic, JointKindName::Cylindrical]
                    };
                    match s.joints.iter().find(|x| x.name == j) {
                        None => {
                            let names = s.joints.iter().map(|x| x.name.clone());
                            self.fail(format!("{key}.joint"), format!("no joint `{j}` (joints: {})", list(names)));
                        }
                        Some(x) if !allowed.contains(&x.kind) => self.fail(
                            format!("{key}.joint"),
                            format!(
                                "a `{}` probe reads a {} joint, but `{j}` is {}",
                                kind_name(p.kind),
                                allowed.iter().map(|k| k.as_str()).collect::<Vec<_>>().join(" or "),
                                x.kind.as_str()
                            ),
                        ),
                        Some(_) => {}
                    }
                }
                &["joint"]
            }
            K::DirectionAngle | K::Distance => {
                for (field, v) in [("from", &p.from), ("to", &p.to)] {
                    if let Some(m) = need(self, field, v) {
                        self.marker_ref(s, &format!("{key}.{field}"), &m);
                    }
                }
                for (field, v) in [("axis", &p.axis), ("reference", &p.reference)] {
                    if let Some(a) = v {
                        self.axis_ref(s, &format!("{key}.{field}"), a);
                    }
                }
                if p.kind == K::DirectionAngle { &["from", "to", "axis", "reference"] } else { &["from", "to"] }
            }
            K::DriverAngle | K::DriverPosition | K::DriverTorque | K::DriverForce | K::DriverPower => {
                if let Some(d) = need(self, "driver", &p.driver) {
                    match s.drivers.iter().find(|x| x.name == d) {
                        None => {
                            let names = s.drivers.iter().map(|x| x.name.clone());
                            self.fail(format!("{key}.driver"), format!("no driver `{d}` (drivers: {})", list(names)));
                        }
                        Some(x) => {
                            let rotation = x.kind == DriverKindName::Rotation;
                            let wrong = match p.kind {
                                K::DriverAngle | K::DriverTorque => !rotation,
                                K::DriverPosition | K::DriverForce => rotation,
                                _ => false,
                            };
                            if wrong {
                                let what = if rotation { "rotation" } else { "translation" };
                                self.fail(
                                    format!("{key}.driver"),
                                    format!(
                                        "`{d}` is a {what} driver; a `{}` probe reads the other kind",
                                        kind_name(p.kind)
                                    ),
                                );
                            }
                        }
                    }
                }
                &["driver"]
            }
            K::KineticEnergy => {
                if let Some(b) = &p.body {
                    if s.body(b).is_none() {
                        let names = s.bodies.iter().map(|x| x.name.clone());
                        self.fail(format!("{key}.body"), format!("no body `{b}` (bodies: {})", list(names)));
                    }
                }
                &["body"]
            }
            K::ConstraintResidual | K::EulerNormError => &[],
            K::ChordDeflection | K::Elongation => {
                let body = self.flexible_ref(s, key, p);
                if p.kind == K::ChordDeflection && need_point(self, p).is_some() {
                    self.vec3(&format!("{key}.point"), &p.point.unwrap_or_default(), "m");
                }
                for (field, v) in [("from", &p.from), ("to", &p.to)] {
                    if let (Some(m), Some(b)) = (v, body) {
                        if self.marker_ref(s, &format!("{key}.{field}"), m)
                            && split_marker_ref(m).is_some_and(|(x, _)| x != b)
                        {
                            self.fail(format!("{key}.{field}"), format!("expected a marker of body `{b}`, got `{m}`"));
                        }
                    }
                }
                if p.kind == K::ChordDeflection {
                    &["body", "point", "from", "to", "component"]
                } else {
                    &["body", "from", "to"]
                }
            }
            K::Temperature => {
                self.flexible_ref(s, key, p);
                if need_point(self, p).is_some() {
                    self.vec3(&format!("{key}.point"), &p.point.unwrap_or_default(), "m");
                }
                &["body", "point"]
            }
            K::TemperatureMin | K::TemperatureMax | K::TemperatureMean => {
                self.flexible_ref(s, key, p);
                if let Some(BoxRegion { min, max }) = &p.region {
                    self.vec3(&format!("{key}.region.min"), min, "m");
                    self.vec3(&format!("{key}.region.max"), max, "m");
                    if (0..3).any(|i| min[i] > max[i]) {
                        self.fail(format!("{key}.region"), "expected min <= max in every component");
                    }
                }
                &["body", "region"]
            }
            K::StrainEnergy | K::ThermalEnergy => {
                self.flexible_ref(s, key, p);
                &["body"]
            }
            K::SpringTension | K::SpringEnergy => {
                if let Some(f) = need(self, "force", &p.force) {
                    match s.forces.iter().find(|x| x.name == f) {
                        None => {
                            let names = s.forces.iter().map(|x| x.name.clone());
                            self.fail(format!("{key}.force"), format!("no force `{f}` (forces: {})", list(names)));
                        }
                        Some(x) if x.kind != ForceKindName::SpringDamper => {
                            self.fail(format!("{key}.force"), format!("`{f}` is not a spring_damper"))
                        }
                        Some(_) => {}
                    }
                }
                &["force"]
            }
            K::JointForce | K::JointTorque => {
                if let Some(j) = need(self, "joint", &p.joint) {
                    if !s.joints.iter().any(|x| x.name == j) {
                        let names = s.joints.iter().map(|x| x.name.clone());
                        self.fail(format!("{key}.joint"), format!("no joint `{j}` (joints: {})", list(names)));
                    }
                }
                &["joint", "component"]
            }
        };
        let given = [
            ("marker", p.marker.is_some()),
            ("from", p.from.is_some()),
            ("to", p.to.is_some()),
            ("axis", p.axis.is_some()),
            ("reference", p.reference.is_some()),
            ("component", p.component.is_some()),
            ("driver", p.driver.is_some()),
            ("body", p.body.is_some()),
            ("point", p.point.is_some()),
            ("region", p.region.is_some()),
            ("force", p.force.is_some()),
            ("joint", p.joint.is_some()),
        ];
        for (field, present) in given {
            if present && !used.contains(&field) {
                self.fail(format!("{key}.{field}"), format!("a `{}` probe does not use `{field}`", kind_name(p.kind)));
            }
        }
    }
}

impl super::validate::Checker {
    fn force_item(&mut self, s: &SystemScene, key: &str, f: &ForceItem) {
        self.item_name(&format!("{key}.name"), &f.name);
        let given = [
            ("a", f.a.is_some()),
            ("b", f.b.is_some()),
            ("stiffness", f.stiffness != 0.0),
            ("damping", f.damping != 0.0),
            ("free_length", f.free_length.is_some()),
            ("marker", f.marker.is_some()),
            ("force", f.force.is_some()),
            ("torque", f.torque.is_some()),
            ("axes", f.axes != LoadAxes::Global),
        ];
        let used: &[&str] = match f.kind {
            ForceKindName::SpringDamper => {
                for (side, r) in [("a", &f.a), ("b", &f.b)] {
                    match r {
                        None => self.fail(
                            format!("{key}.{side}"),
                            format!("a spring_damper needs `{side}` (`body.marker` or `ground.point`)"),
                        ),
                        Some(r) => {
                            self.marker_ref(s, &format!("{key}.{side}"), r);
                        }
                    }
                }
                if let (Some(a), Some(b)) = (&f.a, &f.b) {
                    if split_marker_ref(a).map(|x| x.0) == split_marker_ref(b).map(|x| x.0) && a.starts_with("ground.")
                    {
                        self.fail(format!("{key}.b"), "both ends are on the ground");
                    }
                }
                self.non_negative(&format!("{key}.stiffness"), f.stiffness, "stiffness, N/m");
                self.non_negative(&format!("{key}.damping"), f.damping, "damping, N s/m");
                if let Some(l) = f.free_length {
                    self.non_negative(&format!("{key}.free_length"), l, "free length, m");
                }
                &["a", "b", "stiffness", "damping", "free_length"]
            }
            ForceKindName::Load => {
                match &f.marker {
                    None => self.fail(format!("{key}.marker"), "a load needs its `marker` (`body.marker`)"),
                    Some(m) if m.starts_with("ground.") => {
                        self.fail(format!("{key}.marker"), "a load acts on a body's marker, not on the ground")
                    }
                    Some(m) => {
                        self.marker_ref(s, &format!("{key}.marker"), m);
                    }
                }
                if f.force.is_none() && f.torque.is_none() {
                    self.fail(format!("{key}.force"), "a load needs `force` or `torque` (three signals each)");
                }
                for (what, v, unit) in [("force", &f.force, "N"), ("torque", &f.torque, "N m")] {
                    for (i, sig) in v.iter().flatten().enumerate() {
                        self.finite_signal(&format!("{key}.{what}[{i}]"), sig, unit);
                    }
                }
                &["marker", "force", "torque", "axes"]
            }
        };
        for (field, present) in given {
            if present && !used.contains(&field) {
                let kind = match f.kind {
                    ForceKindName::SpringDamper => "spring_damper",
                    ForceKindName::Load => "load",
                };
                self.fail(format!("{key}.{field}"), format!("a `{kind}` force does not use `{field}`"));
            }
        }
    }

    /// The `body` of a flexible-body probe: present, and a flexible body.
    fn flexible_ref<'s>(&mut self, s: &'s SystemScene, key: &str, p: &ProbeItem) -> Option<&'s str> {
        let flexible = || list(s.bodies.iter().filter(|b| b.kind == BodyKindName::Flexible).map(|b| b.name.clone()));
        let Some(name) = &p.body else {
            self.fail(
                format!("{key}.body"),
                format!("a `{}` probe needs `body` (flexible bodies: {})", kind_name(p.kind), flexible()),
            );
            return None;
        };
        match s.body(name) {
            Some(b) if b.kind == BodyKindName::Flexible => Some(b.name.as_str()),
            Some(_) => {
                self.fail(
                    format!("{key}.body"),
                    format!(
                        "`{name}` is rigid; a `{}` probe reads a flexible body (flexible bodies: {})",
                        kind_name(p.kind),
                        flexible()
                    ),
                );
                None
            }
            None => {
                self.fail(format!("{key}.body"), format!("no body `{name}` (flexible bodies: {})", flexible()));
                None
            }
        }
    }
}

/// The scene's name of a probe kind.
pub fn kind_name(k: ProbeKindName) -> &'static str {
    match k {
        ProbeKindName::Position => "position",
        ProbeKindName::Velocity => "velocity",
        ProbeKindName::DirectionAngle => "direction_angle",
        ProbeKindName::Distance => "distance",
        ProbeKindName::DriverAngle => "driver_angle",
        ProbeKindName::DriverPosition => "driver_position",
        ProbeKindName::DriverTorque => "driver_torque",
        ProbeKindName::DriverForce => "driver_force",
        ProbeKindName::DriverPower => "driver_power",
        ProbeKindName::KineticEnergy => "kinetic_energy",
        ProbeKindName::ConstraintResidual => "constraint_residual",
        ProbeKindName::EulerNormError => "euler_norm_error",
        ProbeKindName::ChordDeflection => "chord_deflection",
        ProbeKindName::Elongation => "elongation",
        ProbeKindName::Temperature => "temperature",
        ProbeKindName::TemperatureMin => "temperature_min",
        ProbeKindName::TemperatureMax => "temperature_max",
        ProbeKindName::TemperatureMean => "temperature_mean",
        ProbeKindName::StrainEnergy => "strain_energy",
        ProbeKindName::ThermalEnergy => "thermal_energy",
        ProbeKindName::SpringTension => "spring_tension",
        ProbeKindName::SpringEnergy => "spring_energy",
        ProbeKindName::Orientation => "orientation",
        ProbeKindName::JointAngle => "joint_angle",
        ProbeKindName::JointTranslation => "joint_translation",
        ProbeKindName::JointForce => "joint_force",
        ProbeKindName::JointTorque => "joint_torque",
    }
}
