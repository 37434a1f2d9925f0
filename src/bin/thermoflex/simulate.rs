//! `thermoflex simulate`: the monolithic run of a scene — a general scene as it is, a format-1
//! scene through its general form — with its history, probe plots, the flexible bodies' VTK
//! series and temperature contours, and a summary (all written by the library's observers).

use crate::common;
use std::path::{Path, PathBuf};
use thermoflex::model::cache::{BodyCache, Cached};
use thermoflex::model::{BodyOrigin, Flow, Model, Observer, build_system, general_form, load_bodies, simulate};
use thermoflex::output::{Projection, RunFiles, RunFolder, TemperatureContours, VtkSeries};
use thermoflex::reduction::{ReducedBody, Stage};
use thermoflex::scene::{Plane, SceneFile, SystemScene};
use thermoflex::solver::GeneralizedAlpha;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Set a scene key, e.g. `--set solver.step=1e-3` or `--set bodies[1].mesh.length=0.2`
    /// (repeatable; docs/scenes.md, "Keys set from the command line").
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<thermoflex::scene::Override>,
    /// Use this reduced-body file instead of reducing the scene.
    #[arg(long)]
    body: Option<PathBuf>,
    /// Override the scene's end time, s.
    #[arg(long)]
    end_time: Option<f64>,
    /// Override the scene's step, s.
    #[arg(long)]
    step: Option<f64>,
    /// Clear an output folder that holds another run's output (another scene's, or a run that
    /// did not finish) instead of refusing it.
    #[arg(long)]
    overwrite: bool,
    /// Body cache of the flexible bodies (default: `bodies` in the output folder, or
    /// $THERMOFLEX_CACHE when set; a one-body scene uses a cache only when one is given).
    #[arg(long)]
    cache: Option<PathBuf>,
    /// Reduce (or find) the flexible bodies in the body cache and stop, without running: a
    /// parameter sweep prepares each distinct body once this way. Prints one line per body.
    #[arg(long)]
    bodies_only: bool,
}

/// The body cache given (`--cache`, then $THERMOFLEX_CACHE).
fn given_cache(args: &Args) -> Option<PathBuf> {
    args.cache.clone().or_else(|| std::env::var_os("THERMOFLEX_CACHE").map(PathBuf::from))
}

/// One line per prepared body: its name, coordinates and where it came from.
fn print_body(name: &str, rb: &ReducedBody, origin: &BodyOrigin) {
    let how = match origin {
        BodyOrigin::File(p) => format!("loaded {}", p.display()),
        BodyOrigin::Cache(Cached::Loaded(p)) => format!("unchanged, loaded {}", p.display()),
        BodyOrigin::Cache(Cached::Reduced(p, r)) => {
            format!("reduced in {:.2} s ({} nodes), stored {}", r.total_seconds, r.nodes, p.display())
        }
    };
    println!("  body {name:<12} p_f {:>3}, p_T {:>3}: {how}", rb.n_f, rb.n_t);
}

pub fn run(args: Args, force: bool) -> Result<(), String> {
    if let Some(path) = &args.scene {
        if let (SceneFile::System(s), base) =
            thermoflex::scene::load_with_overrides(Some(path), &args.set).map_err(|e| e.to_string())?
        {
            return run_system(&args, s, &base, force);
        }
    }
    // A format-1 scene: its body reduced (or the given file), the shorthand expanded into the
    // general form, and run like any general scene.
    let (scene, base, body) = common::scene_and_body(args.scene.as_deref(), args.body.as_deref(), &args.set)?;
    let mut rod = match (body, given_cache(&args)) {
        (Some(rb), _) => rb,
        (None, Some(dir)) => {
            let bar = common::StageBar::new(Stage::ALL.len(), "reduce");
            let got = BodyCache::new(dir).get_or_reduce(&scene, &base, &mut |stage, detail| {
                let index = Stage::ALL.iter().position(|s| *s == stage).unwrap_or(0);
                match detail {
                    None => bar.stage(index, stage.label()),
                    Some(p) => {
                        bar.fraction(index, stage.label(), p.converged as u64, p.requested as u64, "(pairs converged)")
                    }
                }
            });
            bar.finish();
            let (rb, how) = got.map_err(|e| format!("scene `{}`: {e}", scene.name))?;
            print_body("rod", &rb, &BodyOrigin::Cache(how));
            rb
        }
        (None, None) => common::reduce_with_bar(&scene, &base)?.0,
    };
    if args.bodies_only {
        return Ok(());
    }
    let Some(general) = general_form(&scene, &rod).map_err(|e| e.to_string())? else {
        return Err(format!(
            "scene `{}` has no mechanism; `simulate` needs one (use the FMU for a free body, or write it as a general \
             scene with one body)",
            scene.name
        ));
    };
    rod.name = "rod".into();
    run_model(&args, general, vec![rod], force)
}

/// The most steps a run may take (about 3 h at 10 µs per step): beyond it a step or end
/// time is a typo, not a plan.
const MAX_STEPS: f64 = 1e9;

