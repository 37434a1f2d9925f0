//! The reduction's sparse linear algebra: Cholesky solves on a random SPD sparse matrix,
//! refusal of an indefinite one, and the sparse sum / block / product helpers against
//! dense arithmetic.

use nalgebra::DMatrix;
use thermoflex::reduction::linalg::{
    Cholesky, LinalgError, from_triplets, mul, mul_tn, norm_1, sparse_add, sparse_times, submatrix, to_dense,
};

/// Deterministic pseudo-random numbers in [−1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn index(&mut self, n: usize) -> usize {
        ((self.next() + 1.0) * 0.5 * n as f64) as usize % n
    }
}

/// Random symmetric sparse matrix (about `per_col` off-diagonal entries per column) with
/// diagonal `shift + Σ|off-diagonal|` in its row: SPD for shift > 0 (diagonal dominance).
fn random_symmetric(n: usize, per_col: usize, shift: f64, rng: &mut Lcg) -> thermoflex::fe::Sparse {
    let mut t = Vec::new();
    let mut row_sum = vec![0.0; n];
    for j in 0..n {
        for _ in 0..per_col {
            let i = rng.index(n);
            if i != j {
                let v = rng.next();
                t.push((i, j, v));
                t.push((j, i, v));
                row_sum[i] += v.abs();
                row_sum[j] += v.abs();
            }
        }
    }
    for (i, s) in row_sum.iter().enumerate() {
        t.push((i, i, s + shift));
    }
    from_triplets(n, n, &t).unwrap()
}

#[test]
fn cholesky_solves_a_random_spd_matrix() {
    let mut rng = Lcg(42);
    let n = 3000;
    // Weak dominance (shift 1e-3 against row sums ~5): condition number ~1e4.
    let a = random_symmetric(n, 5, 1e-3, &mut rng);
    let chol = Cholesky::new(&a).unwrap();
    assert_eq!(chol.dim(), n);
    let b = DMatrix::from_fn(n, 12, |_, _| rng.next());
    let x = chol.solve(&b);
    let r = sparse_times(&a, &x) - &b;
    // Backward-stable solve: relative residual ~ ε·(growth) ≪ 1e-12.
    let rel = r.norm() / b.norm();
    assert!(rel < 1e-12, "relative residual {rel:e}");
    // Batch and one-at-a-time solves agree.
    let x3 = chol.solve(&b.columns(3, 1).into_owned());
    assert!((x3 - x.columns(3, 1)).amax() < 1e-12 * x.amax());
}

#[test]
fn cholesky_refuses_an_indefinite_matrix() {
    let mut rng = Lcg(7);
    let n = 500;
    let a = random_symmetric(n, 4, 1.0, &mut rng);
    // Subtract a large multiple of one diagonal entry: indefinite.
    let bad = sparse_add(&a, -100.0, &from_triplets(n, n, &[(123, 123, 1.0)]).unwrap());
    let err = Cholesky::new(&bad).unwrap_err();
    assert!(matches!(err, LinalgError::NotPositiveDefinite { dim: 500, .. }), "{err}");
    assert!(err.to_string().contains("not positive definite"));
    // Non-square and non-finite inputs are refused too.
    let rect = from_triplets(3, 4, &[(0, 0, 1.0)]).unwrap();
    assert!(matches!(Cholesky::new(&rect).unwrap_err(), LinalgError::NotSquare { nrows: 3, ncols: 4 }));
    let nan = from_triplets(2, 2, &[(0, 0, 1.0), (1, 1, f64::NAN)]).unwrap();
    assert!(matches!(Cholesky::new(&nan).unwrap_err(), LinalgError::NotFinite { row: 1, col: 1, .. }));
}

#[test]
fn sparse_helpers_agree_with_dense_arithmetic() {
    let mut rng = Lcg(3);
    let n = 60;
    let a = random_symmetric(n, 3, 0.5, &mut rng);
    let b = random_symmetric(n, 2, 0.0, &mut rng);
    let (ad, bd) = (to_dense(&a), to_dense(&b));
    // a + αb, exact in each entry (one rounding).
    let sum = to_dense(&sparse_add(&a, -0.75, &b));
    assert!((sum - (&ad - &bd * 0.75)).amax() < 1e-15);
    // Blocks in arbitrary order.
    let rows = [5, 2, 40, 17];
    let cols = [59, 0, 5];
    let sub = to_dense(&submatrix(&a, &rows, &cols));
    assert_eq!(sub.shape(), (4, 3));
    for (r, &i) in rows.iter().enumerate() {
        for (c, &j) in cols.iter().enumerate() {
            assert_eq!(sub[(r, c)], ad[(i, j)]);
        }
    }
    // Products.
    let x = DMatrix::from_fn(n, 7, |_, _| rng.next());
    assert!((sparse_times(&a, &x) - &ad * &x).amax() < 1e-13);
    assert!((mul(&ad, &x) - &ad * &x).amax() < 1e-13);
    assert!((mul_tn(&x, &ad) - x.transpose() * &ad).amax() < 1e-13);
    // 1-norm.
    let n1 = (0..n).map(|j| ad.column(j).abs().sum()).fold(0.0, f64::max);
    assert!((norm_1(&a) - n1).abs() < 1e-13 * n1);
}
