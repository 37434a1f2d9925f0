//! The study's FMU path: the scene's rod FMU in the external crank-slider loop, integrated
//! by fmpy's CVode at several relative tolerances (examples/study_fmu_cvode.py, which
//! reuses the loop of examples/external_loop.py). The study packages the FMU of the scene's
//! own basis, writes the monolithic model's consistent initial state for the loop
//! ([`monolithic::loop_start`]), runs the script once per tolerance and reads its samples
//! back, so that its rows get the same sample times and the same error function as the
//! monolithic rows.
//!
//! Error floor: the loop's spring-damper joints of stiffness k stretch by F/k under the
//! joint force F, so the slider position and the mid-span deflection cannot agree with the
//! rigid joints of the monolithic reference closer than about (max|F_pin| + max|F_slider|)/k,
//! however tight the tolerance; each row reports that stretch.

use super::{Basis, RunPath, RunResult, RunSettings, n_states, reduce_basis};
use crate::model::monolithic;
use crate::scene::Scene;
use nalgebra::DVector;
use std::path::{Path, PathBuf};
use std::process::Command;

/// How to run the FMU path.
#[derive(Clone, Debug)]
pub struct FmuOptions {
    /// A Python interpreter with fmpy.
    pub python: PathBuf,
    /// examples/study_fmu_cvode.py.
    pub script: PathBuf,
    /// The scene file (the script reads the crank geometry and the patch signals from it).
    pub scene_file: PathBuf,
    /// The cdylib packaged into the FMU (`libthermoflex.so`).
    pub library: PathBuf,
    /// CVode relative tolerances, one row each.
    pub tolerances: Vec<f64>,
    /// Stiffness k of the loop's spring-damper joints, N/m.
    pub joint_stiffness: f64,
    /// Folder for the FMU, the initial state and the script's outputs.
    pub work_dir: PathBuf,
}

/// Whether the study runs the FMU path, and if not, why not (the report says it).
#[derive(Clone, Debug)]
pub enum FmuPath {
    Run(FmuOptions),
    Skip(String),
}

/// The Python to use: `given` (`--python`), else `$THERMOFLEX_PYTHON`, else `fallback` (the
/// caller's default, e.g. a checkout's test venv); it must import fmpy's CVode.
pub fn find_python(given: Option<&Path>, fallback: Option<&Path>) -> Result<PathBuf, String> {
    let (python, from) = match (given, std::env::var_os("THERMOFLEX_PYTHON"), fallback) {
        (Some(p), _, _) => (p.to_path_buf(), "--python"),
        (None, Some(p), _) => (PathBuf::from(p), "THERMOFLEX_PYTHON"),
        (None, None, Some(venv)) => {
            if !venv.is_file() {
                return Err(format!(
                    "no Python with fmpy: give --python PATH or THERMOFLEX_PYTHON, or create {} (bash tests/run_python.sh does)",
                    venv.display()
                ));
            }
            (venv.to_path_buf(), "the default venv")
        }
        (None, None, None) => return Err("no Python with fmpy: give --python PATH or THERMOFLEX_PYTHON".into()),
    };
    let out = Command::new(&python)
        .args(["-c", "import fmpy.sundials"])
        .output()
        .map_err(|e| format!("{} ({from}) cannot be run: {e}", python.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{} ({from}) cannot import fmpy.sundials (pip install 'fmpy>=0.3,<0.4'): {}",
            python.display(),
            last_line(&String::from_utf8_lossy(&out.stderr))
        ));
    }
    Ok(python)
}

/// Where the FMU path's programs are: the Python (`--python`, or the fallback tried after
/// `$THERMOFLEX_PYTHON`) and the loop script (examples/study_fmu_cvode.py of a checkout).
#[derive(Clone, Debug)]
pub struct Programs<'a> {
    pub python: Option<&'a Path>,
    pub python_fallback: Option<&'a Path>,
    pub script: &'a Path,
}

/// The FMU path as the CLI sets it up: `Run` when a Python with fmpy, the script and the
/// cdylib are found, else `Skip` with the reason.
pub fn configure(
    scene_file: Option<&Path>,
    programs: &Programs,
    work_dir: &Path,
    tolerances: Vec<f64>,
    joint_stiffness: f64,
) -> FmuPath {
    let Some(scene_file) = scene_file else {
        return FmuPath::Skip("the built-in scene has no file for the script to read: name the scene file".into());
    };
    let python = match find_python(programs.python, programs.python_fallback) {
        Ok(p) => p,
        Err(why) => return FmuPath::Skip(why),
    };
    let script = programs.script.to_path_buf();
    if !script.is_file() {
        return FmuPath::Skip(format!("{} not found (the FMU path runs from a source checkout)", script.display()));
    }
    let Some(library) = crate::fmi::package::find_library() else {
        return FmuPath::Skip(crate::fmi::package::library_not_found("run with --no-fmu"));
    };
    FmuPath::Run(FmuOptions {
        python,
        script,
        scene_file: scene_file.to_path_buf(),
        library,
        tolerances,
        joint_stiffness,
        work_dir: work_dir.to_path_buf(),
    })
}

/// The scene's own basis (the one `thermoflex fmu SCENE` packages).
pub fn scene_basis(scene: &Scene) -> Basis {
    let r = &scene.reduction;
    // Unset: heat-flux patches are loads — "off" in a basis — unless a prescribed temperature
    // needs the modes (a scene with both keeps its flux patches as loads, which a basis's one
    // switch cannot say; it is then "on").
    let patches = &scene.body.patches;
    let prescribed = patches.iter().any(|p| matches!(p.load, crate::scene::PatchLoad::Temperature { .. }));
    Basis {
        structural_modes: r.structural_modes,
        thermal_modes: r.thermal_modes,
        thermal_constraint_modes: r.thermal_constraint_modes.unwrap_or(prescribed),
        thermally_induced_modes: r.thermally_induced_modes,
    }
}

