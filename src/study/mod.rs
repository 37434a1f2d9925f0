//! What accuracy costs in time: the work-precision study of a scene.
//!
//! A study sweeps the reduction basis (structural modes, thermal modes, thermal constraint
//! modes, thermally induced modes) and the monolithic time step, runs each setting, and
//! measures its CPU time and its error on the named quantities against a *reference run*
//! (richest basis, finest step) and, for the temperature field and the static thermal
//! deformation, against the *full-order FE model* ([`full_order`]). [`report`] writes the
//! CSV, the Markdown table and the log-log plot; [`effects`] prices each effect; [`fmu`]
//! adds the FMU path (the scene's rod FMU in an external loop under fmpy's CVode).
//!
//! Each basis is reduced once and serves every step run on it; bases are worked off in
//! parallel (one thread per core, `std::thread::scope`). CPU time is the thread CPU time of
//! the online run (building the mechanism and integrating), so runs in parallel do not
//! charge each other; the offline reduction time is reported apart.

pub mod effects;
pub mod fmu;
pub mod full_order;
pub mod report;

use crate::model::monolithic::RunError;
use crate::model::{Sampler, build_system, general_form};
use crate::reduction::{self, ReducedBody};
use crate::scene::{PatchLoad, Scene};
use nalgebra::DVector;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

pub use fmu::{FmuOptions, FmuPath};
pub use full_order::FullOrder;

/// Why a study could not be run.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("reduction for {settings}: {message}")]
    Reduction { settings: String, message: String },
    #[error("run {settings}: {source}")]
    Run { settings: String, source: RunError },
    #[error("full-order reference: {0}")]
    FullOrder(String),
    #[error("study setup: {0}")]
    Setup(String),
    #[error("output: {0}")]
    Output(String),
}

/// The reduction settings of one basis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Basis {
    pub structural_modes: usize,
    pub thermal_modes: usize,
    pub thermal_constraint_modes: bool,
    pub thermally_induced_modes: bool,
}

impl std::fmt::Display for Basis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "n_f_modes={} n_T_modes={} tcm={} tim={}",
            self.structural_modes,
            self.thermal_modes,
            if self.thermal_constraint_modes { "on" } else { "off" },
            if self.thermally_induced_modes { "on" } else { "off" }
        )
    }
}

/// How a run integrates the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunPath {
    /// The monolithic generalized-α solver at the run's step.
    Monolithic,
    /// The rod FMU in the external crank-slider loop under fmpy's CVode (BDF) at `rtol`.
    FmuCvode { rtol: f64 },
}

impl RunPath {
    /// The CSV's `path` column.
    pub fn name(&self) -> &'static str {
        match self {
            RunPath::Monolithic => "monolithic",
            RunPath::FmuCvode { .. } => "fmu-cvode",
        }
    }
}

/// One run: a basis, a step and a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSettings {
    pub basis: Basis,
    /// Monolithic time step h, s (NaN on the FMU path: CVode chooses its steps).
    pub step: f64,
    pub path: RunPath,
}

/// The history columns of the scene's temperature summaries (its general form's probes),
/// compared with the full-order FE transient.
const T_SUMMARY: [&str; 2] = ["rod_T_max", "rod_T_mean"];

/// What one run produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub settings: RunSettings,
    /// Continuous states of the rod (FMU count): 2(6 + n_f) + thermal states.
    pub n_states: usize,
    /// Thread CPU time of the online run, s.
    pub cpu_seconds: f64,
    /// Thread CPU time of the reduction of its basis, s.
    pub reduction_seconds: f64,
    /// The history columns of the samples: `time`, then every probe column.
    pub columns: Vec<String>,
    /// Samples (one value per column) at t = kΔ, k = 0..=n.
    pub samples: Vec<Vec<f64>>,
    /// Nodal temperature rises at the sample times (empty without heat conduction).
    pub temperatures: Vec<DVector<f64>>,
    /// p_T at the last sample (for the static thermal deformation).
    pub final_p_t: Vec<f64>,
    /// Reduced static thermal deformation for `final_p_t`, interfaces fixed (3N; empty
    /// without heat conduction).
    pub static_deformation: DVector<f64>,
    /// Why the run failed (the solver diverged, say): such a run has no samples and
    /// infinite errors, and stays in the table as a finding.
    pub failure: Option<String>,
    /// FMU path: the joints' stretch (max|F_pin| + max|F_slider|)/k, m — the floor under
    /// its slider and deflection errors.
    pub joint_stretch: Option<f64>,
}

