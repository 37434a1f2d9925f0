//! The model core of the FMI unit: per-instance state, the variable table, the Co-Simulation
//! integrator and FMU-state snapshots over the free flexible body [`FreeBody`] of a reduced
//! body — everything the FMI ABI needs, with no FMI types, so that `fmi2.rs` (and later
//! `fmi3.rs`) stays a thin layer over it. The ODE itself is [`FreeBody::derivatives`], the
//! same code the rest of thermoflex runs; this module only maps FMI variables onto it.
//!
//! # State layout
//! That of [`FreeBody`]: `x = (R (3), θ (4), p_f (n_f), Ṙ (3), ω̄ (3), ṗ_f (n_f), z (n_z))`,
//! with `θ` the Euler parameters (scalar first) rotating body to global, `ω̄` in body axes and
//! `z` the thermal states of the reduced heat equation (`z = p_s + G p_c`, see
//! `body::ThermalModel`).
//!
//! # Inputs
//! Per interface `k`: force and moment (global). Per thermal patch, in scene order, one
//! input by its kind: `patch.<name>.temperature` (prescribed temperature, absolute K),
//! `patch.<name>.flux` (W/m²) or `patch.<name>.ambient` (convection ambient, absolute K).
//!
//! # Value references
//! Value reference = index into [`Model::variables`], blocks in this order: states,
//! derivatives, parameters, inputs, outputs. All variables are Real.

use super::arrays::Arrays;
use crate::body::{Body, Config, FreeBody, FreeInputs, ThermalInputs};
use crate::reduction::{PatchKind, ReducedBody};
use crate::solver::sdirk::{Ode, Sdirk2};
use nalgebra::Vector3;

/// Causality of a variable (FMI vocabulary, kept free of FMI types).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
}

/// Variability of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// How a variable's initial value is determined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

/// Where a variable's value lives in the model state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Slot {
    /// Continuous state `x[i]`.
    State(usize),
    /// Its derivative `ẋ[i]`.
    Derivative(usize),
    /// Parameter `parameters[i]` (see [`Layout`] for the parameter layout).
    Parameter(usize),
    /// Input `inputs[i]`.
    Input(usize),
    /// Output `i` (computed from the states).
    Output(usize),
}

/// One (Real) variable of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` where FMI forbids the attribute (inputs).
    pub initial: Option<Initial>,
    pub start: Option<f64>,
    pub nominal: Option<f64>,
    pub description: String,
    pub unit: Option<&'static str>,
    pub slot: Slot,
}

/// What an unknown (derivative or output) structurally depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Dep {
    State(usize),
    Input(usize),
    Parameter(usize),
}

/// Sizes and offsets of the state, parameter, input and output vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Structural coordinates p_f.
    pub n_f: usize,
    /// Markers (interfaces), each with force/moment inputs and kinematic outputs.
    pub n_markers: usize,
    /// Thermal states z.
    pub n_z: usize,
    /// Thermal patches, each with one input (temperature, flux or ambient temperature).
    pub n_patches: usize,
}

/// Outputs per marker: position (3), velocity (3), rotation matrix (9), angular velocity (3).
pub const OUTPUTS_PER_MARKER: usize = 18;
/// Inputs per marker: force (3), moment (3).
pub const INPUTS_PER_MARKER: usize = 6;
/// Body outputs after the marker outputs: mid-span deflection (2), elongation, T_max, T_mean.
pub const BODY_OUTPUTS: usize = 5;

impl Layout {
    /// Position-level mechanical states: R, θ, p_f.
    pub fn n_q(&self) -> usize {
        7 + self.n_f
    }
    /// Generalized velocities: Ṙ, ω̄, ṗ_f.
    pub fn n_v(&self) -> usize {
        6 + self.n_f
    }
    /// Index of the first thermal state.
    pub fn z0(&self) -> usize {
        self.n_q() + self.n_v()
    }
    /// All continuous states.
    pub fn n_x(&self) -> usize {
        self.z0() + self.n_z
    }
    /// Index of the first velocity state (Ṙ₁).
    pub fn v0(&self) -> usize {
        self.n_q()
    }
    /// Parameter index of the gravity vector (after the n_x start values).
    pub fn p_gravity(&self) -> usize {
        self.n_x()
    }
    /// Parameter index of the Co-Simulation internal step.
    pub fn p_step(&self) -> usize {
        self.n_x() + 3
    }
    pub fn n_parameters(&self) -> usize {
        self.n_x() + 4
    }
    /// Input index of the first patch input.
    pub fn u_patch0(&self) -> usize {
        INPUTS_PER_MARKER * self.n_markers
    }
    pub fn n_inputs(&self) -> usize {
        self.u_patch0() + self.n_patches
    }
    /// Output index of the first body output (mid-span deflection y).
    pub fn o_body0(&self) -> usize {
        OUTPUTS_PER_MARKER * self.n_markers
    }
    pub fn n_outputs(&self) -> usize {
        self.o_body0() + BODY_OUTPUTS
    }
}

