//! The files of a monolithic run of a model, written by observers as the run goes:
//! `history.csv` (time and every probe column), one PNG plot per probe and `summary.json`
//! (the bodies, the run's statistics and each column's range and final value). What was
//! computed is kept when the run fails: the history is flushed and the summary written at
//! the end either way.

use super::csv::HistoryWriter;
use super::plot::line_plot;
use crate::model::{Flow, Model, Observer, RunReport};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Writes the run's files into one folder.
pub struct RunFiles {
    dir: PathBuf,
    plots: bool,
    csv: Option<HistoryWriter>,
    columns: Vec<String>,
    units: Vec<String>,
    rows: Vec<Vec<f64>>,
    /// Per flexible body: the largest elastic displacement seen, relative to its size.
    deformation: Vec<f64>,
    /// Per flexible body: its size (undeformed bounding-box diagonal), m.
    sizes: Vec<f64>,
    /// Per flexible body: the lowest and highest nodal temperature seen, K.
    temperatures: Vec<(f64, f64)>,
}

/// Elastic displacements above this fraction of a body's size are outside the range a linear
/// reduced body is valid in: the terms it neglects (geometric stiffening, the rotation of the
/// cross-sections in the strain) grow with the square of that fraction. The run warns. (The
/// default rod's start-up vibration reaches 0.02.)
pub const LINEAR_RANGE: f64 = 0.05;

/// Elastic displacements of a body's own size mean the solution has diverged or the body is
/// far outside the linear model (whose answers are not to be read at a fraction of that):
/// the run stops with an error instead of writing numbers that look like results.
pub const DIVERGED: f64 = 1.0;

impl RunFiles {
    /// Files into `dir` (which must exist); PNG plots when `plots`.
    pub fn new(dir: &Path, plots: bool) -> Self {
        RunFiles {
            dir: dir.to_path_buf(),
            plots,
            csv: None,
            columns: Vec::new(),
            units: Vec::new(),
            rows: Vec::new(),
            deformation: Vec::new(),
            sizes: Vec::new(),
            temperatures: Vec::new(),
        }
    }

    /// The samples seen so far.
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Warnings about the run (a flexible body deformed beyond the linear range).
    pub fn warnings(&self, model: &Model) -> Vec<String> {
        model
            .flexible
            .iter()
            .zip(&self.deformation)
            .filter(|(_, d)| **d > LINEAR_RANGE)
            .map(|((b, _), d)| {
                format!(
                    "body `{}`: elastic displacements reach {d:.2} of its size, outside the small-deformation range \
                     (up to {LINEAR_RANGE}) a linear reduced body is valid in: its answers are not to be trusted",
                    model.bodies[*b].name
                )
            })
            .collect()
    }

    fn write_plots(&self, model: &Model) -> Result<(), String> {
        let mut j = 1;
        for probe in &model.probes {
            let cols = probe.columns();
            let series: Vec<(String, Vec<(f64, f64)>)> = cols
                .iter()
                .enumerate()
                .map(|(c, name)| (name.clone(), self.rows.iter().map(|r| (r[0], r[j + c])).collect()))
                .collect();
            let refs: Vec<(&str, &[(f64, f64)])> = series.iter().map(|(n, s)| (n.as_str(), s.as_slice())).collect();
            let file = self.dir.join(format!("{}.png", probe.name));
            line_plot(&file, &probe.name, "time (s)", &format!("{} ({})", probe.name, probe.unit()), &refs)
                .map_err(|e| e.to_string())?;
            j += cols.len();
        }
        Ok(())
    }
}

impl Observer for RunFiles {
    fn on_start(&mut self, model: &Model, columns: &[String], units: &[&str]) -> Result<(), String> {
        let names: Vec<&str> = columns.iter().map(String::as_str).collect();
        self.csv = Some(HistoryWriter::create(&self.dir.join("history.csv"), &names).map_err(|e| e.to_string())?);
        self.columns = columns.to_vec();
        self.units = units.iter().map(|u| u.to_string()).collect();
        self.deformation = vec![0.0; model.flexible.len()];
        self.sizes = model.flexible.iter().map(|(_, body)| body.size().max(f64::MIN_POSITIVE)).collect();
        self.temperatures = vec![(f64::INFINITY, f64::NEG_INFINITY); model.flexible.len()];
        Ok(())
    }

