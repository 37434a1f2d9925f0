//! Mechanisms: ground, rigid and flexible bodies (any [`Body`]), joints (spherical,
//! universal, revolute, cylindrical, prismatic), rotational drivers, gravity, and per-body
//! first-order (thermal) states — the monolithic constrained system the solver integrates:
//!
//!   M(q) v̇ + Jᵀ λ = h(q, v, p_T),   Φ(q, t) = 0,   ż = f(t, z),   p_T = p_T(t, z).
//!
//! The state of body b is a [`Pose`] (R, θ, p_f) and its slice of the global velocity vector
//! v = (…, Ṙ_b, ω̄_b, ṗ_f,b, …). Configuration increments live in the same tangent space as
//! v: q ∘ exp(δ) means R + δ_R, θ ⊗ exp(δ_ω) (body-axis rotation vector), p_f + δ_p.
//! See docs/theory.md, "Mechanism and integrator".

mod forces;
mod joints;
mod thermal;

pub use forces::{Force, LoadLaw};
pub use joints::{
    AngleLaw, Attach, ConstraintEval, Driver, Frame, Joint, JointKind, JointSide, driver_row, joint_rows,
};
pub use thermal::FirstOrder;

use crate::body::{Body, Config, Marker};
use joints::{Kin, Rows};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

/// Why a mechanism could not be built or assembled.
#[derive(Debug, thiserror::Error)]
pub enum MechanismError {
    #[error("mechanism: {0}")]
    Invalid(String),
    #[error(
        "mechanism: cannot assemble the {what} at t = {time} s: constraint residual {residual:e} \
         after {iterations} iterations ({hint})"
    )]
    Assembly { what: &'static str, time: f64, residual: f64, iterations: usize, hint: String },
}

/// Configuration of one body: R (global, m), θ (body → global), p_f.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub r: Vector3<f64>,
    pub rot: UnitQuaternion<f64>,
    pub p_f: Vec<f64>,
}

impl Pose {
    /// A rigid-body pose (no p_f).
    pub fn rigid(r: Vector3<f64>, rot: UnitQuaternion<f64>) -> Self {
        Pose { r, rot, p_f: Vec::new() }
    }

    /// q ∘ exp(δ): δ = (δR global, δω̄ body rotation vector, δp_f).
    pub fn retract(&self, d: &[f64]) -> Pose {
        let mut out = self.clone();
        self.retract_into(d, &mut out);
        out
    }

    /// [`Pose::retract`] into `out` (a pose with as many p_f), without allocating.
    pub fn retract_into(&self, d: &[f64], out: &mut Pose) {
        let dr = Vector3::new(d[0], d[1], d[2]);
        let dw = Vector3::new(d[3], d[4], d[5]);
        let rot = self.rot * UnitQuaternion::from_scaled_axis(dw);
        // Renormalise so that the Euler parameters stay unit to round-off over long runs.
        out.rot = UnitQuaternion::new_normalize(rot.into_inner());
        out.r = self.r + dr;
        for ((o, p), dp) in out.p_f.iter_mut().zip(&self.p_f).zip(&d[6..]) {
            *o = p + dp;
        }
    }
}

struct BodyEntry {
    name: String,
    body: Box<dyn Body>,
    pose0: Pose,
    vel0: DVector<f64>,
    vel_offset: usize,
    thermal: Option<ThermalEntry>,
}

struct ThermalEntry {
    model: Box<dyn FirstOrder>,
    z0: Vec<f64>,
    offset: usize,
}

/// Scratch buffers of a mechanism's evaluations ([`Mechanism::workspace`]): each body's
/// workspace and one marker buffer per joint side and driver.
pub struct Workspace {
    bodies: Vec<crate::body::Workspace>,
    markers: Vec<Marker>,
    /// Two marker buffers per force element (side a, side b).
    force_markers: Vec<Marker>,
}

/// Mass matrix and generalized forces of the whole mechanism.
#[derive(Clone, Debug)]
pub struct Dynamics {
    /// Block-diagonal mass matrix, n_vel × n_vel.
    pub mass: DMatrix<f64>,
    /// Generalized forces h (everything but constraint forces).
    pub forces: DVector<f64>,
}

/// Bodies, joints, drivers and gravity.
pub struct Mechanism {
    bodies: Vec<BodyEntry>,
    joints: Vec<Joint>,
    drivers: Vec<Driver>,
    forces: Vec<Force>,
    /// Gravitational acceleration, global, m/s².
    pub gravity: Vector3<f64>,
    n_vel: usize,
    n_thermal: usize,
    n_constraints: usize,
}

