//! Shared helpers of the FE test binaries: dense conversions, sparse products, and the dense
//! symmetric-definite eigen solve (Cholesky reduction to a standard problem).
#![allow(dead_code)]

use faer::sparse::Triplet;
use nalgebra::{DMatrix, DVector};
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

pub fn dense(a: &Sparse) -> DMatrix<f64> {
    let mut d = DMatrix::zeros(a.nrows(), a.ncols());
    for t in a.triplet_iter() {
        d[(t.row, t.col)] += *t.val;
    }
    d
}

/// The structural mass M = m ⊗ I₃ as a dense matrix.
pub fn mass3(m: &Sparse) -> DMatrix<f64> {
    let n = m.nrows();
    let d = dense(m);
    DMatrix::from_fn(3 * n, 3 * n, |r, c| if r % 3 == c % 3 { d[(r / 3, c / 3)] } else { 0.0 })
}

/// The rows and columns `keep` of `a`.
pub fn restrict(a: &DMatrix<f64>, keep: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(keep.len(), keep.len(), |r, c| a[(keep[r], keep[c])])
}

/// K x = λ M x for symmetric K and symmetric positive definite M: eigenvalues ascending and
/// M-orthonormal eigenvectors, via M = L Lᵀ and the standard problem L⁻¹ K L⁻ᵀ solved by
/// nalgebra's SymmetricEigen. (faer 0.24.4's dense `self_adjoint_eigen` returned wrong
/// eigenvalues on these pencils — its `self_adjoint_eigenvalues` was right — so it is not
/// used here.)
pub fn gen_eig(k: &DMatrix<f64>, m: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let l = nalgebra::Cholesky::new(m.clone()).expect("M is positive definite").unpack();
    let mut y = k.clone();
    assert!(l.solve_lower_triangular_mut(&mut y));
    let mut a = y.transpose();
    assert!(l.solve_lower_triangular_mut(&mut a));
    let a = (&a + a.transpose()) * 0.5;
    let eig = nalgebra::SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let mut x = DMatrix::from_fn(k.nrows(), order.len(), |r, c| eig.eigenvectors[(r, order[c])]);
    assert!(l.transpose().solve_upper_triangular_mut(&mut x));
    (values, x)
}

/// Solves A x = b for symmetric positive definite A.
pub fn solve_spd(a: &DMatrix<f64>, b: &[f64]) -> Vec<f64> {
    let ch = nalgebra::Cholesky::new(a.clone()).expect("A is positive definite");
    ch.solve(&DVector::from_column_slice(b)).as_slice().to_vec()
}

/// Dense A x.
pub fn dense_matvec(a: &DMatrix<f64>, x: &[f64]) -> Vec<f64> {
    (a * DVector::from_column_slice(x)).as_slice().to_vec()
}

/// m ⊗ I₃ as a sparse matrix.
pub fn mass3_sparse(m: &Sparse) -> Sparse {
    let t: Vec<_> = m
        .triplet_iter()
        .flat_map(|t| (0..3).map(move |i| Triplet::new(3 * t.row + i, 3 * t.col + i, *t.val)))
        .collect();
    Sparse::try_new_from_triplets(3 * m.nrows(), 3 * m.ncols(), &t).expect("valid triplets")
}

/// The rows and columns `keep` (sorted) of a sparse matrix.
pub fn restrict_sparse(a: &Sparse, keep: &[usize]) -> Sparse {
    let mut map = vec![usize::MAX; a.nrows()];
    for (i, &k) in keep.iter().enumerate() {
        map[k] = i;
    }
    let t: Vec<_> = a
        .triplet_iter()
        .filter(|t| map[t.row] != usize::MAX && map[t.col] != usize::MAX)
        .map(|t| Triplet::new(map[t.row], map[t.col], *t.val))
        .collect();
    Sparse::try_new_from_triplets(keep.len(), keep.len(), &t).expect("valid triplets")
}

/// A X for sparse A and dense X.
pub fn spmm(a: &Sparse, x: &DMatrix<f64>) -> DMatrix<f64> {
    let mut y = DMatrix::zeros(a.nrows(), x.ncols());
    for t in a.triplet_iter() {
        for c in 0..x.ncols() {
            y[(t.row, c)] += *t.val * x[(t.col, c)];
        }
    }
    y
}

/// The lowest `count` eigenpairs of K x = λ M x (K symmetric positive semi-definite, M
/// positive definite) by shift-invert block subspace iteration with Rayleigh-Ritz: one
/// dense Cholesky factorisation of K − σM (σ = −(2π rad/s)², so rigid modes are allowed)
/// and 30 sweeps of an orthonormalised block of count + 8 vectors. Much faster than a full
/// dense eigen solve for the few lowest modes of a ~1000-dof model.
pub fn lowest_modes(k: &Sparse, m: &Sparse, count: usize) -> (Vec<f64>, DMatrix<f64>) {
    use faer::linalg::solvers::Solve;
    let n = k.nrows();
    let p = (count + 8).min(n);
    let sigma = -(2.0 * std::f64::consts::PI).powi(2);
    // faer's blocked dense Cholesky: ~10× nalgebra's at this size.
    let mut shifted = faer::Mat::<f64>::zeros(n, n);
    for t in k.triplet_iter() {
        shifted[(t.row, t.col)] += *t.val;
    }
    for t in m.triplet_iter() {
        shifted[(t.row, t.col)] -= sigma * *t.val;
    }
    let llt = shifted.llt(faer::Side::Lower).expect("K − σM is positive definite");
    let mut seed = 7u64;
    let mut x = DMatrix::from_fn(n, p, |_, _| {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    });
    let mut values = vec![0.0; p];
    for _ in 0..40 {
        let mx = spmm(m, &x);
        let mut rhs = faer::Mat::from_fn(n, p, |r, c| mx[(r, c)]);
        llt.solve_in_place(rhs.as_mut());
        // Orthonormalise: the block's columns differ in scale by (λ_max − σ)/(λ_min − σ).
        let y = DMatrix::from_fn(n, p, |r, c| rhs[(r, c)]).qr().q();
        let (lam, q) = gen_eig(&(y.transpose() * spmm(k, &y)), &(y.transpose() * spmm(m, &y)));
        x = y * q;
        // Converged when the wanted Ritz values stop moving (1e-12 relative to the largest).
        let scale = lam[count - 1].abs();
        let moved = (0..count).map(|i| (lam[i] - values[i]).abs()).fold(0.0, f64::max);
        values = lam;
        if moved < 1e-12 * scale {
            break;
        }
    }
    (values[..count].to_vec(), x.columns(0, count).into_owned())
}
