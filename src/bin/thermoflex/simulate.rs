//! `thermoflex simulate`: the monolithic run of a scene, with its time histories (CSV and
//! PNG plots), a VTK series of the deformed, heated rod, the rod's temperature contour at
//! four crank angles (the seed's Fig. 3) and a summary.

use crate::common;
use serde_json::json;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::{Path, PathBuf};
use std::time::Instant;
use thermoflex::body::{Body, FlexibleBody};
use thermoflex::model::ROD;
use thermoflex::model::monolithic::{self, QUANTITIES};
use thermoflex::model::{BodyOrigin, build_system, load_bodies};
use thermoflex::model::{Flow, Model, Observer};
use thermoflex::output::RunFiles;
use thermoflex::output::contour::{ContourPanel, Projection, temperature_contours};
use thermoflex::output::csv::HistoryWriter;
use thermoflex::output::plot::line_plot;
use thermoflex::output::vtk::{self, CellBlock, Encoding, FieldValues, PointField, PvdEntry, UnstructuredGrid};
use thermoflex::reduction::cache::{BodyCache, Cached};
use thermoflex::reduction::{ReducedBody, Stage};
use thermoflex::scene::{SceneFile, SystemScene};
use thermoflex::solver::GeneralizedAlpha;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Use this reduced-body file instead of reducing the scene.
    #[arg(long)]
    body: Option<PathBuf>,
    /// Override the scene's end time, s.
    #[arg(long)]
    end_time: Option<f64>,
    /// Override the scene's step, s.
    #[arg(long)]
    step: Option<f64>,
    /// Body cache of a general scene's flexible bodies (default: `bodies` in the output
    /// folder, or $THERMOFLEX_CACHE when set).
    #[arg(long)]
    cache: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), String> {
    if let Some(path) = &args.scene {
        if let (SceneFile::System(s), base) = thermoflex::scene::load_any(path).map_err(|e| e.to_string())? {
            return run_system(&args, s, &base);
        }
    }
    let (mut scene, base, body) = common::scene_and_body(args.scene.as_deref(), args.body.as_deref())?;
    if let Some(t) = args.end_time {
        scene.solver.end_time = t;
    }
    if let Some(h) = args.step {
        scene.solver.step = h;
    }
    thermoflex::scene::validate(&scene).map_err(|e| e.to_string())?;
    let out = common::out_dir(args.out.as_deref(), &scene)?;
    let rb = match body {
        Some(rb) => rb,
        None => common::reduce_with_bar(&scene, &base)?.0,
    };
    let model = monolithic::build(&scene, &rb).map_err(|e| e.to_string())?;
    let mut solver = monolithic::solver(&scene, &model).map_err(|e| e.to_string())?;

    let h = scene.solver.step;
    let n_steps = (scene.solver.end_time / h).round().max(1.0) as usize;
    let every = scene.output.every.max(1);
    let mut csv = HistoryWriter::create(&out.join("history.csv"), &QUANTITIES).map_err(|e| e.to_string())?;
    let mut history: Vec<[f64; 8]> = Vec::new();
    let vtk_dir = out.join("vtk");
    let vtk_frames = if scene.output.vtk { scene.output.vtk_frames.max(1) } else { 0 };
    if vtk_frames > 0 {
        std::fs::create_dir_all(&vtk_dir).map_err(|e| format!("cannot create {}: {e}", vtk_dir.display()))?;
    }
    let vtk_every = n_steps.checked_div(vtk_frames).map_or(usize::MAX, |k| k.max(1));
    let mut pvd = Vec::new();
    let snapshots = ContourSchedule::new(model.crank_speed, scene.solver.end_time);
    let mut panels: Vec<Snapshot> = Vec::new();

    let record =
        |solver: &GeneralizedAlpha, csv: &mut HistoryWriter, history: &mut Vec<[f64; 8]>| -> Result<(), String> {
            let s = monolithic::sample(&model, solver);
            csv.write_row(&s).map_err(|e| e.to_string())?;
            history.push(s);
            Ok(())
        };
    record(&solver, &mut csv, &mut history)?;
    if vtk_frames > 0 {
        pvd.push(write_frame(&vtk_dir, 0, &model.rod, &rb, &solver)?);
    }

    let bar = common::progress_bar(n_steps as u64, "simulate");
    let wall = Instant::now();
    let cpu0 = common::cpu_seconds();
    let mut failure = None;
    let mut max_iter = 0;
    let mut iterations = 0;
    let mut jacobian_updates = 0;
    for k in 1..=n_steps {
        let t_before = solver.time();
        match solver.step() {
            Ok(stats) => {
                iterations += stats.iterations;
                jacobian_updates += stats.jacobian_updates;
                max_iter = max_iter.max(stats.iterations);
            }
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        }
        if let (Some(angle), true) = (snapshots.crossed(t_before, solver.time()), model.rod.n_t() > 0) {
            panels.push(Snapshot::take(angle, &model.rod, &solver));
        }
        if k % every == 0 || k == n_steps {
            record(&solver, &mut csv, &mut history)?;
        }
        if k % vtk_every == 0 {
            pvd.push(write_frame(&vtk_dir, pvd.len(), &model.rod, &rb, &solver)?);
        }
        if k % 64 == 0 {
            bar.set_position(k as u64);
        }
    }
    bar.finish_and_clear();
    let wall_s = wall.elapsed().as_secs_f64();
    let cpu_s = common::cpu_seconds() - cpu0;
    // Whatever happened, keep what was computed.
    csv.finish().map_err(|e| e.to_string())?;
    if !pvd.is_empty() {
        vtk::write_pvd(&out.join("rod.pvd"), &pvd).map_err(|e| e.to_string())?;
    }
    if scene.output.plots && history.len() > 1 {
        write_plots(&out, &history)?;
        if !panels.is_empty() {
            write_contours(&out, &scene.name, &panels, &rb)?;
        }
    }
    let simulated = solver.time();
    let column_stats: serde_json::Map<String, serde_json::Value> = QUANTITIES
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, name)| {
            let (lo, hi) =
                history.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| (lo.min(r[j]), hi.max(r[j])));
            (name.to_string(), json!({ "min": lo, "max": hi, "final": history.last().map(|r| r[j]) }))
        })
        .collect();
    let summary = json!({
        "scene": scene.name,
        "completed": failure.is_none(),
        "error": failure,
        "steps": ((simulated / h).round()) as usize,
        "step_s": h,
        "simulated_s": simulated,
        "wall_s": wall_s,
        "cpu_s": cpu_s,
        "wall_s_per_simulated_s": wall_s / simulated.max(f64::MIN_POSITIVE),
        "us_per_step": 1e6 * wall_s / (simulated / h).max(1.0),
        "newton": { "iterations": iterations, "jacobian_updates": jacobian_updates, "max_iterations_in_step": max_iter },
        "coordinates": { "p_f": rb.n_f, "p_T": rb.n_t, "thermal_states": rb.n_t - rb.n_t_inputs },
        "quantities": column_stats,
        "files": { "history": "history.csv", "vtk": if pvd.is_empty() { None } else { Some("rod.pvd") }, "contour": if panels.is_empty() { None } else { Some("rod_temperature.png") } },
    });
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary).expect("json"))
        .map_err(|e| format!("cannot write summary.json: {e}"))?;
    println!(
        "thermoflex simulate: {} — {} steps of {h} s to t = {simulated:.4} s",
        scene.name,
        (simulated / h).round()
    );
    println!(
        "  wall {wall_s:.2} s ({:.2} s per simulated s, {:.1} µs per step), Newton {iterations} iterations, {jacobian_updates} matrix updates",
        wall_s / simulated.max(1e-300),
        1e6 * wall_s / (simulated / h).max(1.0)
    );
    if let Some(last) = history.last() {
        for (name, v) in QUANTITIES.iter().zip(last).skip(1) {
            println!("  {name:<26} {v:>14.6e}");
        }
    }
    println!("  wrote {}", out.display());
    match failure {
        None => Ok(()),
        Some(e) => Err(format!("{e}\n(the history up to the failure is in {})", out.join("history.csv").display())),
    }
}

