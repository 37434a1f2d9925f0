//! Shared helpers of the mechanism tests and benchmark: the rigid connecting rod of the
//! default scene, the slider-crank spec, its closed-form kinematics, a synthetic modal body
//! and a small deterministic random generator.
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use thermoflex::body::{Body, Config, Marker, RigidBody};
use thermoflex::scene::MechanismSpec;

/// Rod length L, crank radius r, offset e, crank speed Ω of the default slider-crank.
pub const L: f64 = 0.30;
pub const R: f64 = 0.15;
pub const E: f64 = 0.10;
pub const OMEGA: f64 = 150.0;

/// The default scene's mechanism.
pub fn spec() -> MechanismSpec {
    MechanismSpec::SliderCrank { crank_length: R, crank_speed: OMEGA, offset: E, slider_mass: None, crank_mass: 0.5 }
}

/// The 0.30 m round 6 mm steel rod as a rigid body: slender-rod inertia about the centre,
/// frame at marker 0, markers at (0,0,0) and (L,0,0).
pub fn rigid_rod() -> RigidBody {
    let radius = 0.003;
    let m = 7870.0 * std::f64::consts::PI * radius * radius * L;
    let it = m * L * L / 12.0;
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.5 * m * radius * radius, it, it));
    RigidBody::from_com(m, Vector3::new(0.5 * L, 0.0, 0.0), inertia)
        .with_marker(Vector3::zeros(), Matrix3::identity())
        .with_marker(Vector3::new(L, 0.0, 0.0), Matrix3::identity())
}

/// Closed-form slider position x_s(φ) = √(L² − e² − r² + 2 e r sin φ).
pub fn x_s(phi: f64) -> f64 {
    (L * L - E * E - R * R + 2.0 * E * R * phi.sin()).sqrt()
}

/// Closed-form slider velocity ẋ_s = e r Ω cos φ / x_s.
pub fn x_s_dot(phi: f64) -> f64 {
    E * R * OMEGA * phi.cos() / x_s(phi)
}

/// Closed-form slider acceleration (constant Ω).
pub fn x_s_ddot(phi: f64) -> f64 {
    let xs = x_s(phi);
    let xd = x_s_dot(phi);
    (-E * R * OMEGA * OMEGA * phi.sin() - xd * xd) / xs
}

/// Deterministic uniform numbers in [−1, 1) (xorshift).
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    pub fn vec3(&mut self) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next())
    }
    pub fn rot(&mut self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(self.vec3() * 2.0)
    }
}

/// A synthetic body with n_f structural coordinates: the rigid rod plus n_f decoupled unit-
/// mass oscillators of angular frequencies `omega_f`, whose coordinates move marker 1 by
/// Φ p (Φ constant, 3 × n_f, body axes). Not a physical FFRF body: it exercises the n_f > 0
/// paths (stiff modes, finite-difference stiffness) and gives the solver's cost at the size of
/// a 14-mode rod.
pub struct ModalRod {
    pub rigid: RigidBody,
    pub omega_f: Vec<f64>,
    pub phi: DMatrix<f64>,
}

impl ModalRod {
    pub fn new(omega_f: Vec<f64>) -> Self {
        let n = omega_f.len();
        let mut phi = DMatrix::zeros(3, n);
        for k in 0..n {
            phi[(k % 3, k)] = 0.01 / (1.0 + k as f64);
        }
        ModalRod { rigid: rigid_rod(), omega_f, phi }
    }
}

impl Body for ModalRod {
    fn n_f(&self) -> usize {
        self.omega_f.len()
    }
    fn mass(&self) -> f64 {
        self.rigid.mass
    }
    fn mass_matrix(&self, c: &Config) -> DMatrix<f64> {
        let n = self.n_f();
        let mut m = DMatrix::identity(6 + n, 6 + n) * 1e-3;
        m.view_mut((0, 0), (6, 6)).copy_from(&self.rigid.mass_matrix(c));
        m
    }
    fn forces(&self, c: &Config, g: &Vector3<f64>) -> DVector<f64> {
        let n = self.n_f();
        let mut h = DVector::zeros(6 + n);
        h.rows_mut(0, 6).copy_from(&self.rigid.forces(c, g));
        for k in 0..n {
            h[6 + k] = -1e-3 * self.omega_f[k].powi(2) * c.p_f[k];
        }
        h
    }
    fn add_structural_tangent(&self, k: f64, _d: f64, out: &mut nalgebra::DMatrixViewMut<f64>) {
        for (i, w) in self.omega_f.iter().enumerate() {
            out[(6 + i, 6 + i)] += k * 1e-3 * w * w;
        }
    }
    fn n_markers(&self) -> usize {
        2
    }
    fn marker(&self, k: usize, c: &Config) -> Marker {
        let n = self.n_f();
        let rm = self.rigid.marker(k, c);
        let mut jac_v = DMatrix::zeros(3, 6 + n);
        jac_v.view_mut((0, 0), (3, 6)).copy_from(&rm.jac_v);
        let mut jac_w = DMatrix::zeros(3, 6 + n);
        jac_w.view_mut((0, 0), (3, 6)).copy_from(&rm.jac_w);
        if k == 0 {
            return Marker { jac_v, jac_w, ..rm };
        }
        let a = c.rot.to_rotation_matrix().into_inner();
        let p = DVector::from_column_slice(c.p_f);
        let pd = DVector::from_column_slice(c.p_f_dot);
        let u: Vector3<f64> = Vector3::new(L, 0.0, 0.0) + Vector3::from_iterator((&self.phi * &p).iter().copied());
        let ud: Vector3<f64> = Vector3::from_iterator((&self.phi * &pd).iter().copied());
        let w = c.omega;
        jac_v.view_mut((0, 3), (3, 3)).copy_from(&(-a * u.cross_matrix()));
        jac_v.view_mut((0, 6), (3, n)).copy_from(&(a * &self.phi));
        Marker {
            position: c.r + a * u,
            rotation: rm.rotation,
            velocity: c.r_dot + a * (w.cross(&u) + ud),
            angular_velocity: rm.angular_velocity,
            jac_v,
            jac_w,
            accel_bias: a * (w.cross(&w.cross(&u)) + 2.0 * w.cross(&ud)),
            ang_accel_bias: rm.ang_accel_bias,
        }
    }
}
