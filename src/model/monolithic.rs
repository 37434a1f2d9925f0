//! The monolithic run of a scene: the reduced flexible body as the connecting rod of the
//! scene's mechanism, its reduced heat equation driven by the scene's patch signals, all
//! integrated as one constrained system, and sampled into the named quantities that
//! `simulate`, `check` and `study` compare.

use super::slider_crank::{ROD, SLIDER, slider_crank};
use crate::body::{FlexibleBody, ThermalInputs, ThermalModel};
use crate::mechanism::{FirstOrder, Mechanism, MechanismError};
use crate::reduction::{PatchKind, ReducedBody};
use crate::scene::{MechanismSpec, PatchLoad, PatchSpec, Scene, Signal};
use crate::solver::{GeneralizedAlpha, SolverError};
use nalgebra::{DMatrix, Vector3};

/// Why a monolithic run could not be set up or completed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("scene `{0}` has no mechanism; `simulate` needs one (use the FMU for a free body)")]
    NoMechanism(String),
    #[error("the reduced body does not match the scene: {0}")]
    Mismatch(String),
    #[error(transparent)]
    Mechanism(#[from] MechanismError),
    #[error(transparent)]
    Solver(#[from] SolverError),
}

/// The reduced heat equation of the rod with its inputs scheduled by the scene's signals
/// (prescribed patch temperatures, heat fluxes, ambient temperatures).
pub struct ScheduledThermal {
    model: ThermalModel,
    /// One entry per reduced patch, in order: its kind, signal (absolute K or W/m²) and
    /// its interface coordinates in p_T.
    signals: Vec<(PatchKind, Signal, Vec<usize>)>,
    reference_temperature: f64,
}

impl ScheduledThermal {
    /// Pair the body's thermal model with the signals of the scene's patches `patches`.
    pub fn new(patches: &[PatchSpec], rb: &ReducedBody) -> Result<ScheduledThermal, RunError> {
        let model = ThermalModel::new(rb).map_err(|e| RunError::Mismatch(e.to_string()))?;
        let mut signals = Vec::new();
        for p in &rb.patches {
            let spec = patches
                .iter()
                .find(|s| s.name == p.name)
                .ok_or_else(|| RunError::Mismatch(format!("patch `{}` is not in the scene", p.name)))?;
            let signal = match &spec.load {
                PatchLoad::Temperature { temperature } => temperature.clone(),
                PatchLoad::HeatFlux { flux } => flux.clone(),
                PatchLoad::Convection { ambient, .. } => ambient.clone(),
            };
            signals.push((p.kind, signal, p.coordinates.clone()));
        }
        Ok(ScheduledThermal { model, signals, reference_temperature: rb.material.reference_temperature })
    }

    /// The heat-equation inputs at time t.
    pub fn inputs(&self, t: f64) -> ThermalInputs {
        let mut u = ThermalInputs::default();
        let t_ref = self.reference_temperature;
        for (kind, signal, _) in &self.signals {
            let v = signal.at(t);
            match kind {
                PatchKind::Temperature => u.patch_temperature_rise.push(v - t_ref),
                PatchKind::HeatFlux => u.flux.push(v),
                PatchKind::Convection => u.ambient_rise.push(v - t_ref),
            }
        }
        u
    }

    /// The state z at t = 0 of a body at T_ref except on its prescribed patches (which hold
    /// their signals' values at t = 0).
    ///
    /// With p_T = (p_s, p_c) the field is B_s p_s + B_c p_c. A patch that starts above T_ref
    /// cannot leave the rest of the body exactly at T_ref in the reduced basis; the state
    /// nearest to it in the heat-capacity norm, min (ϑ − 0)ᵀ C (ϑ − 0) over the interior
    /// coordinates, is p_s = −C̄_ss⁻¹ C̄_sc p_c, that is z = p_s + G p_c = 0 (docs/theory.md,
    /// "Reduced heat equation"). (p_s = 0 instead would start the body in the patch's static
    /// solution: an insulated bar whose end starts at 393 K would be at 393 K throughout.)
    pub fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.model.n_states()]
    }

    /// The thermal model.
    pub fn model(&self) -> &ThermalModel {
        &self.model
    }
}

impl FirstOrder for ScheduledThermal {
    fn n(&self) -> usize {
        self.model.n_states()
    }

    fn rate(&self, t: f64, z: &[f64], out: &mut [f64]) {
        match self.model.rate(z, &self.inputs(t)) {
            Ok(r) => out.copy_from_slice(r.as_slice()),
            Err(_) => out.fill(f64::NAN),
        }
    }

    fn jacobian(&self) -> DMatrix<f64> {
        self.model.jacobian().clone()
    }

    fn p_t(&self, t: f64, z: &[f64]) -> Vec<f64> {
        match self.model.p_t(z, &self.inputs(t)) {
            Ok(p) => p.as_slice().to_vec(),
            Err(_) => vec![f64::NAN; self.model.n_t()],
        }
    }
}

/// A scene ready to run: its mechanism and, for outputs, the rod.
pub struct SceneModel {
    pub mechanism: Mechanism,
    /// The rod (a copy of the one inside the mechanism), for output quantities.
    pub rod: FlexibleBody,
    /// Crank speed, rad/s.
    pub crank_speed: f64,
    /// T_ref of the rod, K.
    pub reference_temperature: f64,
}

