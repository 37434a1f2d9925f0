//! A general scene (format 2) assembled into a [`Model`]: bodies placed, joint frames
//! derived from the global axes at t = 0, drivers, probes resolved to indices, and the
//! consistent initial state.
//!
//! Joint frames: every joint has one global frame at t = 0 (z along its axis for revolute,
//! prismatic and cylindrical joints; the global axes otherwise). Each side's marker frame is
//! that frame expressed in the side's body axes at its initial placement, so both sides
//! coincide at t = 0 and the joint equations (docs/theory.md, "Joints") hold for any
//! placement the user gives; the remaining position error is projected away.

use super::{BodyEntry, BodyKind, DriverInfo, Model, Point, Probe, ProbeKind, RunSettings};
use crate::body::RigidBody;
use crate::mechanism::{AngleLaw, Attach, Frame, JointKind, Mechanism, MechanismError, Pose, RotationalDriver};
use crate::scene::{AxisRef, BodyKindName, Component, JointKindName, ProbeKindName, SystemScene, split_marker_ref};
use nalgebra::{DVector, Matrix3, Unit, UnitQuaternion, Vector3};

/// Why a model could not be assembled.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A reference or value the scene's validation lets through but the model cannot use.
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Mechanism(#[from] MechanismError),
}

/// A rotation whose z axis is `axis` (unit), x the global axis least aligned with it made
/// perpendicular.
fn frame_with_z(axis: &Vector3<f64>) -> Matrix3<f64> {
    let z = axis.normalize();
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    let pick = e.iter().min_by(|a, b| a.dot(&z).abs().total_cmp(&b.dot(&z).abs())).copied().unwrap_or(Vector3::x());
    let x = (pick - z * pick.dot(&z)).normalize();
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, z])
}

/// One side of a joint while the model is assembled.
enum Side {
    Ground(Vector3<f64>),
    Body { body: usize, position: Vector3<f64> },
}

