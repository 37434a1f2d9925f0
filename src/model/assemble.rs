//! A general scene (format 2) assembled into a [`Model`]: bodies placed, joint frames
//! derived from the global axes at t = 0, drivers, probes resolved to indices, and the
//! consistent initial state.
//!
//! Joint frames: every joint has one global frame at t = 0 (z along its axis for revolute,
//! prismatic and cylindrical joints; the global axes otherwise). Each side's marker frame is
//! that frame expressed in the side's body axes at its initial placement, so both sides
//! coincide at t = 0 and the joint equations (docs/theory.md, "Joints") hold for any
//! placement the user gives; the remaining position error is projected away.

use super::monolithic::ScheduledThermal;
use super::probe::{DriverLaw, Statistic};
use super::{BodyEntry, BodyKind, DriverInfo, Model, Point, Probe, ProbeKind, Reaction, RunSettings};
use crate::body::{Body, FlexibleBody, FramedMarkers, RigidBody};
use crate::mechanism::{AngleLaw, Attach, Driver, Force, Frame, JointKind, Mechanism, MechanismError, Pose};
use crate::reduction::ReducedBody;
use crate::scene::{
    AxisRef, BodyKindName, Component, DriverKindName, ForceItem, ForceKindName, JointKindName, LoadAxes, ProbeItem,
    ProbeKindName, Signal, SystemScene, split_marker_ref,
};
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
    Body { body: usize, marker: usize },
}

/// A body while the model is assembled.
enum Building {
    Rigid(RigidBody),
    Flexible(Box<FramedMarkers<FlexibleBody>>),
}

impl Building {
    /// Add a marker with frame `rotation` (body axes) at named marker `base`.
    fn add_joint_marker(&mut self, base: usize, position: Vector3<f64>, rotation: Matrix3<f64>) -> usize {
        match self {
            Building::Rigid(r) => {
                r.markers.push((position, rotation));
                r.markers.len() - 1
            }
            Building::Flexible(f) => f.add_marker(base, rotation),
        }
    }
}