/// A run's errors.
#[derive(Clone, Debug, PartialEq)]
pub struct RunErrors {
    /// Max-norm error over the run of each compared probe column ([`Study::quantities`]),
    /// relative to the column's range in the reference run.
    pub quantities: Vec<f64>,
    /// Max over samples and nodes of |ϑ − ϑ_FE|, relative to max |ϑ_FE| (NaN: no heat).
    pub temperature_field_vs_fe: f64,
    /// Max nodal |u − u_FE| of the static thermal deformation at the end of the run,
    /// relative to max nodal |u_FE| (NaN: no heat).
    pub thermal_deformation_vs_fe: f64,
    /// Max-norm error over the run of T_max and of T_mean against the full-order FE
    /// transient, relative to the FE quantity's range (NaN: no heat). Unlike the field error
    /// these need only the sampled quantities, so the FMU rows have them too.
    pub t_summary_vs_fe: [f64; 2],
}

/// What a study is asked to do.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    /// The bases to sweep; the first is the reference basis.
    pub bases: Vec<Basis>,
    /// Steps to run on the reference basis (the smallest is the reference step).
    pub steps: Vec<f64>,
    /// Steps to run on every other basis.
    pub basis_steps: Vec<f64>,
    /// End time of every run, s.
    pub end_time: f64,
    /// Sample interval Δ, s (a multiple of every step).
    pub interval: f64,
    /// Worker threads.
    pub threads: usize,
    /// The FMU path: run (its tolerances) or skipped (why).
    pub fmu: FmuPath,
    /// CVode tolerances the FMU path runs at when it is enabled.
    pub fmu_tolerances: Vec<f64>,
    /// The probe columns whose errors are reported, by name; empty: every probe column.
    pub quantities: Vec<String>,
}

/// Everything a study measured.
#[derive(Clone, Debug)]
pub struct Study {
    pub scene: String,
    pub options: StudyOptions,
    /// The compared probe columns, in report order.
    pub quantities: Vec<String>,
    /// Every run, reference first.
    pub runs: Vec<RunResult>,
    pub errors: Vec<RunErrors>,
    /// CPU time of the full-order transient reference, s.
    pub full_order_seconds: f64,
    /// Why the FMU path was not run (None when it was; failed tolerances are failed rows).
    pub fmu_skipped: Option<String>,
}

/// Whether the scene needs thermal constraint modes (a prescribed-temperature patch does).
pub fn needs_constraint_modes(scene: &Scene) -> bool {
    scene.body.patches.iter().any(|p| matches!(p.load, PatchLoad::Temperature { .. }))
}

