//! Benchmarks of the whole offline stage, `reduction::reduce` (mesh, assembly, every basis,
//! reduced matrices and invariants):
//! * `reduce/default_rod` — the default scene's rod (1905 nodes Hex20, 8 + 6 modes);
//! * `reduce_100k/round_bar_100k` — `scenes/round_bar_100k.toml` (about 100k structural +
//!   thermal dofs, 20 + 10 modes), only with `THERMOFLEX_BENCH_100K=1` (minutes per run).
//!
//! Run with `cargo bench --bench reduction` (add `THERMOFLEX_BENCH_100K=1` for the large
//! case); criterion reports the median. Figures: docs/performance_offline.md.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use std::time::Duration;
use thermoflex::reduction::reduce;
use thermoflex::scene;

fn scene_file(name: &str) -> scene::Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name);
    scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn default_rod(c: &mut Criterion) {
    let scene = scene_file("slider_crank_heated.toml");
    let mut group = c.benchmark_group("reduce");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    group.bench_function("default_rod", |b| {
        b.iter(|| {
            let (body, _) = reduce(&scene.body_input(), Path::new("."), &mut |_| {}).expect("reduces");
            // Keep the benchmark honest: the first bending frequency (Euler-Bernoulli 299 Hz).
            assert!((body.frequencies_hz[0] - 299.2).abs() < 3.0, "f1 = {}", body.frequencies_hz[0]);
            body
        })
    });
    group.finish();
}

fn round_bar_100k(c: &mut Criterion) {
    if std::env::var_os("THERMOFLEX_BENCH_100K").is_none() {
        return;
    }
    let scene = scene_file("round_bar_100k.toml");
    let mut group = c.benchmark_group("reduce_100k");
    group.sample_size(10).warm_up_time(Duration::from_millis(1)).measurement_time(Duration::from_secs(1));
    group.bench_function("round_bar_100k", |b| {
        b.iter(|| reduce(&scene.body_input(), Path::new("."), &mut |_| {}).expect("reduces"))
    });
    group.finish();
}

criterion_group!(benches, default_rod, round_bar_100k);
criterion_main!(benches);
