//! Bodies of a mechanism: the FFRF flexible body (seed eq. 3) and the rigid body, behind one
//! trait, [`Body`], that the monolithic solver and the FMI model core both drive; the
//! reduced heat equation of a body ([`ThermalModel`]); and [`FreeBody`], one flexible body
//! with interface loads as a first-order system (the FMI model core).
//!
//! Conventions (see docs/theory.md):
//! * configuration: reference position `R` (global), orientation `θ` as a unit quaternion
//!   (Euler parameters) rotating body-frame vectors to global, structural coordinates `p_f`;
//!   the thermal coordinates `p_T` are given (they come from the heat equation);
//! * generalized velocities `v = (Ṙ, ω̄, ṗ_f)`: `Ṙ` in global axes, `ω̄` the angular velocity
//!   in body axes, so `θ̇ = ½ θ ⊗ (0, ω̄)`;
//! * equations of motion `M(q) v̇ = h(q, v) + Σ Jᵀ λ`, where `h` collects the quadratic
//!   velocity vector, elastic, damping and thermal-stress forces and gravity.

mod flexible;
mod framed;
mod free;
mod rigid;
mod thermal;

pub use flexible::{BodyError, BodyPoint, FlexibleBody, Workspace};
pub use framed::FramedMarkers;
pub use free::{FreeBody, FreeInputs, StateLayout};
pub use rigid::RigidBody;
pub use thermal::{ThermalInputs, ThermalModel};

use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};

/// The configuration and velocity of one body, borrowed from the solver's state vectors.
#[derive(Clone, Copy, Debug)]
pub struct Config<'a> {
    /// Frame origin R, global, m.
    pub r: Vector3<f64>,
    /// Orientation θ (body → global).
    pub rot: UnitQuaternion<f64>,
    /// Structural coordinates p_f (empty for a rigid body).
    pub p_f: &'a [f64],
    /// All thermal coordinates p_T (temperature rises, K); empty when heat conduction is off.
    pub p_t: &'a [f64],
    /// Ṙ, global, m/s.
    pub r_dot: Vector3<f64>,
    /// ω̄, body axes, rad/s.
    pub omega: Vector3<f64>,
    /// ṗ_f.
    pub p_f_dot: &'a [f64],
}

impl<'a> Config<'a> {
    /// The body undeformed and at rest at the global origin, axes aligned (R = 0, θ = identity,
    /// p_f = ṗ_f = 0, no velocity), with thermal coordinates `p_t`; `zeros` holds n_f zeros.
    pub fn undeformed_at_rest(zeros: &'a [f64], p_t: &'a [f64]) -> Config<'a> {
        Config {
            r: Vector3::zeros(),
            rot: UnitQuaternion::identity(),
            p_f: zeros,
            p_t,
            r_dot: Vector3::zeros(),
            omega: Vector3::zeros(),
            p_f_dot: zeros,
        }
    }
}

/// Kinematics of a body-fixed marker (a structural interface master node, or a point of a
/// rigid body), with the Jacobians joints and loads need.
#[derive(Clone, Debug)]
pub struct Marker {
    /// Position, global, m.
    pub position: Vector3<f64>,
    /// Marker frame → global (for a flexible interface: body rotation times the master's
    /// small rotation).
    pub rotation: Matrix3<f64>,
    /// Velocity, global: `jac_v · v`.
    pub velocity: Vector3<f64>,
    /// Angular velocity, global: `jac_w · v`.
    pub angular_velocity: Vector3<f64>,
    /// 3 × n_vel: velocity = jac_v · v.
    pub jac_v: DMatrix<f64>,
    /// 3 × n_vel: angular velocity (global) = jac_w · v.
    pub jac_w: DMatrix<f64>,
    /// Velocity-dependent part of the acceleration: a = jac_v · v̇ + accel_bias.
    pub accel_bias: Vector3<f64>,
    /// Velocity-dependent part of the angular acceleration (global).
    pub ang_accel_bias: Vector3<f64>,
}

/// A body of a mechanism, rigid or flexible.
pub trait Body: Send + Sync {
    /// Number of structural coordinates p_f (0 for a rigid body).
    fn n_f(&self) -> usize;
    /// Number of generalized velocities, 6 + n_f.
    fn n_vel(&self) -> usize {
        6 + self.n_f()
    }
    /// Total mass, kg.
    fn mass(&self) -> f64;
    /// Mass matrix over v = (Ṙ, ω̄, ṗ_f), n_vel × n_vel, symmetric positive definite.
    fn mass_matrix(&self, c: &Config) -> DMatrix<f64>;
    /// Generalized forces h(q, v) over v (everything but constraint forces), with gravity
    /// `g` (global, m/s²; pass zero when the gravity effect is off).
    fn forces(&self, c: &Config, g: &Vector3<f64>) -> DVector<f64>;
    /// Scratch buffers for [`Body::evaluate`], sized for this body (empty for a body that
    /// needs none).
    fn workspace(&self) -> Workspace {
        Workspace::default()
    }
    /// Mass matrix and generalized forces together into `mass` and `forces` (views of a
    /// mechanism's matrices), using the scratch `ws` from [`Body::workspace`]; a body that
    /// shares work between the two, or can evaluate without allocating, overrides this.
    fn evaluate(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        mass: &mut nalgebra::DMatrixViewMut<f64>,
        forces: &mut nalgebra::DVectorViewMut<f64>,
    ) {
        let _ = ws;
        mass.copy_from(&self.mass_matrix(c));
        forces.copy_from(&self.forces(c, g));
    }
    /// Add `k` times the structural stiffness and `d` times the structural damping matrix —
    /// the constant, analytic part of −∂h/∂q and −∂h/∂v, over the p_f block — to `out`
    /// (this body's n_vel × n_vel block of an iteration matrix). A rigid body has neither.
    fn add_structural_tangent(&self, k: f64, d: f64, out: &mut nalgebra::DMatrixViewMut<f64>) {
        let _ = (k, d, out);
    }
    /// Number of markers (interfaces).
    fn n_markers(&self) -> usize;
    /// Kinematics of marker `k`.
    fn marker(&self, k: usize, c: &Config) -> Marker;
    /// Kinematics of marker `k` into `out`, whose Jacobians are 3 × n_vel (see
    /// [`Marker::zeros`]); a body that can fill them without allocating overrides this.
    fn marker_into(&self, k: usize, c: &Config, out: &mut Marker) {
        *out = self.marker(k, c);
    }
}

impl Marker {
    /// A marker at the origin with zero 3 × `n_vel` Jacobians: the buffer for
    /// [`Body::marker_into`].
    pub fn zeros(n_vel: usize) -> Marker {
        Marker {
            position: Vector3::zeros(),
            rotation: Matrix3::identity(),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            jac_v: DMatrix::zeros(3, n_vel),
            jac_w: DMatrix::zeros(3, n_vel),
            accel_bias: Vector3::zeros(),
            ang_accel_bias: Vector3::zeros(),
        }
    }
}
