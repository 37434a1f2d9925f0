//! The sparse eigensolver against closed-form eigenvalues: 1D chains and bars on the
//! sparse (dimension 2000) and dense (100) paths, exactly repeated eigenvalues
//! (block-diagonal copies, a 2D tensor-product Laplacian), singular K with a negative
//! shift, and the refusals.

use crate::eigen_common;

use eigen_common::*;
use nalgebra::DMatrix;
use thermoflex::fe::Sparse;
use thermoflex::reduction::eigen::{
    DENSE_LIMIT, EigenError, EigenOptions, Eigenpairs, lowest_eigenpairs, lowest_eigenpairs_with,
};
use thermoflex::reduction::linalg::{Cholesky, from_triplets, sparse_add, sparse_times, to_dense};

/// Largest |VᵀMV − I|.
fn orthonormality_error(m: &Sparse, v: &DMatrix<f64>) -> f64 {
    let g = v.transpose() * sparse_times(m, v);
    (g - DMatrix::identity(v.ncols(), v.ncols())).amax()
}

/// Largest relative residual ‖K v − λ M v‖ / ((|λ| + scale) ‖M v‖) over the pairs.
fn worst_residual(k: &Sparse, m: &Sparse, e: &Eigenpairs, scale: f64) -> f64 {
    let kv = sparse_times(k, &e.vectors);
    let mv = sparse_times(m, &e.vectors);
    (0..e.values.len())
        .map(|j| {
            let r = (kv.column(j) - mv.column(j) * e.values[j]).norm();
            r / ((e.values[j].abs() + scale) * mv.column(j).norm())
        })
        .fold(0.0, f64::max)
}

/// Largest relative eigenvalue error against `exact` (absolute below `floor`).
fn worst_value_error(values: &[f64], exact: &[f64], floor: f64) -> f64 {
    assert_eq!(values.len(), exact.len().min(values.len()));
    values.iter().zip(exact).map(|(v, x)| (v - x).abs() / x.abs().max(floor)).fold(0.0, f64::max)
}

fn ascending(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[0] <= w[1])
}

#[test]
fn sparse_path_consistent_bar_matches_closed_form() {
    // n = 2000 > DENSE_LIMIT: the block Lanczos path. ‖K‖/λ₁ ≈ 2·10⁶ here, steel scale.
    let (k, m, exact) = consistent_bar(2000);
    assert!(k.nrows() > DENSE_LIMIT);
    let e = lowest_eigenpairs(&k, &m, 20, &EigenOptions::default()).unwrap();
    assert!(ascending(&e.values));
    let err = worst_value_error(&e.values, &exact, 0.0);
    // Eigenvalue errors are quadratic in the residual; the closed form itself is evaluated
    // with relative error ~1e-13 (1 − cos θ for small θ), so 1e-9 is a strict bound.
    assert!(err < 1e-9, "eigenvalue error {err:e}");
    let ortho = orthonormality_error(&m, &e.vectors);
    assert!(ortho < 1e-10, "VᵀMV − I = {ortho:e}");
    // Residual: the solver's own criterion allows the rounding floor 100 ε ‖K‖ ‖v‖ /
    // (λ ‖Mv‖) ≈ 1e-7 here; require it.
    let res = worst_residual(&k, &m, &e, 0.0);
    assert!(res < 1e-7, "residual {res:e}");
    eprintln!("bar n=2000: value error {err:e}, VᵀMV−I {ortho:e}, residual {res:e}");
}

#[test]
fn dense_path_lumped_chain_matches_closed_form() {
    let (k, m, exact) = fixed_chain(100);
    let e = lowest_eigenpairs(&k, &m, 12, &EigenOptions::default()).unwrap();
    let err = worst_value_error(&e.values, &exact, 0.0);
    // Dense symmetric QR: absolute error ~ε‖K‖ ≈ 1e-15, λ₁ ≈ 1e-3: relative 1e-12.
    assert!(err < 1e-11, "eigenvalue error {err:e}");
    assert!(orthonormality_error(&m, &e.vectors) < 1e-12);
    assert!(worst_residual(&k, &m, &e, 0.0) < 1e-10);
    // All pairs (count = dim) also work.
    let all = lowest_eigenpairs(&k, &m, 100, &EigenOptions::default()).unwrap();
    assert!(worst_value_error(&all.values, &exact, 0.0) < 1e-11);
}