impl Mechanism {
    /// An empty mechanism (ground only) with gravity `g`.
    pub fn new(gravity: Vector3<f64>) -> Self {
        Mechanism {
            bodies: Vec::new(),
            joints: Vec::new(),
            drivers: Vec::new(),
            forces: Vec::new(),
            gravity,
            n_vel: 0,
            n_thermal: 0,
            n_constraints: 0,
        }
    }

    /// Add a body with its initial pose and velocity (length n_vel of the body); returns
    /// its index.
    pub fn add_body(
        &mut self,
        name: &str,
        body: Box<dyn Body>,
        pose: Pose,
        velocity: DVector<f64>,
    ) -> Result<usize, MechanismError> {
        let n = body.n_vel();
        if pose.p_f.len() != body.n_f() {
            return Err(MechanismError::Invalid(format!(
                "body '{name}': pose has {} structural coordinates, the body has {}",
                pose.p_f.len(),
                body.n_f()
            )));
        }
        if velocity.len() != n {
            return Err(MechanismError::Invalid(format!(
                "body '{name}': velocity has {} entries, the body has {n}",
                velocity.len()
            )));
        }
        if !(pose.r.iter().all(|x| x.is_finite()) && velocity.iter().all(|x| x.is_finite())) {
            return Err(MechanismError::Invalid(format!("body '{name}': non-finite initial state")));
        }
        let vel_offset = self.n_vel;
        self.n_vel += n;
        self.bodies.push(BodyEntry {
            name: name.to_string(),
            body,
            pose0: pose,
            vel0: velocity,
            vel_offset,
            thermal: None,
        });
        Ok(self.bodies.len() - 1)
    }

    /// Attach first-order states (e.g. the body's reduced heat equation) with initial value
    /// `z0` to body `b`; their output p_T(t, z) becomes the body's `Config::p_t`.
    pub fn attach_first_order(
        &mut self,
        b: usize,
        model: Box<dyn FirstOrder>,
        z0: Vec<f64>,
    ) -> Result<(), MechanismError> {
        let nb = self.bodies.len();
        let Some(entry) = self.bodies.get_mut(b) else {
            return Err(MechanismError::Invalid(format!("first-order states: no body {b} (have {nb})")));
        };
        if entry.thermal.is_some() {
            return Err(MechanismError::Invalid(format!("body '{}' already has first-order states", entry.name)));
        }
        if z0.len() != model.n() || model.jacobian().shape() != (model.n(), model.n()) {
            return Err(MechanismError::Invalid(format!(
                "body '{}': first-order model has n = {}, z0 has {} entries, Jacobian is {:?}",
                entry.name,
                model.n(),
                z0.len(),
                model.jacobian().shape()
            )));
        }
        // Offsets are assigned in body order so that the global z vector is ordered by body.
        entry.thermal = Some(ThermalEntry { model, z0, offset: 0 });
        let mut off = 0;
        for e in &mut self.bodies {
            if let Some(th) = &mut e.thermal {
                th.offset = off;
                off += th.model.n();
            }
        }
        self.n_thermal = off;
        Ok(())
    }

    fn check_attach(&self, a: &Attach, what: &str) -> Result<(), MechanismError> {
        match a {
            Attach::Ground(f) => {
                let r = f.rotation;
                let orth = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
                if orth > 1e-9 || r.determinant() < 0.0 {
                    return Err(MechanismError::Invalid(format!(
                        "{what}: ground frame rotation is not a rotation matrix"
                    )));
                }
                Ok(())
            }
            Attach::Marker { body, marker } => {
                let e = self.bodies.get(*body).ok_or_else(|| {
                    MechanismError::Invalid(format!("{what}: no body {body} (have {})", self.bodies.len()))
                })?;
                if *marker >= e.body.n_markers() {
                    return Err(MechanismError::Invalid(format!(
                        "{what}: body '{}' has {} markers, marker {marker} requested",
                        e.name,
                        e.body.n_markers()
                    )));
                }
                Ok(())
            }
        }
    }