/// One VTK frame: the rod's deformed shape (global), its displacement relative to the
/// undeformed body at the current pose, and its temperature.
fn write_frame(
    dir: &Path,
    k: usize,
    rod: &FlexibleBody,
    rb: &ReducedBody,
    solver: &GeneralizedAlpha,
) -> Result<PvdEntry, String> {
    let c = solver.config(ROD);
    let points = rod.nodal_positions(&c);
    let a = c.rot.to_rotation_matrix();
    let displacement: Vec<[f64; 3]> = points
        .iter()
        .zip(&rb.field.nodes)
        .map(|(p, x)| {
            let rigid = c.r + a * nalgebra::Vector3::from(*x);
            [p[0] - rigid.x, p[1] - rigid.y, p[2] - rigid.z]
        })
        .collect();
    let temperature = if rod.n_t() > 0 {
        rod.nodal_temperatures(c.p_t)
    } else {
        vec![rb.material.reference_temperature; points.len()]
    };
    let grid = UnstructuredGrid {
        points,
        cells: rb.field.cells.iter().map(|(t, n)| CellBlock { vtk_type: *t, nodes: n.clone() }).collect(),
        point_data: vec![
            PointField { name: "displacement".into(), values: FieldValues::Vector(displacement) },
            PointField { name: "temperature".into(), values: FieldValues::Scalar(temperature) },
        ],
    };
    let file = format!("rod_{k:04}.vtu");
    vtk::write_vtu(&dir.join(&file), &grid, Encoding::Base64).map_err(|e| e.to_string())?;
    Ok(PvdEntry { time: solver.time(), file: format!("vtk/{file}") })
}