#[test]
fn exact_pairs_of_two_identical_copies_are_all_found() {
    // diag(bar, bar): every eigenvalue exactly double. The Krylov space of one copy is
    // invariant, so deflated directions must be refilled or half the pairs go missing.
    let (k1, m1, exact1) = consistent_bar(1000);
    let k = block_diagonal(&k1, &k1);
    let m = block_diagonal(&m1, &m1);
    let count = 20;
    let e = lowest_eigenpairs(&k, &m, count, &EigenOptions::default()).unwrap();
    let exact: Vec<f64> = exact1.iter().flat_map(|&x| [x, x]).take(count).collect();
    let err = worst_value_error(&e.values, &exact, 0.0);
    assert!(err < 1e-9, "eigenvalue error {err:e}: {:?}", e.values);
    assert!(orthonormality_error(&m, &e.vectors) < 1e-10);
    assert!(worst_residual(&k, &m, &e, 0.0) < 1e-7);
}

#[test]
fn degenerate_2d_laplacian_matches_dense_reference_and_closed_form() {
    // 2D tensor product of a 25-node consistent bar: 625 dofs (sparse path), eigenvalues
    // λ_i + λ_j with exact pairs (i ≠ j). 30 pairs cover several pairs and singles.
    let (k1, m1, exact1) = consistent_bar(25);
    let count = 30;
    let (k, m, exact) = tensor_pencil(&k1, &m1, &exact1, 2, count);
    assert!(k.nrows() > DENSE_LIMIT && 2 * count < k.nrows());
    let e = lowest_eigenpairs(&k, &m, count, &EigenOptions::default()).unwrap();
    // Independent dense reference: nalgebra Cholesky reduction + SymmetricEigen.
    let (kd, md) = (to_dense(&k), to_dense(&m));
    let l = md.clone().cholesky().unwrap().l();
    let li = l.clone().try_inverse().unwrap();
    let c = &li * &kd * li.transpose();
    let mut reference: Vec<f64> =
        nalgebra::SymmetricEigen::new((&c + c.transpose()) * 0.5).eigenvalues.iter().copied().collect();
    reference.sort_by(f64::total_cmp);
    let vs_dense = worst_value_error(&e.values, &reference[..count], 0.0);
    let vs_exact = worst_value_error(&e.values, &exact, 0.0);
    // Dense reference: absolute error ~ε‖K‖/‖M‖ relative to λ₁ → ~1e-12.
    assert!(vs_dense < 1e-10, "vs dense {vs_dense:e}");
    assert!(vs_exact < 1e-9, "vs closed form {vs_exact:e}");
    let pairs = exact.windows(2).filter(|w| (w[1] - w[0]).abs() < 1e-9 * w[0]).count();
    assert!(pairs >= 8, "test should contain repeated eigenvalues, has {pairs}");
    assert!(orthonormality_error(&m, &e.vectors) < 1e-10);
    assert!(worst_residual(&k, &m, &e, 0.0) < 1e-7);
}

#[test]
fn degenerate_2d_laplacian_sparse_path_large() {
    // 45 × 45 = 2025 dofs, 20 lowest: pairs (1,2)=(2,1), (1,3), (2,3), ... and singles.
    let (k1, m1, exact1) = consistent_bar(45);
    let count = 20;
    let (k, m, exact) = tensor_pencil(&k1, &m1, &exact1, 2, count);
    let e = lowest_eigenpairs(&k, &m, count, &EigenOptions::default()).unwrap();
    let err = worst_value_error(&e.values, &exact, 0.0);
    assert!(err < 1e-9, "eigenvalue error {err:e}\n{:?}\n{:?}", e.values, exact);
    assert!(orthonormality_error(&m, &e.vectors) < 1e-10);
}