/// The sweep: full (structural 0..32, thermal 0..16, tcm and tim off, five steps on the
/// reference basis, four on the others; FMU rtol 1e-3..1e-6) or quick (a handful of runs on
/// a small scene for the test suite; rtol 1e-3 and 1e-5). The steps and the sample interval
/// follow the scene's step h₀: 4h₀, 2h₀, h₀ (quick) or 8h₀ … h₀/2 (full). The FMU path is
/// off ([`FmuPath::Skip`]) until the caller sets [`StudyOptions::fmu`].
pub fn sweep(scene: &Scene, quick: bool) -> StudyOptions {
    let h0 = scene.solver.step;
    let tcm_off_allowed = !needs_constraint_modes(scene);
    let (sm, tm, steps, top_f, top_t): (&[usize], &[usize], Vec<f64>, usize, usize) = if quick {
        (&[0, 2, 4], &[0, 2, 4], vec![4.0 * h0, 2.0 * h0, h0], 8, 8)
    } else {
        (&[0, 2, 4, 8, 16, 32], &[0, 2, 4, 8, 16], vec![8.0 * h0, 4.0 * h0, 2.0 * h0, h0, 0.5 * h0], 32, 16)
    };
    let reference = Basis {
        structural_modes: top_f,
        thermal_modes: top_t,
        thermal_constraint_modes: true,
        thermally_induced_modes: true,
    };
    let mut bases = vec![reference, fmu::scene_basis(scene)];
    let mut push = |b: Basis| {
        if !bases.contains(&b) {
            bases.push(b);
        }
    };
    for &n in sm {
        push(Basis { structural_modes: n, ..reference });
    }
    for &n in tm {
        push(Basis { thermal_modes: n, ..reference });
    }
    push(Basis { thermally_induced_modes: false, ..reference });
    if tcm_off_allowed {
        push(Basis { thermal_constraint_modes: false, ..reference });
    }
    // Cheap combinations for the Pareto front: small bases on both sides.
    for &(f, t) in if quick { &[(2usize, 2usize)][..] } else { &[(2, 2), (4, 2), (4, 4), (8, 4), (8, 8), (16, 8)][..] }
    {
        push(Basis { structural_modes: f, thermal_modes: t, ..reference });
        push(Basis { structural_modes: f, thermal_modes: t, thermally_induced_modes: false, ..reference });
    }
    let coarse = steps[0];
    // Every basis also runs at the reference step, so that its errors there are the
    // basis's alone (at a coarser step the step's error hides the basis's).
    let finest = steps.iter().copied().fold(f64::INFINITY, f64::min);
    let basis_steps = if quick { vec![coarse, h0] } else { vec![8.0 * h0, 2.0 * h0, h0, finest] };
    StudyOptions {
        bases,
        steps,
        basis_steps,
        end_time: scene.solver.end_time,
        interval: coarse,
        threads: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).min(2),
        fmu: FmuPath::Skip("not requested".into()),
        fmu_tolerances: if quick { vec![1e-3, 1e-5] } else { vec![1e-3, 1e-4, 1e-5, 1e-6] },
        quantities: Vec::new(),
    }
}

/// CPU time consumed by the calling thread, s.
pub fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// The scene with a basis's reduction settings.
pub fn scene_with(scene: &Scene, basis: &Basis) -> Scene {
    let mut s = scene.clone();
    s.reduction.structural_modes = basis.structural_modes;
    s.reduction.thermal_modes = basis.thermal_modes;
    s.reduction.thermal_constraint_modes = Some(basis.thermal_constraint_modes);
    s.reduction.thermally_induced_modes = basis.thermally_induced_modes;
    s
}

/// Reduce `scene` with `basis`; returns the body and the thread CPU time it took.
pub fn reduce_basis(scene: &Scene, base_dir: &Path, basis: &Basis) -> Result<(ReducedBody, f64), StudyError> {
    let t0 = thread_cpu_seconds();
    let (rb, _) = reduction::reduce(&scene_with(scene, basis).body_input(), base_dir, &mut |_| {})
        .map_err(|e| StudyError::Reduction { settings: basis.to_string(), message: e.to_string() })?;
    Ok((rb, thread_cpu_seconds() - t0))
}

/// Number of continuous states of the rod (as in its FMU): R, θ, p_f and their rates, and
/// the thermal states (p_T less the prescribed inputs).
pub fn n_states(rb: &ReducedBody) -> usize {
    2 * (6 + rb.n_f) + rb.n_t.saturating_sub(rb.n_t_inputs)
}

