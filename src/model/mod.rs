//! The model layer: a scene and its reduced bodies turned into one runnable system — the
//! mechanism (bodies, joints, drivers, thermal states) with a name for every body, joint and
//! driver, the scene's named probes, and the run settings.
//!
//! [`simulate`] steps a model and hands every sample (one value per probe column) to an
//! [`Observer`]; the command line, the tests and library users compose observers (CSV,
//! plots, summary, an in-memory [`Recorder`]) on top of the same run. The solver's stepping
//! state is built per run, so one read-only [`Model`] serves any number of runs.

mod assemble;
mod bodies;
pub mod cache;
pub mod monolithic;
mod probe;
mod run;
mod slider_crank;
pub mod source;

pub use assemble::{ModelError, build_system};
pub use bodies::{BodyOrigin, BodyProgress, load_bodies};
pub use probe::{DriverInfo, DriverLaw, Point, Probe, ProbeKind, ProbeState, Reaction, Sampler, Statistic};
pub use run::{Flow, Observer, Recorder, RunReport, simulate};
pub use slider_crank::{CRANK, ROD, SLIDER, general_form, slider_crank};

use crate::body::FlexibleBody;
use crate::reduction::eigen::EigenProgress;
use crate::reduction::{ReducedBody, ReductionError, ReductionReport, Stage};
use crate::scene::Scene;
use std::path::Path;

/// Reduce the body of `scene` (with `progress` as in [`crate::reduction::reduce_with_progress`])
/// and record the scene it came from ([`source`]), so that a body file can be checked against
/// the scene it is used with and cached by content.
pub fn reduce_scene(
    scene: &Scene,
    base: &Path,
    progress: &mut dyn FnMut(Stage, Option<EigenProgress>),
) -> Result<(ReducedBody, ReductionReport), ReductionError> {
    let (mut rb, report) = crate::reduction::reduce_with_progress(&scene.body_input(), base, progress)?;
    rb.source = Some(source::record(scene, base).map_err(ReductionError::Cache)?);
    Ok((rb, report))
}
use crate::mechanism::Mechanism;
use crate::solver::{GeneralizedAlpha, SolverError, SolverOptions};

/// What kind of body an entry of the model is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    Rigid,
    Flexible,
}

impl BodyKind {
    /// `"rigid"` or `"flexible"`, as in scenes and summaries.
    pub fn as_str(&self) -> &'static str {
        match self {
            BodyKind::Rigid => "rigid",
            BodyKind::Flexible => "flexible",
        }
    }
}

/// A body of the model: its name and kind (its index is its position in [`Model::bodies`],
/// the same as in the mechanism).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyEntry {
    pub name: String,
    pub kind: BodyKind,
}

/// How a model is run: fixed-step generalized-α.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// End time, s.
    pub end_time: f64,
    /// Step h, s.
    pub step: f64,
    /// Spectral radius at infinity ρ∞.
    pub rho_inf: f64,
    /// Newton tolerances (the solver's defaults when `None`).
    pub newton_rtol: Option<f64>,
    pub newton_atol: Option<f64>,
    /// A sample every this many steps (and at the last step).
    pub every: usize,
}

impl RunSettings {
    /// The solver options these settings call for.
    pub fn solver_options(&self) -> SolverOptions {
        solver_options(self.newton_rtol, self.newton_atol)
    }

    /// Number of steps to the end time (at least one).
    pub fn n_steps(&self) -> usize {
        (self.end_time / self.step).round().max(1.0) as usize
    }
}

/// The solver's options with the Newton tolerances a scene sets (the solver's defaults where
/// it sets none).
pub fn solver_options(newton_rtol: Option<f64>, newton_atol: Option<f64>) -> SolverOptions {
    let d = SolverOptions::default();
    SolverOptions { rtol: newton_rtol.unwrap_or(d.rtol), atol: newton_atol.unwrap_or(d.atol), ..d }
}

/// A runnable system: the mechanism, the names of its parts, its probes and run settings.
pub struct Model {
    /// Scene name.
    pub name: String,
    /// The constrained system the solver integrates.
    pub mechanism: Mechanism,
    /// One entry per body, in mechanism order.
    pub bodies: Vec<BodyEntry>,
    /// The drivers, in mechanism order.
    pub drivers: Vec<DriverInfo>,
    /// The named probes, in column order.
    pub probes: Vec<Probe>,
    /// Copies of the flexible bodies (for their outputs) with their body indices.
    pub flexible: Vec<(usize, FlexibleBody)>,
    /// Per body, its joint-side markers (after its named ones, in order): the named marker
    /// each copies and the constant turn of its frame (body axes at t = 0 → joint frame).
    pub marker_frames: Vec<Vec<(usize, nalgebra::Matrix3<f64>)>>,
    /// How to run it.
    pub settings: RunSettings,
}

impl Model {
    /// The history's columns: `time`, then every probe's columns.
    pub fn columns(&self) -> Vec<String> {
        std::iter::once("time".to_string()).chain(self.probes.iter().flat_map(|p| p.columns())).collect()
    }

    /// The unit of every column of [`Model::columns`].
    pub fn units(&self) -> Vec<&'static str> {
        std::iter::once("s").chain(self.probes.iter().flat_map(|p| vec![p.unit(); p.columns().len()])).collect()
    }

    /// The body index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// A solver for this model with its run settings.
    pub fn solver(&self) -> Result<GeneralizedAlpha<'_>, SolverError> {
        GeneralizedAlpha::new(
            &self.mechanism,
            self.settings.step,
            self.settings.rho_inf,
            self.settings.solver_options(),
        )
    }

    /// One sample row (`time` and the probes) of a state (the solver's, or another with
    /// this model's mechanism).
    pub fn sample(&self, sampler: &mut Sampler, solver: &dyn ProbeState, row: &mut Vec<f64>) {
        let cx = probe::ProbeContext { drivers: &self.drivers, flexible: &self.flexible };
        row.clear();
        row.push(solver.time());
        sampler.sample(&self.probes, &cx, solver, row);
    }
}