#[test]
fn singular_k_with_negative_shift_finds_zero_eigenvalues() {
    // Two free-free chains: the zero eigenvalue is double (two rigid translations).
    let (k1, m1, exact1) = free_chain(1200);
    let k = block_diagonal(&k1, &k1);
    let m = block_diagonal(&m1, &m1);
    let count = 10;
    let exact: Vec<f64> = exact1.iter().flat_map(|&x| [x, x]).take(count).collect();
    // Without a shift K is singular: refused, naming the remedy.
    let err = lowest_eigenpairs(&k, &m, count, &EigenOptions::default()).unwrap_err();
    assert!(matches!(err, EigenError::ShiftNotBelowSpectrum { .. }), "{err}");
    assert!(err.to_string().contains("negative shift"));
    // Shift by a tenth of the first elastic eigenvalue (≈ 6.9e-6).
    let shift = -0.1 * exact1[1];
    let opts = EigenOptions { shift, ..Default::default() };
    let e = lowest_eigenpairs(&k, &m, count, &opts).unwrap();
    // Zero modes: |λ| far below the shift scale (residuals are measured against |σ|).
    for v in &e.values[..2] {
        assert!(v.abs() < 1e-12, "zero eigenvalue found as {v:e}");
    }
    let err = worst_value_error(&e.values[2..], &exact[2..], 0.0);
    assert!(err < 1e-9, "elastic eigenvalue error {err:e}");
    assert!(orthonormality_error(&m, &e.vectors) < 1e-10);
    // The zero modes are rigid translations of each chain: K v = 0.
    let kv = sparse_times(&k, &e.vectors.columns(0, 2).into_owned());
    assert!(kv.amax() < 1e-12, "K v of a zero mode {:e}", kv.amax());
}

#[test]
fn reusing_a_factorisation_gives_the_same_pairs() {
    let (k, m, exact) = consistent_bar(1500);
    let factor = Cholesky::new(&k).unwrap();
    let e = lowest_eigenpairs_with(&factor, &k, &m, 8, &EigenOptions::default()).unwrap();
    assert!(worst_value_error(&e.values, &exact, 0.0) < 1e-9);
    // A factor of the wrong size is refused.
    let (k2, _, _) = consistent_bar(1400);
    let small = Cholesky::new(&k2).unwrap();
    let err = lowest_eigenpairs_with(&small, &k, &m, 8, &EigenOptions::default()).unwrap_err();
    assert!(matches!(err, EigenError::FactorDimension { factor: 1400, dim: 1500 }), "{err}");
}

#[test]
fn refusals_name_the_problem() {
    let (k, m, _) = fixed_chain(50);
    // count 0: empty; count > dim: refused.
    let e = lowest_eigenpairs(&k, &m, 0, &EigenOptions::default()).unwrap();
    assert!(e.values.is_empty() && e.vectors.shape() == (50, 0));
    let err = lowest_eigenpairs(&k, &m, 51, &EigenOptions::default()).unwrap_err();
    assert!(matches!(err, EigenError::TooMany { count: 51, dim: 50 }), "{err}");

    // M with a negative diagonal entry.
    let bad_m = sparse_add(&m, -2.0, &from_triplets(50, 50, &[(7, 7, 1.0)]).unwrap());
    let err = lowest_eigenpairs(&k, &bad_m, 3, &EigenOptions::default()).unwrap_err();
    assert!(matches!(err, EigenError::MassNotPositiveDefinite(_)), "{err}");
    assert!(err.to_string().contains("diagonal entry 7"), "{err}");

    // Indefinite M with a positive diagonal, dense and sparse paths.
    for n in [50, 1000] {
        let (k, _, _) = fixed_chain(n);
        let m = tridiagonal(&vec![1.0; n], 2.0);
        let err = lowest_eigenpairs(&k, &m, 3, &EigenOptions::default()).unwrap_err();
        assert!(matches!(err, EigenError::MassNotPositiveDefinite(_)), "n = {n}: {err}");
    }

    // Shape mismatch.
    let (k2, _, _) = fixed_chain(40);
    let err = lowest_eigenpairs(&k2, &m, 3, &EigenOptions::default()).unwrap_err();
    assert!(matches!(err, EigenError::Shape { .. }), "{err}");

    // Non-convergence is reported with the count converged.
    let (k, m, _) = consistent_bar(2000);
    let opts = EigenOptions { max_iterations: 1, ..Default::default() };
    let err = lowest_eigenpairs(&k, &m, 20, &opts).unwrap_err();
    match err {
        EigenError::NotConverged { converged, requested: 20, iterations: 1, .. } => assert!(converged < 20),
        other => panic!("expected NotConverged, got {other}"),
    }
}
