//! Performance of the monolithic slider-crank with the real reduced connecting rod: wall
//! time per generalized-α step (and so per simulated second) for scene (a) (the heated rod,
//! scenes/slider_crank_heated.toml) and scene (c) (the elastic rod,
//! scenes/slider_crank_elastic.toml) with their default mode counts and h = 1e-4 s, the
//! same with 14 structural modes (the Exudyn comparison of benches/exudyn), and one
//! derivative evaluation of the flexible body (mass matrix + forces, `evaluate_into`).
//! Each step benchmark runs twice: with the default iteration matrix (the structural
//! tangent) and, as the baseline measured in the same run, with the finite-difference one.
//!
//! `cargo bench --bench mech_rod`; the figures go to docs/performance.md.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector, Vector3};
use std::path::Path;
use thermoflex::body::Body;
use thermoflex::model::ROD;
use thermoflex::model::monolithic;
use thermoflex::reduction;
use thermoflex::scene::{self, Scene};
use thermoflex::solver::{BlockSaddle, GeneralizedAlpha, SolverOptions, Tangent};

fn load(name: &str) -> (Scene, std::path::PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    (scene::load(&dir.join(format!("{name}.toml"))).expect("scene"), dir)
}

fn bench_scene(c: &mut Criterion, label: &str, scene: &Scene, dir: &Path) {
    let (rb, _) = reduction::reduce(&scene.body_input(), dir, &mut |_| {}).expect("reduce");
    let model = monolithic::build(scene, &rb).expect("model");
    let h = scene.solver.step;
    for tangent in [Tangent::Structural, Tangent::FiniteDifference] {
        let opts = SolverOptions { tangent: Some(tangent), ..Default::default() };
        let mut s = GeneralizedAlpha::new(&model.mechanism, h, scene.solver.rho_inf, opts).expect("solver");
        // Past the start-up transient, then steady stepping.
        for _ in 0..200 {
            s.step().expect("step");
        }
        let name = format!("{label}: step, {tangent:?} tangent (h = {h:e} s, n_f = {}, n_t = {})", rb.n_f, rb.n_t);
        c.bench_function(&name, |b| b.iter(|| s.step().expect("step")));
        let st = s.stats();
        eprintln!(
            "{name}: Newton {:.2} it/step, {:.4} factorisations/step, {} fallbacks in {} steps",
            st.iterations as f64 / st.steps as f64,
            st.jacobian_updates as f64 / st.steps as f64,
            st.fallbacks,
            st.steps
        );
    }
    let mut s = monolithic::solver(scene, &model).expect("solver");
    for _ in 0..200 {
        s.step().expect("step");
    }

    // The parts of one residual evaluation and of one matrix factorisation, at that state.
    let mech = &model.mechanism;
    let (poses, v, p_t) = (s.poses().to_vec(), s.velocities().clone(), s.thermal_outputs().to_vec());
    // Into the solver's reused buffers, as its residual evaluates them.
    let mut ws = mech.workspace();
    let mut d = mech.dynamics(&poses, &v, &p_t);
    c.bench_function(&format!("{label}: mechanism dynamics (mass matrix + forces, all bodies)"), |b| {
        b.iter(|| mech.dynamics_into(&poses, &v, &p_t, &mut ws, &mut d))
    });
    let mut ev = mech.constraints(s.time(), &poses, &v, &p_t);
    c.bench_function(&format!("{label}: mechanism constraints (Φ, J, bias)"), |b| {
        b.iter(|| mech.constraints_into(s.time(), &poses, &v, &p_t, &mut ws, &mut ev))
    });
    let (nv, nc) = (ev.jac.ncols(), ev.jac.nrows());
    let mut kkt = DMatrix::zeros(nv + nc, nv + nc);
    kkt.view_mut((0, 0), (nv, nv)).copy_from(&d.mass);
    kkt.view_mut((0, nv), (nv, nc)).copy_from(&ev.jac.transpose());
    kkt.view_mut((nv, 0), (nc, nv)).copy_from(&ev.jac);
    c.bench_function(&format!("{label}: dense LU of the {}×{} iteration matrix", nv + nc, nv + nc), |b| {
        b.iter(|| kkt.clone().lu())
    });
    let lu = kkt.clone().lu();
    let rhs = DVector::from_element(nv + nc, 1.0);
    c.bench_function(&format!("{label}: solve with the dense LU"), |b| b.iter(|| lu.solve(&rhs)));
    // The solver's structured factorisation of the same matrix, with the structural tangent
    // in the body blocks as the solver builds it.
    let (_, am, af, gamma, beta) = s.parameters();
    let (bp, gp) = ((1.0 - am) / (beta * h * h * (1.0 - af)), gamma / (beta * h));
    let mut a = d.mass.clone();
    mech.add_structural_tangent(1.0 / bp, gp / bp, &mut a);
    let structure = (0..mech.n_bodies()).map(|b| (mech.vel_range(b), mech.constraint_rows_of(b))).collect();
    let mut saddle = BlockSaddle::new(structure, nc);
    c.bench_function(&format!("{label}: structured factorisation (BlockSaddle) of the iteration matrix"), |b| {
        b.iter(|| assert!(saddle.factor(&a, &ev.jac, &ev.jac)))
    });
    let mut x = rhs.clone();
    c.bench_function(&format!("{label}: solve with the structured factorisation"), |b| {
        b.iter(|| {
            x.copy_from(&rhs);
            saddle.solve_mut(&mut x)
        })
    });

    // One derivative evaluation of the rod at the current state.
    let rod = &model.rod;
    let cfg = s.config(ROD);
    let g = Vector3::zeros();
    let mut ws = rod.workspace();
    let nv = rod.n_vel();
    let (mut m, mut f) = (DMatrix::zeros(nv, nv), DVector::zeros(nv));
    c.bench_function(&format!("{label}: rod mass matrix + forces (n_vel = {nv})"), |b| {
        b.iter(|| rod.evaluate_into(&cfg, &g, &mut ws, &mut m, &mut f))
    });
}

fn benches(c: &mut Criterion) {
    let (heated, dir) = load("slider_crank_heated");
    bench_scene(c, "(a) heated", &heated, &dir);
    let (elastic, dir) = load("slider_crank_elastic");
    bench_scene(c, "(c) elastic", &elastic, &dir);
    let mut elastic14 = elastic.clone();
    elastic14.reduction.structural_modes = 14;
    bench_scene(c, "(c) elastic, 14 modes", &elastic14, &dir);
}

criterion_group! {
    name = mech_rod;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(mech_rod);