fn write_plots(out: &Path, history: &[[f64; 8]]) -> Result<(), String> {
    let series = |j: usize, scale: f64| -> Vec<(f64, f64)> { history.iter().map(|r| (r[0], scale * r[j])).collect() };
    let plot = |file: &str, title: &str, y: &str, s: &[(&str, &[(f64, f64)])]| {
        line_plot(&out.join(file), title, "time (s)", y, s).map_err(|e| e.to_string())
    };
    plot("slider_position.png", "Slider position along the rail", "x_s (m)", &[("slider", &series(2, 1.0))])?;
    plot(
        "rod_deflection.png",
        "Rod mid-span deflection (rod frame, relative to the chord)",
        "deflection (mm)",
        &[("y", &series(3, 1e3)), ("z", &series(4, 1e3))],
    )?;
    plot(
        "rod_elongation.png",
        "Rod elongation (joint-to-joint distance change)",
        "elongation (µm)",
        &[("elongation", &series(5, 1e6))],
    )?;
    plot(
        "rod_temperatures.png",
        "Rod temperature",
        "T (K)",
        &[("T_max", &series(6, 1.0)), ("T_mean", &series(7, 1.0))],
    )?;
    Ok(())
}

/// The crank angles of the contour panels: 0, π/2, π, 3π/2 in the last full revolution of
/// the run (or the first, if the run is shorter than a revolution).
struct ContourSchedule {
    times: Vec<(f64, f64)>,
}

impl ContourSchedule {
    fn new(omega: f64, end: f64) -> Self {
        if omega <= 0.0 {
            return ContourSchedule { times: Vec::new() };
        }
        let revolutions = ((omega * end - 1.5 * std::f64::consts::PI) / TAU).floor().max(0.0);
        let times = (0..4)
            .map(|k| {
                let angle = k as f64 * FRAC_PI_2;
                ((revolutions * TAU + angle) / omega, angle)
            })
            .filter(|(t, _)| *t <= end)
            .collect();
        ContourSchedule { times }
    }

    /// The panel angle whose time lies in (t0, t1], if any (t = 0 counts for the first step).
    fn crossed(&self, t0: f64, t1: f64) -> Option<f64> {
        self.times.iter().find(|(t, _)| (*t > t0 || (*t == 0.0 && t0 == 0.0)) && *t <= t1).map(|(_, a)| *a)
    }
}

struct Snapshot {
    title: String,
    positions: Vec<[f64; 3]>,
    temperatures: Vec<f64>,
    pin: [f64; 3],
}

