//! `thermoflex study`: what accuracy costs in time. Sweeps the basis and the step of a
//! scene, writes `study.csv`, `study.md`, `study.png`/`.svg`, and the effects' price list
//! `effects.md`, into the output folder.

use crate::common;
use std::path::PathBuf;
use thermoflex::study::{self, effects, report};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A small sweep (seconds on a small scene), as run by the test suite.
    #[arg(long)]
    quick: bool,
    /// Shorten the scene's end time to this many seconds (the full study's wall time
    /// grows with it).
    #[arg(long)]
    end_time: Option<f64>,
    /// Skip the effects' price list.
    #[arg(long)]
    no_effects: bool,
    /// Python with fmpy for the FMU path (default: $THERMOFLEX_PYTHON, else the test venv
    /// target/pyvenv/bin/python); without one the FMU rows are reported as skipped.
    #[arg(long)]
    python: Option<PathBuf>,
    /// Leave out the FMU path (the rod FMU under fmpy's CVode).
    #[arg(long)]
    no_fmu: bool,
    /// The probe columns whose errors are reported, comma-separated (default: every probe).
    #[arg(long, value_delimiter = ',')]
    probes: Vec<String>,
}

/// Stiffness of the FMU loop's spring-damper joints, N/m: `thermoflex check`'s default, at
/// which the loop agrees with the monolithic run (stiffer joints make its Newton fail).
const JOINT_STIFFNESS: f64 = 1e8;

pub fn run(args: Args) -> Result<(), String> {
    let (mut scene, base) = common::read_scene(args.scene.as_deref(), &[])?;
    if let Some(t) = args.end_time {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("--end-time must be a positive number of seconds, not {t}"));
        }
        scene.solver.end_time = t;
    }
    let out = common::out_dir(args.out.as_deref(), &scene)?;
    let mut options = study::sweep(&scene, args.quick);
    options.quantities = args.probes.clone();
    options.fmu = if args.no_fmu {
        study::FmuPath::Skip("left out (--no-fmu)".into())
    } else {
        // The study is a development tool run from a source checkout: its script and its
        // test venv are found there.
        let checkout = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let (venv, script) = (checkout.join("target/pyvenv/bin/python"), checkout.join("examples/study_fmu_cvode.py"));
        let programs =
            study::fmu::Programs { python: args.python.as_deref(), python_fallback: Some(&venv), script: &script };
        study::fmu::configure(
            args.scene.as_deref(),
            &programs,
            &out.join("fmu_path"),
            options.fmu_tolerances.clone(),
            JOINT_STIFFNESS,
        )
    };
    let n_fmu = if matches!(options.fmu, study::FmuPath::Run(_)) { options.fmu_tolerances.len() } else { 0 };
    let n_runs = 1 + options.steps.len() + (options.bases.len() - 1) * options.basis_steps.len() + n_fmu;
    let bar = common::progress_bar(n_runs as u64, "study");
    let wall = std::time::Instant::now();
    let result = study::run(&scene, &base, &options, &|done, _total, what| {
        bar.set_position(done as u64);
        bar.set_message(what.to_string());
    })
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let command = command_line(&args);
    report::write(&result, &out, &command).map_err(|e| e.to_string())?;
    println!("study of `{}`: {} runs in {:.1} s wall", scene.name, result.runs.len(), wall.elapsed().as_secs_f64());
    if let Some(why) = &result.fmu_skipped {
        println!("FMU path skipped: {why}");
    }
    if !args.no_effects {
        // The price list runs each variant for a fraction of the scene's end time: the costs
        // are per simulated second and the answer shifts grow with time, so this is a lower
        // bound on how much an answer moves over the full run.
        let t_end = (scene.solver.end_time * if args.quick { 1.0 } else { 0.25 }).max(scene.solver.step * 10.0);
        let bar = common::progress_bar(thermoflex::scene::Effect::ALL.len() as u64, "effects");
        let mut k = 0;
        let prices = effects::price_list(&scene, &base, t_end, &mut |name| {
            bar.set_position(k);
            bar.set_message(name.to_string());
            k += 1;
        });
        bar.finish_and_clear();
        let given = effects::as_given(&scene, &base, t_end).ok();
        let md = format!("Made by `{command}`.\n\n{}", effects::markdown(&scene.name, &prices, t_end, given.as_ref()));
        let p = out.join("effects.md");
        std::fs::write(&p, md).map_err(|e| format!("{}: {e}", p.display()))?;
    }
    println!("wrote {}", out.display());
    Ok(())
}

fn command_line(args: &Args) -> String {
    let mut c = String::from("thermoflex study");
    if let Some(s) = &args.scene {
        c.push_str(&format!(" {}", s.display()));
    }
    if let Some(o) = &args.out {
        c.push_str(&format!(" --out {}", o.display()));
    }
    if args.quick {
        c.push_str(" --quick");
    }
    if let Some(t) = args.end_time {
        c.push_str(&format!(" --end-time {t}"));
    }
    if args.no_fmu {
        c.push_str(" --no-fmu");
    }
    c
}