/// Build the scene's mechanism around the reduced rod.
pub fn build(scene: &Scene, rb: &ReducedBody) -> Result<SceneModel, RunError> {
    let spec = scene.mechanism.as_ref().ok_or_else(|| RunError::NoMechanism(scene.name.clone()))?;
    let MechanismSpec::SliderCrank { crank_speed, .. } = *spec;
    let rod = FlexibleBody::try_new(rb).map_err(|e| RunError::Mismatch(e.to_string()))?;
    let gravity = match (rb.effects.gravity, scene.loads.gravity) {
        (true, Some(g)) => Vector3::from(g),
        _ => Vector3::zeros(),
    };
    let mut mechanism = slider_crank(spec, Box::new(rod.clone()), gravity)?;
    if rb.effects.heat_conduction && rb.n_t > 0 {
        let thermal = ScheduledThermal::new(&scene.body.patches, rb)?;
        let z0 = thermal.initial_state();
        mechanism.attach_first_order(ROD, Box::new(thermal), z0)?;
        mechanism.make_consistent(1e-12)?;
    }
    Ok(SceneModel { mechanism, rod, crank_speed, reference_temperature: rb.material.reference_temperature })
}

pub use super::slider_crank::QUANTITIES;

/// Sample the named quantities ([`QUANTITIES`]) of the current solver state.
pub fn sample(model: &SceneModel, solver: &GeneralizedAlpha) -> [f64; 8] {
    let t = solver.time();
    let rod_cfg = solver.config(ROD);
    let slider = solver.config(SLIDER);
    let [dy, dz] = model.rod.midspan_deflection(&rod_cfg);
    let (t_max, t_mean) = if model.rod.n_t() > 0 {
        model.rod.temperature_summary(rod_cfg.p_t)
    } else {
        (model.reference_temperature, model.reference_temperature)
    };
    [t, model.crank_speed * t, slider.r.x, dy, dz, model.rod.elongation(&rod_cfg), t_max, t_mean]
}

/// Create the scene's integrator (generalized-α with the scene's step and ρ∞).
pub fn solver<'m>(scene: &Scene, model: &'m SceneModel) -> Result<GeneralizedAlpha<'m>, RunError> {
    let opts = super::solver_options(scene.solver.newton_rtol, scene.solver.newton_atol);
    Ok(GeneralizedAlpha::new(&model.mechanism, scene.solver.step, scene.solver.rho_inf, opts)?)
}

/// The initial state of an *external* crank-slider loop around the scene's rod FMU (a host
/// that owns the crank, the slider and spring-damper joints: `thermoflex check`, and the FMU
/// path of `thermoflex study` through examples/study_fmu_cvode.py), taken from this model's
/// consistent initial state so that the loop and the monolithic run start alike.
#[derive(Clone, Debug)]
pub struct LoopStart {
    /// FMU start values by variable name: R0, R_dot0, omega0, theta0, p_f0, p_f_dot0, z0, g.
    pub start_values: Vec<(String, f64)>,
    /// Slider position and velocity along the rail, m and m/s.
    pub slider: [f64; 2],
    /// The universal joint's rod-side axis at t = 0 (the rod's body y), global axes.
    pub rod_axis: [f64; 3],
    /// Slider mass of this model, kg (the scene's, or half the rod's).
    pub slider_mass: f64,
}

impl LoopStart {
    /// As JSON: `{"start": {name: value}, "slider": [x, v], "rod_axis": [..], "slider_mass": m}`
    /// (what examples/study_fmu_cvode.py reads with `--start`).
    pub fn to_json(&self) -> String {
        let start: serde_json::Map<String, serde_json::Value> =
            self.start_values.iter().map(|(k, v)| (k.clone(), serde_json::Value::from(*v))).collect();
        serde_json::json!({
            "start": start,
            "slider": self.slider,
            "rod_axis": self.rod_axis,
            "slider_mass": self.slider_mass,
        })
        .to_string()
    }
}

/// The external loop's start for `model` (built from `scene` and `rb` by [`build`]).
pub fn loop_start(scene: &Scene, rb: &ReducedBody, model: &SceneModel) -> Result<LoopStart, RunError> {
    let solver0 = solver(scene, model)?;
    let c0 = solver0.config(ROD);
    let q = c0.rot.quaternion();
    let mut v: Vec<(String, f64)> = Vec::new();
    for i in 0..3 {
        v.push((format!("R0[{}]", i + 1), c0.r[i]));
        v.push((format!("R_dot0[{}]", i + 1), c0.r_dot[i]));
        v.push((format!("omega0[{}]", i + 1), c0.omega[i]));
    }
    for (i, x) in [q.w, q.i, q.j, q.k].iter().enumerate() {
        v.push((format!("theta0[{}]", i + 1), *x));
    }
    for (i, (p, pd)) in c0.p_f.iter().zip(c0.p_f_dot).enumerate() {
        v.push((format!("p_f0[{}]", i + 1), *p));
        v.push((format!("p_f_dot0[{}]", i + 1), *pd));
    }
    // Thermal start state: this model's consistent z(0).
    for (i, z) in solver0.first_order_states_of(ROD).iter().enumerate() {
        v.push((format!("z0[{}]", i + 1), *z));
    }
    // The FMU has `g` only when the body was reduced with gravity.
    if rb.effects.gravity {
        for (i, gi) in scene.loads.gravity.unwrap_or_default().iter().enumerate() {
            v.push((format!("g[{}]", i + 1), *gi));
        }
    }
    let slider = solver0.config(SLIDER);
    let axis = c0.rot * Vector3::y();
    let spec = scene.mechanism.as_ref().ok_or_else(|| RunError::NoMechanism(scene.name.clone()))?;
    let MechanismSpec::SliderCrank { slider_mass, .. } = *spec;
    Ok(LoopStart {
        start_values: v,
        slider: [slider.r.x, slider.r_dot.x],
        rod_axis: [axis.x, axis.y, axis.z],
        slider_mass: slider_mass.unwrap_or(0.5 * crate::body::Body::mass(&model.rod)),
    })
}
