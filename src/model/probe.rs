//! Probes: named output channels evaluated from the solver state. A probe refers to the
//! model by resolved indices (bodies, markers, drivers), never by the scene's names; the
//! names live in the column headers.

use crate::body::{BodyPoint, Config, FlexibleBody};
use crate::mechanism::{Mechanism, Pose};
use crate::solver::GeneralizedAlpha;
use nalgebra::DVector;
use nalgebra::{Matrix3, Vector3};

/// A point a probe reads: marker `marker` of body `body`, or a ground point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Point {
    Ground(Vector3<f64>),
    Marker { body: usize, marker: usize },
}

/// What a probe computes (units in docs/scenes.md, "Probes").
#[derive(Clone, Debug, PartialEq)]
pub enum ProbeKind {
    /// Global position of a point, m; `component` 0, 1, 2 or all three.
    Position { point: Point, component: Option<usize> },
    /// Global velocity of a point, m/s.
    Velocity { point: Point, component: Option<usize> },
    /// Euler parameters (w, x, y, z) of marker `marker` of body `body`, frame → global.
    Orientation { body: usize, marker: usize },
    /// Rotation about z of joint `joint`'s side-b frame relative to its side-a frame, rad,
    /// continuous.
    JointAngle { joint: usize },
    /// z_a · (p_b − p_a) of joint `joint`, m.
    JointTranslation { joint: usize },
    /// Angle of `to − from` about `axis` measured from `reference` (both unit, reference ⟂
    /// axis), rad, unwrapped so that it is continuous over turns.
    DirectionAngle { from: Point, to: Point, axis: Vector3<f64>, reference: Vector3<f64> },
    /// |to − from|, m.
    Distance { from: Point, to: Point },
    /// The prescribed angle (rad) or displacement (m) of driver `driver`, as its law gives it.
    DriverAngle { driver: usize },
    /// Torque the rotation driver `driver` applies about its axis, N m (force along its axis
    /// for a translation driver, N).
    DriverTorque { driver: usize },
    /// Power the driver puts into the system, W.
    DriverPower { driver: usize },
    /// Kinetic energy of one body, or of all, J.
    KineticEnergy { body: Option<usize> },
    /// max |Φ| over the position constraints.
    ConstraintResidual,
    /// max over bodies of |‖q‖ − 1| of the Euler parameters.
    EulerNormError,
    /// Displacement of a point of flexible body `flexible` relative to the chord between its
    /// interfaces `a` and `b`, body axes, m; `component` 0, 1, 2 or all three.
    ChordDeflection { flexible: usize, point: BodyPoint, a: usize, b: usize, component: Option<usize> },
    /// Change of the distance between interfaces `a` and `b` of a flexible body, m.
    Elongation { flexible: usize, a: usize, b: usize },
    /// Temperature at a point of a flexible body, K.
    Temperature { flexible: usize, point: BodyPoint },
    /// Lowest, highest or mean nodal temperature of a flexible body (over `nodes`, or the
    /// whole body when `None`), K.
    TemperatureRange { flexible: usize, nodes: Option<Vec<usize>>, statistic: Statistic },
    /// Strain energy ½ ∫ (ε − ε_θ)ᵀ D (ε − ε_θ) dV of a flexible body, J.
    StrainEnergy { flexible: usize },
    /// Heat stored above T_ref, m c (T_mean − T_ref), J.
    ThermalEnergy { flexible: usize },
    /// Tension of spring-damper `force` (index into the mechanism's forces), N.
    SpringTension { force: usize },
    /// Energy in its spring, J.
    SpringEnergy { force: usize },
    /// Force joint `rows` (its constraint rows) apply to body `body`, global, N.
    JointForce { reaction: Reaction, component: Option<usize> },
    /// Their torque about marker `marker` of that body, global, N m.
    JointTorque { reaction: Reaction, component: Option<usize> },
}