/// A general (format 2) scene: the library's run with its files and a progress bar.
fn run_system(args: &Args, mut scene: SystemScene, base: &Path, force: bool) -> Result<(), String> {
    if args.body.is_some() {
        return Err(
            "--body: a general scene names each flexible body's file in its section (`body_file`); --body is for a \
             format 1 scene"
                .into(),
        );
    }
    let cache_dir = match given_cache(args) {
        Some(dir) => dir,
        None => output_folder(args, &scene.name)?.join("bodies"),
    };
    let cache = BodyCache::new(cache_dir);
    let bar = common::StageBar::new(Stage::ALL.len(), "reduce");
    let loaded = load_bodies(&mut scene, base, &cache, &mut |_, name, stage, detail| {
        let index = Stage::ALL.iter().position(|s| *s == stage).unwrap_or(0);
        let label = format!("{name}: {}", stage.label());
        match detail {
            None => bar.stage(index, &label),
            Some(p) => bar.fraction(index, &label, p.converged as u64, p.requested as u64, "(pairs converged)"),
        }
    });
    bar.finish();
    let loaded = loaded.map_err(|e| format!("scene `{}`: {e}", scene.name))?;
    for (rb, origin) in &loaded {
        print_body(&rb.name, rb, origin);
    }
    if args.bodies_only {
        return Ok(());
    }
    run_model(args, scene, loaded.into_iter().map(|(rb, _)| rb).collect(), force)
}

/// Run a general scene with its reduced bodies: the history, the probe plots, the VTK series
/// and temperature contours of the flexible bodies, the summary, and a progress bar.
fn run_model(args: &Args, mut scene: SystemScene, reduced: Vec<ReducedBody>, force: bool) -> Result<(), String> {
    for (option, value) in [("--end-time", args.end_time), ("--step", args.step)] {
        if let Some(v) = value {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{option}: expected a positive number of seconds, got {v}"));
            }
        }
    }
    if let Some(t) = args.end_time {
        scene.solver.end_time = t;
    }
    if let Some(h) = args.step {
        scene.solver.step = h;
    }
    let steps = scene.solver.end_time / scene.solver.step;
    if steps > MAX_STEPS && !force {
        let what = if args.step.is_some() || args.end_time.is_some() { "--step / --end-time" } else { "solver.step" };
        return Err(format!(
            "{what}: {} s to an end time of {} s is {steps:.2e} steps, more than {MAX_STEPS:.0e} (hours of computing): \
             raise the step or shorten the run (or --force)",
            scene.solver.step, scene.solver.end_time
        ));
    }
    let out = output_folder(args, &scene.name)?;
    let _folder = RunFolder::claim(&out, &scene.name, args.overwrite)?;
    let model = build_system(&scene, &reduced).map_err(|e| format!("scene `{}`: {e}", scene.name))?;
    let mut files = RunFiles::new(&out, scene.output.plots);
    let mut vtk = VtkSeries::new(&out, scene.output.vtk_frames);
    let plane = scene.output.contour_plane.map(|p| match p {
        Plane::Xy => Projection::XY,
        Plane::Xz => Projection::XZ,
        Plane::Yz => Projection::YZ,
    });
    let mut contours = TemperatureContours::new(&out, plane);
    let mut pictures: (Option<&mut VtkSeries>, Option<&mut TemperatureContours>) =
        (scene.output.vtk.then_some(&mut vtk), scene.output.plots.then_some(&mut contours));
    let mut progress = Progress {
        bar: common::progress_bar(model.settings.n_steps() as u64, "simulate"),
        tenths: 0,
        last_line: std::time::Instant::now(),
    };
    common::catch_interrupt();
    let report = simulate(&model, &mut (&mut files, (&mut pictures, &mut progress)));
    progress.bar.finish_and_clear();
    let per_step = 1e6 * report.wall_s / report.steps.max(1) as f64;
    println!(
        "thermoflex simulate: {} — {} steps of {} s to t = {:.4} s, wall {:.2} s ({per_step:.1} µs per step), Newton {} \
         iterations",
        scene.name, report.steps, model.settings.step, report.simulated, report.wall_s, report.iterations
    );
    if let Some(last) = files.rows().last() {
        for (name, v) in files.columns().iter().zip(last).skip(1) {
            println!("  {name:<26} {v:>14.6e}");
        }
    }
    for w in files.warnings(&model).into_iter().chain(report.warnings()) {
        eprintln!("warning: {w}");
    }
    println!("  wrote {}", out.display());
    match report.failure {
        None => Ok(()),
        Some(e) => Err(format!("{e}\n(the history up to the failure is in {})", out.join("history.csv").display())),
    }
}

/// The output folder (`--out`, or out/<scene name>), created.
fn output_folder(args: &Args, name: &str) -> Result<PathBuf, String> {
    let out = args.out.clone().unwrap_or_else(|| Path::new("out").join(name));
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create output folder {}: {e}", out.display()))?;
    Ok(out)
}

/// A progress bar over the steps on a terminal; elsewhere (a log, CI) a line at each tenth of
/// a run of 10 000 steps or more, and at least every 30 s of wall time whatever the step
/// count (a few slow steps of a big model), so that a long run is never silent.
struct Progress {
    bar: indicatif::ProgressBar,
    /// The last tenth reported.
    tenths: usize,
    /// When the last line was written.
    last_line: std::time::Instant,
}

const PROGRESS_LINE_EVERY_S: f64 = 30.0;

impl Observer for Progress {
    fn on_step(&mut self, m: &Model, s: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        if step % 64 == 0 {
            self.bar.set_position(step as u64);
        }
        let n = m.settings.n_steps();
        if self.bar.is_hidden() && step > 0 {
            let tenth = if n >= 10_000 { step * 10 / n } else { 0 };
            let due = self.last_line.elapsed().as_secs_f64() >= PROGRESS_LINE_EVERY_S;
            if tenth > self.tenths || due {
                self.tenths = self.tenths.max(tenth);
                self.last_line = std::time::Instant::now();
                let pct = 100.0 * step as f64 / n.max(1) as f64;
                eprintln!("simulate {}: {pct:.0}% (t = {:.4} s of {} s)", m.name, s.time(), m.settings.end_time);
            }
        }
        if let Some(signal) = common::interruption() {
            return Err(format!("interrupted by {signal} at t = {:.6} s", s.time()));
        }
        Ok(Flow::Continue)
    }
}