/// Characteristic magnitudes behind the state nominals (fmpy turns a nominal into an
/// absolute tolerance, nominal × rtol).
pub mod nominal {
    /// Reference position: a mechanism of decimetre size.
    pub const POSITION: f64 = 0.1;
    /// Euler parameters are of unit size.
    pub const EULER: f64 = 1.0;
    /// Reference translational speed, m/s.
    pub const SPEED: f64 = 1.0;
    /// Reference angular speed, rad/s (a crank at about 1000 rpm).
    pub const ANGULAR_SPEED: f64 = 100.0;
    /// Characteristic elastic displacement amplitude, m (0.1 mm).
    pub const DISPLACEMENT: f64 = 1e-4;
    /// Characteristic temperature rise, K: the peak rise a thermal coordinate's nominal
    /// value causes (thermal transients of interest are tens to hundreds of kelvin).
    pub const TEMPERATURE: f64 = 10.0;
}

/// The mutable per-instance state: everything an FMU state snapshot has to hold.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelState {
    pub time: f64,
    pub x: Vec<f64>,
    pub parameters: Vec<f64>,
    pub inputs: Vec<f64>,
}

const STATE_MAGIC: &[u8; 8] = b"TFXSTAT1";

impl ModelState {
    /// Serialize: magic, four u64 lengths (1, n_x, n_par, n_in), then the f64s (little endian).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(8 + 32 + 8 * (1 + self.x.len() + self.parameters.len() + self.inputs.len()));
        b.extend_from_slice(STATE_MAGIC);
        for n in [1, self.x.len(), self.parameters.len(), self.inputs.len()] {
            b.extend_from_slice(&(n as u64).to_le_bytes());
        }
        for v in std::iter::once(&self.time).chain(&self.x).chain(&self.parameters).chain(&self.inputs) {
            b.extend_from_slice(&v.to_le_bytes());
        }
        b
    }

    /// Deserialize a state written by [`ModelState::to_bytes`] for a model with `layout`.
    pub fn from_bytes(bytes: &[u8], layout: &Layout) -> Result<ModelState, String> {
        if bytes.len() < 40 || &bytes[..8] != STATE_MAGIC {
            return Err("serialized FMU state: not a thermoflex state (bad header)".into());
        }
        let n = |i: usize| u64::from_le_bytes(bytes[8 + 8 * i..16 + 8 * i].try_into().unwrap_or([0; 8])) as usize;
        let want = [1, layout.n_x(), layout.n_parameters(), layout.n_inputs()];
        let got = [n(0), n(1), n(2), n(3)];
        if got != want {
            return Err(format!("serialized FMU state: sizes {got:?} do not match this model's {want:?}"));
        }
        let total: usize = want.iter().sum();
        if bytes.len() != 40 + 8 * total {
            return Err(format!("serialized FMU state: {} bytes, expected {}", bytes.len(), 40 + 8 * total));
        }
        let vals: Vec<f64> =
            bytes[40..].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect();
        let (t, rest) = vals.split_at(1);
        let (x, rest) = rest.split_at(want[1]);
        let (p, u) = rest.split_at(want[2]);
        Ok(ModelState { time: t[0], x: x.to_vec(), parameters: p.to_vec(), inputs: u.to_vec() })
    }
}

/// The model: the free body, its variable table and the per-instance state.
pub struct Model {
    free: FreeBody,
    /// Per patch (scene order): kind and index among the patches of that kind (the
    /// position in the matching [`ThermalInputs`] list).
    patches: Vec<(PatchKind, usize)>,
    /// Reference temperature T_ref, K (absolute temperature inputs are converted to rises).
    t_ref: f64,
    layout: Layout,
    variables: Vec<Variable>,
    /// The FMI 3 array view of `variables`.
    arrays: Arrays,
    /// The value reference of each slot.
    value_references: std::collections::HashMap<Slot, u32>,
    nominals: Vec<f64>,
    initial: ModelState,
    state: ModelState,
}

/// 1-based index suffix for structured variable names.
fn idx(name: &str, i: usize) -> String {
    format!("{name}[{}]", i + 1)
}