/// Where a joint's reaction is read: its constraint rows, the body it acts on and that
/// body's marker of the joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Reaction {
    pub rows: std::ops::Range<usize>,
    pub body: usize,
    pub marker: usize,
}

impl Reaction {
    /// (force, torque about the marker), global, that the joint's constraint forces apply
    /// to the body: the body's generalized constraint force −J_bᵀ λ has the resultant force
    /// in its Ṙ rows and the body-axis moment about the frame origin R in its ω̄ rows.
    fn wrench(&self, s: &dyn ProbeState) -> (Vector3<f64>, Vector3<f64>) {
        let nan = Vector3::repeat(f64::NAN);
        let Some(lambda) = s.multipliers() else { return (nan, nan) };
        let mech = s.mechanism();
        let ev = mech.constraints(s.time(), s.poses(), s.velocities(), s.thermal_outputs());
        let cols = mech.vel_range(self.body);
        let mut g = [0.0; 6];
        for (k, gk) in g.iter_mut().enumerate() {
            *gk = -self.rows.clone().map(|r| ev.jac[(r, cols.start + k)] * lambda[r]).sum::<f64>();
        }
        let c = s.config(self.body);
        let f = Vector3::new(g[0], g[1], g[2]);
        let about_origin = c.rot * Vector3::new(g[3], g[4], g[5]);
        let p = mech.body(self.body).marker(self.marker, &c).position;
        (f, about_origin - (p - c.r).cross(&f))
    }
}

/// Which statistic of a set of nodal temperatures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Statistic {
    Min,
    Max,
    Mean,
}

/// A named probe.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    pub name: String,
    pub kind: ProbeKind,
}

impl Probe {
    /// The history columns of this probe: its name, or `name.x`, `name.y`, `name.z` for a
    /// vector probe without a component.
    pub fn columns(&self) -> Vec<String> {
        match self.kind {
            ProbeKind::Position { component: None, .. }
            | ProbeKind::Velocity { component: None, .. }
            | ProbeKind::ChordDeflection { component: None, .. }
            | ProbeKind::JointForce { component: None, .. }
            | ProbeKind::JointTorque { component: None, .. } => {
                ["x", "y", "z"].iter().map(|c| format!("{}.{c}", self.name)).collect()
            }
            ProbeKind::Orientation { .. } => {
                ["w", "x", "y", "z"].iter().map(|c| format!("{}.{c}", self.name)).collect()
            }
            _ => vec![self.name.clone()],
        }
    }

    /// The unit of this probe's columns.
    pub fn unit(&self) -> &'static str {
        match self.kind {
            ProbeKind::Position { .. }
            | ProbeKind::Distance { .. }
            | ProbeKind::ChordDeflection { .. }
            | ProbeKind::Elongation { .. } => "m",
            ProbeKind::Velocity { .. } => "m/s",
            ProbeKind::DirectionAngle { .. } | ProbeKind::DriverAngle { .. } | ProbeKind::JointAngle { .. } => "rad",
            ProbeKind::JointTranslation { .. } => "m",
            ProbeKind::Orientation { .. } => "1",
            ProbeKind::DriverTorque { .. } => "N m",
            ProbeKind::DriverPower { .. } => "W",
            ProbeKind::KineticEnergy { .. }
            | ProbeKind::StrainEnergy { .. }
            | ProbeKind::ThermalEnergy { .. }
            | ProbeKind::SpringEnergy { .. } => "J",
            ProbeKind::SpringTension { .. } | ProbeKind::JointForce { .. } => "N",
            ProbeKind::JointTorque { .. } => "N m",
            ProbeKind::ConstraintResidual => "m or rad",
            ProbeKind::EulerNormError => "1",
            ProbeKind::Temperature { .. } | ProbeKind::TemperatureRange { .. } => "K",
        }
    }
}

