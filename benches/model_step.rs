//! Time per step on the general model path: the default scene through its general form
//! against the specialised slider-crank builder (interleaved, same solver settings), and a
//! chain of 1, 2, 4 and 8 flexible bars (planar pendulum under gravity, revolute joints) to
//! see the cost grow with the number of bodies.
//!
//! `cargo bench --bench model_step` (criterion; the table in docs/performance.md).

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use thermoflex::model::cache::BodyCache;
use thermoflex::model::monolithic;
use thermoflex::model::{build_system, general_form, load_bodies};
use thermoflex::reduction;
use thermoflex::scene::{SceneFile, any_from_toml_str, default_scene};

/// A chain of `n` steel bars (0.2 m, 8 mm round, 6 structural modes, elastic only) hanging
/// from the origin, each joined to the next by a revolute joint about z, released from the
/// horizontal under gravity.
fn chain(n: usize) -> String {
    let mut t = String::from("format = 2\nname = \"chain\"\n\n[loads]\ngravity = [0.0, -9.81, 0.0]\n\n");
    for i in 0..n {
        t += &format!(
            r#"[[bodies]]
name = "bar{i}"
kind = "flexible"
position = [{x}, 0.0, 0.0]
mesh = {{ kind = "round_bar", length = 0.2, radius = 0.004, axial_divisions = 20, element = "hex20" }}
material = {{ youngs_modulus = 200e9, poisson_ratio = 0.3, density = 7870.0, conductivity = 45.0, specific_heat = 460.0, expansion = 1.2e-5, reference_temperature = 293.15 }}
reduction = {{ structural_modes = 6, damping_ratio = 0.01 }}
interfaces = [{{ name = "a", faces = {{ set = "end0" }} }}, {{ name = "b", faces = {{ set = "end1" }} }}]

"#,
            x = 0.2 * i as f64
        );
    }
    for i in 0..n {
        let a = if i == 0 { "ground.origin".to_string() } else { format!("bar{}.b", i - 1) };
        t += &format!(
            "[[joints]]\nname = \"j{i}\"\nkind = \"revolute\"\na = \"{a}\"\nb = \"bar{i}.a\"\naxis = \"z\"\n\n"
        );
    }
    t += "[solver]\nend_time = 1.0\nstep = 1e-4\n";
    t
}

fn benches(c: &mut Criterion) {
    // The default scene: specialised builder against the general form, same reduced rod.
    let scene = default_scene();
    let (rb, _) =
        reduction::reduce(&scene.body_input(), Path::new("."), &mut |_| {}).expect("the default scene reduces");
    let special = monolithic::build(&scene, &rb).expect("specialised model");
    let mut rod = rb.clone();
    rod.name = "rod".into();
    let general = build_system(&general_form(&scene, &rb).unwrap().unwrap(), &[rod]).expect("general model");
    let mut s1 = monolithic::solver(&scene, &special).expect("solver");
    let mut s2 = general.solver().expect("solver");
    let mut group = c.benchmark_group("default scene, one step");
    group.bench_function("specialised slider-crank", |b| b.iter(|| s1.step().expect("step")));
    group.bench_function("general form", |b| b.iter(|| s2.step().expect("step")));
    group.finish();

    // Chains: one reduced bar (the bars share their section, so one cache file).
    let cache_dir = std::env::temp_dir().join(format!("thermoflex-bench-chain-{}", std::process::id()));
    let cache = BodyCache::new(&cache_dir);
    let mut group = c.benchmark_group("chain of flexible bars, one step");
    for n in [1usize, 2, 4, 8] {
        let SceneFile::System(mut s) = any_from_toml_str(&chain(n), "chain").expect("chain scene") else {
            unreachable!()
        };
        let bodies: Vec<_> = load_bodies(&mut s, Path::new("."), &cache, &mut |_, _, _, _| {})
            .expect("bars")
            .into_iter()
            .map(|(b, _)| b)
            .collect();
        let model = build_system(&s, &bodies).expect("chain model");
        let mut solver = model.solver().expect("solver");
        group.bench_function(format!("{n} bars"), |b| b.iter(|| solver.step().expect("step")));
        eprintln!("{n} bars: {:?}", solver.stats());
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&cache_dir);
}

criterion_group! {
    name = model_step;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(model_step);