/// The packaged FMU and the loop's initial state, shared by the tolerance runs.
pub(crate) struct Prepared {
    basis: Basis,
    fmu: PathBuf,
    start: PathBuf,
    n_states: usize,
    reduction_seconds: f64,
}

/// Reduce the scene's basis, package its FMU and write the loop's initial state.
pub(crate) fn prepare(scene: &Scene, base_dir: &Path, o: &FmuOptions) -> Result<Prepared, String> {
    let basis = scene_basis(scene);
    let (rb, reduction_seconds) = reduce_basis(scene, base_dir, &basis).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&o.work_dir).map_err(|e| format!("{}: {e}", o.work_dir.display()))?;
    let fmu = o.work_dir.join(format!("{}.fmu", scene.name));
    // FMI 2.0: the script drives it through fmpy's FMU2Model.
    crate::fmi::package_body(&rb, &o.library, &scene.name, &fmu, crate::fmi::FmiVersion::V2)
        .map_err(|e| format!("packaging the FMU: {e}"))?;
    let model = monolithic::build(scene, &rb).map_err(|e| e.to_string())?;
    let ls = monolithic::loop_start(scene, &rb, &model).map_err(|e| e.to_string())?;
    let start = o.work_dir.join("start.json");
    std::fs::write(&start, ls.to_json()).map_err(|e| format!("{}: {e}", start.display()))?;
    Ok(Prepared { basis, fmu, start, n_states: n_states(&rb), reduction_seconds })
}

/// Run the loop at one tolerance; a failure (script error, unreadable output) becomes a
/// failed row with the reason.
pub(crate) fn run_one(p: &Prepared, o: &FmuOptions, rtol: f64, end_time: f64, interval: f64) -> RunResult {
    let settings = RunSettings { basis: p.basis, step: f64::NAN, path: RunPath::FmuCvode { rtol } };
    let mut r = RunResult {
        settings,
        n_states: p.n_states,
        cpu_seconds: f64::NAN,
        reduction_seconds: p.reduction_seconds,
        columns: Vec::new(),
        samples: Vec::new(),
        temperatures: Vec::new(),
        final_p_t: Vec::new(),
        static_deformation: DVector::zeros(0),
        failure: None,
        joint_stretch: None,
    };
    match run_script(p, o, rtol, end_time, interval) {
        Ok((columns, samples, cpu, stretch)) => {
            r.columns = columns;
            r.samples = samples;
            r.cpu_seconds = cpu;
            r.joint_stretch = Some(stretch);
        }
        Err(why) => r.failure = Some(why),
    }
    r
}

/// What the script gave: its columns, its rows, its CPU time and the joints' stretch.
type ScriptRun = (Vec<String>, Vec<Vec<f64>>, f64, f64);

fn run_script(p: &Prepared, o: &FmuOptions, rtol: f64, end_time: f64, interval: f64) -> Result<ScriptRun, String> {
    let tag = format!("rtol{rtol:.0e}");
    let csv = o.work_dir.join(format!("cvode_{tag}.csv"));
    let summary = o.work_dir.join(format!("cvode_{tag}.json"));
    let unzip = o.work_dir.join(format!("unzipped_{tag}"));
    let out = Command::new(&o.python)
        .arg(&o.script)
        .arg(&p.fmu)
        .arg(&o.scene_file)
        .args(["--rtol", &rtol.to_string(), "--end-time", &end_time.to_string(), "--interval", &interval.to_string()])
        .args(["--joint-stiffness", &o.joint_stiffness.to_string()])
        .arg("--out")
        .arg(&csv)
        .arg("--summary")
        .arg(&summary)
        .arg("--start")
        .arg(&p.start)
        .arg("--unzip-dir")
        .arg(&unzip)
        .output()
        .map_err(|e| format!("{} cannot be run: {e}", o.python.display()))?;
    let _ = std::fs::remove_dir_all(&unzip);
    if !out.status.success() {
        return Err(format!("{} failed: {}", o.script.display(), last_line(&String::from_utf8_lossy(&out.stderr))));
    }
    let text = std::fs::read_to_string(&csv).map_err(|e| format!("{}: {e}", csv.display()))?;
    // The script's columns are named like the monolithic run's probes (the shorthand's
    // quantities); errors are compared by name.
    let columns: Vec<String> = text.lines().next().unwrap_or("").split(',').map(|c| c.trim().to_string()).collect();
    if columns.first().map(String::as_str) != Some("time") {
        return Err(format!("{}: the first column must be `time`", csv.display()));
    }
    let mut samples = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{} line {}: {e}", csv.display(), i + 1))?;
        if v.len() != columns.len() {
            return Err(format!("{} line {}: expected {} columns", csv.display(), i + 1, columns.len()));
        }
        samples.push(v);
    }
    // The rows must be the monolithic runs' sample times k·interval, or no error compares.
    let expected = (end_time / interval).round() as usize + 1;
    if samples.len() != expected
        || samples.iter().enumerate().any(|(k, r)| (r[0] - k as f64 * interval).abs() > 1e-9 * end_time)
    {
        return Err(format!("{}: {} rows, expected {expected} at t = k·{interval} s", csv.display(), samples.len()));
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).map_err(|e| format!("{}: {e}", summary.display()))?)
            .map_err(|e| format!("{}: {e}", summary.display()))?;
    let num = |k: &str| json[k].as_f64().ok_or_else(|| format!("{}: no number `{k}`", summary.display()));
    Ok((columns, samples, num("cpu_seconds")?, num("joint_stretch")?))
}

fn last_line(s: &str) -> String {
    s.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("(no message)").trim().to_string()
}
