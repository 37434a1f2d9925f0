//! Sparse and dense linear algebra the reduction needs: a sparse Cholesky with batched
//! solves (faer), sparse × dense products, sums and sub-blocks of sparse matrices (to
//! partition K, M, C, K_T into internal/interface blocks), and dense products on nalgebra
//! storage run through faer's parallel kernels.
//!
//! Matrices are [`crate::fe::Sparse`] (faer `SparseColMat<usize, f64>`) and nalgebra
//! `DMatrix<f64>`; both are column-major, so dense data is handed to faer as views, never
//! copied.

use crate::fe::Sparse;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SymbolicSparseColMat, Triplet};
use faer::{Accum, MatMut, MatRef, Side};
use nalgebra::DMatrix;

/// Why a sparse linear-algebra operation failed.
#[derive(Debug, thiserror::Error)]
pub enum LinalgError {
    #[error("matrix is not square ({nrows}×{ncols})")]
    NotSquare { nrows: usize, ncols: usize },
    #[error("matrix of dimension {dim} has a non-finite entry at ({row}, {col})")]
    NotFinite { dim: usize, row: usize, col: usize },
    #[error(
        "matrix of dimension {dim} is not positive definite \
         (non-positive pivot at elimination step {step} of the AMD-ordered factorisation)"
    )]
    NotPositiveDefinite { dim: usize, step: usize },
    #[error("sparse factorisation failed: {0}")]
    Factorisation(String),
    #[error("cannot build a {nrows}×{ncols} sparse matrix: {message}")]
    Build { nrows: usize, ncols: usize, message: String },
}

/// A sparse Cholesky factorisation `A = L Lᵀ` of a symmetric positive definite matrix
/// (faer: AMD fill-reducing ordering, supernodal or simplicial as faer decides). Only the
/// lower triangle of `A` is read.
#[derive(Clone, Debug)]
pub struct Cholesky {
    llt: Llt<usize, f64>,
    dim: usize,
}

impl Cholesky {
    /// Factorise `a`. Fails, naming the reason, when `a` is not square, has a non-finite
    /// entry, or is not positive definite.
    pub fn new(a: &Sparse) -> Result<Cholesky, LinalgError> {
        let (nrows, ncols) = (a.nrows(), a.ncols());
        if nrows != ncols {
            return Err(LinalgError::NotSquare { nrows, ncols });
        }
        check_finite(a)?;
        let llt = a.sp_cholesky(Side::Lower).map_err(|e| match e {
            faer::sparse::linalg::LltError::Numeric(
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index },
            ) => LinalgError::NotPositiveDefinite { dim: nrows, step: index },
            other => LinalgError::Factorisation(format!("{other:?}")),
        })?;
        Ok(Cholesky { llt, dim: nrows })
    }

    /// Dimension of the factorised matrix.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Solve `A X = B` for all columns of `b` in one batch (far faster than one column at
    /// a time: the factor is streamed once per batch).
    pub fn solve(&self, b: &DMatrix<f64>) -> DMatrix<f64> {
        let mut x = b.clone();
        self.solve_in_place(&mut x);
        x
    }

    /// Solve `A X = B` in place: `b` is overwritten by `X`.
    pub fn solve_in_place(&self, b: &mut DMatrix<f64>) {
        assert_eq!(b.nrows(), self.dim, "right-hand side rows differ from the factor dimension");
        if b.ncols() == 0 || self.dim == 0 {
            return;
        }
        self.llt.solve_in_place(view_mut(b));
    }
}

/// Fail on the first non-finite stored entry of `a`.
pub fn check_finite(a: &Sparse) -> Result<(), LinalgError> {
    for j in 0..a.ncols() {
        for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            if !v.is_finite() {
                return Err(LinalgError::NotFinite { dim: a.nrows(), row: i, col: j });
            }
        }
    }
    Ok(())
}

/// faer view of a nalgebra matrix (both column-major, no copy).
pub(crate) fn view(a: &DMatrix<f64>) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(a.as_slice(), a.nrows(), a.ncols())
}

/// Mutable faer view of a nalgebra matrix.
pub(crate) fn view_mut(a: &mut DMatrix<f64>) -> MatMut<'_, f64> {
    let (r, c) = (a.nrows(), a.ncols());
    MatMut::from_column_major_slice_mut(a.as_mut_slice(), r, c)
}

/// `a · b` for a sparse `a` and a dense `b`.
pub fn sparse_times(a: &Sparse, b: &DMatrix<f64>) -> DMatrix<f64> {
    assert_eq!(a.ncols(), b.nrows(), "sparse_times: inner dimensions differ");
    let mut out = DMatrix::zeros(a.nrows(), b.ncols());
    if a.nrows() > 0 && b.ncols() > 0 && a.ncols() > 0 {
        faer::sparse::linalg::matmul::sparse_dense_matmul(
            view_mut(&mut out),
            Accum::Replace,
            a.as_ref(),
            view(b),
            1.0,
            faer::get_global_parallelism(),
        );
    }
    out
}