impl Model {
    /// Build the model over the reduced body `rb`: the free body, the variable table,
    /// nominals and the start state.
    pub fn new(rb: &ReducedBody) -> Result<Model, String> {
        let free = FreeBody::new(rb).map_err(|e| e.to_string())?;
        let sl = free.layout();
        let layout =
            Layout { n_f: sl.n_f, n_markers: free.body().n_markers(), n_z: sl.n_z, n_patches: rb.patches.len() };
        if sl.n != layout.n_x() || sl.z != layout.z0() || sl.r_dot != layout.v0() {
            return Err(format!("free body state layout {sl:?} does not match the FMI layout {layout:?}"));
        }
        let mut counts = [0usize; 3];
        let patches: Vec<(PatchKind, usize)> = rb
            .patches
            .iter()
            .map(|p| {
                let c = &mut counts[p.kind as usize];
                *c += 1;
                (p.kind, *c - 1)
            })
            .collect();
        let t_ref = rb.material.reference_temperature;
        let nominals = state_nominals(&free, rb)?;
        let variables = variable_table(&layout, &nominals, rb, free.body().effects().gravity);
        let mut parameters = vec![0.0; layout.n_parameters()];
        let mut inputs = vec![0.0; layout.n_inputs()];
        for v in &variables {
            match (v.slot, v.start) {
                (Slot::Parameter(p), Some(s)) => parameters[p] = s,
                (Slot::Input(i), Some(s)) => inputs[i] = s,
                _ => {}
            }
        }
        let mut initial = ModelState { time: 0.0, x: vec![0.0; layout.n_x()], parameters, inputs };
        initial.x = start_states(&layout, &initial.parameters);
        let arrays = Arrays::of(&variables);
        let value_references = variables.iter().map(|v| (v.slot, v.value_reference)).collect();
        Ok(Model {
            free,
            patches,
            t_ref,
            layout,
            variables,
            arrays,
            value_references,
            nominals,
            state: initial.clone(),
            initial,
        })
    }