/// Assemble a validated general scene (see [`crate::scene::load_any`]) with the reduced
/// bodies of its flexible bodies (named after them; see [`super::load_bodies`]) into a model.
pub fn build_system(s: &SystemScene, reduced: &[ReducedBody]) -> Result<Model, ModelError> {
    let bad = |m: String| ModelError::Invalid(m);
    let vec = |a: &[f64; 3]| Vector3::from(*a);
    let axis_of = |key: &str, a: &Option<AxisRef>| -> Result<Option<Vector3<f64>>, ModelError> {
        match a {
            None => Ok(None),
            Some(r) => s.axis(r).map(|v| Some(vec(&v).normalize())).ok_or_else(|| bad(format!("{key}: unknown axis"))),
        }
    };

    // Bodies: the named markers first (index = position in the scene's list: a rigid body's
    // markers, a flexible body's interfaces), then one marker per joint side, added below.
    let mut built: Vec<Building> = Vec::new();
    let mut marker_frames: Vec<Vec<(usize, Matrix3<f64>)>> = vec![Vec::new(); s.bodies.len()];
    let mut placement: Vec<UnitQuaternion<f64>> = Vec::new();
    let mut flexible = Vec::new();
    for (i, b) in s.bodies.iter().enumerate() {
        let key = format!("bodies[{i}] `{}`", b.name);
        built.push(match b.kind {
            BodyKindName::Rigid => {
                let (Some(mass), Some(j)) = (b.mass, b.inertia) else {
                    return Err(bad(format!(
                        "{key}: a rigid body needs mass and inertia (one given by a mesh gets them from load_bodies)"
                    )));
                };
                let inertia = Matrix3::from_fn(|r, c| j[r][c]);
                let mut body = RigidBody::from_com(mass, vec(&b.center_of_mass), inertia);
                for m in &b.markers {
                    body = body.with_marker(vec(&m.position), Matrix3::identity());
                }
                Building::Rigid(body)
            }
            BodyKindName::Flexible => {
                let rb = reduced
                    .iter()
                    .find(|r| r.name == b.name)
                    .ok_or_else(|| bad(format!("{key}: no reduced body was given for it")))?;
                let body = FlexibleBody::try_new(rb).map_err(|e| bad(format!("{key}: {e}")))?;
                let names: Vec<&str> = rb.interfaces.iter().map(|x| x.name.as_str()).collect();
                if names != b.marker_names() {
                    return Err(bad(format!(
                        "{key}: the reduced body's interfaces {names:?} are not the scene's {:?}",
                        b.marker_names()
                    )));
                }
                flexible.push((i, body.clone()));
                Building::Flexible(Box::new(FramedMarkers::new(body)))
            }
        });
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
            .marker_index(marker)
            .ok_or_else(|| bad(format!("{key}: body `{body}` has no marker `{marker}`")))?;
        Ok(Side::Body { body: b, marker: m })
    };

    // Joints: the global frame at t = 0, then a marker on each body side.
    let mut joints: Vec<(JointKind, Attach, Attach)> = Vec::new();
    // Per joint: its global frame at t = 0 and the (body, marker) of its body side.
    type JointFrame = (Matrix3<f64>, Option<(usize, usize)>);
    let mut joint_frames: Vec<JointFrame> = Vec::new();
    // Per joint: its constraint rows and the (body, marker) its reaction is read on (side b,
    // or side a when b is the ground).
    let mut reactions: Vec<Option<Reaction>> = Vec::new();
    let mut row = 0;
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
                Side::Body { body, marker } => {
                    let local = placement[body].to_rotation_matrix().matrix().transpose() * frame;
                    let position = match &s.bodies[body].markers.get(marker) {
                        Some(m) if s.bodies[body].kind == BodyKindName::Rigid => vec(&m.position),
                        _ => Vector3::zeros(),
                    };
                    marker_frames[body].push((marker, local));
                    let marker = built[body].add_joint_marker(marker, position, local);
                    (Attach::Marker { body, marker }, Some((body, marker)))
                }
            })
        };
        let (a, on_a) = attach(&format!("{key}.a"), &j.a)?;
        let (b, on_b) = attach(&format!("{key}.b"), &j.b)?;
        let rows = row..row + kind.n_equations();
        row = rows.end;
        reactions.push(on_b.or(on_a).map(|(body, marker)| Reaction { rows, body, marker }));
        joints.push((kind, a, b));
        joint_frames.push((frame, on_a.or(on_b)));
    }

    let gravity = s.loads.gravity.map(|g| vec(&g)).unwrap_or_else(Vector3::zeros);
    let mut mechanism = Mechanism::new(gravity);
    let mut extent: f64 = 1.0;
    for (i, (b, body)) in s.bodies.iter().zip(built).enumerate() {
        let q = placement[i];
        let r = vec(&b.position);
        extent = extent.max(r.norm());
        let body: Box<dyn Body> = match body {
            Building::Rigid(r) => Box::new(r),
            Building::Flexible(f) => f,
        };
        let n_f = body.n_f();
        let mut v = DVector::zeros(6 + n_f);
        v.fixed_rows_mut::<3>(0).copy_from(&vec(&b.velocity));
        // The body's angular velocity coordinates are in body axes.
        v.fixed_rows_mut::<3>(3).copy_from(&(q.inverse() * vec(&b.angular_velocity)));
        mechanism.add_body(&b.name, body, Pose { r, rot: q, p_f: vec![0.0; n_f] }, v)?;
    }
    // Each heated flexible body's reduced heat equation, driven by its patch signals.
    for (i, b) in s.bodies.iter().enumerate() {
        let Some(rb) = reduced.iter().find(|r| r.name == b.name && b.kind == BodyKindName::Flexible) else {
            continue;
        };
        if rb.effects.heat_conduction && rb.n_t > 0 {
            let thermal =
                ScheduledThermal::new(&b.patches, rb).map_err(|e| bad(format!("bodies[{i}] `{}`: {e}", b.name)))?;
            let z0 = thermal.initial_state();
            mechanism.attach_first_order(i, Box::new(thermal), z0)?;
        }
    }
    for (kind, a, b) in joints {
        mechanism.add_joint(kind, a, b)?;
    }
    for (i, f) in s.forces.iter().enumerate() {
        mechanism.add_force(force(s, reduced, &placement, i, f)?)?;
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
        let law = match (&d.speed, &d.signal) {
            (Some(w), _) => DriverLaw::Speed(*w),
            (None, Some(sig)) => DriverLaw::Signal(sig.clone()),
            (None, None) => return Err(bad(format!("{key}: no speed and no signal"))),
        };
        let translation = d.kind == DriverKindName::Translation;
        // A translation is measured from the marker's position at t = 0.
        let slide_from = if translation {
            // The joint-side marker is a copy of a named one.
            let item = &s.bodies[body];
            let named = item.marker_names();
            let base = if marker < named.len() { marker } else { marker_frames[body][marker - named.len()].0 };
            Some(attachment(s, reduced, &placement, &key, &format!("{}.{}", item.name, named[base]))?.1)
        } else {
            None
        };
        let l = law.clone();
        mechanism.add_driver(Driver {
            body,
            marker,
            ground,
            law: AngleLaw::Custom(Box::new(move |t| l.eval(t))),
            slide_from,
        })?;
        drivers.push(DriverInfo { name: d.name.clone(), row: joint_rows + i, body, marker, ground, translation, law });
    }
    mechanism.make_consistent(1e-12 * extent)?;

    let cx = Resolve { s, drivers: &drivers, flexible: &flexible, reactions: &reactions };
    let probes = s
        .probes
        .iter()
        .enumerate()
        .map(|(i, p)| probe(&cx, i, p).map(|kind| Probe { name: p.name.clone(), kind }))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Model {
        name: s.name.clone(),
        mechanism,
        bodies: s
            .bodies
            .iter()
            .map(|b| BodyEntry {
                name: b.name.clone(),
                kind: match b.kind {
                    BodyKindName::Rigid => BodyKind::Rigid,
                    BodyKindName::Flexible => BodyKind::Flexible,
                },
            })
            .collect(),
        drivers,
        probes,
        flexible,
        marker_frames,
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

/// What probes are resolved against.
struct Resolve<'a> {
    s: &'a SystemScene,
    drivers: &'a [DriverInfo],
    flexible: &'a [(usize, FlexibleBody)],
    reactions: &'a [Option<Reaction>],
}

