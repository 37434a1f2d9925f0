//! The spatial slider-crank, with any body as connecting rod.
//!
//! Geometry convention: the crank turns about the global x axis through the origin, its pin
//! at (0, 0, r) at t = 0, at constant speed Ω (a rotational driver, φ = Ω t, positive about
//! +x, so the pin is at (0, −r sin φ, r cos φ)); the rod's marker 0 joins the crank pin
//! (spherical joint) and its marker 1 the slider (universal joint); the slider runs on a rail
//! parallel to x at y = −e, z = 0 (prismatic joint to ground). Closure gives
//! x_s(φ) = √(L² − e² − r² + 2 e r sin φ).
//!
//! The universal joint's slider-side axis is the global z axis (normal to the rail and to
//! the offset); its rod-side axis is the rod's body y axis, chosen at t = 0 as z × u₀ (u₀
//! the rod direction), so the rod never passes the gimbal-lock direction (|u · z| ≤ r/L).

use crate::body::{Body, Config, RigidBody};
use crate::mechanism::{AngleLaw, Attach, Driver, Frame, JointKind, Mechanism, MechanismError, Pose};
use crate::reduction::ReducedBody;
use crate::scene::{
    AxisRef, BodyItem, BodyKindName, Component, DriverItem, DriverKindName, GroundSpec, JointItem, JointKindName,
    MarkerItem, MechanismSpec, Orientation, OutputSettings, Plane, ProbeItem, ProbeKindName, SYSTEM_FORMAT, Scene,
    SystemScene,
};
use nalgebra::{DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};

/// The named quantities of the slider-crank, in column order: its sample row and the
/// probe names of its general form.
pub const QUANTITIES: [&str; 8] = [
    "time",
    "crank_angle",
    "slider_position",
    "rod_midspan_deflection_y",
    "rod_midspan_deflection_z",
    "rod_elongation",
    "rod_T_max",
    "rod_T_mean",
];

/// Body index of the crank in [`slider_crank`]'s mechanism.
pub const CRANK: usize = 0;
/// Body index of the connecting rod.
pub const ROD: usize = 1;
/// Body index of the slider.
pub const SLIDER: usize = 2;

/// Rotation whose z axis is the global x axis (x → global y, y → global z): the joint frame
/// of the crank bearing and of the rail.
fn z_along_global_x() -> Matrix3<f64> {
    Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()])
}