/// Assemble a validated general scene (see [`crate::scene::load_any`]) into a model.
pub fn build_system(s: &SystemScene) -> Result<Model, ModelError> {
    let bad = |m: String| ModelError::Invalid(m);
    let vec = |a: &[f64; 3]| Vector3::from(*a);
    let axis_of = |key: &str, a: &Option<AxisRef>| -> Result<Option<Vector3<f64>>, ModelError> {
        match a {
            None => Ok(None),
            Some(r) => s.axis(r).map(|v| Some(vec(&v).normalize())).ok_or_else(|| bad(format!("{key}: unknown axis"))),
        }
    };

    // Bodies: the named markers first (index = position in the scene's list), then one
    // marker per joint side, added below.
    let mut rigid: Vec<RigidBody> = Vec::new();
    let mut placement: Vec<UnitQuaternion<f64>> = Vec::new();
    for (i, b) in s.bodies.iter().enumerate() {
        if b.kind != BodyKindName::Rigid {
            return Err(bad(format!("bodies[{i}] `{}`: only rigid bodies in a general scene for now", b.name)));
        }
        let (Some(mass), Some(j)) = (b.mass, b.inertia) else {
            return Err(bad(format!("bodies[{i}] `{}`: a rigid body needs mass and inertia", b.name)));
        };
        let inertia = Matrix3::from_fn(|r, c| j[r][c]);
        let mut body = RigidBody::from_com(mass, vec(&b.center_of_mass), inertia);
        for m in &b.markers {
            body = body.with_marker(vec(&m.position), Matrix3::identity());
        }
        rigid.push(body);
        placement.push(match &b.orientation {
            Some(o) => UnitQuaternion::from_axis_angle(&Unit::new_normalize(vec(&o.axis)), o.angle),
            None => UnitQuaternion::identity(),
        });
    }
    let side = |key: &str, r: &str| -> Result<Side, ModelError> {
        let (body, marker) = split_marker_ref(r).ok_or_else(|| bad(format!("{key}: expected `body.marker`")))?;
        if body == "ground" {
            let p = s.ground_point(marker).ok_or_else(|| bad(format!("{key}: no ground point `{marker}`")))?;
            return Ok(Side::Ground(vec(&p)));
        }
        let b = s.bodies.iter().position(|x| x.name == body).ok_or_else(|| bad(format!("{key}: no body `{body}`")))?;
        let m = s.bodies[b]
            .markers
            .iter()
            .find(|x| x.name == marker)
            .ok_or_else(|| bad(format!("{key}: body `{body}` has no marker `{marker}`")))?;
        Ok(Side::Body { body: b, position: vec(&m.position) })
    };

    // Joints: the global frame at t = 0, then a marker on each body side.
    let mut joints: Vec<(JointKind, Attach, Attach)> = Vec::new();
    // Per joint: its global frame at t = 0 and the (body, marker) of its body side.
    type JointFrame = (Matrix3<f64>, Option<(usize, usize)>);
    let mut joint_frames: Vec<JointFrame> = Vec::new();
    for (i, j) in s.joints.iter().enumerate() {
        let key = format!("joints[{i}] `{}`", j.name);
        let axis = axis_of(&key, &j.axis)?;
        let frame = match axis {
            Some(z) => frame_with_z(&z),
            None => Matrix3::identity(),
        };
        let kind = match j.kind {
            JointKindName::Spherical => JointKind::Spherical,
            JointKindName::Revolute => JointKind::Revolute,
            JointKindName::Cylindrical => JointKind::Cylindrical,
            JointKindName::Prismatic => JointKind::Prismatic,
            JointKindName::Fixed => JointKind::Fixed,
            JointKindName::Universal => {
                let (Some(a), Some(b)) = (axis_of(&key, &j.axis_a)?, axis_of(&key, &j.axis_b)?) else {
                    return Err(bad(format!("{key}: a universal joint needs axis_a and axis_b")));
                };
                // The joint frame is the global axes, so the cross axes are the same in it.
                JointKind::Universal { axis_a: frame.transpose() * a, axis_b: frame.transpose() * b }
            }
        };
        let mut attach = |key: &str, r: &str| -> Result<(Attach, Option<(usize, usize)>), ModelError> {
            Ok(match side(key, r)? {
                Side::Ground(p) => (Attach::Ground(Frame { position: p, rotation: frame }), None),
                Side::Body { body, position } => {
                    let local = placement[body].to_rotation_matrix().matrix().transpose() * frame;
                    let marker = rigid[body].markers.len();
                    rigid[body].markers.push((position, local));
                    (Attach::Marker { body, marker }, Some((body, marker)))
                }
            })
        };
        let (a, on_a) = attach(&format!("{key}.a"), &j.a)?;
        let (b, on_b) = attach(&format!("{key}.b"), &j.b)?;
        joints.push((kind, a, b));
        joint_frames.push((frame, on_a.or(on_b)));
    }

    let gravity = s.loads.gravity.map(|g| vec(&g)).unwrap_or_else(Vector3::zeros);
    let mut mechanism = Mechanism::new(gravity);
    let mut extent: f64 = 1.0;
    for (i, (b, body)) in s.bodies.iter().zip(rigid).enumerate() {
        let q = placement[i];
        let mut v = DVector::zeros(6);
        v.fixed_rows_mut::<3>(0).copy_from(&vec(&b.velocity));
        // The body's angular velocity coordinates are in body axes.
        v.fixed_rows_mut::<3>(3).copy_from(&(q.inverse() * vec(&b.angular_velocity)));
        extent = extent.max(vec(&b.position).norm());
        mechanism.add_body(&b.name, Box::new(body), Pose::rigid(vec(&b.position), q), v)?;
    }
    for (kind, a, b) in joints {
        mechanism.add_joint(kind, a, b)?;
    }
    let joint_rows: usize = mechanism.n_constraints();
    let mut drivers = Vec::new();
    for (i, d) in s.drivers.iter().enumerate() {
        let key = format!("drivers[{i}] `{}`", d.name);
        let j = s.joints.iter().position(|j| j.name == d.joint).ok_or_else(|| bad(format!("{key}: no joint")))?;
        let (ground, on_body) = joint_frames[j];
        let Some((body, marker)) = on_body else {
            return Err(bad(format!("{key}: joint `{}` has no body side", d.joint)));
        };
        mechanism.add_driver(RotationalDriver {
            body,
            marker,
            ground,
            law: AngleLaw::ConstantSpeed { phi0: 0.0, speed: d.speed },
        })?;
        drivers.push(DriverInfo {
            name: d.name.clone(),
            row: joint_rows + i,
            body,
            marker,
            ground,
            phi0: 0.0,
            speed: d.speed,
        });
    }
    mechanism.make_consistent(1e-12 * extent)?;

    let probes = s
        .probes
        .iter()
        .enumerate()
        .map(|(i, p)| probe(s, &drivers, i, p).map(|kind| Probe { name: p.name.clone(), kind }))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Model {
        name: s.name.clone(),
        mechanism,
        bodies: s.bodies.iter().map(|b| BodyEntry { name: b.name.clone(), kind: BodyKind::Rigid }).collect(),
        drivers,
        probes,
        flexible: Vec::new(),
        reference_temperature: Vec::new(),
        settings: RunSettings {
            end_time: s.solver.end_time,
            step: s.solver.step,
            rho_inf: s.solver.rho_inf,
            newton_rtol: s.solver.newton_rtol,
            newton_atol: s.solver.newton_atol,
            every: s.output.every,
        },
    })
}