/// A marker reference of a force element as an attachment, with its global position at
/// t = 0 (from the scene's placements).
fn attachment(
    s: &SystemScene,
    reduced: &[ReducedBody],
    placement: &[UnitQuaternion<f64>],
    key: &str,
    r: &str,
) -> Result<(Attach, Vector3<f64>), ModelError> {
    let bad = |m: String| ModelError::Invalid(format!("{key}: {m}"));
    let (body, marker) = split_marker_ref(r).ok_or_else(|| bad("expected `body.marker`".into()))?;
    if body == "ground" {
        let p = Vector3::from(s.ground_point(marker).ok_or_else(|| bad(format!("no ground point `{marker}`")))?);
        return Ok((Attach::Ground(Frame::at(p)), p));
    }
    let b = s.bodies.iter().position(|x| x.name == body).ok_or_else(|| bad(format!("no body `{body}`")))?;
    let item = &s.bodies[b];
    let m = item.marker_index(marker).ok_or_else(|| bad(format!("body `{body}` has no marker `{marker}`")))?;
    let local = match item.kind {
        BodyKindName::Rigid => Vector3::from(item.markers[m].position),
        BodyKindName::Flexible => {
            let rb = reduced.iter().find(|x| x.name == item.name).ok_or_else(|| bad("no reduced body".into()))?;
            Vector3::from(rb.interfaces[m].position)
        }
    };
    Ok((Attach::Marker { body: b, marker: m }, Vector3::from(item.position) + placement[b] * local))
}

