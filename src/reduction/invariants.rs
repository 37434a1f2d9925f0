//! Inertia invariants of a reduced body: the sums over the nodal field that the FFRF mass
//! matrix and quadratic velocity vector need, precomputed once so that the online stage
//! costs nothing per FE node.
//!
//! With the scalar consistent mass pattern `m_ab` (so `M_ab = m_ab I₃`), undeformed
//! body-frame positions `x̄_a` and basis rows `Φ_a` (3 × n_p), for `i, j ∈ {x, y, z}`:
//!
//! * `mass = Σ_ab m_ab`,
//! * `s0_i = Σ_ab m_ab x̄_b,i`, `s1_i = Σ_ab m_ab Φ_b,i` (so `s(p) = s0 + s1 p`),
//! * `i0_ij = Σ_ab m_ab x̄_a,i x̄_b,j`,
//! * `i1_ij = Σ_ab m_ab x̄_a,i Φ_b,j` (a row of length n_p),
//! * `i2_ij = Σ_ab m_ab Φ_a,iᵀ Φ_b,j` (n_p × n_p).
//!
//! The second moment of the deformed body is then
//! `Π_ij(p) = i0_ij + i1_ij p + i1_ji p + pᵀ i2_ij p` and `M_pp = Σ_i i2_ii`.

use super::linalg::sparse_times;
use crate::fe::Sparse;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The inertia invariants of one body (see the module docs for the definitions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Invariants {
    pub mass: f64,
    pub s0: Vector3<f64>,
    /// 3 × n_p: row i is s1_i.
    #[serde(deserialize_with = "super::file::matrix")]
    pub s1: DMatrix<f64>,
    pub i0: Matrix3<f64>,
    /// Row-major over (i, j): `i1[3 i + j]` is the row i1_ij (length n_p).
    pub i1: Vec<DVector<f64>>,
    /// Row-major over (i, j): `i2[3 i + j]` is i2_ij (n_p × n_p). Note i2_ji = i2_ijᵀ.
    #[serde(deserialize_with = "super::file::matrices")]
    pub i2: Vec<DMatrix<f64>>,
}

impl Invariants {
    /// Number of coordinates p the invariants are built over.
    pub fn n_p(&self) -> usize {
        self.s1.ncols()
    }

    /// Compute the invariants from the nodal field: the scalar mass pattern `mass` (N×N),
    /// the undeformed positions `x` (N) and the basis `phi` (3N × n_p, node-major rows).
    pub fn from_nodal(mass: &Sparse, x: &[[f64; 3]], phi: &DMatrix<f64>) -> Invariants {
        let n = x.len();
        assert_eq!(mass.nrows(), n, "mass pattern and node count differ");
        assert_eq!(phi.nrows(), 3 * n, "basis rows and node count differ");
        let n_p = phi.ncols();
        // Component-wise position columns X_i (N) and basis blocks P_i (N × n_p).
        let xs: Vec<DVector<f64>> = (0..3).map(|i| DVector::from_fn(n, |a, _| x[a][i])).collect();
        let ps: Vec<DMatrix<f64>> = (0..3).map(|i| DMatrix::from_fn(n, n_p, |a, k| phi[(3 * a + i, k)])).collect();
        let mx: Vec<DVector<f64>> = xs
            .iter()
            .map(|v| sparse_times(mass, &DMatrix::from_column_slice(n, 1, v.as_slice())).column(0).into_owned())
            .collect();
        let mp: Vec<DMatrix<f64>> = ps.iter().map(|p| sparse_times(mass, p)).collect();
        let ones = DVector::from_element(n, 1.0);
        let m1 = sparse_times(mass, &DMatrix::from_column_slice(n, 1, ones.as_slice())).column(0).into_owned();
        let total = m1.sum();
        let s0 = Vector3::from_fn(|i, _| m1.dot(&xs[i]));
        let mut s1 = DMatrix::zeros(3, n_p);
        for i in 0..3 {
            s1.row_mut(i).copy_from(&(m1.transpose() * &ps[i]));
        }
        let i0 = Matrix3::from_fn(|i, j| xs[i].dot(&mx[j]));
        let mut i1 = Vec::with_capacity(9);
        let mut i2 = Vec::with_capacity(9);
        for i in 0..3 {
            for j in 0..3 {
                // Σ_ab x_a,i m_ab Φ_b,j = (m X_i)ᵀ P_j, m being symmetric.
                i1.push((mx[i].transpose() * &ps[j]).transpose());
                i2.push(ps[i].transpose() * &mp[j]);
            }
        }
        Invariants { mass: total, s0, s1, i0, i1, i2 }
    }
}