/// The state probes read: the monolithic solver's, or any other that has the mechanism's
/// poses, velocities and thermal outputs (a co-simulation host's, say).
pub trait ProbeState {
    fn time(&self) -> f64;
    fn mechanism(&self) -> &Mechanism;
    fn poses(&self) -> &[Pose];
    fn velocities(&self) -> &DVector<f64>;
    fn thermal_outputs(&self) -> &[Vec<f64>];
    /// The constraint multipliers λ, when the state has them (probes of constraint forces
    /// give NaN without).
    fn multipliers(&self) -> Option<&DVector<f64>>;
    /// Configuration of body `b`.
    fn config(&self, b: usize) -> Config<'_> {
        self.mechanism().config(b, self.poses(), self.velocities(), self.thermal_outputs())
    }
}

impl ProbeState for GeneralizedAlpha<'_> {
    fn time(&self) -> f64 {
        GeneralizedAlpha::time(self)
    }
    fn mechanism(&self) -> &Mechanism {
        GeneralizedAlpha::mechanism(self)
    }
    fn poses(&self) -> &[Pose] {
        GeneralizedAlpha::poses(self)
    }
    fn velocities(&self) -> &DVector<f64> {
        GeneralizedAlpha::velocities(self)
    }
    fn thermal_outputs(&self) -> &[Vec<f64>] {
        GeneralizedAlpha::thermal_outputs(self)
    }
    fn multipliers(&self) -> Option<&DVector<f64>> {
        Some(GeneralizedAlpha::multipliers(self))
    }
    fn config(&self, b: usize) -> Config<'_> {
        GeneralizedAlpha::config(self, b)
    }
}

/// What a probe needs from the model besides the solver state.
pub(crate) struct ProbeContext<'a> {
    /// Per driver: its constraint row, its ground frame's rotation and its law's (φ, φ̇) at t.
    pub drivers: &'a [DriverInfo],
    /// The flexible bodies' copies and their body indices.
    pub flexible: &'a [(usize, FlexibleBody)],
}

/// A driver as the probes see it.
#[derive(Clone, Debug)]
pub struct DriverInfo {
    pub name: String,
    /// Its row in the constraint vector (after every joint's rows).
    pub row: usize,
    /// Body and marker it moves, and the ground frame it moves in.
    pub body: usize,
    pub marker: usize,
    pub ground: Matrix3<f64>,
    /// Whether it prescribes a translation (along z_g) rather than a rotation (about z_g).
    pub translation: bool,
    /// The prescribed angle (rad) or displacement (m) over time.
    pub law: DriverLaw,
}

/// A driver's prescribed value φ(t) from its value at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub enum DriverLaw {
    /// φ = speed · t.
    Speed(f64),
    /// φ = signal(t) (starting at 0); φ̇ the table's slope, φ̈ = 0 between its points.
    Signal(crate::scene::Signal),
}

impl DriverLaw {
    /// (φ, φ̇, φ̈) at t.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            DriverLaw::Speed(w) => (w * t, *w, 0.0),
            DriverLaw::Signal(s) => (s.at(t), s.slope(t), 0.0),
        }
    }
}

/// The probes' evaluation state: the previous angles, for unwrapping.
#[derive(Clone, Debug, Default)]
pub struct Sampler {
    previous: Vec<Option<f64>>,
}

impl Sampler {
    /// A sampler for `n` probes.
    pub fn new(n: usize) -> Self {
        Sampler { previous: vec![None; n] }
    }

    /// Angle `raw` of probe `k` on the branch nearest to its previous sample (samples are far
    /// less than half a turn apart), so that the probe is continuous over turns.
    fn unwrapped(&mut self, k: usize, raw: f64) -> f64 {
        let tau = std::f64::consts::TAU;
        let a = match self.previous[k] {
            Some(prev) => raw + tau * ((prev - raw) / tau).round(),
            None => raw,
        };
        self.previous[k] = Some(a);
        a
    }