/// A force element of the scene.
fn force(
    s: &SystemScene,
    reduced: &[ReducedBody],
    placement: &[UnitQuaternion<f64>],
    i: usize,
    f: &ForceItem,
) -> Result<Force, ModelError> {
    let key = format!("forces[{i}] `{}`", f.name);
    let missing = |what: &str| ModelError::Invalid(format!("{key}: `{what}` is missing"));
    Ok(match f.kind {
        ForceKindName::SpringDamper => {
            let (a, pa) = attachment(s, reduced, placement, &key, f.a.as_deref().ok_or_else(|| missing("a"))?)?;
            let (b, pb) = attachment(s, reduced, placement, &key, f.b.as_deref().ok_or_else(|| missing("b"))?)?;
            Force::SpringDamper {
                a,
                b,
                stiffness: f.stiffness,
                damping: f.damping,
                free_length: f.free_length.unwrap_or((pb - pa).norm()),
            }
        }
        ForceKindName::Load => {
            let (Attach::Marker { body, marker }, _) =
                attachment(s, reduced, placement, &key, f.marker.as_deref().ok_or_else(|| missing("marker"))?)?
            else {
                return Err(ModelError::Invalid(format!("{key}: a load acts on a body's marker")));
            };
            let zero = || [Signal::Constant(0.0), Signal::Constant(0.0), Signal::Constant(0.0)];
            let (fs, ts) = (f.force.clone().unwrap_or_else(zero), f.torque.clone().unwrap_or_else(zero));
            let at = |v: &[Signal; 3], t: f64| Vector3::new(v[0].at(t), v[1].at(t), v[2].at(t));
            Force::Load {
                body,
                marker,
                law: Box::new(move |t| (at(&fs, t), at(&ts, t))),
                marker_axes: f.axes == LoadAxes::Marker,
            }
        }
    })
}

