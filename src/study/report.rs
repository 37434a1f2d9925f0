//! The study's outputs: `study.csv` (one row per run), `study.md` (the table and the
//! cheapest run within each error budget), and `study.png` / `study.svg` (worst error of
//! each run against its CPU time, log-log, Pareto front marked).

use super::{RunErrors, RunPath, RunResult, Study, StudyError};
use crate::output::plot::{loglog_plot, pareto_front};
use std::fmt::Write as _;
use std::path::Path;

/// The CSV header, in column order (`quantities`: the compared probe columns).
pub fn csv_columns(quantities: &[String]) -> Vec<String> {
    let mut c: Vec<String> = [
        "path",
        "structural_modes",
        "thermal_modes",
        "thermal_constraint_modes",
        "thermally_induced_modes",
        "step",
        "rtol",
        "n_states",
        "cpu_seconds",
        "reduction_cpu_seconds",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    c.extend(quantities.iter().map(|q| format!("err_{q}")));
    c.push("err_temperature_field_vs_fe".into());
    c.push("err_thermal_deformation_vs_fe".into());
    c.push("err_T_max_vs_fe".into());
    c.push("err_T_mean_vs_fe".into());
    c.push("joint_stretch".into());
    c
}

fn csv_row(r: &RunResult, e: &RunErrors) -> String {
    let b = &r.settings.basis;
    // Empty cells where a column does not apply (the step of a CVode run, the tolerance of
    // a fixed-step run, the joint stretch of the monolithic solver's rigid joints).
    let (step, rtol) = match r.settings.path {
        RunPath::Monolithic => (format!("{:e}", r.settings.step), String::new()),
        RunPath::FmuCvode { rtol } => (String::new(), format!("{rtol:e}")),
    };
    let mut s = format!(
        "{},{},{},{},{},{step},{rtol},{},{:.6},{:.6}",
        r.settings.path.name(),
        b.structural_modes,
        b.thermal_modes,
        b.thermal_constraint_modes as u8,
        b.thermally_induced_modes as u8,
        r.n_states,
        r.cpu_seconds,
        r.reduction_seconds
    );
    for v in
        e.quantities.iter().chain([&e.temperature_field_vs_fe, &e.thermal_deformation_vs_fe]).chain(&e.t_summary_vs_fe)
    {
        let _ = write!(s, ",{v:.6e}");
    }
    s.push(',');
    if let Some(d) = r.joint_stretch {
        let _ = write!(s, "{d:.6e}");
    }
    s
}

/// Write `study.csv`, `study.md`, `study.png` and `study.svg` into `dir`.
pub fn write(study: &Study, dir: &Path, command: &str) -> Result<(), StudyError> {
    let io = |e: std::io::Error, p: &Path| StudyError::Output(format!("{}: {e}", p.display()));
    let mut csv = csv_columns(&study.quantities).join(",");
    csv.push('\n');
    for (r, e) in study.runs.iter().zip(&study.errors) {
        csv.push_str(&csv_row(r, e));
        csv.push('\n');
    }
    let p = dir.join("study.csv");
    std::fs::write(&p, csv).map_err(|e| io(e, &p))?;
    let p = dir.join("study.md");
    std::fs::write(&p, markdown(study, command)).map_err(|e| io(e, &p))?;
    for ext in ["png", "svg"] {
        let p = dir.join(format!("study.{ext}"));
        plot(study, &p).map_err(|e| StudyError::Output(format!("{}: {e}", p.display())))?;
    }
    Ok(())
}

/// The worst of a run's errors on the dynamic quantities (the figure of merit plotted).
pub fn worst_error(e: &RunErrors) -> f64 {
    e.quantities.iter().copied().fold(0.0, f64::max)
}

/// The plot: one point per run at (CPU time, worst of its probe errors), the
/// monolithic runs and the FMU runs as two series, and the Pareto front over all of them.
/// (Per-quantity errors are in the CSV and the table: plotted together, a front pooled over
/// quantities would mark the cheapest slider error, not the cheapest run.)
fn plot(study: &Study, path: &Path) -> Result<(), crate::output::OutputError> {
    let worst = |path: &str| -> Vec<(f64, f64)> {
        study
            .runs
            .iter()
            .zip(&study.errors)
            .skip(1)
            .filter(|(r, _)| r.settings.path.name() == path)
            .map(|(r, e)| (r.cpu_seconds, worst_error(e)))
            .collect()
    };
    let mut series: Vec<(String, Vec<(f64, f64)>)> = vec![("monolithic runs".into(), worst("monolithic"))];
    let fmu = worst("fmu-cvode");
    if !fmu.is_empty() {
        series.push(("FMU under CVode".into(), fmu));
    }
    let refs: Vec<(&str, &[(f64, f64)])> = series.iter().map(|(n, p)| (n.as_str(), p.as_slice())).collect();
    loglog_plot(
        path,
        &format!("{}: worst probe error against CPU time", study.scene),
        "CPU time of the run, s",
        "max-norm error / range (worst over the compared probes)",
        &refs,
        true,
    )
}

fn fmt_e(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else if v.is_infinite() {
        "failed".into()
    } else {
        format!("{v:.1e}")
    }
}

fn settings_label(r: &RunResult) -> String {
    let b = &r.settings.basis;
    let integration = match r.settings.path {
        RunPath::Monolithic => format!("{:.1e}", r.settings.step),
        RunPath::FmuCvode { rtol } => format!("FMU+CVode rtol {rtol:.0e}"),
    };
    format!(
        "{} / {} / {} / {} / {integration}",
        b.structural_modes,
        b.thermal_modes,
        if b.thermal_constraint_modes { "on" } else { "off" },
        if b.thermally_induced_modes { "on" } else { "off" },
    )
}

/// The Markdown report: the table, the Pareto runs, and the cheapest run per error budget.
pub fn markdown(study: &Study, command: &str) -> String {
    let mut s = String::new();
    let o = &study.options;
    let _ = writeln!(s, "### Study of `{}`\n", study.scene);
    let _ = writeln!(
        s,
        "Made by `{command}`. End time {} s, sampled every {:.1e} s; {} runs on {} threads.",
        o.end_time,
        o.interval,
        study.runs.len(),
        o.threads
    );
    let _ = writeln!(
        s,
        "Reference run: the first row (richest basis, finest step). Errors are max-norm over the run, relative to the quantity's range in the reference; \"vs FE\" columns compare with the full-order FE model (Crank–Nicolson, {:.1} s CPU). CPU time is the thread CPU time of the online run; the reduction is offline and listed apart.",
        study.full_order_seconds
    );
    match &study.fmu_skipped {
        Some(why) => {
            let _ = writeln!(s, "\nFMU path (fmpy CVode): skipped — {why}.");
        }
        None => {
            let stretch = study.runs.iter().filter_map(|r| r.joint_stretch).fold(f64::NAN, f64::max);
            let _ = writeln!(
                s,
                "\nFMU path (rows \"FMU+CVode\"): the scene's own basis packaged as an FMU, in the external crank-slider loop (examples/study_fmu_cvode.py: fmpy FMU2Model, CVode BDF, absolute tolerance rtol × the FMU's state nominals) with spring-damper joints of stiffness {:.0e} N/m; CPU time is the Python process's during the integration. The joints stretch by up to {} m ((max|F_pin| + max|F_slider|)/k): the floor under its slider and deflection errors. No nodal field comes out of the FMU, so the \"vs FE\" columns are empty.",
                match &study.options.fmu {
                    super::FmuPath::Run(o) => o.joint_stiffness,
                    super::FmuPath::Skip(_) => f64::NAN,
                },
                fmt_e(stretch)
            );
        }
    }
    let names: String = study.quantities.iter().map(|q| format!(" {q} |")).collect();
    let _ = writeln!(
        s,
        "\n| n_f modes / n_T modes / tcm / tim / h | states | CPU s | reduce s |{names} T field vs FE | thermal deformation vs FE | T_max vs FE | T_mean vs FE |"
    );
    let _ = writeln!(s, "|---|---|---|---|{}---|---|---|---|", "---|".repeat(study.quantities.len()));
    for (r, e) in study.runs.iter().zip(&study.errors) {
        let q: String = e.quantities.iter().map(|v| format!(" {} |", fmt_e(*v))).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {:.2} |{q} {} | {} | {} | {} |",
            settings_label(r),
            r.n_states,
            r.cpu_seconds,
            r.reduction_seconds,
            fmt_e(e.temperature_field_vs_fe),
            fmt_e(e.thermal_deformation_vs_fe),
            fmt_e(e.t_summary_vs_fe[0]),
            fmt_e(e.t_summary_vs_fe[1])
        );
    }
    let failed: Vec<&RunResult> = study.runs.iter().filter(|r| r.failure.is_some()).collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "\nFailed runs (kept as findings):\n");
        for r in failed {
            let _ = writeln!(s, "- {}: {}", settings_label(r), r.failure.as_deref().unwrap_or(""));
        }
    }
    let reference_cpu = study.runs.first().map(|r| r.cpu_seconds).unwrap_or(f64::NAN);
    let pts: Vec<(f64, f64)> =
        study.runs.iter().zip(&study.errors).skip(1).map(|(r, e)| (r.cpu_seconds, worst_error(e))).collect();
    let front = pareto_front(&pts);
    let _ = writeln!(s, "\nPareto front (worst error over the compared probes against CPU time):\n");
    for &i in &front {
        let r = &study.runs[i + 1];
        let _ = writeln!(s, "- {} — worst error {}, {:.3} s CPU", settings_label(r), fmt_e(pts[i].1), r.cpu_seconds);
    }
    let _ = writeln!(
        s,
        "\nWhat to pick (cheapest run whose error against the reference run is within the budget; settings n_f modes / n_T modes / tcm / tim / h). The last column is the same run's T_max / T_mean error against the full-order FE transient: for the temperatures the reference run is itself a reduced model, and this column says how far both may be from the FE model.\n"
    );
    let _ = writeln!(s, "| budget | on | pick | error | CPU s | speed-up vs reference | T_max / T_mean vs FE |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for budget in [0.1, 0.01, 0.001] {
        for (qi, q) in study.quantities.iter().enumerate() {
            let best = study
                .runs
                .iter()
                .zip(&study.errors)
                .skip(1)
                .filter(|(_, e)| e.quantities[qi] <= budget)
                .min_by(|a, b| a.0.cpu_seconds.total_cmp(&b.0.cpu_seconds));
            match best {
                Some((r, e)) => {
                    let _ = writeln!(
                        s,
                        "| {} % | {q} | {} | {} | {:.3} | {:.1}× | {} / {} |",
                        budget * 100.0,
                        settings_label(r),
                        fmt_e(e.quantities[qi]),
                        r.cpu_seconds,
                        reference_cpu / r.cpu_seconds,
                        fmt_e(e.t_summary_vs_fe[0]),
                        fmt_e(e.t_summary_vs_fe[1])
                    );
                }
                None => {
                    let _ = writeln!(s, "| {} % | {q} | none but the reference | | | | |", budget * 100.0);
                }
            }
        }
    }
    s
}