impl Snapshot {
    fn take(angle: f64, rod: &FlexibleBody, solver: &GeneralizedAlpha) -> Snapshot {
        let c = solver.config(ROD);
        let temperatures =
            if rod.n_t() > 0 { rod.nodal_temperatures(c.p_t) } else { vec![0.0; rod.nodal_positions(&c).len()] };
        let pin = rod.marker(0, &c).position;
        let names = ["θ = 0", "θ = π/2", "θ = π", "θ = 3π/2"];
        let k = ((angle / FRAC_PI_2).round() as usize).min(3);
        Snapshot {
            title: format!("{} (t = {:.4} s)", names[k], solver.time()),
            positions: rod.nodal_positions(&c),
            temperatures,
            pin: pin.into(),
        }
    }
}

fn write_contours(out: &Path, name: &str, shots: &[Snapshot], rb: &ReducedBody) -> Result<(), String> {
    let panels: Vec<ContourPanel> = shots
        .iter()
        .map(|s| ContourPanel {
            title: s.title.clone(),
            positions: &s.positions,
            temperatures: &s.temperatures,
            faces: &rb.field.surface,
            // The crank, from the origin to the pin.
            lines: vec![vec![[0.0, 0.0, 0.0], s.pin]],
        })
        .collect();
    temperature_contours(
        &out.join("rod_temperature.png"),
        &format!("{name}: rod temperature at four crank angles"),
        &panels,
        Projection::XZ,
        None,
    )
    .map_err(|e| e.to_string())
}

/// A general (format 2) scene: the library's run with its files and a progress bar.
fn run_system(args: &Args, mut scene: SystemScene, base: &Path) -> Result<(), String> {
    if args.body.is_some() {
        return Err(
            "--body: a general scene names each flexible body's file in its section (`body_file`); --body is for a \
             format 1 scene"
                .into(),
        );
    }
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
    let out = args.out.clone().unwrap_or_else(|| Path::new("out").join(&scene.name));
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create output folder {}: {e}", out.display()))?;
    let cache_dir = args
        .cache
        .clone()
        .or_else(|| std::env::var_os("THERMOFLEX_CACHE").map(PathBuf::from))
        .unwrap_or_else(|| out.join("bodies"));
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
        let how = match origin {
            BodyOrigin::File(p) => format!("loaded {}", p.display()),
            BodyOrigin::Cache(Cached::Loaded(p)) => format!("unchanged, loaded {}", p.display()),
            BodyOrigin::Cache(Cached::Reduced(p, r)) => {
                format!("reduced in {:.2} s ({} nodes), stored {}", r.total_seconds, r.nodes, p.display())
            }
        };
        println!("  body {:<12} p_f {:>3}, p_T {:>3}: {how}", rb.name, rb.n_f, rb.n_t);
    }
    let reduced: Vec<ReducedBody> = loaded.into_iter().map(|(rb, _)| rb).collect();
    let model = build_system(&scene, &reduced).map_err(|e| format!("scene `{}`: {e}", scene.name))?;
    let mut files = RunFiles::new(&out, scene.output.plots);
    let mut progress = Progress(common::progress_bar(model.settings.n_steps() as u64, "simulate"));
    let report = thermoflex::model::simulate(&model, &mut (&mut files, &mut progress));
    progress.0.finish_and_clear();
    println!(
        "thermoflex simulate: {} — {} steps of {} s to t = {:.4} s, wall {:.2} s, Newton {} iterations",
        scene.name, report.steps, model.settings.step, report.simulated, report.wall_s, report.iterations
    );
    if let Some(last) = files.rows().last() {
        for (name, v) in files.columns().iter().zip(last).skip(1) {
            println!("  {name:<26} {v:>14.6e}");
        }
    }
    println!("  wrote {}", out.display());
    match report.failure {
        None => Ok(()),
        Some(e) => Err(format!("{e}\n(the history up to the failure is in {})", out.join("history.csv").display())),
    }
}

/// A progress bar over the steps.
struct Progress(indicatif::ProgressBar);

impl Observer for Progress {
    fn on_step(&mut self, _: &Model, _: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        if step % 64 == 0 {
            self.0.set_position(step as u64);
        }
        Ok(Flow::Continue)
    }
}