    /// Add a joint between frames `a` and `b`; returns its index.
    pub fn add_joint(&mut self, kind: JointKind, a: Attach, b: Attach) -> Result<usize, MechanismError> {
        let what = format!("joint {} ({kind:?})", self.joints.len());
        self.check_attach(&a, &what)?;
        self.check_attach(&b, &what)?;
        if matches!((a, b), (Attach::Ground(_), Attach::Ground(_))) {
            return Err(MechanismError::Invalid(format!("{what}: both sides on the ground")));
        }
        if let JointKind::Universal { axis_a, axis_b } = kind {
            if (axis_a.norm() - 1.0).abs() > 1e-9 || (axis_b.norm() - 1.0).abs() > 1e-9 {
                return Err(MechanismError::Invalid(format!("{what}: universal joint axes must be unit vectors")));
            }
        }
        self.joints.push(Joint { kind, a, b });
        self.n_constraints += kind.n_equations();
        Ok(self.joints.len() - 1)
    }

    /// Add a rotational driver; returns its index.
    pub fn add_driver(&mut self, driver: Driver) -> Result<usize, MechanismError> {
        let what = format!("driver {}", self.drivers.len());
        self.check_attach(&Attach::Marker { body: driver.body, marker: driver.marker }, &what)?;
        self.check_attach(&Attach::Ground(Frame { position: Vector3::zeros(), rotation: driver.ground }), &what)?;
        self.drivers.push(driver);
        self.n_constraints += 1;
        Ok(self.drivers.len() - 1)
    }

    /// Add a force element; returns its index.
    pub fn add_force(&mut self, force: Force) -> Result<usize, MechanismError> {
        let what = format!("force {}", self.forces.len());
        let (a, b) = force.sides();
        self.check_attach(&a, &what)?;
        self.check_attach(&b, &what)?;
        if let Force::SpringDamper { stiffness, damping, free_length, a, b } = &force {
            if matches!((a, b), (Attach::Ground(_), Attach::Ground(_))) {
                return Err(MechanismError::Invalid(format!("{what}: both ends on the ground")));
            }
            if !(stiffness.is_finite() && damping.is_finite() && free_length.is_finite() && *free_length >= 0.0) {
                return Err(MechanismError::Invalid(format!(
                    "{what}: stiffness {stiffness}, damping {damping} and free length {free_length} must be finite, the \
                     free length non-negative"
                )));
            }
        }
        self.forces.push(force);
        Ok(self.forces.len() - 1)
    }

    /// The drivers, in order.
    pub fn drivers(&self) -> &[Driver] {
        &self.drivers
    }

    /// The force elements, in order.
    pub fn forces(&self) -> &[Force] {
        &self.forces
    }

    /// The marker kinematics of force element `k`'s two sides at a configuration (a ground
    /// side gives an empty marker).
    pub fn force_markers(&self, k: usize, poses: &[Pose], v: &DVector<f64>, p_t: &[Vec<f64>]) -> (Marker, Marker) {
        let (a, b) = self.forces[k].sides();
        let get = |s: &Attach| match s {
            Attach::Marker { body, marker } => {
                self.bodies[*body].body.marker(*marker, &self.config(*body, poses, v, p_t))
            }
            Attach::Ground(_) => Marker::zeros(0),
        };
        (get(&a), get(&b))
    }

    /// Add the force elements' generalized forces at time t to `h` (n_vel).
    pub fn add_applied_forces(
        &self,
        t: f64,
        poses: &[Pose],
        v: &DVector<f64>,
        p_t: &[Vec<f64>],
        ws: &mut Workspace,
        h: &mut DVector<f64>,
    ) {
        let offset = |b: usize| self.bodies[b].vel_offset;
        for (k, f) in self.forces.iter().enumerate() {
            let (a, b) = f.sides();
            let (ma, rest) = ws.force_markers[2 * k..].split_at_mut(1);
            for (side, m) in [(&a, &mut ma[0]), (&b, &mut rest[0])] {
                if let Attach::Marker { body, marker } = side {
                    self.bodies[*body].body.marker_into(*marker, &self.config(*body, poses, v, p_t), m);
                }
            }
            f.add_to(t, &ws.force_markers[2 * k], &ws.force_markers[2 * k + 1], &offset, h);
        }
    }

