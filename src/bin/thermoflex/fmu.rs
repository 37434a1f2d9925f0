//! `thermoflex fmu [SCENE] -o X.fmu`: reduce the scene (or load `--body FILE`) and package
//! it as an FMI 2.0 FMU, or with `--fmi-version 3` an FMI 3.0 FMU (Model Exchange and
//! Co-Simulation in either); `--write-model-description F`
//! also writes the generated `modelDescription.xml` to F (how `modelDescription/` in the
//! repository is regenerated).

use crate::common;
use std::path::PathBuf;
use thermoflex::fmi;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// The FMU to write.
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Use this reduced body file (from `thermoflex reduce`) instead of reducing the scene.
    #[arg(long)]
    body: Option<PathBuf>,
    /// The cdylib to package (default: libthermoflex.so next to this executable or in its deps/ folder).
    #[arg(long)]
    library: Option<PathBuf>,
    /// Also write the model description to this file.
    #[arg(long)]
    write_model_description: Option<PathBuf>,
    /// FMI version of the FMU: 2 (FMI 2.0) or 3 (FMI 3.0).
    #[arg(long, default_value = "2", value_parser = parse_version)]
    fmi_version: fmi::FmiVersion,
    /// Set a scene key, e.g. `--set body.material.conductivity=30` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<thermoflex::scene::Override>,
}

fn parse_version(s: &str) -> Result<fmi::FmiVersion, String> {
    match s {
        "2" | "2.0" => Ok(fmi::FmiVersion::V2),
        "3" | "3.0" => Ok(fmi::FmiVersion::V3),
        other => Err(format!("FMI version {other:?}: give 2 or 3")),
    }
}

pub fn run(args: Args) -> Result<(), String> {
    // The library first: a missing one is reported before a reduction of minutes.
    let library = match args.library.clone().or_else(fmi::package::find_library) {
        Some(l) => l,
        None => return Err(fmi::package::library_not_found("pass it with --library FILE")),
    };
    let (scene, base, body) = common::scene_and_body(args.scene.as_deref(), args.body.as_deref(), &args.set)?;
    let body = match body {
        Some(rb) => rb,
        None => common::reduce_with_bar(&scene, &base)?.0,
    };
    let xml =
        fmi::package_body(&body, &library, &scene.name, &args.out, args.fmi_version).map_err(|e| e.to_string())?;
    if let Some(p) = &args.write_model_description {
        std::fs::write(p, &xml).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
        println!("wrote {}", p.display());
    }
    println!(
        "thermoflex fmu: {} → {} (FMI {}, {} structural coordinates, {} thermal coordinates, library {})",
        scene.name,
        args.out.display(),
        args.fmi_version.number(),
        body.n_f,
        body.n_t,
        library.display()
    );
    Ok(())
}
