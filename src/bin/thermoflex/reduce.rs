//! `thermoflex reduce`: build the reduced body, save it, write `report.json` and print a
//! summary.

use crate::common;
use serde_json::json;
use std::path::PathBuf;
use thermoflex::reduction;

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
}

pub fn run(args: Args) -> Result<(), String> {
    let (scene, base) = common::read_scene(args.scene.as_deref(), &args.set)?;
    let out = common::out_dir(args.out.as_deref(), &scene)?;
    let (body, report) = common::reduce_with_bar(&scene, &base)?;
    let body_path = out.join("body.tfbody");
    let t0 = std::time::Instant::now();
    reduction::file::save(&body, &body_path).map_err(|e| e.to_string())?;
    let save_s = t0.elapsed().as_secs_f64();
    let bytes = std::fs::metadata(&body_path).map(|m| m.len()).unwrap_or(0);

    let effects = thermoflex::scene::Effects::report(&scene);
    let n_states_t = body.n_t - body.n_t_inputs;
    // Coordinates each effect adds to the reduced model.
    let adds = |e: thermoflex::scene::Effect| -> String {
        use thermoflex::scene::Effect::*;
        match e {
            Elasticity => format!("{} structural coordinates p_f", body.n_f),
            HeatConduction => format!("{n_states_t} thermal states, {} thermal inputs", body.n_t_inputs),
            ThermalExpansion => format!("{} thermally induced deformation columns B_fT", body.n_t),
            _ => "no coordinates".to_string(),
        }
    };
    let effects_json: serde_json::Map<String, serde_json::Value> = effects
        .iter()
        .map(|s| {
            (
                s.effect.name().to_string(),
                json!({ "on": s.on, "why": s.reason, "adds": if s.on { adds(s.effect) } else { "nothing".into() } }),
            )
        })
        .collect();
    let n_free_patch = body.n_t - body.n_t_modes - body.n_t_inputs;
    let n_t_shifted = body.n_t_modes - body.time_constants_s.len();
    let time_scales = scene.thermal_time_scales();
    let json = json!({
        "scene": scene.name,
        "fe": {
            "nodes": report.nodes,
            "elements": report.elements,
            "structural_dofs": report.structural_dofs,
            "thermal_dofs": report.thermal_dofs,
        },
        "effects": effects_json,
        "coordinates": {
            "p_f": body.n_f,
            "p_f_modal": body.n_f_modes,
            "p_f_interface": body.n_f - body.n_f_modes,
            "p_T": body.n_t,
            "p_T_modal": body.n_t_modes,
            "p_T_shifted_constraint_modes": n_t_shifted,
            "p_T_free_patch": n_free_patch,
            "p_T_prescribed_inputs": body.n_t_inputs,
        },
        "structural": { "frequencies_hz": body.frequencies_hz },
        "thermal": {
            "time_constants_s": body.time_constants_s,
            "time_scales_s": time_scales.0,
            "time_scales_why": time_scales.1,
        },
        "mass_kg": body.invariants.mass,
        "timings_s": report.stage_seconds.iter().map(|(s, t)| (format!("{s:?}"), *t)).collect::<std::collections::BTreeMap<_, _>>(),
        "total_s": report.total_seconds,
        "save_s": save_s,
        "body_file": body_path.display().to_string(),
        "body_file_bytes": bytes,
    });
    let report_path = out.join("report.json");
    thermoflex::output::write_atomic(&report_path, serde_json::to_string_pretty(&json).unwrap_or_default())
        .map_err(|e| format!("cannot write {e}"))?;

    println!("thermoflex reduce: {}", scene.name);
    println!(
        "  FE model      {} nodes, {} elements, {} structural + {} thermal dofs",
        report.nodes, report.elements, report.structural_dofs, report.thermal_dofs
    );
    println!("  effects");
    for s in &effects {
        println!("    {s}");
    }
    println!(
        "  coordinates   p_f: {} ({} modal + {} interface), p_T: {} ({} modal, of which {} shifted constraint modes, + {} free patch + {} prescribed inputs)",
        body.n_f,
        body.n_f_modes,
        body.n_f - body.n_f_modes,
        body.n_t,
        body.n_t_modes,
        n_t_shifted,
        n_free_patch,
        body.n_t_inputs
    );
    println!("  mass          {:.6} kg", body.invariants.mass);
    if !body.frequencies_hz.is_empty() {
        println!(
            "  frequencies   {} Hz",
            body.frequencies_hz.iter().map(|f| format!("{f:.1}")).collect::<Vec<_>>().join(", ")
        );
    }
    if !body.time_constants_s.is_empty() {
        println!(
            "  time consts   {} s",
            body.time_constants_s.iter().map(|t| format!("{t:.4}")).collect::<Vec<_>>().join(", ")
        );
    }
    for (stage, t) in &report.stage_seconds {
        println!("  {:<38} {:>8.3} s", stage.label(), t);
    }
    println!("  total                                  {:>8.3} s", report.total_seconds);
    println!("  wrote {} ({} bytes) and {}", body_path.display(), bytes, report_path.display());
    Ok(())
}
