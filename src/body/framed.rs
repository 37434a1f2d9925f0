//! A body with extra markers: each is one of the body's own markers with a constant
//! rotation of its frame. Joints need a marker frame aligned with the joint (its axis along
//! marker z); a flexible body's markers are its interface masters, whose frames are the
//! body axes, so the model adds one turned copy per joint side.

use super::{Body, Config, Marker, Workspace};
use nalgebra::{DMatrix, DMatrixViewMut, DVector, DVectorViewMut, Matrix3, Vector3};

/// `inner` with extra markers appended after its own: extra marker `k` is marker
/// `extra[k].0` of `inner` with its frame turned by the constant `extra[k].1`
/// (marker frame → the base marker's frame). Position, velocity, angular velocity and
/// Jacobians are the base marker's.
pub struct FramedMarkers<B: Body> {
    pub inner: B,
    extra: Vec<(usize, Matrix3<f64>)>,
}

impl<B: Body> FramedMarkers<B> {
    /// `inner` without extra markers yet.
    pub fn new(inner: B) -> Self {
        FramedMarkers { inner, extra: Vec::new() }
    }

    /// Add a marker: `base`'s frame turned by `rotation`; returns its index.
    pub fn add_marker(&mut self, base: usize, rotation: Matrix3<f64>) -> usize {
        self.extra.push((base, rotation));
        self.inner.n_markers() + self.extra.len() - 1
    }
}

impl<B: Body> Body for FramedMarkers<B> {
    fn n_f(&self) -> usize {
        self.inner.n_f()
    }
    fn mass(&self) -> f64 {
        self.inner.mass()
    }
    fn mass_matrix(&self, c: &Config) -> DMatrix<f64> {
        self.inner.mass_matrix(c)
    }
    fn forces(&self, c: &Config, g: &Vector3<f64>) -> DVector<f64> {
        self.inner.forces(c, g)
    }
    fn workspace(&self) -> Workspace {
        self.inner.workspace()
    }
    fn evaluate(
        &self,
        c: &Config,
        g: &Vector3<f64>,
        ws: &mut Workspace,
        mass: &mut DMatrixViewMut<f64>,
        forces: &mut DVectorViewMut<f64>,
    ) {
        self.inner.evaluate(c, g, ws, mass, forces)
    }
    fn add_structural_tangent(&self, k: f64, d: f64, out: &mut DMatrixViewMut<f64>) {
        self.inner.add_structural_tangent(k, d, out)
    }
    fn n_markers(&self) -> usize {
        self.inner.n_markers() + self.extra.len()
    }
    fn marker(&self, k: usize, c: &Config) -> Marker {
        let mut m = Marker::zeros(self.n_vel());
        self.marker_into(k, c, &mut m);
        m
    }
    fn marker_into(&self, k: usize, c: &Config, out: &mut Marker) {
        let own = self.inner.n_markers();
        if k < own {
            return self.inner.marker_into(k, c, out);
        }
        let (base, turn) = &self.extra[k - own];
        self.inner.marker_into(*base, c, out);
        out.rotation *= turn;
    }
}
