//! The monolithic run of a model: fixed steps of generalized-α, a sample of every probe
//! every `every` steps, and observers that receive them.

use super::{Model, Sampler};
use crate::solver::GeneralizedAlpha;
use std::time::Instant;

/// Whether the run goes on after an observer has seen a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    Continue,
    Stop,
}

/// Receives a run's samples. Every method has a no-op default, and `()` observes nothing.
///
/// An error from an observer (say, a full disk) ends the run; it is reported, and the
/// observers still get [`Observer::on_finish`] so that what was computed is kept.
pub trait Observer {
    /// Once, before the first sample: the column names and units.
    fn on_start(&mut self, model: &Model, columns: &[String], units: &[&str]) -> Result<(), String> {
        let _ = (model, columns, units);
        Ok(())
    }
    /// After every step (and once at t = 0 with `step` 0), with the solver's state.
    fn on_step(&mut self, model: &Model, solver: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        let _ = (model, solver, step);
        Ok(Flow::Continue)
    }
    /// Every sample row: time, then the probes' columns.
    fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
        let _ = row;
        Ok(Flow::Continue)
    }
    /// Once, at the end, whether the run completed or not.
    fn on_finish(&mut self, model: &Model, report: &RunReport) -> Result<(), String> {
        let _ = (model, report);
        Ok(())
    }
}

impl Observer for () {}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn on_start(&mut self, model: &Model, columns: &[String], units: &[&str]) -> Result<(), String> {
        self.0.on_start(model, columns, units)?;
        self.1.on_start(model, columns, units)
    }
    fn on_step(&mut self, model: &Model, solver: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        let a = self.0.on_step(model, solver, step)?;
        let b = self.1.on_step(model, solver, step)?;
        Ok(if a == Flow::Stop || b == Flow::Stop { Flow::Stop } else { Flow::Continue })
    }
    fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
        let a = self.0.on_sample(row)?;
        let b = self.1.on_sample(row)?;
        Ok(if a == Flow::Stop || b == Flow::Stop { Flow::Stop } else { Flow::Continue })
    }
    fn on_finish(&mut self, model: &Model, report: &RunReport) -> Result<(), String> {
        let a = self.0.on_finish(model, report);
        let b = self.1.on_finish(model, report);
        a.and(b)
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_start(&mut self, model: &Model, columns: &[String], units: &[&str]) -> Result<(), String> {
        (**self).on_start(model, columns, units)
    }
    fn on_step(&mut self, model: &Model, solver: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        (**self).on_step(model, solver, step)
    }
    fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
        (**self).on_sample(row)
    }
    fn on_finish(&mut self, model: &Model, report: &RunReport) -> Result<(), String> {
        (**self).on_finish(model, report)
    }
}

/// Keeps every sample in memory.
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Recorder {
    /// The history of column `name` (empty if there is no such column).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// An observer that may be absent (`None` observes nothing).
impl<O: Observer> Observer for Option<O> {
    fn on_start(&mut self, model: &Model, columns: &[String], units: &[&str]) -> Result<(), String> {
        self.as_mut().map_or(Ok(()), |o| o.on_start(model, columns, units))
    }
    fn on_step(&mut self, model: &Model, solver: &GeneralizedAlpha, step: usize) -> Result<Flow, String> {
        self.as_mut().map_or(Ok(Flow::Continue), |o| o.on_step(model, solver, step))
    }
    fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
        self.as_mut().map_or(Ok(Flow::Continue), |o| o.on_sample(row))
    }
    fn on_finish(&mut self, model: &Model, report: &RunReport) -> Result<(), String> {
        self.as_mut().map_or(Ok(()), |o| o.on_finish(model, report))
    }
}

impl Observer for Recorder {
    fn on_start(&mut self, _: &Model, columns: &[String], _: &[&str]) -> Result<(), String> {
        self.columns = columns.to_vec();
        self.rows.clear();
        Ok(())
    }
    fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
        self.rows.push(row.to_vec());
        Ok(Flow::Continue)
    }
}