/// A probe of the scene resolved to model indices.
fn probe(cx: &Resolve, i: usize, p: &ProbeItem) -> Result<ProbeKind, ModelError> {
    let (s, drivers) = (cx.s, cx.drivers);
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
        let m = s.bodies[b].marker_index(marker).ok_or_else(|| bad("no such marker"))?;
        Ok(Point::Marker { body: b, marker: m })
    };
    // The flexible body of a flexible-body probe: (index into the model's flexible bodies, body).
    let flexible = || -> Result<(usize, &FlexibleBody), ModelError> {
        let name = p.body.as_deref().ok_or_else(|| bad("a body is missing"))?;
        let b = s.bodies.iter().position(|x| x.name == name).ok_or_else(|| bad("no such body"))?;
        let k = cx.flexible.iter().position(|(i, _)| *i == b).ok_or_else(|| bad("the body is not flexible"))?;
        Ok((k, &cx.flexible[k].1))
    };
    // Interfaces `from` and `to` of that body (default: its first two).
    let chord = |body: &FlexibleBody| -> Result<(usize, usize), ModelError> {
        let index = |r: &Option<String>, default: usize| -> Result<usize, ModelError> {
            match r {
                None if default < body.n_interfaces() => Ok(default),
                None => Err(bad("the body has fewer than two interfaces: give `from` and `to`")),
                Some(r) => match point(&Some(r.clone()))? {
                    Point::Marker { marker, .. } => Ok(marker),
                    Point::Ground(_) => Err(bad("expected a marker of the body, not a ground point")),
                },
            }
        };
        let (a, b) = (index(&p.from, 0)?, index(&p.to, 1)?);
        if a == b {
            return Err(bad("`from` and `to` must be different markers"));
        }
        Ok((a, b))
    };
    let body_point = |body: &FlexibleBody| -> Result<crate::body::BodyPoint, ModelError> {
        let x = p.point.ok_or_else(|| bad("a point is missing"))?;
        body.point(x).map_err(|e| ModelError::Invalid(format!("{key}.point: {e}")))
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
        ProbeKindName::Orientation => match point(&p.marker)? {
            Point::Marker { body, marker } => ProbeKind::Orientation { body, marker },
            Point::Ground(_) => return Err(bad("the ground has no moving frame")),
        },
        ProbeKindName::JointAngle | ProbeKindName::JointTranslation => {
            let name = p.joint.as_deref().ok_or_else(|| bad("a joint is missing"))?;
            let joint = s.joints.iter().position(|x| x.name == name).ok_or_else(|| bad("no such joint"))?;
            if p.kind == ProbeKindName::JointAngle {
                ProbeKind::JointAngle { joint }
            } else {
                ProbeKind::JointTranslation { joint }
            }
        }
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
        ProbeKindName::DriverAngle | ProbeKindName::DriverPosition => ProbeKind::DriverAngle { driver: driver()? },
        ProbeKindName::DriverTorque | ProbeKindName::DriverForce => ProbeKind::DriverTorque { driver: driver()? },
        ProbeKindName::DriverPower => ProbeKind::DriverPower { driver: driver()? },
        ProbeKindName::KineticEnergy => ProbeKind::KineticEnergy {
            body: match &p.body {
                Some(b) => Some(s.bodies.iter().position(|x| &x.name == b).ok_or_else(|| bad("no such body"))?),
                None => None,
            },
        },
        ProbeKindName::ConstraintResidual => ProbeKind::ConstraintResidual,
        ProbeKindName::EulerNormError => ProbeKind::EulerNormError,
        ProbeKindName::ChordDeflection => {
            let (flexible, body) = flexible()?;
            let (a, b) = chord(body)?;
            ProbeKind::ChordDeflection { flexible, point: body_point(body)?, a, b, component }
        }
        ProbeKindName::Elongation => {
            let (flexible, body) = flexible()?;
            let (a, b) = chord(body)?;
            ProbeKind::Elongation { flexible, a, b }
        }
        ProbeKindName::Temperature => {
            let (flexible, body) = flexible()?;
            ProbeKind::Temperature { flexible, point: body_point(body)? }
        }
        ProbeKindName::TemperatureMin | ProbeKindName::TemperatureMax | ProbeKindName::TemperatureMean => {
            let (flexible, body) = flexible()?;
            let nodes = match &p.region {
                None => None,
                Some(r) => {
                    let n = body.nodes_within(r.min, r.max);
                    if n.is_empty() {
                        return Err(ModelError::Invalid(format!("{key}.region: no node of the body lies in it")));
                    }
                    Some(n)
                }
            };
            let statistic = match p.kind {
                ProbeKindName::TemperatureMin => Statistic::Min,
                ProbeKindName::TemperatureMax => Statistic::Max,
                _ => Statistic::Mean,
            };
            ProbeKind::TemperatureRange { flexible, nodes, statistic }
        }
        ProbeKindName::SpringTension | ProbeKindName::SpringEnergy => {
            let name = p.force.as_deref().ok_or_else(|| bad("a force is missing"))?;
            let force = s.forces.iter().position(|x| x.name == name).ok_or_else(|| bad("no such force"))?;
            if p.kind == ProbeKindName::SpringTension {
                ProbeKind::SpringTension { force }
            } else {
                ProbeKind::SpringEnergy { force }
            }
        }
        ProbeKindName::JointForce | ProbeKindName::JointTorque => {
            let name = p.joint.as_deref().ok_or_else(|| bad("a joint is missing"))?;
            let j = s.joints.iter().position(|x| x.name == name).ok_or_else(|| bad("no such joint"))?;
            let reaction = cx.reactions[j].clone().ok_or_else(|| bad("the joint has no body side"))?;
            if p.kind == ProbeKindName::JointForce {
                ProbeKind::JointForce { reaction, component }
            } else {
                ProbeKind::JointTorque { reaction, component }
            }
        }
        ProbeKindName::StrainEnergy => ProbeKind::StrainEnergy { flexible: flexible()?.0 },
        ProbeKindName::ThermalEnergy => ProbeKind::ThermalEnergy { flexible: flexible()?.0 },
    })
}
