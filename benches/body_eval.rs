//! Cost of one FFRF body evaluation (mass matrix + generalized forces) at the default
//! scene's size, n_f = 14 structural and n_t = 12 thermal coordinates, on a synthetic
//! reduced body; also one free-body derivative (with the dense Cholesky solve) and one
//! interface marker. Run: `cargo bench --bench body_eval`.

#[path = "../tests/body_common/mod.rs"]
mod body_common;

use body_common::{Rng, Spec, State, build};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector, Vector3};
use std::hint::black_box;
use thermoflex::body::{Body, FlexibleBody, FreeBody};

fn bench(c: &mut Criterion) {
    let s = build(Spec { n_nodes: 60, n_f: 14, n_t: 12, n_t_inputs: 2, seed: 1, ..Spec::default() });
    let body = FlexibleBody::new(&s.rb);
    let mut rng = Rng::new(4);
    let st = State::random(&mut rng, body.n_f(), s.rb.n_t);
    let cfg = st.config();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let n = body.n_vel();
    let mut ws = body.workspace();
    let mut m = DMatrix::zeros(n, n);
    let mut h = DVector::zeros(n);
    c.bench_function("flexible n_f=14 n_t=12: mass + forces (evaluate_into)", |b| {
        b.iter(|| {
            body.evaluate_into(black_box(&cfg), &g, &mut ws, &mut m, &mut h);
            black_box(h[0])
        })
    });
    c.bench_function("flexible n_f=14 n_t=12: mass_matrix + forces (trait)", |b| {
        b.iter(|| black_box(body.mass_matrix(black_box(&cfg))[(0, 0)] + body.forces(&cfg, &g)[0]))
    });
    c.bench_function("flexible n_f=14 n_t=12: one marker", |b| {
        b.iter(|| black_box(body.marker(1, black_box(&cfg)).position))
    });
    let fb = FreeBody::new(&s.rb).expect("free body");
    let u = fb.zero_inputs();
    let p_t0: Vec<f64> = vec![1.0; fb.thermal().n_t()];
    let x = fb.initial_state(st.r, st.rot, &st.p_f, st.r_dot, st.omega, &st.p_f_dot, &p_t0).expect("state");
    c.bench_function("free body n_f=14 n_t=12: derivatives", |b| {
        b.iter(|| black_box(fb.derivatives(0.0, black_box(x.as_slice()), &u).expect("derivatives")[0]))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
