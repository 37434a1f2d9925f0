//! Benchmarks of the reduction's numerical kernels:
//! * `eigen/lowest_20_3d_29791` — the lowest 20 eigenpairs of a 3D tensor-product
//!   (hexahedral-like, 27-point) Laplacian pencil of 31³ = 29 791 dofs, factorisation
//!   included, as the fixed-interface modes of a fine body mesh cost;
//! * `body_file/load_2mb` — decoding a reduced-body file of about the default rod's size.
//!
//! Run with `cargo bench --bench eigen`; criterion reports the median.

#[path = "../tests/eigen_common/mod.rs"]
mod eigen_common;

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;
use thermoflex::reduction::eigen::{EigenOptions, lowest_eigenpairs};

fn eigen(c: &mut Criterion) {
    // `cargo bench` passes --bench; under `cargo test --benches` (one smoke pass, dev
    // profile) a 12³ grid keeps the pass quick.
    let full = std::env::args().any(|a| a == "--bench");
    let side = if full { 31 } else { 12 };
    let (k1, m1, exact1) = eigen_common::consistent_bar(side);
    let (k, m, exact) = eigen_common::tensor_pencil(&k1, &m1, &exact1, 3, 20);
    let mut group = c.benchmark_group("eigen");
    group.sample_size(10).measurement_time(Duration::from_secs(30));
    group.bench_function(format!("lowest_20_3d_{}", k.nrows()), |b| {
        b.iter(|| {
            let e = lowest_eigenpairs(&k, &m, 20, &EigenOptions::default()).expect("converges");
            // Keep the benchmark honest: the answer must be right.
            let err = e.values.iter().zip(&exact).map(|(v, x)| (v - x).abs() / x).fold(0.0, f64::max);
            assert!(err < 1e-8, "eigenvalue error {err:e}");
            e
        })
    });
    group.finish();
}

fn body_file(c: &mut Criterion) {
    let body = rod_sized_body();
    let bytes = thermoflex::reduction::file::to_bytes(&body);
    let mut group = c.benchmark_group("body_file");
    group.bench_function(format!("load_{}kB", bytes.len() / 1000), |b| {
        b.iter(|| thermoflex::reduction::file::from_bytes(&bytes).expect("decodes"))
    });
    group.finish();
}

/// A body with about the default rod's field size: 2000 nodes, 40 coordinates.
fn rod_sized_body() -> thermoflex::reduction::ReducedBody {
    use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
    use thermoflex::reduction::*;
    let (nodes, n_f, n_t) = (2000, 26, 14);
    let n_p = n_f + n_t;
    let fill = |r: usize, c: usize| DMatrix::from_fn(r, c, |i, j| ((i * 7 + j * 3) as f64).sin());
    ReducedBody {
        name: "bench".into(),
        source: None,
        effects: thermoflex::scene::Effects {
            elasticity: true,
            heat_conduction: true,
            thermal_expansion: true,
            thermal_inertia_coupling: true,
            thermoelastic_heating: false,
            structural_damping: true,
            gravity: true,
        },
        material: thermoflex::scene::Material::steel(),
        n_f,
        n_f_modes: 14,
        n_t,
        n_t_modes: 10,
        n_t_inputs: 2,
        frequencies_hz: vec![100.0; 14],
        time_constants_s: vec![10.0; 10],
        invariants: Invariants {
            mass: 1.0,
            s0: Vector3::zeros(),
            s1: fill(3, n_p),
            i0: Matrix3::identity(),
            i1: vec![DVector::zeros(n_p); 9],
            i2: vec![fill(n_p, n_p); 9],
        },
        k_ff: fill(n_f, n_f),
        d_ff: fill(n_f, n_f),
        k_ft: fill(n_f, n_t),
        k_tt_strain: DMatrix::zeros(n_t, n_t),
        c_tt: fill(n_t, n_t),
        k_tt: fill(n_t, n_t),
        interfaces: vec![],
        patches: vec![],
        field: FieldRows {
            nodes: vec![[0.0; 3]; nodes],
            cells: (0..nodes / 4).map(|e| (12u8, (e..e + 8).collect())).collect(),
            displacement: fill(3 * nodes, n_p),
            temperature: fill(nodes, n_t),
            mean_temperature: DVector::zeros(n_t),
            surface: Vec::new(),
        },
    }
}

criterion_group!(benches, eigen, body_file);
criterion_main!(benches);