    pub fn layout(&self) -> &Layout {
        &self.layout
    }
    /// The free body whose ODE this model integrates.
    pub fn free_body(&self) -> &FreeBody {
        &self.free
    }
    /// Reference temperature T_ref, K.
    pub fn reference_temperature(&self) -> f64 {
        self.t_ref
    }
    /// The variable table; `variables()[vr]` has value reference `vr`.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }
    /// The value reference of the variable in `slot`.
    pub fn value_reference(&self, slot: Slot) -> Option<u32> {
        self.value_references.get(&slot).copied()
    }
    /// The variables grouped into FMI 3 arrays (vectors, matrices, modal coordinates).
    pub fn arrays(&self) -> &Arrays {
        &self.arrays
    }
    pub fn n_states(&self) -> usize {
        self.layout.n_x()
    }
    /// Nominal values of the continuous states (all positive).
    pub fn nominals(&self) -> &[f64] {
        &self.nominals
    }
    pub fn time(&self) -> f64 {
        self.state.time
    }
    pub fn set_time(&mut self, t: f64) {
        self.state.time = t;
    }
    pub fn states(&self) -> &[f64] {
        &self.state.x
    }
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), String> {
        if x.len() != self.layout.n_x() {
            return Err(format!("{} states given, the model has {}", x.len(), self.layout.n_x()));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!("state {} ({}) is not finite: {}", i, self.variables[i].name, x[i]));
        }
        self.state.x.copy_from_slice(x);
        Ok(())
    }
    pub fn inputs(&self) -> &[f64] {
        &self.state.inputs
    }
    pub fn parameters(&self) -> &[f64] {
        &self.state.parameters
    }
    /// The Co-Simulation internal step, s.
    pub fn internal_step(&self) -> f64 {
        self.state.parameters[self.layout.p_step()]
    }
    /// Whether the body was reduced with the gravity effect: only then has the model the
    /// parameters `g[1..3]`, and only then does gravity act.
    pub fn has_gravity(&self) -> bool {
        self.free.body().effects().gravity
    }
    /// The gravitational acceleration, global, m/s² (zero without [`Model::has_gravity`]).
    pub fn gravity(&self) -> Vector3<f64> {
        let g = self.layout.p_gravity();
        Vector3::from_column_slice(&self.state.parameters[g..g + 3])
    }

    /// Back to the state right after construction (start values of all variables).
    pub fn reset(&mut self) {
        self.state = self.initial.clone();
    }
    pub fn snapshot(&self) -> ModelState {
        self.state.clone()
    }
    pub fn restore(&mut self, s: &ModelState) -> Result<(), String> {
        let l = &self.layout;
        if s.x.len() != l.n_x() || s.parameters.len() != l.n_parameters() || s.inputs.len() != l.n_inputs() {
            return Err("FMU state belongs to a model of another size".into());
        }
        self.state = s.clone();
        Ok(())
    }

    /// Recompute the states from their start parameters (initialization), normalising θ
    /// when it is not zero. [`Model::check_start`] rejects a zero θ.
    pub fn apply_start_values(&mut self) {
        self.state.x = start_states(&self.layout, &self.state.parameters);
    }
    /// Check the start values are a valid configuration.
    pub fn check_start(&self) -> Result<(), String> {
        let p = &self.state.parameters;
        let n = (p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]).sqrt();
        if !(n > 1e-12) {
            return Err("theta0 (the initial Euler parameters) is zero: no orientation".into());
        }
        Ok(())
    }

    /// The value of a variable (derivatives and outputs are computed from the states).
    pub fn get_real(&self, vr: u32) -> Result<f64, String> {
        let mut out = [0.0];
        self.get_reals(&[vr], &mut out)?;
        Ok(out[0])
    }

    /// Values of several variables; derivatives and outputs are evaluated once per call.
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        let mut der: Option<Vec<f64>> = None;
        let mut outs: Option<Vec<f64>> = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let var = self.variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
            out[k] = match var.slot {
                Slot::State(i) => self.state.x[i],
                Slot::Parameter(i) => self.state.parameters[i],
                Slot::Input(i) => self.state.inputs[i],
                Slot::Derivative(i) => {
                    if der.is_none() {
                        let mut d = vec![0.0; self.layout.n_x()];
                        self.derivatives(&mut d)?;
                        der = Some(d);
                    }
                    der.as_ref().map_or(0.0, |d| d[i])
                }
                Slot::Output(i) => {
                    if outs.is_none() {
                        outs = Some(self.outputs_of(&self.state.x, &self.state.inputs)?);
                    }
                    outs.as_ref().map_or(0.0, |o| o[i])
                }
            };
        }
        Ok(())
    }

    /// Set a parameter or input (the FMI layer decides *when* a variable may be set).
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let layout = self.layout;
        let var = self.variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        if !value.is_finite() {
            return Err(format!("{} = {value}: not a finite number", var.name));
        }
        match var.slot {
            Slot::Parameter(p) => {
                if p == layout.p_step() && !(value > 0.0) {
                    return Err(format!("{} = {value}: the internal step must be positive", var.name));
                }
                self.state.parameters[p] = value;
            }
            Slot::Input(i) => self.state.inputs[i] = value,
            _ => return Err(format!("{} is not settable (it is computed by the model)", var.name)),
        }
        Ok(())
    }

    /// The free-body inputs for the FMI input vector `u` and the gravity parameter.
    fn free_inputs(&self, u: &[f64]) -> Result<FreeInputs, String> {
        let l = &self.layout;
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(format!("input {} is not finite: {}", self.input_name(i), u[i]));
        }
        let v3 = |o: usize| Vector3::new(u[o], u[o + 1], u[o + 2]);
        let forces = (0..l.n_markers).map(|k| v3(INPUTS_PER_MARKER * k)).collect();
        let moments = (0..l.n_markers).map(|k| v3(INPUTS_PER_MARKER * k + 3)).collect();
        let mut thermal = ThermalInputs::zeros(self.free.thermal());
        for (j, &(kind, k)) in self.patches.iter().enumerate() {
            let v = u[l.u_patch0() + j];
            match kind {
                PatchKind::Temperature => thermal.patch_temperature_rise[k] = v - self.t_ref,
                PatchKind::HeatFlux => thermal.flux[k] = v,
                PatchKind::Convection => thermal.ambient_rise[k] = v - self.t_ref,
            }
        }
        Ok(FreeInputs { forces, moments, thermal, gravity: self.gravity() })
    }

    fn input_name(&self, i: usize) -> &str {
        self.variables.iter().find(|v| v.slot == Slot::Input(i)).map_or("?", |v| v.name.as_str())
    }

    /// ẋ at the current time, states and inputs.
    pub fn derivatives(&self, out: &mut [f64]) -> Result<(), String> {
        self.derivatives_of(&self.state.x, &self.state.inputs, out)
    }

    /// ẋ = f(x, u) for any state vector `x` and inputs `u` ([`FreeBody::derivatives`]).
    pub fn derivatives_of(&self, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), String> {
        if out.len() != self.layout.n_x() {
            return Err(format!("{} derivatives requested, the model has {}", out.len(), self.layout.n_x()));
        }
        let inputs = self.free_inputs(u)?;
        let t = self.state.time;
        let xd = self.free.derivatives(t, x, &inputs).map_err(|e| format!("{e} at t = {t}"))?;
        if let Some(i) = xd.iter().position(|v| !v.is_finite()) {
            return Err(format!("derivative of {} is not finite at t = {t}", self.variables[i].name));
        }
        out.copy_from_slice(xd.as_slice());
        Ok(())
    }

    /// All outputs for a state vector and inputs: per marker position, velocity, rotation
    /// matrix (marker → global, row-major) and angular velocity (global); then the mid-span
    /// deflection (body y, z), the elongation, and T_max and T_mean.
    pub fn outputs_of(&self, x: &[f64], u: &[f64]) -> Result<Vec<f64>, String> {
        let inputs = self.free_inputs(u)?;
        let p_t = self.free.p_t(x, &inputs.thermal).map_err(|e| e.to_string())?;
        let c = self.free.config(x, p_t.as_slice());
        let body = self.free.body();
        let mut o = Vec::with_capacity(self.layout.n_outputs());
        for k in 0..self.layout.n_markers {
            let mk = body.marker(k, &c);
            o.extend(mk.position.iter());
            o.extend(mk.velocity.iter());
            for i in 0..3 {
                for j in 0..3 {
                    o.push(mk.rotation[(i, j)]);
                }
            }
            o.extend(mk.angular_velocity.iter());
        }
        o.extend(body.midspan_deflection(&c));
        o.push(body.elongation(&c));
        let (t_max, t_mean) = body.temperature_summary(p_t.as_slice());
        o.push(t_max);
        o.push(t_mean);
        Ok(o)
    }

    /// Inputs of the prescribed-temperature patches (they enter p_T directly, so whatever
    /// depends on p_T depends on them without delay).
    fn temperature_input_deps(&self) -> Vec<Dep> {
        let u0 = self.layout.u_patch0();
        self.patches
            .iter()
            .enumerate()
            .filter(|(_, (k, _))| *k == PatchKind::Temperature)
            .map(|(j, _)| Dep::Input(u0 + j))
            .collect()
    }

    /// Whether the displacement field depends on p_T (thermally induced deformation).
    fn thermal_deformation(&self) -> bool {
        let e = self.free.body().effects();
        e.heat_conduction && e.thermal_expansion
    }

    /// Structural dependencies of the derivative of state `i`.
    pub fn derivative_deps(&self, i: usize) -> Vec<Dep> {
        let l = &self.layout;
        let v0 = l.v0();
        if i < 3 {
            vec![Dep::State(v0 + i)]
        } else if i < 7 {
            (3..7).chain(v0 + 3..v0 + 6).map(Dep::State).collect()
        } else if i < l.n_q() {
            vec![Dep::State(v0 + 6 + (i - 7))]
        } else if i < l.z0() {
            // v̇: every state, every input, and gravity when it acts.
            let mut d: Vec<Dep> = (0..l.n_x()).map(Dep::State).collect();
            d.extend((0..l.n_inputs()).map(Dep::Input));
            if self.has_gravity() {
                d.extend((l.p_gravity()..l.p_gravity() + 3).map(Dep::Parameter));
            }
            d
        } else {
            // ż: the thermal states and the patch inputs (the heat equation is linear and
            // decoupled from the mechanics).
            let mut d: Vec<Dep> = (l.z0()..l.n_x()).map(Dep::State).collect();
            d.extend((l.u_patch0()..l.n_inputs()).map(Dep::Input));
            d
        }
    }

    /// Structural dependencies of output `o`. No output depends on a force or moment
    /// input (no direct feedthrough, so an external loop has no algebraic loop). Kinematic
    /// and deformation outputs depend on the states and, when thermal expansion is on, on
    /// the prescribed patch temperatures (through p_T); temperature outputs on z and the
    /// prescribed patch temperatures.
    pub fn output_deps(&self, o: usize) -> Vec<Dep> {
        let l = &self.layout;
        let thermal: Vec<Dep> = (l.z0()..l.n_x()).map(Dep::State).chain(self.temperature_input_deps()).collect();
        let mut d: Vec<Dep> = if o < l.o_body0() {
            let within = o % OUTPUTS_PER_MARKER;
            let position_level = (0..3).contains(&within) || (6..15).contains(&within);
            let n = if position_level { l.n_q() } else { l.n_q() + l.n_v() };
            (0..n).map(Dep::State).collect()
        } else if o < l.o_body0() + 3 {
            // Deflection and elongation: the body-frame deformation, p_f and p_T.
            (7..l.n_q()).map(Dep::State).collect()
        } else {
            return thermal;
        };
        if self.thermal_deformation() {
            d.extend(thermal);
        }
        d
    }

    /// The start parameters that determine state `i` at initialization.
    pub fn start_parameters_of_state(&self, i: usize) -> Vec<usize> {
        if (3..7).contains(&i) { (3..7).collect() } else { vec![i] }
    }

    /// Directional derivative Σ_j ∂unknown/∂known_j · dv_j of derivatives/outputs with
    /// respect to states/inputs, by central differences (error O(ε²) relative to the
    /// nominal scale, ε = 1e-6).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let mut scale: f64 = 0.0;
        for (&vr, &d) in knowns.iter().zip(dv) {
            let var = self.variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
            if !matches!(var.slot, Slot::State(_) | Slot::Input(_)) {
                return Err(format!(
                    "{}: directional derivatives are with respect to states and inputs only",
                    var.name
                ));
            }
            if !d.is_finite() {
                return Err(format!("seed for {} is not finite", var.name));
            }
            scale = scale.max(d.abs() / var.nominal.unwrap_or(1.0));
        }
        for &vr in unknowns {
            let var = self.variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
            if !matches!(var.slot, Slot::Derivative(_) | Slot::Output(_)) {
                return Err(format!("{}: directional derivatives are of derivatives and outputs only", var.name));
            }
        }
        if scale == 0.0 {
            out.iter_mut().for_each(|v| *v = 0.0);
            return Ok(());
        }
        let eps = 1e-6 / scale;
        let saved = self.state.clone();
        let mut plus = vec![0.0; unknowns.len()];
        let mut minus = vec![0.0; unknowns.len()];
        for (sign, buf) in [(1.0, &mut plus), (-1.0, &mut minus)] {
            for (&vr, &d) in knowns.iter().zip(dv) {
                match self.variables[vr as usize].slot {
                    Slot::State(i) => self.state.x[i] += sign * eps * d,
                    Slot::Input(i) => self.state.inputs[i] += sign * eps * d,
                    _ => {}
                }
            }
            let r = self.get_reals(unknowns, buf);
            self.state = saved.clone();
            r?;
        }
        for k in 0..unknowns.len() {
            out[k] = (plus[k] - minus[k]) / (2.0 * eps);
        }
        Ok(())
    }

    /// Advance from the current time by `h` with the implicit integrator (see
    /// [`Model::integrate`]); on failure the state is left unchanged.
    pub fn do_step(&mut self, h: f64) -> Result<(), String> {
        if !(h >= 0.0) || !h.is_finite() {
            return Err(format!("communication step {h} is not a non-negative number"));
        }
        let saved = self.state.clone();
        let r = self.integrate(h);
        if r.is_err() {
            self.state = saved;
        }
        r
    }

    /// Fixed internal steps of [`Model::internal_step`] with the 2-stage L-stable SDIRK
    /// (Alexander, order 2, stiffly accurate); the last step is shortened to land exactly
    /// on t + h. A step whose Newton iteration fails is halved (up to 10 times).
    fn integrate(&mut self, h: f64) -> Result<(), String> {
        let t0 = self.state.time;
        let t_end = t0 + h;
        let h_int = self.internal_step();
        let n = ((h / h_int) - 1e-9).ceil().max(0.0) as u64;
        for k in 0..n {
            let t = t0 + k as f64 * h_int;
            let t_next = if k + 1 == n { t_end } else { t0 + (k + 1) as f64 * h_int };
            self.step_halving(t, t_next - t)?;
            self.state.time = t_next;
        }
        self.state.time = t_end;
        Ok(())
    }

    /// One internal step of `dt` from time `t`, split in 2, 4, … equal pieces while Newton
    /// fails.
    fn step_halving(&mut self, t: f64, dt: f64) -> Result<(), String> {
        let start = self.state.x.clone();
        let mut pieces = 1u32;
        loop {
            let sub = dt / pieces as f64;
            let mut result = Ok(());
            for _ in 0..pieces {
                match self.sdirk_step(sub) {
                    Ok(x) => self.state.x = x,
                    Err(e) => {
                        result = Err(e);
                        break;
                    }
                }
            }
            match result {
                Ok(()) => return Ok(()),
                Err(e) if pieces >= 1024 => {
                    self.state.x = start;
                    return Err(format!("implicit integrator: {e} at t = {t} even with step {sub:e}"));
                }
                Err(_) => {
                    self.state.x = start.clone();
                    pieces *= 2;
                }
            }
        }
    }

    /// One SDIRK2 step of size `dt` from the current state (a fresh Newton matrix every
    /// step); returns the new state with θ projected back to unit norm.
    fn sdirk_step(&self, dt: f64) -> Result<Vec<f64>, String> {
        struct Frozen<'a>(&'a Model);
        impl Ode for Frozen<'_> {
            fn rate(&mut self, _: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
                self.0.derivatives_of(y, &self.0.state.inputs, dy)
            }
        }
        let mut x = self.state.x.clone();
        Sdirk2::new(0).step(&mut Frozen(self), self.state.time, dt, &mut x, &self.nominals)?;
        self.free.normalize(&mut x);
        Ok(x)
    }
}