/// Run the monolithic solver on a reduced body with step `step` to `end_time`, sampling
/// every `interval` (a multiple of `step`).
pub fn run_monolithic(
    scene: &Scene,
    rb: &ReducedBody,
    settings: RunSettings,
    end_time: f64,
    interval: f64,
) -> Result<RunResult, StudyError> {
    let per_sample = (interval / settings.step).round().max(1.0) as usize;
    if ((per_sample as f64) * settings.step - interval).abs() > 1e-9 * interval {
        return Err(StudyError::Setup(format!(
            "step {} does not divide the sample interval {interval}",
            settings.step
        )));
    }
    let n_samples = (end_time / interval).round() as usize;
    let label = || format!("{} h={}", settings.basis, settings.step);
    let setup = |m: String| StudyError::Run { settings: label(), source: RunError::Mismatch(m) };
    let t0 = thread_cpu_seconds();
    // The scene's general form at the run's step, sampled every `per_sample` steps.
    let mut s = scene.clone();
    s.solver.step = settings.step;
    s.solver.end_time = end_time;
    let general = general_form(&s, rb)
        .map_err(|e| StudyError::Run { settings: label(), source: RunError::Mechanism(e) })?
        .ok_or_else(|| StudyError::Run { settings: label(), source: RunError::NoMechanism(s.name.clone()) })?;
    let mut rod = rb.clone();
    rod.name = "rod".into();
    let model = build_system(&general, std::slice::from_ref(&rod)).map_err(|e| setup(e.to_string()))?;
    let rod_index = model.body_index("rod").ok_or_else(|| setup("the general form has no rod".into()))?;
    let mut solver = model.solver().map_err(|e| StudyError::Run { settings: label(), source: RunError::Solver(e) })?;
    let mut sampler = Sampler::new(model.probes.len());
    let mut row = Vec::new();
    let thermal = rb.n_t > 0;
    let field = |p_t: &[f64]| &rb.field.temperature * DVector::from_column_slice(p_t);
    let mut samples = Vec::with_capacity(n_samples + 1);
    let mut temperatures = Vec::new();
    model.sample(&mut sampler, &solver, &mut row);
    samples.push(row.clone());
    if thermal {
        temperatures.push(field(solver.config(rod_index).p_t));
    }
    for _ in 0..n_samples {
        for _ in 0..per_sample {
            solver.step().map_err(|e| StudyError::Run { settings: label(), source: RunError::Solver(e) })?;
        }
        model.sample(&mut sampler, &solver, &mut row);
        samples.push(row.clone());
        if thermal {
            temperatures.push(field(solver.config(rod_index).p_t));
        }
    }
    let cpu_seconds = thread_cpu_seconds() - t0;
    let final_p_t = solver.config(rod_index).p_t.to_vec();
    let static_deformation =
        if thermal { full_order::reduced_static_deformation(rb, &final_p_t) } else { DVector::zeros(0) };
    Ok(RunResult {
        settings,
        n_states: n_states(rb),
        cpu_seconds,
        reduction_seconds: 0.0,
        columns: model.columns(),
        samples,
        temperatures,
        final_p_t,
        static_deformation,
        failure: None,
        joint_stretch: None,
    })
}

/// The probe columns a study compares by default: every column but `time`.
pub fn default_quantities(columns: &[String]) -> Vec<String> {
    columns.iter().filter(|c| *c != "time").cloned().collect()
}

/// Errors of `run` against `reference` (same sample times) on the probe columns
/// `quantities` (by name), and against the full-order model.
pub fn errors(run: &RunResult, reference: &RunResult, full: Option<&FullOrder>, quantities: &[String]) -> RunErrors {
    // A run that failed (or has other sample times) is not comparable.
    if run.failure.is_some() || run.samples.len() != reference.samples.len() {
        return RunErrors {
            quantities: vec![f64::INFINITY; quantities.len()],
            temperature_field_vs_fe: f64::INFINITY,
            thermal_deformation_vs_fe: f64::INFINITY,
            t_summary_vs_fe: [f64::INFINITY; 2],
        };
    }
    let col = |r: &RunResult, name: &str| r.columns.iter().position(|c| c == name);
    let quantities = quantities
        .iter()
        .map(|name| {
            let (Some(i), Some(j)) = (col(run, name), col(reference, name)) else { return f64::NAN };
            let (lo, hi) = reference
                .samples
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| (l.min(r[j]), h.max(r[j])));
            let err = run.samples.iter().zip(&reference.samples).map(|(a, b)| (a[i] - b[j]).abs()).fold(0.0, f64::max);
            let range = hi - lo;
            if range > 0.0 {
                err / range
            } else if err == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let (mut t_err, mut u_err) = (f64::NAN, f64::NAN);
    let mut t_summary_vs_fe = [f64::NAN; 2];
    if let Some(fo) = full {
        if fo.summaries.len() == run.samples.len() {
            for (j, name) in T_SUMMARY.iter().enumerate() {
                let Some(c) = col(run, name) else { continue };
                let (lo, hi) = fo
                    .summaries
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| (l.min(s[j]), h.max(s[j])));
                let e = run.samples.iter().zip(&fo.summaries).map(|(a, b)| (a[c] - b[j]).abs()).fold(0.0, f64::max);
                t_summary_vs_fe[j] = if hi > lo { e / (hi - lo) } else { e };
            }
        }
        if !run.temperatures.is_empty() && run.temperatures.len() == fo.temperatures.len() {
            let scale = fo.temperatures.iter().map(|t| t.amax()).fold(0.0, f64::max);
            let e = run.temperatures.iter().zip(&fo.temperatures).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
            t_err = if scale > 0.0 { e / scale } else { e };
            if let Some(last) = fo.temperatures.last() {
                let u_fe = fo.static_deformation(last);
                u_err = nodal_max(&(&run.static_deformation - &u_fe)) / nodal_max(&u_fe).max(f64::MIN_POSITIVE);
            }
        }
    }
    RunErrors { quantities, temperature_field_vs_fe: t_err, thermal_deformation_vs_fe: u_err, t_summary_vs_fe }
}