/// A probe of the scene resolved to model indices.
fn probe(
    s: &SystemScene,
    drivers: &[DriverInfo],
    i: usize,
    p: &crate::scene::ProbeItem,
) -> Result<ProbeKind, ModelError> {
    let key = format!("probes[{i}] `{}`", p.name);
    let bad = |m: &str| ModelError::Invalid(format!("{key}: {m}"));
    let point = |r: &Option<String>| -> Result<Point, ModelError> {
        let r = r.as_deref().ok_or_else(|| bad("a marker is missing"))?;
        let (body, marker) = split_marker_ref(r).ok_or_else(|| bad("expected `body.marker`"))?;
        if body == "ground" {
            let x = s.ground_point(marker).ok_or_else(|| bad("no such ground point"))?;
            return Ok(Point::Ground(Vector3::from(x)));
        }
        let b = s.bodies.iter().position(|x| x.name == body).ok_or_else(|| bad("no such body"))?;
        let m = s.bodies[b].markers.iter().position(|x| x.name == marker).ok_or_else(|| bad("no such marker"))?;
        Ok(Point::Marker { body: b, marker: m })
    };
    let component = p.component.map(|c| match c {
        Component::X => 0,
        Component::Y => 1,
        Component::Z => 2,
    });
    let driver = || -> Result<usize, ModelError> {
        let d = p.driver.as_deref().ok_or_else(|| bad("a driver is missing"))?;
        drivers.iter().position(|x| x.name == d).ok_or_else(|| bad("no such driver"))
    };
    Ok(match p.kind {
        ProbeKindName::Position => ProbeKind::Position { point: point(&p.marker)?, component },
        ProbeKindName::Velocity => ProbeKind::Velocity { point: point(&p.marker)?, component },
        ProbeKindName::Distance => ProbeKind::Distance { from: point(&p.from)?, to: point(&p.to)? },
        ProbeKindName::DirectionAngle => {
            let axis = match &p.axis {
                Some(a) => Vector3::from(s.axis(a).ok_or_else(|| bad("unknown axis"))?).normalize(),
                None => Vector3::z(),
            };
            let reference = match &p.reference {
                Some(a) => Vector3::from(s.axis(a).ok_or_else(|| bad("unknown reference"))?),
                None => frame_with_z(&axis).column(0).into(),
            };
            let reference = reference - axis * reference.dot(&axis);
            if reference.norm() < 1e-9 {
                return Err(bad("the reference direction is parallel to the axis"));
            }
            ProbeKind::DirectionAngle {
                from: point(&p.from)?,
                to: point(&p.to)?,
                axis,
                reference: reference.normalize(),
            }
        }
        ProbeKindName::DriverTorque => ProbeKind::DriverTorque { driver: driver()? },
        ProbeKindName::DriverPower => ProbeKind::DriverPower { driver: driver()? },
        ProbeKindName::KineticEnergy => ProbeKind::KineticEnergy {
            body: match &p.body {
                Some(b) => Some(s.bodies.iter().position(|x| &x.name == b).ok_or_else(|| bad("no such body"))?),
                None => None,
            },
        },
        ProbeKindName::ConstraintResidual => ProbeKind::ConstraintResidual,
        ProbeKindName::EulerNormError => ProbeKind::EulerNormError,
    })
}