/// Build the slider-crank of `spec` with `rod` as connecting rod (marker 0 at the crank pin,
/// marker 1 at the slider; body x axis along the rod) and gravity `gravity`. The initial
/// state is consistent: closed-form positions (then projected, so a rod whose marker
/// distance is not exactly L also assembles) and velocities from the velocity constraints.
/// Attach the rod's thermal model afterwards with [`Mechanism::attach_first_order`] and call
/// [`Mechanism::make_consistent`] if it changes the rod's length at t = 0.
pub fn slider_crank(
    spec: &MechanismSpec,
    rod: Box<dyn Body>,
    gravity: Vector3<f64>,
) -> Result<Mechanism, MechanismError> {
    let MechanismSpec::SliderCrank { crank_length: r, crank_speed: omega, offset: e, slider_mass, crank_mass } = *spec;
    let bad = |m: String| Err(MechanismError::Invalid(format!("slider-crank: {m}")));
    if !(r > 0.0 && r.is_finite() && e >= 0.0 && e.is_finite() && omega.is_finite()) {
        return bad(format!("crank length {r} m, offset {e} m, speed {omega} rad/s must be finite, r > 0"));
    }
    if !(crank_mass > 0.0 && crank_mass.is_finite()) {
        return bad(format!("crank mass {crank_mass} kg must be positive"));
    }
    if rod.n_markers() < 2 {
        return bad(format!("the rod needs 2 markers (crank pin, slider), it has {}", rod.n_markers()));
    }
    // Rod length from the undeformed markers.
    let zeros = vec![0.0; rod.n_f()];
    let c0 = Config::undeformed_at_rest(&zeros, &[]);
    let (m0, m1) = (rod.marker(0, &c0), rod.marker(1, &c0));
    let l = (m1.position - m0.position).norm();
    let disc = l * l - e * e - r * r; // x_s² at φ = 0
    if !(disc > 0.0) || l - r < e {
        return bad(format!(
            "rod length {l} m cannot reach the rail (needs L > r + e = {} m for a full revolution)",
            r + e
        ));
    }
    let x_s = disc.sqrt();
    let rod_mass = rod.mass();
    let slider_mass = slider_mass.unwrap_or(0.5 * rod_mass);
    if !(slider_mass > 0.0 && slider_mass.is_finite()) {
        return bad(format!("slider mass {slider_mass} kg must be positive"));
    }

    let mut mech = Mechanism::new(gravity);

    // Crank: a slender bar from the axis to the pin, along its body z.
    let ic = crank_mass * r * r / 12.0;
    let crank = RigidBody::from_com(
        crank_mass,
        Vector3::new(0.0, 0.0, 0.5 * r),
        Matrix3::from_diagonal(&Vector3::new(ic, ic, 1e-3 * ic)),
    )
    .with_marker(Vector3::zeros(), z_along_global_x())
    .with_marker(Vector3::new(0.0, 0.0, r), Matrix3::identity());
    let mut v_crank = DVector::zeros(6);
    v_crank[3] = omega;
    mech.add_body("crank", Box::new(crank), Pose::rigid(Vector3::zeros(), UnitQuaternion::identity()), v_crank)?;

    // Rod: body x along the rod, y = z × u₀ (the universal joint's rod-side axis).
    let pin = Vector3::new(0.0, 0.0, r);
    let slider_pos = Vector3::new(x_s, -e, 0.0);
    let u0 = (slider_pos - pin).normalize();
    let y0 = Vector3::z().cross(&u0).normalize();
    let rot_rod = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[u0, y0, u0.cross(&y0)]));
    let rot_rod = UnitQuaternion::from_rotation_matrix(&rot_rod);
    // The rod frame origin sits at marker 0 for the undeformed rod.
    let r_rod = pin - rot_rod * m0.position;
    let n_f = rod.n_f();
    let pose_rod = Pose { r: r_rod, rot: rot_rod, p_f: vec![0.0; n_f] };
    mech.add_body("rod", rod, pose_rod, DVector::zeros(6 + n_f))?;

    // Slider: a small block, axes parallel to the global axes.
    let is = slider_mass * 0.02 * 0.02 / 6.0;
    let slider = RigidBody::from_com(slider_mass, Vector3::zeros(), Matrix3::from_diagonal_element(is))
        .with_marker(Vector3::zeros(), z_along_global_x())
        .with_marker(Vector3::zeros(), Matrix3::identity());
    mech.add_body("slider", Box::new(slider), Pose::rigid(slider_pos, UnitQuaternion::identity()), DVector::zeros(6))?;

    let bearing = Frame { position: Vector3::zeros(), rotation: z_along_global_x() };
    let rail = Frame { position: Vector3::new(0.0, -e, 0.0), rotation: z_along_global_x() };
    let mk = |body, marker| Attach::Marker { body, marker };
    mech.add_joint(JointKind::Revolute, Attach::Ground(bearing), mk(CRANK, 0))?;
    mech.add_joint(JointKind::Spherical, mk(CRANK, 1), mk(ROD, 0))?;
    mech.add_joint(JointKind::Universal { axis_a: Vector3::y(), axis_b: Vector3::z() }, mk(ROD, 1), mk(SLIDER, 1))?;
    mech.add_joint(JointKind::Prismatic, Attach::Ground(rail), mk(SLIDER, 0))?;
    mech.add_driver(Driver {
        body: CRANK,
        marker: 0,
        ground: bearing.rotation,
        law: AngleLaw::ConstantSpeed { phi0: 0.0, speed: omega },
        slide_from: None,
    })?;
    mech.make_consistent(1e-13 * l.max(1.0))?;
    Ok(mech)
}