    fn on_step(
        &mut self,
        model: &Model,
        solver: &crate::solver::GeneralizedAlpha,
        step: usize,
    ) -> Result<Flow, String> {
        // At the sample steps: the largest nodal elastic displacement of each flexible body
        // (its nodes' displacement from the undeformed body at the current pose) and the
        // range of its nodal temperatures.
        let every = model.settings.every.max(1);
        if step % every != 0 {
            return Ok(Flow::Continue);
        }
        for (k, (b, body)) in model.flexible.iter().enumerate() {
            let c = solver.config(*b);
            let a = c.rot.to_rotation_matrix();
            let nodes = &body.field().nodes;
            let worst = body
                .nodal_positions(&c)
                .iter()
                .zip(nodes)
                .map(|(p, x)| (nalgebra::Vector3::from(*p) - (c.r + a * nalgebra::Vector3::from(*x))).norm())
                .fold(0.0, f64::max);
            self.deformation[k] = self.deformation[k].max(worst / self.sizes[k]);
            if !(worst <= DIVERGED * self.sizes[k]) {
                return Err(format!(
                    "the run stopped at t = {} s: body `{}`'s elastic displacements reach {:.3e} m, more than its size \
                     ({:.3e} m): the solution diverged, or the loads take the body far outside a linear body's range; \
                     reduce solver.step (or lower solver.rho_inf to damp the unresolved modes more), or check the \
                     material and the loads",
                    solver.time(),
                    model.bodies[*b].name,
                    worst,
                    self.sizes[k]
                ));
            }
            if body.n_t() > 0 {
                let (lo, hi, _) = body.temperature_range(None, c.p_t);
                let range = &mut self.temperatures[k];
                *range = (range.0.min(lo), range.1.max(hi));
            }
        }
        Ok(Flow::Continue)
    }

    fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
        if let Some(csv) = &mut self.csv {
            csv.write_row(row).map_err(|e| e.to_string())?;
        }
        self.rows.push(row.to_vec());
        Ok(Flow::Continue)
    }

    fn on_finish(&mut self, model: &Model, report: &RunReport) -> Result<(), String> {
        if let Some(csv) = self.csv.take() {
            csv.finish().map_err(|e| e.to_string())?;
        }
        let plots = if self.plots && self.rows.len() > 1 { self.write_plots(model) } else { Ok(()) };
        let columns: serde_json::Map<String, serde_json::Value> = self
            .columns
            .iter()
            .enumerate()
            .skip(1)
            .map(|(j, name)| {
                let (lo, hi) = self
                    .rows
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| (lo.min(r[j]), hi.max(r[j])));
                let last = self.rows.last().map(|r| r[j]);
                (name.clone(), json!({ "unit": self.units[j], "min": lo, "max": hi, "final": last }))
            })
            .collect();
        let h = model.settings.step;
        let summary = json!({
            "scene": model.name,
            "bodies": model.bodies.iter().enumerate().map(|(i, b)| {
                let body = model.mechanism.body(i);
                let mut entry = json!({ "name": b.name, "kind": b.kind.as_str(), "mass_kg": body.mass() });
                if let Some(k) = model.flexible.iter().position(|(k, _)| *k == i) {
                    let f = &model.flexible[k].1;
                    entry["coordinates"] = json!({ "p_f": body.n_f(), "p_T": f.n_t() });
                    // Over the run's sample steps, every node of the field.
                    if let Some(&(lo, hi)) = self.temperatures.get(k).filter(|r| f.n_t() > 0 && r.0 <= r.1) {
                        entry["temperature"] = json!({ "min_K": lo, "max_K": hi });
                    }
                }
                entry
            }).collect::<Vec<_>>(),
            "completed": report.completed(),
            "error": report.failure,
            "steps": report.steps,
            "step_s": h,
            "simulated_s": report.simulated,
            "wall_s": report.wall_s,
            "us_per_step": 1e6 * report.wall_s / (report.steps.max(1) as f64),
            "newton": {
                "iterations": report.iterations,
                "jacobian_updates": report.jacobian_updates,
                "max_iterations_in_step": report.max_iterations_in_step,
                "split_steps": report.split_steps,
                "substeps": report.substeps,
                "smallest_substep_s": report.smallest_substep_s,
            },
            "probes": columns,
            "warnings": self.warnings(model).into_iter().chain(report.warnings()).collect::<Vec<_>>(),
            "files": { "history": "history.csv" },
        });
        let path = self.dir.join("summary.json");
        super::write_atomic(&path, serde_json::to_string_pretty(&summary).unwrap_or_default())
            .map_err(|e| format!("cannot write {e}"))?;
        plots
    }
}