/// States from their start parameters (θ normalised when nonzero).
fn start_states(layout: &Layout, parameters: &[f64]) -> Vec<f64> {
    let mut x = parameters[..layout.n_x()].to_vec();
    let n = (x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]).sqrt();
    if n > 1e-12 {
        for v in &mut x[3..7] {
            *v /= n;
        }
    }
    x
}

/// Positive nominals of all states. Structural coordinates: for `p_i` the body's RMS
/// displacement per unit coordinate is √(M_pp,ii / m), so `p_i` of the characteristic
/// amplitude δ is δ √(m / M_pp,ii); its rate is that times the mode's frequency
/// √(K_ii / M_ii), with K_ii = −∂h_i/∂p_i by a finite difference (the reference angular speed
/// when the mode has no stiffness). Thermal states: the value whose field B_TT,i has a peak
/// nodal rise of [`nominal::TEMPERATURE`].
fn state_nominals(free: &FreeBody, rb: &ReducedBody) -> Result<Vec<f64>, String> {
    let l = free.layout();
    let body = free.body();
    let mut nom = vec![0.0; l.n];
    nom[l.r..l.r + 3].fill(nominal::POSITION);
    nom[l.theta..l.theta + 4].fill(nominal::EULER);
    nom[l.r_dot..l.r_dot + 3].fill(nominal::SPEED);
    nom[l.omega..l.omega + 3].fill(nominal::ANGULAR_SPEED);
    if l.n_f > 0 {
        let zeros = vec![0.0; l.n_f];
        let p_t = vec![0.0; body.n_t()];
        let c = Config::undeformed_at_rest(&zeros, &p_t);
        let m = body.mass_matrix(&c);
        let h0 = body.forces(&c, &Vector3::zeros());
        let mass = body.mass();
        for i in 0..l.n_f {
            let m_ii = m[(6 + i, 6 + i)];
            if !(m_ii > 0.0) || !(mass > 0.0) {
                return Err(format!("body: modal mass of p_f[{}] is {m_ii}, total mass {mass}", i + 1));
            }
            let p_nom = nominal::DISPLACEMENT * (mass / m_ii).sqrt();
            let mut p = zeros.clone();
            let d = 1e-3 * p_nom;
            p[i] = d;
            let cp = Config { p_f: &p, ..c };
            let k_ii = -(body.forces(&cp, &Vector3::zeros())[6 + i] - h0[6 + i]) / d;
            let omega = if k_ii > 0.0 && k_ii.is_finite() { (k_ii / m_ii).sqrt() } else { nominal::ANGULAR_SPEED };
            nom[l.p_f + i] = p_nom;
            nom[l.p_f_dot + i] = p_nom * omega;
        }
    }
    let temp = &rb.field.temperature;
    for i in 0..l.n_z {
        let peak = if i < temp.ncols() { temp.column(i).amax() } else { 0.0 };
        nom[l.z + i] = if peak > 0.0 && peak.is_finite() { nominal::TEMPERATURE / peak } else { nominal::TEMPERATURE };
    }
    if let Some(i) = nom.iter().position(|v| !(*v > 0.0 && v.is_finite())) {
        return Err(format!("nominal of state {i} is {} (must be positive)", nom[i]));
    }
    Ok(nom)
}