/// How a run went.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunReport {
    /// Steps taken.
    pub steps: usize,
    /// Simulated time reached, s.
    pub simulated: f64,
    /// Wall time of the stepping, s.
    pub wall_s: f64,
    /// Newton iterations in all, and the most in one step.
    pub iterations: usize,
    pub max_iterations_in_step: usize,
    /// Iteration-matrix factorisations.
    pub jacobian_updates: usize,
    /// Steps whose Newton iteration failed at the full step and were redone in substeps,
    /// the substeps they took, and the smallest substep, s (0 when none was split).
    pub split_steps: usize,
    pub substeps: usize,
    pub smallest_substep_s: f64,
    /// Why the run stopped early: a solver failure or an observer's error (`None` when it
    /// reached the end time or an observer asked it to stop).
    pub failure: Option<String>,
}

impl RunReport {
    /// Whether the run reached its end without a failure.
    pub fn completed(&self) -> bool {
        self.failure.is_none()
    }

    /// What a user should know about how the run was stepped (empty when every step
    /// converged at the step size asked for).
    pub fn warnings(&self) -> Vec<String> {
        if self.split_steps == 0 {
            return Vec::new();
        }
        vec![format!(
            "{} of {} steps did not converge at the step size and were redone in {} substeps (smallest {:.3e} s): \
             the step is close to the largest this model converges at; compare with a smaller step before trusting \
             the fast dynamics",
            self.split_steps, self.steps, self.substeps, self.smallest_substep_s
        )]
    }
}

/// Run `model` to its end time, sampling its probes every `settings.every` steps (and at
/// t = 0 and the last step) into `observer`. A solver failure ends the run and is returned
/// in the report; the observers have seen every sample up to it.
pub fn simulate(model: &Model, observer: &mut dyn Observer) -> RunReport {
    let mut report = RunReport::default();
    let mut solver = match model.solver() {
        Ok(s) => s,
        Err(e) => {
            report.failure = Some(e.to_string());
            let _ = observer.on_finish(model, &report);
            return report;
        }
    };
    let columns = model.columns();
    let units = model.units();
    let mut sampler = Sampler::new(model.probes.len());
    let mut row = Vec::with_capacity(columns.len());
    let n_steps = model.settings.n_steps();
    let every = model.settings.every.max(1);
    let wall = Instant::now();
    let result = (|| -> Result<(), String> {
        observer.on_start(model, &columns, &units)?;
        model.sample(&mut sampler, &solver, &mut row);
        let mut flow = observer.on_sample(&row)?;
        if observer.on_step(model, &solver, 0)? == Flow::Stop {
            flow = Flow::Stop;
        }
        let mut k = 0;
        while flow == Flow::Continue && k < n_steps {
            k += 1;
            let stats = solver.step().map_err(|e| e.to_string())?;
            report.steps = k;
            report.iterations += stats.iterations;
            report.jacobian_updates += stats.jacobian_updates;
            report.max_iterations_in_step = report.max_iterations_in_step.max(stats.iterations);
            if stats.substeps > 0 {
                report.split_steps += 1;
                report.substeps += stats.substeps;
            }
            if k % every == 0 || k == n_steps {
                model.sample(&mut sampler, &solver, &mut row);
                flow = observer.on_sample(&row)?;
            }
            if observer.on_step(model, &solver, k)? == Flow::Stop {
                flow = Flow::Stop;
            }
        }
        Ok(())
    })();
    report.failure = result.err();
    report.wall_s = wall.elapsed().as_secs_f64();
    report.simulated = solver.time();
    report.smallest_substep_s = solver.stats().smallest_substep;
    if let Err(e) = observer.on_finish(model, &report) {
        report.failure.get_or_insert(e);
    }
    report
}