    /// Number of bodies (the ground excluded).
    pub fn n_bodies(&self) -> usize {
        self.bodies.len()
    }
    /// Body `b`.
    pub fn body(&self, b: usize) -> &dyn Body {
        self.bodies[b].body.as_ref()
    }
    /// Name of body `b`.
    pub fn body_name(&self, b: usize) -> &str {
        &self.bodies[b].name
    }
    /// Total number of generalized velocities.
    pub fn n_vel(&self) -> usize {
        self.n_vel
    }
    /// Total number of scalar constraint equations.
    pub fn n_constraints(&self) -> usize {
        self.n_constraints
    }
    /// Total number of first-order states.
    pub fn n_first_order(&self) -> usize {
        self.n_thermal
    }
    /// Joints, in row order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Range of body `b`'s velocities in the global v.
    pub fn vel_range(&self, b: usize) -> std::ops::Range<usize> {
        let e = &self.bodies[b];
        e.vel_offset..e.vel_offset + e.body.n_vel()
    }
    /// The constraint rows (joint rows first, in joint order, then the drivers, as in
    /// [`Mechanism::constraints`]) whose equations involve body `b`: the sparsity of J by
    /// body.
    pub fn constraint_rows_of(&self, b: usize) -> Vec<usize> {
        let on = |a: &Attach| matches!(a, Attach::Marker { body, .. } if *body == b);
        let mut rows = Vec::new();
        let mut row = 0;
        for j in &self.joints {
            let n = j.kind.n_equations();
            if on(&j.a) || on(&j.b) {
                rows.extend(row..row + n);
            }
            row += n;
        }
        for d in &self.drivers {
            if d.body == b {
                rows.push(row);
            }
            row += 1;
        }
        rows
    }
    /// Range of body `b`'s first-order states in the global z (empty if none).
    pub fn first_order_range(&self, b: usize) -> std::ops::Range<usize> {
        match &self.bodies[b].thermal {
            Some(th) => th.offset..th.offset + th.model.n(),
            None => 0..0,
        }
    }
    /// The first-order model of body `b`, if any.
    pub fn first_order(&self, b: usize) -> Option<&dyn FirstOrder> {
        self.bodies[b].thermal.as_ref().map(|t| t.model.as_ref())
    }

    /// Initial poses.
    pub fn initial_poses(&self) -> Vec<Pose> {
        self.bodies.iter().map(|e| e.pose0.clone()).collect()
    }
    /// Initial global velocity vector.
    pub fn initial_velocities(&self) -> DVector<f64> {
        let mut v = DVector::zeros(self.n_vel);
        for (b, e) in self.bodies.iter().enumerate() {
            v.rows_mut(self.vel_range(b).start, e.body.n_vel()).copy_from(&e.vel0);
        }
        v
    }
    /// Initial global first-order state vector.
    pub fn initial_first_order(&self) -> DVector<f64> {
        let mut z = DVector::zeros(self.n_thermal);
        for e in &self.bodies {
            if let Some(th) = &e.thermal {
                for (i, zi) in th.z0.iter().enumerate() {
                    z[th.offset + i] = *zi;
                }
            }
        }
        z
    }
    /// Replace the initial state of all bodies.
    pub fn set_initial(&mut self, poses: &[Pose], v: &DVector<f64>) -> Result<(), MechanismError> {
        if poses.len() != self.bodies.len() || v.len() != self.n_vel {
            return Err(MechanismError::Invalid(format!(
                "set_initial: {} poses and {} velocities given, need {} and {}",
                poses.len(),
                v.len(),
                self.bodies.len(),
                self.n_vel
            )));
        }
        for b in 0..self.bodies.len() {
            let range = self.vel_range(b);
            let e = &mut self.bodies[b];
            if poses[b].p_f.len() != e.body.n_f() {
                return Err(MechanismError::Invalid(format!("set_initial: body '{}' p_f length", e.name)));
            }
            e.pose0 = poses[b].clone();
            e.vel0 = v.rows(range.start, range.len()).into_owned();
        }
        Ok(())
    }

    /// p_T of every body at (t, z) (empty for bodies without first-order states).
    pub fn thermal_outputs(&self, t: f64, z: &DVector<f64>) -> Vec<Vec<f64>> {
        self.bodies
            .iter()
            .map(|e| match &e.thermal {
                Some(th) => th.model.p_t(t, &z.as_slice()[th.offset..th.offset + th.model.n()]),
                None => Vec::new(),
            })
            .collect()
    }

    /// ż = f(t, z) of all first-order states.
    pub fn first_order_rates(&self, t: f64, z: &DVector<f64>, out: &mut DVector<f64>) {
        for e in &self.bodies {
            if let Some(th) = &e.thermal {
                let r = th.offset..th.offset + th.model.n();
                th.model.rate(t, &z.as_slice()[r.clone()], &mut out.as_mut_slice()[r]);
            }
        }
    }

