//! `thermoflex check [SCENE]`: the co-simulation self-check of any scene. Each flexible body
//! is packaged as its FMU (or the one given is reused), loaded through the C ABI and run in
//! a host that integrates the rigid bodies and joins everything by stiff spring-dampers on
//! the joint equations (`thermoflex::check`); the monolithic solver runs the same model; the
//! two are compared probe by probe, printed, saved to `DIR/check.json`, and the command
//! fails when any probe disagrees.

use crate::common;
use serde_json::json;
use std::path::{Path, PathBuf};
use thermoflex::check::{CheckSettings, check};
use thermoflex::fmi::host;
use thermoflex::model::cache::BodyCache;
use thermoflex::model::{BodyKind, build_system, general_form, load_bodies};
use thermoflex::reduction::ReducedBody;
use thermoflex::scene::{SceneFile, SystemScene};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML, either format); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Reuse this FMU instead of packaging one (a scene with one flexible body).
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Simulated time, s (default: the scene's end time).
    #[arg(long)]
    end_time: Option<f64>,
    /// Penalty stiffness k of the joints' position equations, N/m (orientation equations:
    /// 1e-4 k L², L the mechanism's size).
    #[arg(long, default_value_t = 1e8)]
    joint_stiffness: f64,
    /// Multiplies every tolerance (a tiny value makes the check fail: a test of the test).
    #[arg(long, default_value_t = 1.0)]
    tolerance_scale: f64,
}

/// The scene as a general one with its reduced bodies.
fn general_scene(args: &Args, out: &Path) -> Result<(SystemScene, Vec<ReducedBody>), String> {
    if let Some(path) = &args.scene {
        if let (SceneFile::System(mut s), base) = thermoflex::scene::load_any(path).map_err(|e| e.to_string())? {
            let cache = BodyCache::new(out.join("bodies"));
            let loaded = load_bodies(&mut s, &base, &cache, &mut |_, _, _, _| {}).map_err(|e| e.to_string())?;
            return Ok((s, loaded.into_iter().map(|(rb, _)| rb).collect()));
        }
    }
    let (scene, base) = common::read_scene(args.scene.as_deref(), &[])?;
    let (mut rod, _) = common::reduce_with_bar(&scene, &base)?;
    let general = general_form(&scene, &rod)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| format!("scene `{}` has no mechanism: `check` needs bodies joined to something", scene.name))?;
    rod.name = "rod".into();
    Ok((general, vec![rod]))
}

pub fn run(args: Args) -> Result<bool, String> {
    for (option, v) in [
        ("--joint-stiffness", Some(args.joint_stiffness)),
        ("--tolerance-scale", Some(args.tolerance_scale)),
        ("--end-time", args.end_time),
    ] {
        if let Some(v) = v {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{option} {v}: must be a positive number"));
            }
        }
    }
    let name = match &args.scene {
        Some(p) => thermoflex::scene::load_any(p).map_err(|e| e.to_string())?.0.name().to_string(),
        None => thermoflex::scene::default_scene().name,
    };
    let out = args.out.clone().unwrap_or_else(|| Path::new("out").join(&name));
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create output folder {}: {e}", out.display()))?;
    let (mut scene, reduced) = general_scene(&args, &out)?;
    if let Some(t) = args.end_time {
        scene.solver.end_time = t;
    }
    let model = build_system(&scene, &reduced).map_err(|e| format!("scene `{}`: {e}", scene.name))?;

    // One FMU per flexible body, unpacked for the host.
    let flexible: Vec<usize> =
        (0..model.bodies.len()).filter(|&b| model.bodies[b].kind == BodyKind::Flexible).collect();
    if args.fmu.is_some() && flexible.len() != 1 {
        return Err(format!("--fmu: the scene has {} flexible bodies; --fmu stands for exactly one", flexible.len()));
    }
    let library = thermoflex::fmi::package::find_library();
    let mut fmus = Vec::new();
    let mut fmu_files = Vec::new();
    for &b in &flexible {
        let body = &model.bodies[b].name;
        let file = match &args.fmu {
            Some(f) => f.clone(),
            None => {
                let library = library.as_ref().ok_or_else(|| {
                    thermoflex::fmi::package::library_not_found("pass a packaged FMU with --fmu FILE")
                })?;
                let rb = reduced.iter().find(|r| &r.name == body).ok_or("a flexible body has no reduced body")?;
                let path = out.join(format!("{}_{body}.fmu", scene.name));
                thermoflex::fmi::package_body(
                    rb,
                    library,
                    &format!("{}_{body}", scene.name),
                    &path,
                    thermoflex::fmi::FmiVersion::V2,
                )
                .map_err(|e| e.to_string())?;
                path
            }
        };
        let unzipped = out.join(format!("check_fmu_{body}"));
        let _ = std::fs::remove_dir_all(&unzipped);
        host::unpack(&file, &unzipped).map_err(|e| e.to_string())?;
        fmus.push((b, unzipped));
        fmu_files.push(file);
    }
    let settings = CheckSettings { joint_stiffness: args.joint_stiffness, tolerance_scale: args.tolerance_scale };
    let report = check(&model, &scene, &fmus, settings)?;

    let k = args.joint_stiffness;
    println!(
        "check `{}`: {} s simulated, step {} s, {} FMU{}, joint stiffness {k:.3e} N/m",
        scene.name,
        model.settings.end_time,
        model.settings.step,
        fmus.len(),
        if fmus.len() == 1 { "" } else { "s" }
    );
    println!("  joint stretch δ = Σ max(|F|/k + |M| L/k_rot) = {:.3e} m", report.joint_stretch);
    println!("  {:<30} {:>12} {:>12}  verdict", "probe", "max error", "tolerance");
    let mut quantities = Vec::new();
    for c in &report.columns {
        let (tol, verdict) = match c.tolerance {
            Some(t) => (format!("{t:>12.3e}"), if c.ok { "ok" } else { "FAIL" }),
            None => (format!("{:>12}", "—"), "not compared"),
        };
        println!("  {:<30} {:>12.3e} {tol}  {verdict}", c.column, c.max_error);
        quantities.push(json!({
            "quantity": c.column, "max_error": c.max_error, "tolerance": c.tolerance,
            "compliance_term": c.compliance, "discretization_term": c.discretization, "range": c.range,
            "compared": c.tolerance.is_some(), "ok": c.ok,
        }));
    }
    println!(
        "  wall time: co-simulation {:.3} s, monolithic {:.3} s",
        report.seconds_external, report.seconds_monolithic
    );
    let json = json!({
        "scene": scene.name,
        "end_time": model.settings.end_time,
        "step": model.settings.step,
        "joint_stiffness": k,
        "joint_damping": report.joint_damping,
        "rotational_stiffness": report.rotational_stiffness,
        "max_joint_stretch": report.max_joint_stretch,
        "joint_stretch": report.joint_stretch,
        "tolerance_scale": args.tolerance_scale,
        "quantities": quantities,
        "wall_time_s": { "external_loop": report.seconds_external, "monolithic": report.seconds_monolithic },
        "fmu": fmu_files.first().map(|p| p.display().to_string()),
        "fmus": fmu_files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "agree": report.agree,
    });
    let path = out.join("check.json");
    thermoflex::output::write_atomic(&path, serde_json::to_string_pretty(&json).unwrap_or_default())
        .map_err(|e| e.to_string())?;
    println!("  {} -> {}", if report.agree { "AGREE" } else { "DISAGREE" }, path.display());
    Ok(report.agree)
}
