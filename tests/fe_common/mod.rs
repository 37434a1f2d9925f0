//! Shared helpers of the FE test binaries: dense conversions, sparse products, and the dense
//! symmetric-definite eigen solve (Cholesky reduction to a standard problem).
#![allow(dead_code)]

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use thermoflex::fe::Sparse;
use thermoflex::scene::Material;

pub fn steel() -> Material {
    Material::steel()
}

/// y = A x.
pub fn matvec(a: &Sparse, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    let (sym, val) = a.parts();
    let cp = sym.col_ptr();
    let ri = sym.row_idx();
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            y[ri[p]] += val[p] * x[j];
        }
    }
    y
}

/// Sum of all entries.
pub fn total(a: &Sparse) -> f64 {
    a.val().iter().sum()
}

pub fn dense(a: &Sparse) -> Mat<f64> {
    a.to_dense()
}

/// The structural mass M = m ⊗ I₃ as a dense matrix.
pub fn mass3(m: &Sparse) -> Mat<f64> {
    let n = m.nrows();
    let d = m.to_dense();
    Mat::from_fn(3 * n, 3 * n, |r, c| if r % 3 == c % 3 { d[(r / 3, c / 3)] } else { 0.0 })
}

/// The rows and columns `keep` of `a`.
pub fn restrict(a: &Mat<f64>, keep: &[usize]) -> Mat<f64> {
    Mat::from_fn(keep.len(), keep.len(), |r, c| a[(keep[r], keep[c])])
}

/// K x = λ M x for symmetric K and symmetric positive definite M: eigenvalues ascending and
/// M-orthonormal eigenvectors, via M = L Lᵀ and the standard problem L⁻¹ K L⁻ᵀ.
pub fn gen_eig(k: &Mat<f64>, m: &Mat<f64>) -> (Vec<f64>, Mat<f64>) {
    let llt = m.llt(Side::Lower).expect("M is positive definite");
    let l = llt.L();
    let mut y = k.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, y.as_mut(), faer::Par::Seq);
    let mut a = y.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, a.as_mut(), faer::Par::Seq);
    let a = Mat::from_fn(a.nrows(), a.ncols(), |r, c| 0.5 * (a[(r, c)] + a[(c, r)]));
    let eig = a.self_adjoint_eigen(Side::Lower).expect("eigen solve converges");
    let values: Vec<f64> = (0..a.nrows()).map(|i| eig.S()[i]).collect();
    let mut x = eig.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), x.as_mut(), faer::Par::Seq);
    (values, x)
}

/// Solves A x = b for symmetric positive definite A.
pub fn solve_spd(a: &Mat<f64>, b: &[f64]) -> Vec<f64> {
    let llt = a.llt(Side::Lower).expect("A is positive definite");
    let mut x = Mat::from_fn(b.len(), 1, |r, _| b[r]);
    llt.solve_in_place(x.as_mut());
    (0..b.len()).map(|i| x[(i, 0)]).collect()
}

/// Dense A x.
pub fn dense_matvec(a: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    (0..a.nrows()).map(|r| (0..a.ncols()).map(|c| a[(r, c)] * x[c]).sum()).collect()
}