/// Dense product `a · b` (faer's parallel kernel on nalgebra storage).
pub fn mul(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    assert_eq!(a.ncols(), b.nrows(), "mul: inner dimensions differ");
    let mut out = DMatrix::zeros(a.nrows(), b.ncols());
    faer::linalg::matmul::matmul(
        view_mut(&mut out),
        Accum::Replace,
        view(a),
        view(b),
        1.0,
        faer::get_global_parallelism(),
    );
    out
}

/// Dense product `aᵀ · b` (faer's parallel kernel on nalgebra storage).
pub fn mul_tn(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    assert_eq!(a.nrows(), b.nrows(), "mul_tn: inner dimensions differ");
    let mut out = DMatrix::zeros(a.ncols(), b.ncols());
    faer::linalg::matmul::matmul(
        view_mut(&mut out),
        Accum::Replace,
        view(a).transpose(),
        view(b),
        1.0,
        faer::get_global_parallelism(),
    );
    out
}

/// Build a sparse matrix column by column from (row, value) lists; rows within a column
/// must be distinct and are sorted here.
fn from_columns(nrows: usize, columns: Vec<Vec<(usize, f64)>>) -> Sparse {
    let ncols = columns.len();
    let nnz: usize = columns.iter().map(Vec::len).sum();
    let mut col_ptr = Vec::with_capacity(ncols + 1);
    let mut row_idx = Vec::with_capacity(nnz);
    let mut val = Vec::with_capacity(nnz);
    col_ptr.push(0);
    for mut col in columns {
        col.sort_unstable_by_key(|&(i, _)| i);
        for (i, v) in col {
            row_idx.push(i);
            val.push(v);
        }
        col_ptr.push(row_idx.len());
    }
    Sparse::new(SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, row_idx), val)
}

/// `a + α b` for two sparse matrices of one shape; the result's pattern is the union of
/// both patterns (explicit zeros kept, so the pattern does not depend on α).
pub fn sparse_add(a: &Sparse, alpha: f64, b: &Sparse) -> Sparse {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "sparse_add: shapes differ");
    let n = a.nrows();
    // Dense accumulator per column: slot[i] is the position of row i in the column being
    // built (usize::MAX when absent), so the merge is O(nnz).
    let mut slot = vec![usize::MAX; n];
    let mut columns = Vec::with_capacity(a.ncols());
    for j in 0..a.ncols() {
        let mut col: Vec<(usize, f64)> = Vec::new();
        let parts = [(a, 1.0), (b, alpha)];
        for (m, s) in parts {
            for (&i, &v) in m.symbolic().row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
                if slot[i] == usize::MAX {
                    slot[i] = col.len();
                    col.push((i, s * v));
                } else {
                    col[slot[i]].1 += s * v;
                }
            }
        }
        for &(i, _) in &col {
            slot[i] = usize::MAX;
        }
        columns.push(col);
    }
    from_columns(n, columns)
}

/// The block `a[rows, cols]`; `rows` and `cols` are index lists into `a` (any order,
/// each distinct), giving the block's row and column order.
pub fn submatrix(a: &Sparse, rows: &[usize], cols: &[usize]) -> Sparse {
    let mut new_row = vec![usize::MAX; a.nrows()];
    for (k, &i) in rows.iter().enumerate() {
        assert!(i < a.nrows(), "submatrix: row {i} out of range ({} rows)", a.nrows());
        assert!(new_row[i] == usize::MAX, "submatrix: row {i} listed twice");
        new_row[i] = k;
    }
    let columns = cols
        .iter()
        .map(|&j| {
            assert!(j < a.ncols(), "submatrix: column {j} out of range ({} columns)", a.ncols());
            a.symbolic()
                .row_idx_of_col_raw(j)
                .iter()
                .zip(a.val_of_col(j))
                .filter(|(i, _)| new_row[**i] != usize::MAX)
                .map(|(&i, &v)| (new_row[i], v))
                .collect()
        })
        .collect();
    from_columns(rows.len(), columns)
}

/// Sparse matrix from (row, column, value) triplets; duplicates are summed.
pub fn from_triplets(nrows: usize, ncols: usize, triplets: &[(usize, usize, f64)]) -> Result<Sparse, LinalgError> {
    let t: Vec<Triplet<usize, usize, f64>> =
        triplets.iter().map(|&(row, col, val)| Triplet { row, col, val }).collect();
    Sparse::try_new_from_triplets(nrows, ncols, &t).map_err(|e| LinalgError::Build {
        nrows,
        ncols,
        message: format!("{e:?}"),
    })
}

/// Dense copy of a sparse matrix (for small problems and tests).
pub fn to_dense(a: &Sparse) -> DMatrix<f64> {
    let mut d = DMatrix::zeros(a.nrows(), a.ncols());
    for j in 0..a.ncols() {
        for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            d[(i, j)] += v;
        }
    }
    d
}

/// The 1-norm (largest absolute column sum); for a symmetric matrix it bounds the 2-norm.
pub fn norm_1(a: &Sparse) -> f64 {
    (0..a.ncols()).map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// The diagonal of a square sparse matrix (absent entries are zero).
pub fn diagonal(a: &Sparse) -> Vec<f64> {
    let mut d = vec![0.0; a.nrows().min(a.ncols())];
    for (j, dj) in d.iter_mut().enumerate() {
        for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            if i == j {
                *dj += v;
            }
        }
    }
    d
}