/// max over nodes of the Euclidean norm of a 3N nodal vector.
fn nodal_max(u: &DVector<f64>) -> f64 {
    u.as_slice().chunks(3).map(|c| c.iter().map(|x| x * x).sum::<f64>().sqrt()).fold(0.0, f64::max)
}

/// Run the study: reduce every basis, run its steps, the full-order reference, errors.
/// `progress(done, total, what)` is called after each run (from worker threads).
pub fn run(
    scene: &Scene,
    base_dir: &Path,
    options: &StudyOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Study, StudyError> {
    if options.bases.is_empty() || options.steps.is_empty() {
        return Err(StudyError::Setup("the sweep has no bases or no steps".into()));
    }
    let h_ref = options.steps.iter().copied().fold(f64::INFINITY, f64::min);
    // Jobs: (basis index, steps). The reference basis carries all steps.
    let jobs: Vec<(usize, Vec<f64>)> = options
        .bases
        .iter()
        .enumerate()
        .map(|(i, _)| (i, if i == 0 { sorted_fine_first(&options.steps) } else { options.basis_steps.clone() }))
        .collect();
    // The FMU path: package once here (a reduction and a zip), then one job per tolerance.
    let (prepared, mut fmu_skipped) = match &options.fmu {
        FmuPath::Skip(why) => (None, Some(why.clone())),
        FmuPath::Run(o) => match fmu::prepare(scene, base_dir, o) {
            Ok(p) => (Some((p, o)), None),
            Err(why) => (None, Some(format!("could not prepare the FMU: {why}"))),
        },
    };
    let fmu_jobs: &[f64] = if prepared.is_some() { &options.fmu_tolerances } else { &[] };
    if prepared.is_some() && fmu_jobs.is_empty() {
        fmu_skipped = Some("no CVode tolerances given".into());
    }
    let total: usize = jobs.iter().map(|(_, s)| s.len()).sum::<usize>() + 1 + fmu_jobs.len();
    let done = AtomicUsize::new(0);
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, RunResult)>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<StudyError>> = Mutex::new(None);
    let full_slot: Mutex<Option<(Result<FullOrder, StudyError>, f64)>> = Mutex::new(None);
    let n_samples = (options.end_time / options.interval).round() as usize;
    std::thread::scope(|sc| {
        for _ in 0..options.threads.max(1) {
            sc.spawn(|| {
                loop {
                    if failure.lock().map(|f| f.is_some()).unwrap_or(true) {
                        return;
                    }
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    // Job index `jobs.len()` is the full-order reference.
                    if k == jobs.len() {
                        let t0 = thread_cpu_seconds();
                        let r = reduce_basis(scene, base_dir, &options.bases[0]).and_then(|(rb, _)| {
                            if rb.n_t == 0 {
                                Err(StudyError::FullOrder("the scene has no heat conduction".into()))
                            } else {
                                let sub = (options.interval / h_ref).round().max(1.0) as usize;
                                FullOrder::new(scene, base_dir, &rb, options.interval, n_samples, sub)
                            }
                        });
                        let dt = thread_cpu_seconds() - t0;
                        if let Ok(mut slot) = full_slot.lock() {
                            *slot = Some((r, dt));
                        }
                        let d = done.fetch_add(1, Ordering::SeqCst) + 1;
                        progress(d, total, "full-order FE reference");
                        continue;
                    }
                    if k > jobs.len() {
                        let Some((p, o)) = &prepared else { return };
                        let Some(&rtol) = fmu_jobs.get(k - jobs.len() - 1) else { return };
                        let r = fmu::run_one(p, o, rtol, options.end_time, options.interval);
                        let d = done.fetch_add(1, Ordering::SeqCst) + 1;
                        progress(d, total, &format!("FMU under CVode, rtol {rtol:.0e}"));
                        if let Ok(mut v) = results.lock() {
                            v.push((options.bases.len(), r));
                        }
                        continue;
                    }
                    let (bi, steps) = &jobs[k];
                    let basis = options.bases[*bi];
                    let outcome = reduce_basis(scene, base_dir, &basis).and_then(|(rb, red_s)| {
                        let mut out = Vec::new();
                        for &h in steps {
                            let settings = RunSettings { basis, step: h, path: RunPath::Monolithic };
                            let mut r = match run_monolithic(scene, &rb, settings, options.end_time, options.interval) {
                                Ok(r) => r,
                                Err(StudyError::Run { source, .. }) => failed_run(settings, &rb, source.to_string()),
                                Err(e) => return Err(e),
                            };
                            r.reduction_seconds = red_s;
                            let d = done.fetch_add(1, Ordering::SeqCst) + 1;
                            progress(d, total, &format!("{basis} h={h:.2e}"));
                            out.push(r);
                        }
                        Ok(out)
                    });
                    match outcome {
                        Ok(rs) => {
                            if let Ok(mut v) = results.lock() {
                                v.extend(rs.into_iter().map(|r| (*bi, r)));
                            }
                        }
                        Err(e) => {
                            if let Ok(mut f) = failure.lock() {
                                f.get_or_insert(e);
                            }
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut runs = results.into_inner().map_err(|_| StudyError::Setup("a worker panicked".into()))?;
    // Order: by basis in sweep order, then finest step first; the reference is first; the
    // FMU rows last, loosest tolerance first.
    let key = |r: &RunResult| match r.settings.path {
        RunPath::Monolithic => r.settings.step,
        RunPath::FmuCvode { rtol } => -rtol,
    };
    runs.sort_by(|a, b| a.0.cmp(&b.0).then(key(&a.1).total_cmp(&key(&b.1))));
    let runs: Vec<RunResult> = runs.into_iter().map(|(_, r)| r).collect();
    let (full, full_order_seconds) = match full_slot.into_inner().ok().flatten() {
        Some((Ok(f), s)) => (Some(f), s),
        Some((Err(_), s)) => (None, s),
        None => (None, 0.0),
    };
    let reference = runs
        .iter()
        .find(|r| {
            r.settings.path == RunPath::Monolithic && r.settings.basis == options.bases[0] && r.settings.step == h_ref
        })
        .ok_or_else(|| StudyError::Setup("the reference run is missing".into()))?;
    if let Some(why) = &reference.failure {
        return Err(StudyError::Setup(format!("the reference run failed: {why}")));
    }
    let quantities =
        if options.quantities.is_empty() { default_quantities(&reference.columns) } else { options.quantities.clone() };
    if let Some(q) = quantities.iter().find(|q| !reference.columns.contains(q)) {
        return Err(StudyError::Setup(format!(
            "no probe column `{q}` (columns: {})",
            default_quantities(&reference.columns).join(", ")
        )));
    }
    let errors = runs.iter().map(|r| errors(r, reference, full.as_ref(), &quantities)).collect();
    Ok(Study {
        scene: scene.name.clone(),
        options: options.clone(),
        quantities,
        runs,
        errors,
        full_order_seconds,
        fmu_skipped,
    })
}

/// The row of a run that did not complete.
fn failed_run(settings: RunSettings, rb: &ReducedBody, why: String) -> RunResult {
    RunResult {
        settings,
        n_states: n_states(rb),
        cpu_seconds: f64::NAN,
        reduction_seconds: 0.0,
        columns: Vec::new(),
        samples: Vec::new(),
        temperatures: Vec::new(),
        final_p_t: Vec::new(),
        static_deformation: DVector::zeros(0),
        failure: Some(why),
        joint_stretch: None,
    }
}

fn sorted_fine_first(steps: &[f64]) -> Vec<f64> {
    let mut s = steps.to_vec();
    s.sort_by(f64::total_cmp);
    s
}
