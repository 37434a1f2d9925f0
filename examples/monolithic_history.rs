//! The monolithic solver's run of a scene as a CSV history (the [`QUANTITIES`] columns, one
//! row per step), for hosts that compare against it (tests/python/test_external_loop.py):
//!
//!     cargo run --example monolithic_history -- SCENE.toml END_TIME OUT.csv [OUT.fmu]
//!
//! With OUT.fmu it also packages the FMU of the same reduced body (so a host compares the
//! very same rod). Prints the wall time of the run (reduction excluded) on stdout.

use std::io::Write;
use thermoflex::model::monolithic::{self, QUANTITIES};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 3 && args.len() != 4 {
        eprintln!("usage: monolithic_history SCENE.toml END_TIME OUT.csv [OUT.fmu]");
        std::process::exit(2);
    }
    if let Err(e) = run(&args[0], &args[1], &args[2], args.get(3)) {
        eprintln!("monolithic_history: {e}");
        std::process::exit(1);
    }
}

fn run(scene_path: &str, end: &str, out: &str, fmu: Option<&String>) -> Result<(), String> {
    let path = std::path::Path::new(scene_path);
    let scene = thermoflex::scene::load(path).map_err(|e| e.to_string())?;
    let end: f64 = end.parse().map_err(|e| format!("END_TIME {end:?}: {e}"))?;
    let base = path.parent().unwrap_or(std::path::Path::new("."));
    let (rb, _) = thermoflex::reduction::reduce(&scene.body_input(), base, &mut |_| {}).map_err(|e| e.to_string())?;
    if let Some(fmu) = fmu {
        let lib = thermoflex::fmi::package::find_library()
            .ok_or("libthermoflex.so not found next to the example (cargo build)")?;
        thermoflex::fmi::package_body(
            &rb,
            &lib,
            &scene.name,
            std::path::Path::new(fmu),
            thermoflex::fmi::FmiVersion::V2,
        )
        .map_err(|e| e.to_string())?;
    }
    let model = monolithic::build(&scene, &rb).map_err(|e| e.to_string())?;
    let t0 = std::time::Instant::now();
    let mut solver = monolithic::solver(&scene, &model).map_err(|e| e.to_string())?;
    let steps = (end / scene.solver.step).round().max(1.0) as usize;
    let mut rows = vec![monolithic::sample(&model, &solver)];
    for _ in 0..steps {
        solver.step().map_err(|e| e.to_string())?;
        rows.push(monolithic::sample(&model, &solver));
    }
    let seconds = t0.elapsed().as_secs_f64();
    let mut f = std::io::BufWriter::new(std::fs::File::create(out).map_err(|e| format!("{out}: {e}"))?);
    let io = |e: std::io::Error| format!("{out}: {e}");
    writeln!(f, "{}", QUANTITIES.join(",")).map_err(io)?;
    for r in &rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:.12e}")).collect();
        writeln!(f, "{}", line.join(",")).map_err(io)?;
    }
    println!("{seconds}");
    Ok(())
}
