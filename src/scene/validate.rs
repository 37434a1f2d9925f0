//! Semantic validation of a parsed scene: the checks the TOML schema cannot express
//! (positive lengths, material sanity, signal tables, unique names, consistent effects,
//! solver settings). Every issue names the key path and what was expected; all issues of a
//! scene are collected, not just the first.

use super::effects::{EffectStatus, unmet_prerequisite};
use super::{
    BoxRegion, Effect, Effects, FaceSelection, FrameSpec, MechanismSpec, MeshSource, OutputSettings, PatchLoad, Scene,
    Signal, SolverSettings,
};

/// One problem: the key path (e.g. `body.patches[0].load.temperature.time`) and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Issue {
    pub key: String,
    pub message: String,
}

/// All issues of `scene` (empty when it is valid).
pub(super) fn issues(scene: &Scene) -> Vec<Issue> {
    let mut c = Checker::default();
    c.scene(scene);
    c.issues
}

/// The most nodes a generated mesh may have (its upper estimate): some 6e6 structural dofs.
const MAX_NODES: f64 = 2e6;

/// The most fixed-interface modes of each family a scene may ask for.
const MAX_MODES: usize = 1000;

#[derive(Default)]
pub(super) struct Checker {
    pub issues: Vec<Issue>,
}

/// What a signal's values must be.
#[derive(Clone, Copy)]
enum SignalKind {
    /// Absolute temperature, K: finite and > 0.
    AbsoluteTemperature,
    /// Any finite number, in this unit.
    Finite(&'static str),
}

impl Checker {
    pub(super) fn fail(&mut self, key: impl Into<String>, message: impl Into<String>) {
        self.issues.push(Issue { key: key.into(), message: message.into() });
    }

    pub(super) fn finite(&mut self, key: &str, v: f64, what: &str) -> bool {
        if v.is_finite() {
            true
        } else {
            self.fail(key, format!("expected a finite number ({what}), got {v}"));
            false
        }
    }

    pub(super) fn positive(&mut self, key: &str, v: f64, what: &str) {
        if self.finite(key, v, what) && v <= 0.0 {
            self.fail(key, format!("expected a positive number ({what}), got {v}"));
        }
    }

    /// 0 < v ≤ max, named by the key's last part ("expected 0 < newton_rtol <= 1e-3").
    pub(super) fn positive_at_most(&mut self, key: &str, v: f64, what: &str, max: f64) {
        if self.finite(key, v, what) && !(v > 0.0 && v <= max) {
            let name = key.rsplit('.').next().unwrap_or(key);
            self.fail(key, format!("expected 0 < {name} <= {max:e} ({what}), got {v}"));
        }
    }

    pub(super) fn non_negative(&mut self, key: &str, v: f64, what: &str) {
        if self.finite(key, v, what) && v < 0.0 {
            self.fail(key, format!("expected a number >= 0 ({what}), got {v}"));
        }
    }

    pub(super) fn count(&mut self, key: &str, n: usize, what: &str) {
        if n == 0 {
            self.fail(key, format!("expected at least 1 ({what}), got 0"));
        }
    }