/// The variable table: states, derivatives, parameters, inputs, outputs (in value-reference
/// order). Names follow the structured naming convention (modelDescription/README.md).
fn variable_table(l: &Layout, nominals: &[f64], rb: &ReducedBody, gravity_on: bool) -> Vec<Variable> {
    // (name, unit, description) of each state.
    let mut states: Vec<(String, &'static str, &'static str, String)> = Vec::new();
    for i in 0..3 {
        states.push((idx("R", i), "m", "m/s", format!("frame origin R, global axis {}", i + 1)));
    }
    for i in 0..4 {
        states.push((idx("theta", i), "1", "1/s", format!("Euler parameter θ_{i} (θ_0 scalar), body → global")));
    }
    for i in 0..l.n_f {
        states.push((idx("p_f", i), "1", "1/s", format!("structural coordinate p_f,{}", i + 1)));
    }
    for i in 0..3 {
        states.push((idx("R_dot", i), "m/s", "m/s2", format!("frame velocity Ṙ, global axis {}", i + 1)));
    }
    for i in 0..3 {
        states.push((idx("omega", i), "rad/s", "rad/s2", format!("angular velocity ω̄, body axis {}", i + 1)));
    }
    for i in 0..l.n_f {
        states.push((idx("p_f_dot", i), "1/s", "1/s2", format!("structural velocity ṗ_f,{}", i + 1)));
    }
    for i in 0..l.n_z {
        states.push((
            idx("z", i),
            "1",
            "1/s",
            format!("thermal state z_{} = p_T,{} + (G p_c)_{} (temperature rise coordinate)", i + 1, i + 1, i + 1),
        ));
    }
    debug_assert_eq!(states.len(), l.n_x());

    let mut vars = Vec::new();
    let push = |vars: &mut Vec<Variable>,
                name: String,
                causality,
                variability,
                initial,
                start,
                nominal,
                description: String,
                unit: Option<&'static str>,
                slot| {
        let value_reference = vars.len() as u32;
        vars.push(Variable {
            name,
            value_reference,
            causality,
            variability,
            initial,
            start,
            nominal,
            description,
            unit,
            slot,
        });
    };
    use Causality::*;
    use Variability::*;
    for (i, (name, unit, _, d)) in states.iter().enumerate() {
        push(
            &mut vars,
            name.clone(),
            Local,
            Continuous,
            Some(Initial::Calculated),
            None,
            Some(nominals[i]),
            d.clone(),
            Some(*unit),
            Slot::State(i),
        );
    }
    for (i, (name, _, dunit, d)) in states.iter().enumerate() {
        push(
            &mut vars,
            format!("der({name})"),
            Local,
            Continuous,
            Some(Initial::Calculated),
            None,
            None,
            format!("derivative of {d}"),
            Some(*dunit),
            Slot::Derivative(i),
        );
    }
    // Start values of the states, in state order: `R0[1]`, `theta0[1]`, ...
    for (i, (name, unit, _, d)) in states.iter().enumerate() {
        let (base, rest) = name.split_once('[').unwrap_or((name.as_str(), ""));
        let start = if i == 3 { 1.0 } else { 0.0 };
        push(
            &mut vars,
            format!("{base}0[{rest}"),
            Parameter,
            Fixed,
            Some(Initial::Exact),
            Some(start),
            None,
            format!("initial {d}"),
            Some(*unit),
            Slot::Parameter(i),
        );
    }
    // Gravity only where it acts: a body reduced without the gravity effect has no weight
    // term, so a `g` there would be a parameter that changes nothing.
    let g = [0.0, 0.0, -9.81];
    for i in (0..3).filter(|_| gravity_on) {
        push(
            &mut vars,
            idx("g", i),
            Parameter,
            Fixed,
            Some(Initial::Exact),
            Some(g[i]),
            None,
            format!("gravitational acceleration, global axis {}", i + 1),
            Some("m/s2"),
            Slot::Parameter(l.p_gravity() + i),
        );
    }
    push(
        &mut vars,
        "solver.step".into(),
        Parameter,
        Fixed,
        Some(Initial::Exact),
        Some(1e-3),
        None,
        "Co-Simulation: internal step of the implicit integrator (SDIRK2), s".into(),
        Some("s"),
        Slot::Parameter(l.p_step()),
    );
    for k in 0..l.n_markers {
        for i in 0..3 {
            push(
                &mut vars,
                format!("marker[{}].force[{}]", k + 1, i + 1),
                Input,
                Continuous,
                None,
                Some(0.0),
                None,
                format!("force on marker {}, global axis {}", k + 1, i + 1),
                Some("N"),
                Slot::Input(INPUTS_PER_MARKER * k + i),
            );
        }
        for i in 0..3 {
            push(
                &mut vars,
                format!("marker[{}].moment[{}]", k + 1, i + 1),
                Input,
                Continuous,
                None,
                Some(0.0),
                None,
                format!("moment on marker {}, global axis {}", k + 1, i + 1),
                Some("N.m"),
                Slot::Input(INPUTS_PER_MARKER * k + 3 + i),
            );
        }
    }
    let t_ref = rb.material.reference_temperature;
    for (j, p) in rb.patches.iter().enumerate() {
        let (what, start, unit, desc) = match p.kind {
            PatchKind::Temperature => {
                ("temperature", t_ref, "K", format!("prescribed temperature of patch `{}` (absolute)", p.name))
            }
            PatchKind::HeatFlux => ("flux", 0.0, "W/m2", format!("heat flux into patch `{}`", p.name)),
            PatchKind::Convection => (
                "ambient",
                t_ref,
                "K",
                format!("ambient temperature of the convection on patch `{}` (absolute)", p.name),
            ),
        };
        push(
            &mut vars,
            format!("patch.{}.{what}", p.name),
            Input,
            Continuous,
            None,
            Some(start),
            None,
            desc,
            Some(unit),
            Slot::Input(l.u_patch0() + j),
        );
    }
    for k in 0..l.n_markers {
        let o = OUTPUTS_PER_MARKER * k;
        let m = k + 1;
        let out = |vars: &mut Vec<Variable>, name: String, desc: String, unit, j| {
            push(
                vars,
                name,
                Output,
                Continuous,
                Some(Initial::Calculated),
                None,
                None,
                desc,
                Some(unit),
                Slot::Output(o + j),
            );
        };
        for i in 0..3 {
            out(
                &mut vars,
                format!("marker[{m}].position[{}]", i + 1),
                format!("position of marker {m}, global axis {}", i + 1),
                "m",
                i,
            );
        }
        for i in 0..3 {
            out(
                &mut vars,
                format!("marker[{m}].velocity[{}]", i + 1),
                format!("velocity of marker {m}, global axis {}", i + 1),
                "m/s",
                3 + i,
            );
        }
        for i in 0..3 {
            for j in 0..3 {
                out(
                    &mut vars,
                    format!("marker[{m}].rotation[{},{}]", i + 1, j + 1),
                    format!("rotation matrix marker {m} → global, row {} column {}", i + 1, j + 1),
                    "1",
                    6 + 3 * i + j,
                );
            }
        }
        for i in 0..3 {
            out(
                &mut vars,
                format!("marker[{m}].angular_velocity[{}]", i + 1),
                format!("angular velocity of marker {m}, global axis {}", i + 1),
                "rad/s",
                15 + i,
            );
        }
    }
    let o = l.o_body0();
    let body_out = |vars: &mut Vec<Variable>, name: &str, desc: &str, unit, j| {
        push(
            vars,
            name.into(),
            Output,
            Continuous,
            Some(Initial::Calculated),
            None,
            None,
            desc.into(),
            Some(unit),
            Slot::Output(o + j),
        );
    };
    body_out(
        &mut vars,
        "body.midspan_deflection[1]",
        "mid-span deflection relative to the chord of the first two interfaces, body y",
        "m",
        0,
    );
    body_out(
        &mut vars,
        "body.midspan_deflection[2]",
        "mid-span deflection relative to the chord of the first two interfaces, body z",
        "m",
        1,
    );
    body_out(&mut vars, "body.elongation", "change of the distance between the first two interfaces", "m", 2);
    body_out(&mut vars, "body.T_max", "maximum nodal temperature", "K", 3);
    body_out(&mut vars, "body.T_mean", "heat-capacity-weighted mean temperature", "K", 4);
    vars
}