    /// ∂f/∂z of all first-order states (block diagonal, constant).
    pub fn first_order_jacobian(&self) -> DMatrix<f64> {
        let mut f = DMatrix::zeros(self.n_thermal, self.n_thermal);
        for e in &self.bodies {
            if let Some(th) = &e.thermal {
                let n = th.model.n();
                f.view_mut((th.offset, th.offset), (n, n)).copy_from(&th.model.jacobian());
            }
        }
        f
    }

    /// The bodies' configurations borrowed from the state.
    pub fn configs<'a>(&self, poses: &'a [Pose], v: &'a DVector<f64>, p_t: &'a [Vec<f64>]) -> Vec<Config<'a>> {
        (0..self.bodies.len()).map(|b| self.config(b, poses, v, p_t)).collect()
    }

    /// Body `b`'s configuration borrowed from the state.
    pub fn config<'a>(&self, b: usize, poses: &'a [Pose], v: &'a DVector<f64>, p_t: &'a [Vec<f64>]) -> Config<'a> {
        const EMPTY: &[f64] = &[];
        let e = &self.bodies[b];
        let o = e.vel_offset;
        let vs = v.as_slice();
        Config {
            r: poses[b].r,
            rot: poses[b].rot,
            p_f: &poses[b].p_f,
            p_t: p_t.get(b).map(|x| x.as_slice()).unwrap_or(EMPTY),
            r_dot: Vector3::new(vs[o], vs[o + 1], vs[o + 2]),
            omega: Vector3::new(vs[o + 3], vs[o + 4], vs[o + 5]),
            p_f_dot: &vs[o + 6..o + e.body.n_vel()],
        }
    }

    /// q ∘ exp(δ) for every body; δ over the global tangent space (length n_vel).
    pub fn retract(&self, poses: &[Pose], d: &DVector<f64>) -> Vec<Pose> {
        let mut out = poses.to_vec();
        self.retract_into(poses, d, &mut out);
        out
    }

    /// [`Mechanism::retract`] into `out` (poses of this mechanism, overwritten in place).
    pub fn retract_into(&self, poses: &[Pose], d: &DVector<f64>, out: &mut [Pose]) {
        for (b, (p, o)) in poses.iter().zip(out.iter_mut()).enumerate() {
            p.retract_into(&d.as_slice()[self.vel_range(b)], o);
        }
    }

    /// Scratch buffers for [`Mechanism::dynamics_into`] and [`Mechanism::constraints_into`]
    /// (so that the solver's residual does not allocate).
    pub fn workspace(&self) -> Workspace {
        let marker = |a: &Attach| match a {
            Attach::Marker { body, .. } => Marker::zeros(self.bodies[*body].body.n_vel()),
            Attach::Ground(_) => Marker::zeros(0),
        };
        let mut markers = Vec::new();
        for j in &self.joints {
            markers.push(marker(&j.a));
            markers.push(marker(&j.b));
        }
        for d in &self.drivers {
            markers.push(Marker::zeros(self.bodies[d.body].body.n_vel()));
        }
        let mut force_markers = Vec::new();
        for f in &self.forces {
            let (a, b) = f.sides();
            force_markers.push(marker(&a));
            force_markers.push(marker(&b));
        }
        Workspace { bodies: self.bodies.iter().map(|e| e.body.workspace()).collect(), markers, force_markers }
    }

    /// Mass matrix and generalized forces.
    pub fn dynamics(&self, poses: &[Pose], v: &DVector<f64>, p_t: &[Vec<f64>]) -> Dynamics {
        let mut out = Dynamics { mass: DMatrix::zeros(self.n_vel, self.n_vel), forces: DVector::zeros(self.n_vel) };
        self.dynamics_into(poses, v, p_t, &mut self.workspace(), &mut out);
        out
    }

    /// [`Mechanism::dynamics`] into `out` (n_vel × n_vel and n_vel; the off-diagonal blocks
    /// of the mass matrix are left as they are, i.e. zero).
    pub fn dynamics_into(
        &self,
        poses: &[Pose],
        v: &DVector<f64>,
        p_t: &[Vec<f64>],
        ws: &mut Workspace,
        out: &mut Dynamics,
    ) {
        for (b, e) in self.bodies.iter().enumerate() {
            let o = e.vel_offset;
            let n = e.body.n_vel();
            e.body.evaluate(
                &self.config(b, poses, v, p_t),
                &self.gravity,
                &mut ws.bodies[b],
                &mut out.mass.view_mut((o, o), (n, n)),
                &mut out.forces.rows_mut(o, n),
            );
        }
    }

    /// Add each body's structural tangent (`k` K_ff + `d` D_ff, see
    /// [`Body::add_structural_tangent`]) to its diagonal block of the n_vel × n_vel `out`.
    pub fn add_structural_tangent(&self, k: f64, d: f64, out: &mut DMatrix<f64>) {
        for e in &self.bodies {
            let n = e.body.n_vel();
            e.body.add_structural_tangent(k, d, &mut out.view_mut((e.vel_offset, e.vel_offset), (n, n)));
        }
    }

    /// Φ, J, Φ_t and γ at time t (joint rows first, in joint order, then the drivers).
    pub fn constraints(&self, t: f64, poses: &[Pose], v: &DVector<f64>, p_t: &[Vec<f64>]) -> ConstraintEval {
        let nc = self.n_constraints;
        let mut ev = ConstraintEval {
            phi: DVector::zeros(nc),
            jac: DMatrix::zeros(nc, self.n_vel),
            phi_t: DVector::zeros(nc),
            gamma: DVector::zeros(nc),
        };
        self.constraints_into(t, poses, v, p_t, &mut self.workspace(), &mut ev);
        ev
    }

    /// [`Mechanism::constraints`] into `ev` (n_c rows, n_vel columns).
    pub fn constraints_into(
        &self,
        t: f64,
        poses: &[Pose],
        v: &DVector<f64>,
        p_t: &[Vec<f64>],
        ws: &mut Workspace,
        ev: &mut ConstraintEval,
    ) {
        let fill = |a: &Attach, out: &mut Marker| {
            if let Attach::Marker { body, marker } = a {
                self.bodies[*body].body.marker_into(*marker, &self.config(*body, poses, v, p_t), out);
            }
        };
        let mut slots = ws.markers.iter_mut();
        for j in &self.joints {
            fill(&j.a, slots.next().expect("workspace of this mechanism"));
            fill(&j.b, slots.next().expect("workspace of this mechanism"));
        }
        for d in &self.drivers {
            fill(
                &Attach::Marker { body: d.body, marker: d.marker },
                slots.next().expect("workspace of this mechanism"),
            );
        }
        fn kin<'m>(mech: &Mechanism, a: &Attach, m: &'m Marker) -> Kin<'m> {
            match a {
                Attach::Ground(f) => Kin::ground(f),
                Attach::Marker { body, .. } => Kin::marker(m, mech.bodies[*body].vel_offset),
            }
        }
        // (A slice fill: nalgebra's `fill` walks its generic iterator, ~10 instructions an entry.)
        ev.jac.as_mut_slice().fill(0.0);
        let mut rows = Rows { ev, row: 0 };
        let mut slots = ws.markers.iter();
        for j in &self.joints {
            let ka = kin(self, &j.a, slots.next().expect("workspace"));
            let kb = kin(self, &j.b, slots.next().expect("workspace"));
            rows.joint(&j.kind, &ka, &kb);
        }
        for d in &self.drivers {
            let km = kin(self, &Attach::Marker { body: d.body, marker: d.marker }, slots.next().expect("workspace"));
            rows.driver(&km, d, t);
        }
    }

    /// Solve the saddle-point system [M Jᵀ; J 0] [x; μ] = [f; g].
    fn kkt_solve(
        mass: &DMatrix<f64>,
        jac: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
    ) -> Option<(DVector<f64>, DVector<f64>)> {
        let (nv, nc) = (mass.nrows(), jac.nrows());
        let mut s = DMatrix::zeros(nv + nc, nv + nc);
        s.view_mut((0, 0), (nv, nv)).copy_from(mass);
        s.view_mut((nv, 0), (nc, nv)).copy_from(jac);
        s.view_mut((0, nv), (nv, nc)).copy_from(&jac.transpose());
        let mut rhs = DVector::zeros(nv + nc);
        rhs.rows_mut(0, nv).copy_from(f);
        rhs.rows_mut(nv, nc).copy_from(g);
        let x = s.lu().solve(&rhs)?;
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some((x.rows(0, nv).into_owned(), x.rows(nv, nc).into_owned()))
    }

    /// The smallest correction d in the kinetic-energy norm ½ dᵀ M d with J d = g, first
    /// over the rigid-body coordinates (R, θ of every body) alone, and over all coordinates
    /// only when rigid-body motion cannot satisfy the constraints.
    ///
    /// Why rigid first: a flexible body's interface constraint modes carry almost no
    /// inertia (the default rod's end rotations 6e-5 kg m², its twist 1e-7 kg m²), so the
    /// kinetic-energy-minimal correction over all coordinates would start the mechanism with
    /// the rod's ends whipping at thousands of rad/s (elastic energy it does not have) rather
    /// than moving the rod as a rigid body. The rigid-body rows are often redundant where
    /// the full ones are not (the rod's spin between two ball joints, or a cone closed by a
    /// universal joint), where the KKT solve is singular: the rigid step then takes the
    /// least-squares minimum-norm solution ([`Self::min_norm_change`]).
    fn least_change(&self, mass: &DMatrix<f64>, jac: &DMatrix<f64>, g: &DVector<f64>) -> Option<DVector<f64>> {
        let rigid: Vec<usize> =
            (0..self.bodies.len()).flat_map(|b| self.vel_range(b).start..self.vel_range(b).start + 6).collect();
        if rigid.len() < self.n_vel {
            let m_r = mass.select_rows(&rigid).select_columns(&rigid);
            let j_r = jac.select_columns(&rigid);
            // Accept only a solution that satisfies the constraints (rigid-body motion alone
            // may not be able to).
            let scale = g.amax().max(f64::MIN_POSITIVE);
            let satisfies = |d_r: &DVector<f64>| (&j_r * d_r - g).amax() <= 1e-9 * scale;
            let d_r = Self::kkt_solve(&m_r, &j_r, &DVector::zeros(rigid.len()), g)
                .map(|(d_r, _)| d_r)
                .filter(|d_r| satisfies(d_r))
                .or_else(|| Self::min_norm_change(&m_r, &j_r, g).filter(|d_r| satisfies(d_r)));
            if let Some(d_r) = d_r {
                let mut d = DVector::zeros(self.n_vel);
                for (k, &i) in rigid.iter().enumerate() {
                    d[i] = d_r[k];
                }
                return Some(d);
            }
        }
        Self::kkt_solve(mass, jac, &DVector::zeros(self.n_vel), g).map(|(d, _)| d)
    }

    /// The d of least ½ dᵀ M d with J d = g in the least-squares sense: d = L⁻ᵀ (J L⁻ᵀ)⁺ g
    /// for M = L Lᵀ, the pseudo-inverse by SVD. Unlike the KKT solve it takes redundant rows,
    /// which the rigid-body coordinates of a mechanism often have where the full, flexible
    /// ones do not (a crank, a rod with a spherical and a universal end: 12 rigid-body
    /// coordinates, 12 constraint rows and one degree of freedom). `None` when M is not
    /// positive definite.
    fn min_norm_change(mass: &DMatrix<f64>, jac: &DMatrix<f64>, g: &DVector<f64>) -> Option<DVector<f64>> {
        let l = mass.clone().cholesky()?;
        // A = J L⁻ᵀ, from L X = Jᵀ.
        let mut x = jac.transpose();
        l.l_dirty().solve_lower_triangular_mut(&mut x);
        let a = x.transpose();
        let svd = a.svd(true, true);
        let tol = 1e-10 * svd.singular_values.max();
        let mut d = svd.solve(g, tol).ok()?;
        l.l().tr_solve_lower_triangular_mut(&mut d);
        d.iter().all(|v| v.is_finite()).then_some(d)
    }

    /// Consistent accelerations and multipliers from the index-1 system
    /// M v̇ + Jᵀ λ = h, J v̇ = γ.
    pub fn accelerations(
        &self,
        t: f64,
        poses: &[Pose],
        v: &DVector<f64>,
        p_t: &[Vec<f64>],
    ) -> Result<(DVector<f64>, DVector<f64>), MechanismError> {
        let mut dynamics = self.dynamics(poses, v, p_t);
        self.add_applied_forces(t, poses, v, p_t, &mut self.workspace(), &mut dynamics.forces);
        let ev = self.constraints(t, poses, v, p_t);
        Self::kkt_solve(&dynamics.mass, &ev.jac, &dynamics.forces, &ev.gamma).ok_or_else(|| {
            MechanismError::Invalid(format!(
                "singular index-1 system at t = {t} s: redundant or degenerate constraints \
                 (check the joint axes and the joint geometry)"
            ))
        })
    }

    /// Positions satisfying Φ(q, t) = 0 near `poses`: Gauss-Newton with mass-weighted
    /// least-norm corrections ([`Self::least_change`]; p_T held at `p_t`), to ‖Φ‖∞ ≤ `tol`.
    pub fn project_positions(
        &self,
        t: f64,
        poses: &[Pose],
        p_t: &[Vec<f64>],
        tol: f64,
    ) -> Result<Vec<Pose>, MechanismError> {
        let v0 = DVector::zeros(self.n_vel);
        let mut q = poses.to_vec();
        let mut res = f64::INFINITY;
        const MAX_ITER: usize = 50;
        for it in 0..MAX_ITER {
            let ev = self.constraints(t, &q, &v0, p_t);
            res = ev.phi.amax();
            if res <= tol {
                return Ok(q);
            }
            let m = self.dynamics(&q, &v0, p_t).mass;
            let Some(d) = self.least_change(&m, &ev.jac, &(-&ev.phi)) else {
                return Err(MechanismError::Assembly {
                    what: "positions",
                    time: t,
                    residual: res,
                    iterations: it,
                    hint: "singular constraint Jacobian: redundant or degenerate joints".into(),
                });
            };
            q = self.retract(&q, &d);
        }
        Err(MechanismError::Assembly {
            what: "positions",
            time: t,
            residual: res,
            iterations: MAX_ITER,
            hint: "check the joint geometry and the initial guess".into(),
        })
    }

    /// Velocities satisfying J v + Φ_t = 0 closest to `v_guess` (see [`Self::least_change`]:
    /// rigid-body velocities first, the elastic velocities kept as given where possible).
    pub fn project_velocities(
        &self,
        t: f64,
        poses: &[Pose],
        v_guess: &DVector<f64>,
        p_t: &[Vec<f64>],
    ) -> Result<DVector<f64>, MechanismError> {
        let ev = self.constraints(t, poses, v_guess, p_t);
        let m = self.dynamics(poses, v_guess, p_t).mass;
        let g = -(&ev.jac * v_guess + &ev.phi_t);
        self.least_change(&m, &ev.jac, &g).map(|dv| v_guess + dv).ok_or_else(|| MechanismError::Assembly {
            what: "velocities",
            time: t,
            residual: g.amax(),
            iterations: 0,
            hint: "singular constraint Jacobian: redundant or degenerate joints".into(),
        })
    }

    /// Make the stored initial state consistent at t = 0: project the positions (with the
    /// initial p_T) and then the velocities.
    pub fn make_consistent(&mut self, tol: f64) -> Result<(), MechanismError> {
        let z0 = self.initial_first_order();
        let p_t = self.thermal_outputs(0.0, &z0);
        let q = self.project_positions(0.0, &self.initial_poses(), &p_t, tol)?;
        let v = self.project_velocities(0.0, &q, &self.initial_velocities(), &p_t)?;
        self.set_initial(&q, &v)
    }

    /// Kinetic energy ½ vᵀ M v.
    pub fn kinetic_energy(&self, poses: &[Pose], v: &DVector<f64>, p_t: &[Vec<f64>]) -> f64 {
        let m = self.dynamics(poses, v, p_t).mass;
        0.5 * v.dot(&(&m * v))
    }

    /// Potential of uniform gravity, −g · Σ_b (m_b R_b + A_b s̄_b). The first moment s̄_b is
    /// not part of the [`Body`] trait, so it is recovered from the gravity generalized forces
    /// at zero velocity, whose rotation rows are s̄ × ḡ: two body-axis directions of ḡ
    /// (x̄ and ȳ) determine s̄.
    pub fn gravity_potential(&self, poses: &[Pose], p_t: &[Vec<f64>]) -> f64 {
        if self.gravity == Vector3::zeros() {
            return 0.0;
        }
        let v0 = DVector::zeros(self.n_vel);
        let cfg = self.configs(poses, &v0, p_t);
        let mut pot = 0.0;
        for (b, e) in self.bodies.iter().enumerate() {
            let a = cfg[b].rot.to_rotation_matrix().into_inner();
            let h0 = e.body.forces(&cfg[b], &Vector3::zeros());
            let u = |dir: Vector3<f64>| -> Vector3<f64> {
                let hg = e.body.forces(&cfg[b], &(a * dir));
                Vector3::new(hg[3] - h0[3], hg[4] - h0[4], hg[5] - h0[5])
            };
            let u1 = u(Vector3::x()); // s̄ × x̄ = (0, s_z, −s_y)
            let u2 = u(Vector3::y()); // s̄ × ȳ = (−s_z, 0, s_x)
            let s = Vector3::new(u2[2], -u1[2], u1[1]);
            pot -= self.gravity.dot(&(e.body.mass() * cfg[b].r + a * s));
        }
        pot
    }
}