    /// Evaluate every probe at the solver's current state, appending to `row`.
    pub(crate) fn sample(&mut self, probes: &[Probe], cx: &ProbeContext, s: &dyn ProbeState, row: &mut Vec<f64>) {
        let mech = s.mechanism();
        let point = |p: &Point| -> (Vector3<f64>, Vector3<f64>) {
            match *p {
                Point::Ground(x) => (x, Vector3::zeros()),
                Point::Marker { body, marker } => {
                    let m = mech.body(body).marker(marker, &s.config(body));
                    (m.position, m.velocity)
                }
            }
        };
        let push3 = |row: &mut Vec<f64>, v: Vector3<f64>, c: Option<usize>| match c {
            Some(i) => row.push(v[i]),
            None => row.extend_from_slice(v.as_slice()),
        };
        for (k, probe) in probes.iter().enumerate() {
            match &probe.kind {
                ProbeKind::Position { point: p, component } => push3(row, point(p).0, *component),
                ProbeKind::Velocity { point: p, component } => push3(row, point(p).1, *component),
                ProbeKind::DirectionAngle { from, to, axis, reference } => {
                    let d = point(to).0 - point(from).0;
                    let raw = reference.cross(&d).dot(axis).atan2(reference.dot(&d));
                    row.push(self.unwrapped(k, raw));
                }
                ProbeKind::Distance { from, to } => row.push((point(to).0 - point(from).0).norm()),
                ProbeKind::Orientation { body, marker } => {
                    let m = mech.body(*body).marker(*marker, &s.config(*body));
                    let q = nalgebra::UnitQuaternion::from_matrix(&m.rotation);
                    // The sign that keeps w ≥ 0 (q and −q are the same rotation).
                    let q = if q.w < 0.0 { -q.into_inner() } else { q.into_inner() };
                    row.extend_from_slice(&[q.w, q.i, q.j, q.k]);
                }
                ProbeKind::JointAngle { joint } => {
                    let (ra, _, rb, _) = joint_frames(mech, *joint, s);
                    let rel = ra.transpose() * rb;
                    let raw = rel[(1, 0)].atan2(rel[(0, 0)]);
                    row.push(self.unwrapped(k, raw));
                }
                ProbeKind::JointTranslation { joint } => {
                    let (ra, pa, _, pb) = joint_frames(mech, *joint, s);
                    row.push(ra.column(2).dot(&(pb - pa)));
                }
                ProbeKind::DriverAngle { driver } => row.push(cx.drivers[*driver].law.eval(s.time()).0),
                ProbeKind::DriverTorque { driver } => row.push(driver_torque(&cx.drivers[*driver], s)),
                ProbeKind::DriverPower { driver } => {
                    let d = &cx.drivers[*driver];
                    row.push(driver_torque(d, s) * d.law.eval(s.time()).1);
                }
                ProbeKind::KineticEnergy { body } => {
                    let v = s.velocities();
                    let energy = |b: usize| {
                        let r = mech.vel_range(b);
                        let vb = v.rows(r.start, r.len());
                        0.5 * vb.dot(&(mech.body(b).mass_matrix(&s.config(b)) * vb))
                    };
                    row.push(match body {
                        Some(b) => energy(*b),
                        None => (0..mech.n_bodies()).map(energy).sum(),
                    });
                }
                ProbeKind::ConstraintResidual => {
                    let ev = mech.constraints(s.time(), s.poses(), s.velocities(), s.thermal_outputs());
                    row.push(ev.phi.amax());
                }
                ProbeKind::EulerNormError => {
                    let e = (0..mech.n_bodies())
                        .map(|b| (s.config(b).rot.quaternion().norm() - 1.0).abs())
                        .fold(0.0, f64::max);
                    row.push(e);
                }
                ProbeKind::ChordDeflection { flexible, point, a, b, component } => {
                    let (i, body) = &cx.flexible[*flexible];
                    push3(row, body.chord_deflection(point, *a, *b, &s.config(*i)), *component);
                }
                ProbeKind::Elongation { flexible, a, b } => {
                    let (i, body) = &cx.flexible[*flexible];
                    row.push(body.elongation_between(*a, *b, &s.config(*i)));
                }
                ProbeKind::Temperature { flexible, point } => {
                    let (i, body) = &cx.flexible[*flexible];
                    row.push(body.point_temperature(point, s.config(*i).p_t));
                }
                ProbeKind::TemperatureRange { flexible, nodes, statistic } => {
                    let (i, body) = &cx.flexible[*flexible];
                    let (lo, hi, mean) = body.temperature_range(nodes.as_deref(), s.config(*i).p_t);
                    row.push(match statistic {
                        Statistic::Min => lo,
                        Statistic::Max => hi,
                        Statistic::Mean => mean,
                    });
                }
                ProbeKind::StrainEnergy { flexible } => {
                    let (i, body) = &cx.flexible[*flexible];
                    row.push(body.strain_energy(&s.config(*i)));
                }
                ProbeKind::ThermalEnergy { flexible } => {
                    let (i, body) = &cx.flexible[*flexible];
                    row.push(body.thermal_energy(s.config(*i).p_t));
                }
                ProbeKind::SpringTension { force } | ProbeKind::SpringEnergy { force } => {
                    let (ma, mb) = mech.force_markers(*force, s.poses(), s.velocities(), s.thermal_outputs());
                    let (f, e) = mech.forces()[*force].tension(&ma, &mb).unwrap_or((f64::NAN, f64::NAN));
                    row.push(if matches!(probe.kind, ProbeKind::SpringTension { .. }) { f } else { e });
                }
                ProbeKind::JointForce { reaction, component } => push3(row, reaction.wrench(s).0, *component),
                ProbeKind::JointTorque { reaction, component } => push3(row, reaction.wrench(s).1, *component),
            }
        }
    }
}

