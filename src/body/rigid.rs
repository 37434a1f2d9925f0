//! The rigid body: constant first and second moments about the body frame origin.

use super::{Body, Config, Marker};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// A rigid body with its frame at any body point.
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// Mass m, kg.
    pub mass: f64,
    /// First moment s̄ = m c̄ about the frame origin (c̄ the centre of mass), body axes, kg m.
    pub first_moment: Vector3<f64>,
    /// Inertia J̄ about the frame origin, body axes, kg m².
    pub inertia: Matrix3<f64>,
    /// Markers: position x̄ and orientation (marker → body) of each attachment point.
    pub markers: Vec<(Vector3<f64>, Matrix3<f64>)>,
}

impl RigidBody {
    /// A body with centre of mass `com` and inertia `inertia_com` about it (body axes); the
    /// inertia about the frame origin follows from the parallel-axis theorem.
    pub fn from_com(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        let c = com;
        let steiner = mass * (c.dot(&c) * Matrix3::identity() - c * c.transpose());
        RigidBody { mass, first_moment: mass * c, inertia: inertia_com + steiner, markers: Vec::new() }
    }

    /// Add a marker at `position` with orientation `orientation` (marker → body); returns its index.
    pub fn with_marker(mut self, position: Vector3<f64>, orientation: Matrix3<f64>) -> Self {
        self.markers.push((position, orientation));
        self
    }
}

impl Body for RigidBody {
    fn n_f(&self) -> usize {
        0
    }

    fn mass(&self) -> f64 {
        self.mass
    }

    fn mass_matrix(&self, c: &Config) -> DMatrix<f64> {
        let (mut m, mut h) = (DMatrix::zeros(6, 6), DVector::zeros(6));
        self.evaluate(
            c,
            &Vector3::zeros(),
            &mut super::Workspace::default(),
            &mut m.view_mut((0, 0), (6, 6)),
            &mut h.rows_mut(0, 6),
        );
        m
    }

    fn forces(&self, c: &Config, g: &Vector3<f64>) -> DVector<f64> {
        let (mut m, mut h) = (DMatrix::zeros(6, 6), DVector::zeros(6));
        self.evaluate(c, g, &mut super::Workspace::default(), &mut m.view_mut((0, 0), (6, 6)), &mut h.rows_mut(0, 6));
        h
    }

    fn n_markers(&self) -> usize {
        self.markers.len()
    }

    fn marker(&self, k: usize, c: &Config) -> Marker {
        let mut m = Marker::zeros(6);
        self.marker_into(k, c, &mut m);
        m
    }

    fn marker_into(&self, k: usize, c: &Config, out: &mut Marker) {
        let (x, orient) = self.markers[k];
        let a = c.rot.to_rotation_matrix().into_inner();
        let w = c.omega;
        out.jac_v.as_mut_slice().fill(0.0);
        out.jac_v.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        out.jac_v.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-a * x.cross_matrix()));
        out.jac_w.as_mut_slice().fill(0.0);
        out.jac_w.fixed_view_mut::<3, 3>(0, 3).copy_from(&a);
        out.position = c.r + a * x;
        out.rotation = a * orient;
        out.velocity = c.r_dot + a * w.cross(&x);
        out.angular_velocity = a * w;
        out.accel_bias = a * w.cross(&w.cross(&x));
        out.ang_accel_bias = Vector3::zeros();
    }

    fn evaluate(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        _ws: &mut super::Workspace,
        mass: &mut nalgebra::DMatrixViewMut<f64>,
        forces: &mut nalgebra::DVectorViewMut<f64>,
    ) {
        let a = c.rot.to_rotation_matrix().into_inner();
        let m_rw = -a * self.first_moment.cross_matrix();
        mass.fixed_view_mut::<3, 3>(0, 0).copy_from(&(self.mass * Matrix3::identity()));
        mass.fixed_view_mut::<3, 3>(0, 3).copy_from(&m_rw);
        mass.fixed_view_mut::<3, 3>(3, 0).copy_from(&m_rw.transpose());
        mass.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        let w = c.omega;
        let s = self.first_moment;
        forces.fixed_rows_mut::<3>(0).copy_from(&(-a * w.cross(&w.cross(&s)) + self.mass * g));
        forces.fixed_rows_mut::<3>(3).copy_from(&(-w.cross(&(self.inertia * w)) + s.cross(&(a.transpose() * g))));
    }
}