/// The slider-crank shorthand of a format-1 scene written out as a general scene: the same
/// bodies in the same order (crank, rod, slider), the same joints and driver, the rod's body
/// section as the scene's `[body]`, and the shorthand's quantities as named probes
/// ([`QUANTITIES`]). `rb` is the scene's reduced rod (its interface
/// masters give the rod length, as in [`slider_crank`]); `None` for a scene without a
/// mechanism.
pub fn general_form(scene: &Scene, rb: &ReducedBody) -> Result<Option<SystemScene>, MechanismError> {
    let Some(spec) = &scene.mechanism else { return Ok(None) };
    let MechanismSpec::SliderCrank { crank_length: r, crank_speed: omega, offset: e, slider_mass, crank_mass } = *spec;
    let bad = |m: String| Err(MechanismError::Invalid(format!("slider-crank: {m}")));
    if rb.interfaces.len() < 2 {
        return bad(format!("the rod needs 2 interfaces (crank pin, slider), it has {}", rb.interfaces.len()));
    }
    let (x0, x1) = (Vector3::from(rb.interfaces[0].position), Vector3::from(rb.interfaces[1].position));
    let l = (x1 - x0).norm();
    let disc = l * l - e * e - r * r;
    if !(disc > 0.0) || l - r < e {
        return bad(format!(
            "rod length {l} m cannot reach the rail (needs L > r + e = {} m for a full revolution)",
            r + e
        ));
    }
    let x_s = disc.sqrt();
    let pin = Vector3::new(0.0, 0.0, r);
    let u0 = (Vector3::new(x_s, -e, 0.0) - pin).normalize();
    let y0 = Vector3::z().cross(&u0).normalize();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        u0,
        y0,
        u0.cross(&y0),
    ])));
    let orientation = rot.axis_angle().map(|(axis, angle)| Orientation { axis: (*axis).into(), angle });
    let rod_mass = rb.invariants.mass;
    let slider_mass = slider_mass.unwrap_or(0.5 * rod_mass);
    let ic = crank_mass * r * r / 12.0;
    let is = slider_mass * 0.02 * 0.02 / 6.0;
    let diag = |d: [f64; 3]| [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]];
    let marker = |name: &str, p: [f64; 3]| MarkerItem { name: name.into(), position: p };
    let rigid = |name: &str, mass: f64, com: [f64; 3], inertia, markers, position| BodyItem {
        name: name.into(),
        kind: BodyKindName::Rigid,
        mass: Some(mass),
        center_of_mass: com,
        inertia: Some(inertia),
        markers,
        position,
        orientation: None,
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
        mesh: None,
        density: None,
        material: None,
        interfaces: Vec::new(),
        patches: Vec::new(),
        frame: None,
        reduction: None,
        effects: None,
        body_file: None,
    };
    let mut crank = rigid(
        "crank",
        crank_mass,
        [0.0, 0.0, 0.5 * r],
        diag([ic, ic, 1e-3 * ic]),
        vec![marker("axis", [0.0; 3]), marker("pin", [0.0, 0.0, r])],
        [0.0; 3],
    );
    crank.angular_velocity = [omega, 0.0, 0.0];
    let b = &scene.body;
    let rod = BodyItem {
        kind: BodyKindName::Flexible,
        mass: None,
        inertia: None,
        markers: Vec::new(),
        position: (pin - rot * x0).into(),
        orientation,
        mesh: Some(b.mesh.clone()),
        material: Some(b.material),
        interfaces: b.interfaces.clone(),
        patches: b.patches.clone(),
        frame: Some(b.frame),
        reduction: Some(scene.reduction.clone()),
        effects: Some(scene.effects),
        ..rigid("rod", 0.0, [0.0; 3], diag([0.0; 3]), Vec::new(), [0.0; 3])
    };
    let slider = rigid("slider", slider_mass, [0.0; 3], diag([is; 3]), vec![marker("pin", [0.0; 3])], [x_s, -e, 0.0]);
    let (end0, end1) = (&rb.interfaces[0].name, &rb.interfaces[1].name);
    let joint = |name: &str, kind, a: &str, b: &str, axis: Option<&str>| JointItem {
        name: name.into(),
        kind,
        a: a.into(),
        b: b.into(),
        axis: axis.map(|x| AxisRef::Named(x.into())),
        axis_a: None,
        axis_b: None,
    };
    let mut wrist = joint("wrist", JointKindName::Universal, &format!("rod.{end1}"), "slider.pin", None);
    wrist.axis_a = Some(AxisRef::Vector(y0.into()));
    wrist.axis_b = Some(AxisRef::Named("z".into()));
    let probe = |name: &str, kind| ProbeItem {
        name: name.into(),
        kind,
        marker: None,
        from: None,
        to: None,
        axis: None,
        reference: None,
        component: None,
        driver: None,
        body: None,
        point: None,
        region: None,
        force: None,
        joint: None,
    };
    let rod_probe = |name: &str, kind| ProbeItem { body: Some("rod".into()), ..probe(name, kind) };
    // Half-way between the rod's joints, to ten significant digits (round-off of the
    // generated mesh's masters, 1e-17 m, is not part of a scene's value).
    let snap = |x: f64| if x.abs() < 1e-12 * l { 0.0 } else { format!("{x:.9e}").parse().unwrap_or(x) };
    let point: [f64; 3] = (0.5 * (x0 + x1)).map(snap).into();
    let midspan = |name: &str, c| ProbeItem {
        point: Some(point),
        component: Some(c),
        ..rod_probe(name, ProbeKindName::ChordDeflection)
    };
    let probes = vec![
        ProbeItem { driver: Some("motor".into()), ..probe(QUANTITIES[1], ProbeKindName::DriverAngle) },
        ProbeItem {
            marker: Some("slider.pin".into()),
            component: Some(Component::X),
            ..probe(QUANTITIES[2], ProbeKindName::Position)
        },
        midspan(QUANTITIES[3], Component::Y),
        midspan(QUANTITIES[4], Component::Z),
        rod_probe(QUANTITIES[5], ProbeKindName::Elongation),
        rod_probe(QUANTITIES[6], ProbeKindName::TemperatureMax),
        rod_probe(QUANTITIES[7], ProbeKindName::TemperatureMean),
    ];
    let mut ground = GroundSpec::default();
    ground.points.insert("rail".into(), [0.0, -e, 0.0]);
    Ok(Some(SystemScene {
        format: SYSTEM_FORMAT,
        name: scene.name.clone(),
        ground,
        bodies: vec![crank, rod, slider],
        joints: vec![
            joint("crank_bearing", JointKindName::Revolute, "ground.origin", "crank.axis", Some("x")),
            joint("crank_pin", JointKindName::Spherical, "crank.pin", &format!("rod.{end0}"), None),
            wrist,
            joint("rail", JointKindName::Prismatic, "ground.rail", "slider.pin", Some("x")),
        ],
        drivers: vec![DriverItem {
            name: "motor".into(),
            joint: "crank_bearing".into(),
            kind: DriverKindName::Rotation,
            speed: Some(omega),
            signal: None,
        }],
        forces: Vec::new(),
        probes,
        loads: if rb.effects.gravity { scene.loads.clone() } else { Default::default() },
        solver: scene.solver.clone(),
        // The shorthand's contours look from −y, as the literature's figures do.
        output: OutputSettings {
            contour_plane: scene.output.contour_plane.or(Some(Plane::Xz)),
            ..scene.output.clone()
        },
    }))
}