/// The frames (rotation, origin) of joint `j`'s two sides, global.
fn joint_frames(
    mech: &Mechanism,
    j: usize,
    s: &dyn ProbeState,
) -> (Matrix3<f64>, Vector3<f64>, Matrix3<f64>, Vector3<f64>) {
    let frame = |a: &crate::mechanism::Attach| match a {
        crate::mechanism::Attach::Ground(f) => (f.rotation, f.position),
        crate::mechanism::Attach::Marker { body, marker } => {
            let m = mech.body(*body).marker(*marker, &s.config(*body));
            (m.rotation, m.position)
        }
    };
    let joint = &mech.joints()[j];
    let ((ra, pa), (rb, pb)) = (frame(&joint.a), frame(&joint.b));
    (ra, pa, rb, pb)
}

/// The torque about the driver's axis (or, for a translation driver, the force along it)
/// that its constraint force applies to the body.
///
/// Translation: the row is J_d = z_gᵀ jac_v, so the force on the marker is −λ_d z_g.
///
/// With M v̇ + Jᵀ λ = h the constraint force is −J_dᵀ λ_d; the driver row is
/// J_d = (e × c)ᵀ J_ω (docs/theory.md, "Joints"), so the torque vector is −λ_d (e × c) and
/// its component along the axis z_g is −λ_d e · (c × z_g) = −λ_d e · (x_g cos φ + y_g sin φ).
fn driver_torque(d: &DriverInfo, s: &dyn ProbeState) -> f64 {
    let Some(lambda) = s.multipliers().map(|l| l[d.row]) else { return f64::NAN };
    if d.translation {
        return -lambda;
    }
    let m = s.mechanism().body(d.body).marker(d.marker, &s.config(d.body));
    let e: Vector3<f64> = m.rotation.column(0).into();
    let phi = d.law.eval(s.time()).0;
    let xg: Vector3<f64> = d.ground.column(0).into();
    let yg: Vector3<f64> = d.ground.column(1).into();
    -lambda * e.dot(&(xg * phi.cos() + yg * phi.sin()))
}