    pub(super) fn vec3(&mut self, key: &str, v: &[f64; 3], what: &str) {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), *x, what);
        }
    }

    pub(super) fn name(&mut self, key: &str, name: &str) {
        if name.trim().is_empty() {
            self.fail(key, "expected a non-empty name");
        }
    }

    pub(super) fn unique_names<'a>(&mut self, list: &str, names: impl Iterator<Item = &'a str>) {
        let mut seen: Vec<&str> = Vec::new();
        for (i, n) in names.enumerate() {
            if let Some(j) = seen.iter().position(|&s| s == n) {
                self.fail(
                    format!("{list}[{i}].name"),
                    format!("expected a unique name, but `{n}` is also {list}[{j}].name"),
                );
            }
            seen.push(n);
        }
    }

    /// The scene's `name`: an identifier (the FMU's model identifier, the output folder).
    pub(super) fn scene_name(&mut self, name: &str) {
        let ident = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ident {
            self.fail(
                "name",
                format!(
                    "expected a name of letters, digits and `_` starting with a letter (it is the FMU's \
                     model identifier and the output folder name), got `{name}`"
                ),
            );
        }
    }

    fn scene(&mut self, s: &Scene) {
        self.scene_name(&s.name);
        self.mesh(&s.body.graded_mesh());
        self.material(s);
        self.interfaces(s);
        self.patches(s);
        self.mechanism(s);
        if let Some(g) = &s.loads.gravity {
            self.vec3("loads.gravity", g, "m/s²");
        }
        self.reduction_and_effects(s);
        self.solver(&s.solver);
        self.output(&s.output);
    }

    pub(super) fn output(&mut self, o: &OutputSettings) {
        if o.every == 0 {
            self.fail("output.every", "expected at least 1 (write a history row every this many steps), got 0");
        }
        if o.vtk && o.vtk_frames == 0 {
            self.fail("output.vtk_frames", "expected at least 1 frame when output.vtk = true, got 0");
        }
    }

    fn mesh(&mut self, m: &MeshSource) {
        // An upper estimate of the generated mesh's node count, checked before anything is
        // built: a count of a million divisions would otherwise fail only after a minute, as
        // a failed allocation.
        let estimate = |cells: f64, per_cell: f64| cells * per_cell;
        // A graded bar's layer count (the refinement's own errors at its key).
        let mut graded = |length: f64, layers: usize, refine: &Option<crate::fe::AxialRefinement>| -> usize {
            match refine {
                Some(r) if length.is_finite() && length > 0.0 && layers > 0 => {
                    match crate::fe::axial_layer_count(length, layers, Some(r)) {
                        Ok(n) => n,
                        Err(e) => {
                            self.fail("body.mesh.refine", e.to_string());
                            layers
                        }
                    }
                }
                _ => layers,
            }
        };
        let (nodes, key) = match m {
            MeshSource::BoxBar { length, divisions: [x, y, z], refine, .. } => {
                let x = graded(*length, *x, refine);
                (estimate((x as f64 + 1.0) * (*y as f64 + 1.0) * (*z as f64 + 1.0), 4.0), "body.mesh.divisions")
            }
            MeshSource::RoundBar { length, axial_divisions, section_divisions, refine, .. } => {
                let n = *section_divisions as f64;
                let layers = graded(*length, *axial_divisions, refine);
                let (section, axial) = (12.0 * n * n + 8.0 * n + 1.0, layers as f64 + 1.0);
                // Named at the larger factor, where the typo most likely is.
                let key = if section > axial { "body.mesh.section_divisions" } else { "body.mesh.axial_divisions" };
                (estimate(section * axial, 4.0), key)
            }
            MeshSource::Gmsh { .. } => (0.0, ""),
        };
        if nodes > MAX_NODES {
            self.fail(
                key,
                format!(
                    "the generated mesh would have up to {nodes:.1e} nodes, more than {MAX_NODES:.0e} (its reduction would \
                     need tens of GB): use fewer divisions"
                ),
            );
        }
        match m {
            MeshSource::BoxBar { length, width, height, divisions, .. } => {
                self.positive("body.mesh.length", *length, "bar length, m");
                self.positive("body.mesh.width", *width, "bar width, m");
                self.positive("body.mesh.height", *height, "bar height, m");
                for (i, d) in divisions.iter().enumerate() {
                    self.count(&format!("body.mesh.divisions[{i}]"), *d, "element count");
                }
            }
            MeshSource::RoundBar { length, radius, axial_divisions, section_divisions, .. } => {
                self.positive("body.mesh.length", *length, "bar length, m");
                self.positive("body.mesh.radius", *radius, "bar radius, m");
                self.count("body.mesh.axial_divisions", *axial_divisions, "element layers along the axis");
                self.count("body.mesh.section_divisions", *section_divisions, "cross-section refinement");
            }
            MeshSource::Gmsh { path } => {
                if path.trim().is_empty() {
                    self.fail("body.mesh.path", "expected the path of a Gmsh 4.1 .msh file, got an empty string");
                }
            }
        }
    }

    fn material(&mut self, s: &Scene) {
        let m = &s.body.material;
        let k = "body.material";
        self.positive(&format!("{k}.youngs_modulus"), m.youngs_modulus, "Young's modulus E, Pa");
        if self.finite(&format!("{k}.poisson_ratio"), m.poisson_ratio, "Poisson's ratio")
            && !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5)
        {
            self.fail(
                format!("{k}.poisson_ratio"),
                format!("expected -1 < ν < 0.5 (a stable isotropic solid), got {}", m.poisson_ratio),
            );
        }
        self.positive(&format!("{k}.density"), m.density, "density ρ, kg/m³");
        self.positive(&format!("{k}.conductivity"), m.conductivity, "thermal conductivity k, W/(m K)");
        self.positive(&format!("{k}.specific_heat"), m.specific_heat, "specific heat c, J/(kg K)");
        self.finite(&format!("{k}.expansion"), m.expansion, "expansion coefficient α, 1/K");
        self.positive(
            &format!("{k}.reference_temperature"),
            m.reference_temperature,
            "absolute reference temperature T_ref, K",
        );
        // Far outside any solid's range a constant is a typo, and it would fail only late,
        // as a residual of inf after minutes of eigensolver (the bounds are some 10× beyond
        // the stiffest, densest, most conductive real materials).
        let bounds = [
            ("youngs_modulus", m.youngs_modulus.abs(), 1e13, "Pa; diamond is 1.2e12"),
            ("density", m.density.abs(), 1e5, "kg/m³; osmium is 2.3e4"),
            ("conductivity", m.conductivity.abs(), 1e5, "W/(m K); diamond is 2.2e3"),
            ("specific_heat", m.specific_heat.abs(), 1e6, "J/(kg K); hydrogen is 1.4e4"),
            ("expansion", m.expansion.abs(), 1e-2, "1/K; plastics are 2e-4"),
            ("reference_temperature", m.reference_temperature.abs(), 1e4, "K"),
        ];
        for (name, v, max, note) in bounds {
            if v.is_finite() && v > max {
                self.fail(format!("{k}.{name}"), format!("expected at most {max:e} ({note}), got {v:e}"));
            }
        }
    }

    fn faces(&mut self, key: &str, f: &FaceSelection) {
        if f.set.trim().is_empty() {
            self.fail(
                format!("{key}.set"),
                "expected the name of a face set (end0, end1, lateral or a Gmsh physical group)",
            );
        }
        if let Some(BoxRegion { min, max }) = &f.within {
            self.vec3(&format!("{key}.within.min"), min, "m");
            self.vec3(&format!("{key}.within.max"), max, "m");
            for i in 0..3 {
                if min[i] > max[i] {
                    self.fail(
                        format!("{key}.within"),
                        format!(
                            "expected min <= max in every component, but min[{i}] = {} > max[{i}] = {}",
                            min[i], max[i]
                        ),
                    );
                }
            }
        }
    }

    fn interfaces(&mut self, s: &Scene) {
        let list = &s.body.interfaces;
        for (i, itf) in list.iter().enumerate() {
            let key = format!("body.interfaces[{i}]");
            self.name(&format!("{key}.name"), &itf.name);
            self.faces(&format!("{key}.faces"), &itf.faces);
            if let Some(m) = &itf.master {
                self.vec3(&format!("{key}.master"), m, "master node position, m");
            }
        }
        self.unique_names("body.interfaces", list.iter().map(|i| i.name.as_str()));
        if s.mechanism.is_some() && list.len() < 2 {
            self.fail(
                "body.interfaces",
                format!(
                    "expected at least two interfaces (the joints of the mechanism attach to them), got {}",
                    list.len()
                ),
            );
        } else if !s.body.rigid {
            let need = match s.body.frame {
                FrameSpec::Chord => 2,
                FrameSpec::FirstInterface => 1,
            };
            if list.len() < need {
                self.fail(
                    "body.interfaces",
                    format!(
                        "expected at least {need} interface{} for body.frame = {:?} (the body frame is built from them), got {}",
                        if need == 1 { "" } else { "s" },
                        s.body.frame,
                        list.len()
                    ),
                );
            }
        }
    }

    /// A signal of finite values in `unit`.
    pub(super) fn finite_signal(&mut self, key: &str, sig: &Signal, unit: &'static str) {
        self.signal(key, sig, SignalKind::Finite(unit));
    }

    fn signal(&mut self, key: &str, sig: &Signal, kind: SignalKind) {
        let check_value = |c: &mut Checker, key: &str, v: f64| match kind {
            SignalKind::AbsoluteTemperature => c.positive(key, v, "absolute temperature, K"),
            SignalKind::Finite(unit) => {
                c.finite(key, v, unit);
            }
        };
        match sig {
            Signal::Constant(v) => check_value(self, key, *v),
            Signal::Table { time, value } => {
                if time.is_empty() {
                    self.fail(format!("{key}.time"), "expected at least one entry in the signal table");
                }
                if time.len() != value.len() {
                    self.fail(
                        key,
                        format!(
                            "expected `time` and `value` of equal length, got {} times and {} values",
                            time.len(),
                            value.len()
                        ),
                    );
                }
                for (i, t) in time.iter().enumerate() {
                    self.finite(&format!("{key}.time[{i}]"), *t, "time, s");
                }
                for w in 1..time.len() {
                    if time[w].is_finite() && time[w - 1].is_finite() && time[w] <= time[w - 1] {
                        self.fail(
                            format!("{key}.time"),
                            format!(
                                "expected strictly increasing times, but time[{w}] = {} follows time[{}] = {}",
                                time[w],
                                w - 1,
                                time[w - 1]
                            ),
                        );
                        break;
                    }
                }
                for (i, v) in value.iter().enumerate() {
                    check_value(self, &format!("{key}.value[{i}]"), *v);
                }
            }
        }
    }

    fn patches(&mut self, s: &Scene) {
        for (i, p) in s.body.patches.iter().enumerate() {
            let key = format!("body.patches[{i}]");
            self.name(&format!("{key}.name"), &p.name);
            self.faces(&format!("{key}.faces"), &p.faces);
            match &p.load {
                PatchLoad::Temperature { temperature } => {
                    self.signal(&format!("{key}.load.temperature"), temperature, SignalKind::AbsoluteTemperature);
                    if s.reduction.thermal_constraint_modes == Some(false) {
                        self.fail(
                            format!("{key}.load"),
                            "a prescribed temperature needs reduction.thermal_constraint_modes = true: the patch \
                             temperature is an interface coordinate of the reduced model, and without the thermal \
                             constraint modes Ψ_TT there is no coordinate to prescribe",
                        );
                    }
                }
                PatchLoad::HeatFlux { flux } => {
                    self.signal(&format!("{key}.load.flux"), flux, SignalKind::Finite("W/m²"));
                }
                PatchLoad::Convection { film_coefficient, ambient } => {
                    self.positive(
                        &format!("{key}.load.film_coefficient"),
                        *film_coefficient,
                        "film coefficient h, W/(m² K)",
                    );
                    self.signal(&format!("{key}.load.ambient"), ambient, SignalKind::AbsoluteTemperature);
                }
            }
        }
        self.unique_names("body.patches", s.body.patches.iter().map(|p| p.name.as_str()));
    }

    fn mechanism(&mut self, s: &Scene) {
        let Some(MechanismSpec::SliderCrank { crank_length, crank_speed, offset, slider_mass, crank_mass }) =
            &s.mechanism
        else {
            return;
        };
        self.positive("mechanism.crank_length", *crank_length, "crank length r, m");
        self.finite("mechanism.crank_speed", *crank_speed, "crank speed, rad/s");
        self.finite("mechanism.offset", *offset, "slider offset e, m");
        if let Some(m) = slider_mass {
            self.positive("mechanism.slider_mass", *m, "slider mass, kg");
        }
        self.positive("mechanism.crank_mass", *crank_mass, "crank mass, kg");
        // The slider position x_s = √(L² − e² − r² + 2 e r sin φ) is real for every crank
        // angle only if L ≥ r + |e|.
        let rod = match &s.body.mesh {
            MeshSource::BoxBar { length, .. } | MeshSource::RoundBar { length, .. } => Some(*length),
            MeshSource::Gmsh { .. } => None,
        };
        if let Some(l) = rod {
            let reach = crank_length + offset.abs();
            if l.is_finite() && reach.is_finite() && l <= reach {
                self.fail(
                    "mechanism.crank_length",
                    format!(
                        "the crank cannot turn a full revolution: the rod length {l} m must exceed \
                         crank_length + |offset| = {reach} m"
                    ),
                );
            }
        }
    }

    fn reduction_and_effects(&mut self, s: &Scene) {
        // A bound, so that a typo (100000) is an error here, not minutes of eigensolver.
        for (key, n) in [
            ("reduction.structural_modes", s.reduction.structural_modes),
            ("reduction.thermal_modes", s.reduction.thermal_modes),
        ] {
            if n > MAX_MODES {
                self.fail(key, format!("expected at most {MAX_MODES} modes, got {n}"));
            }
        }
        self.non_negative("reduction.damping_ratio", s.reduction.damping_ratio, "modal damping ratio ζ");
        for (k, &tau) in s.reduction.thermal_time_scales.iter().flatten().enumerate() {
            self.positive(&format!("reduction.thermal_time_scales[{k}]"), tau, "thermal time scale τ, s");
        }
        // Contradictory forced switches: forced on while a prerequisite is off.
        let report: Vec<EffectStatus> = Effects::report(s);
        for (i, e) in Effect::ALL.into_iter().enumerate() {
            if e.switch(&s.effects) == Some(true) {
                if let Some(unmet) = unmet_prerequisite(e, s, &report[..i]) {
                    self.fail(format!("effects.{}", e.name()), format!("cannot be forced on: {unmet}"));
                }
            }
        }
        if s.effects.thermoelastic_heating == Some(true) {
            self.fail(
                "effects.thermoelastic_heating",
                "thermoelastic heating is not implemented yet: remove the key or set it to false",
            );
        }
        if s.effects.structural_damping == Some(true) && s.reduction.damping_ratio == 0.0 {
            self.fail("effects.structural_damping", "forced on, but reduction.damping_ratio = 0: set a positive ratio");
        }
        if s.effects.gravity == Some(true) && s.loads.gravity.is_none() {
            self.fail("effects.gravity", "forced on, but there is no loads.gravity vector (m/s²) to apply");
        }
        let fx = Effects::resolve(s);
        if fx.heat_conduction && s.reduction.thermal_modes == 0 && s.reduction.thermal_constraint_modes == Some(false) {
            self.fail(
                "reduction.thermal_modes",
                "heat conduction is on, but with thermal_modes = 0 and thermal_constraint_modes = false the \
                 reduced model has no thermal coordinates",
            );
        }
    }

    pub(super) fn solver(&mut self, v: &SolverSettings) {
        self.positive("solver.end_time", v.end_time, "end time, s");
        self.positive("solver.step", v.step, "step size h, s");
        if v.step.is_finite() && v.end_time.is_finite() && v.step > v.end_time && v.end_time > 0.0 {
            self.fail("solver.step", format!("expected step <= end_time = {} s, got {} s", v.end_time, v.step));
        }
        // Beyond 1e9 steps (hours of computing) a step is a typo, not a plan.
        if v.step > 0.0 && v.end_time / v.step > 1e9 {
            self.fail(
                "solver.step",
                format!(
                    "{} s to end_time = {} s is {:.2e} steps, more than 1e9: raise the step or shorten the run",
                    v.step,
                    v.end_time,
                    v.end_time / v.step
                ),
            );
        }
        if self.finite("solver.rho_inf", v.rho_inf, "spectral radius ρ∞") && !(0.0..=1.0).contains(&v.rho_inf) {
            self.fail("solver.rho_inf", format!("expected 0 <= ρ∞ <= 1, got {}", v.rho_inf));
        }
        // Looser than 1e-3 of the step's increment, the Newton error would rival the
        // integrator's own.
        if let Some(rtol) = v.newton_rtol {
            self.positive_at_most("solver.newton_rtol", rtol, "Newton relative tolerance", 1e-3);
        }
        if let Some(atol) = v.newton_atol {
            self.positive_at_most("solver.newton_atol", atol, "Newton absolute tolerance", 1e-6);
        }
    }
}
