//! Time per generalized-α step of the slider-crank: rigid rod, and a 14-coordinate
//! synthetic modal rod (the size of the 14-mode flexible rod: n_vel = 32, 18 constraints),
//! with the iteration matrix reused (modified Newton) or rebuilt every step.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use std::f64::consts::PI;
use thermoflex::body::Body;
use thermoflex::model::slider_crank;
use thermoflex::solver::{GeneralizedAlpha, SolverOptions};

#[path = "../tests/mech_common/mod.rs"]
mod mech_common;
use mech_common::*;

fn bench_rod(c: &mut Criterion, name: &str, rod: impl Fn() -> Box<dyn Body>, h: f64, opts: SolverOptions) {
    let m = slider_crank(&spec(), rod(), Vector3::zeros()).expect("slider-crank");
    let mut s = GeneralizedAlpha::new(&m, h, 0.8, opts).expect("solver");
    c.bench_function(name, |b| b.iter(|| s.step().expect("step")));
    eprintln!("{name}: {:?}", s.stats());
}

fn benches(c: &mut Criterion) {
    let h_rigid = 2.0 * PI / OMEGA / 100.0;
    let reuse = SolverOptions::default();
    let every = SolverOptions { reuse_jacobian: false, ..Default::default() };
    bench_rod(c, "rigid slider-crank, 100 steps/rev, reuse", || Box::new(rigid_rod()), h_rigid, reuse.clone());
    bench_rod(c, "rigid slider-crank, 100 steps/rev, rebuild", || Box::new(rigid_rod()), h_rigid, every.clone());
    // Modal rod: 14 modes from 1 to 40 kHz, h = 1e-4 s (Exudyn's step): ω h up to 25.
    let modal = || -> Box<dyn Body> {
        Box::new(ModalRod::new((0..14).map(|k| 2.0 * PI * 1000.0 * (1.0 + 3.0 * k as f64)).collect()))
    };
    bench_rod(c, "14-mode modal rod slider-crank, h = 1e-4, reuse", modal, 1e-4, reuse);
    bench_rod(c, "14-mode modal rod slider-crank, h = 1e-4, rebuild", modal, 1e-4, every);
}

criterion_group! {
    name = mech_step;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(mech_step);
