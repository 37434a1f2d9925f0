//! Test pencils with closed-form eigenvalues, shared by the eigensolver tests and the
//! benchmark: 1D spring-mass chains and linear-element bars, and their tensor products
//! (2D/3D Laplacian-like pencils with exactly repeated eigenvalues).
#![allow(dead_code)]

use std::f64::consts::PI;
use thermoflex::fe::Sparse;
use thermoflex::reduction::linalg::from_triplets;

/// Symmetric tridiagonal sparse matrix with `diag` (length n) and constant `off`.
pub fn tridiagonal(diag: &[f64], off: f64) -> Sparse {
    let n = diag.len();
    let mut t = Vec::new();
    for i in 0..n {
        t.push((i, i, diag[i]));
        if i + 1 < n {
            t.push((i, i + 1, off));
            t.push((i + 1, i, off));
        }
    }
    from_triplets(n, n, &t).expect("valid triplets")
}

/// Fixed-fixed chain of n unit masses and unit springs (lumped mass):
/// λ_j = 4 sin²(jπ/(2(n+1))), j = 1..n.
pub fn fixed_chain(n: usize) -> (Sparse, Sparse, Vec<f64>) {
    let k = tridiagonal(&vec![2.0; n], -1.0);
    let m = tridiagonal(&vec![1.0; n], 0.0);
    let exact = (1..=n).map(|j| 4.0 * (j as f64 * PI / (2.0 * (n as f64 + 1.0))).sin().powi(2)).collect();
    (k, m, exact)
}

/// Free-free chain of n unit masses and n−1 unit springs (singular K):
/// λ_j = 4 sin²(jπ/(2n)), j = 0..n−1.
pub fn free_chain(n: usize) -> (Sparse, Sparse, Vec<f64>) {
    let mut d = vec![2.0; n];
    d[0] = 1.0;
    d[n - 1] = 1.0;
    let k = tridiagonal(&d, -1.0);
    let m = tridiagonal(&vec![1.0; n], 0.0);
    let exact = (0..n).map(|j| 4.0 * (j as f64 * PI / (2.0 * n as f64)).sin().powi(2)).collect();
    (k, m, exact)
}

/// Fixed-fixed bar of unit length with n interior nodes, linear elements, consistent
/// mass, E = 200e9, ρ = 7870 (steel-like scale, far from unit size):
/// K = (E/h) tridiag(−1, 2, −1), M = (ρh/6) tridiag(1, 4, 1),
/// λ_j = 6E/(ρh²) (1 − cos θ_j)/(2 + cos θ_j), θ_j = jπ/(n+1).
pub fn consistent_bar(n: usize) -> (Sparse, Sparse, Vec<f64>) {
    let (e, rho) = (200e9, 7870.0);
    let h = 1.0 / (n as f64 + 1.0);
    let k = tridiagonal(&vec![2.0 * e / h; n], -e / h);
    let m = tridiagonal(&vec![4.0 * rho * h / 6.0; n], rho * h / 6.0);
    let exact = (1..=n)
        .map(|j| {
            let c = (j as f64 * PI / (n as f64 + 1.0)).cos();
            6.0 * e / (rho * h * h) * (1.0 - c) / (2.0 + c)
        })
        .collect();
    (k, m, exact)
}

/// Kronecker product a ⊗ b.
pub fn kron(a: &Sparse, b: &Sparse) -> Sparse {
    let (ta, tb) = (triplets(a), triplets(b));
    let mut t = Vec::with_capacity(ta.len() * tb.len());
    for &(i, j, x) in &ta {
        for &(k, l, y) in &tb {
            t.push((i * b.nrows() + k, j * b.ncols() + l, x * y));
        }
    }
    from_triplets(a.nrows() * b.nrows(), a.ncols() * b.ncols(), &t).expect("valid triplets")
}

/// Stored entries of a sparse matrix.
pub fn triplets(a: &Sparse) -> Vec<(usize, usize, f64)> {
    let mut t = Vec::new();
    for j in 0..a.ncols() {
        for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            t.push((i, j, v));
        }
    }
    t
}

/// Block-diagonal diag(a, b).
pub fn block_diagonal(a: &Sparse, b: &Sparse) -> Sparse {
    let mut t = triplets(a);
    t.extend(triplets(b).into_iter().map(|(i, j, v)| (i + a.nrows(), j + a.ncols(), v)));
    from_triplets(a.nrows() + b.nrows(), a.ncols() + b.ncols(), &t).expect("valid triplets")
}

/// Tensor-product pencil in `dim` dimensions from a 1D pencil (k, m) with eigenvalues
/// `exact`: K = Σ_d m⊗…⊗k⊗…⊗m, M = m⊗…⊗m; its eigenvalues are all sums of `dim` 1D
/// eigenvalues, so permutations of distinct indices give exactly repeated eigenvalues.
/// Returns the sorted lowest `count` exact eigenvalues.
pub fn tensor_pencil(k: &Sparse, m: &Sparse, exact: &[f64], dim: usize, count: usize) -> (Sparse, Sparse, Vec<f64>) {
    let mut kk = k.clone();
    let mut mm = m.clone();
    for _ in 1..dim {
        let a = kron(&kk, m);
        let b = kron(&mm, k);
        kk = thermoflex::reduction::linalg::sparse_add(&a, 1.0, &b);
        mm = kron(&mm, m);
    }
    // Lowest sums: only the lowest `count` 1D values can take part.
    let e = &exact[..exact.len().min(count)];
    let mut sums = vec![0.0];
    for _ in 0..dim {
        sums = sums.iter().flat_map(|s| e.iter().map(move |x| s + x)).collect();
    }
    sums.sort_by(f64::total_cmp);
    sums.truncate(count);
    (kk, mm, sums)
}
