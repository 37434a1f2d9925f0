//! The FMU's `documentation/index.html`: what the model is and where it is valid, the scene
//! and reduction it was built from, its fastest eigenvalues with the explicit-solver step
//! limits they imply, and every variable of the model description with its unit and meaning
//! (from the same variable table, [`Model::variables`], and for FMI 3 the same arrays).

use super::FmiVersion;
use super::arrays::Arrays;
use super::core::{Causality, Model, Variable};
use super::description::{array_description, display_unit, escape};
use crate::body::{Body, Config};
use crate::reduction::ReducedBody;
use nalgebra::{Complex, DMatrix};
use std::fmt::Write;

/// RK4's stability limit on the imaginary axis: |λ h| ≤ 2√2 for an undamped oscillation.
pub const RK4_IMAGINARY_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;

/// The fastest eigenvalues of the FMU's ODE linearised at rest (undeformed, at the reference
/// temperature, no motion, no loads). There the heat equation does not depend on the
/// mechanics, so the eigenvalues are those of the structural vibration (the free-floating
/// body's, with its damping) and those of the reduced heat equation; the rigid-body and
/// Euler-parameter ones are zero.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Highest angular frequency of the undamped elastic vibration, rad/s (0 without
    /// structural coordinates): √ of the largest generalized eigenvalue of (K̄_ff, M_eff),
    /// M_eff the structural block of the body's mass matrix with its rigid-body coupling
    /// condensed out (M_ff − M_fr M_rr⁻¹ M_rf: the body floats free, nothing holds its frame).
    pub omega_max: f64,
    /// Eigenvalues of the linearised structural part with the body's damping D̄_ff (when
    /// structural damping is on), 1/s: those of [[0, I], [−M_eff⁻¹ K̄_ff, −M_eff⁻¹ D̄_ff]].
    pub structural: Vec<Complex<f64>>,
    /// Highest thermal decay rate r, 1/s (0 without thermal states): the largest
    /// generalized eigenvalue of (K̄_TT, C̄_TT) over the thermal states (the prescribed patch
    /// coordinates are inputs, not states).
    pub thermal_rate_max: f64,
}

impl Spectrum {
    /// The spectrum of `model`, built over the reduced body `rb`.
    pub fn of(model: &Model, rb: &ReducedBody) -> Result<Spectrum, String> {
        let l = model.layout();
        let n_f = l.n_f;
        let (mut omega_max, mut structural) = (0.0, Vec::new());
        if n_f > 0 {
            let zeros = vec![0.0; n_f];
            let p_t = vec![0.0; rb.n_t];
            let c = Config::undeformed_at_rest(&zeros, &p_t);
            let m = model.free_body().body().mass_matrix(&c);
            let (m_rr, m_rf) = (m.view((0, 0), (6, 6)), m.view((0, 6), (6, n_f)));
            let coupling = m_rr.into_owned().cholesky().ok_or("the rigid-body mass matrix is not positive definite")?;
            let m_eff = m.view((6, 6), (n_f, n_f)) - m_rf.transpose() * coupling.solve(&m_rf.into_owned());
            omega_max = largest_generalized(&rb.k_ff, &m_eff, "the condensed structural mass matrix")?.max(0.0).sqrt();
            // In the coordinates y = Lᵀ p (M_eff = L Lᵀ) and ẏ / ω_max the first-order matrix
            // is [[0, ω I], [−K̃ / ω, −D̃]], K̃ = L⁻¹ K̄_ff L⁻ᵀ, D̃ likewise: a similarity of
            // [[0, I], [−M⁻¹K, −M⁻¹D]] whose entries are all of size ω. Unbalanced (1 next to
            // ω² ~ 5e9) the Schur iteration loses 1e-2 of the eigenvalues.
            let chol = m_eff.cholesky().ok_or("the condensed structural mass matrix is not positive definite")?;
            let congruent = |x: &DMatrix<f64>| -> Result<DMatrix<f64>, String> {
                let l = chol.l();
                let lx = l.solve_lower_triangular(x).ok_or("the condensed structural mass matrix is singular")?;
                l.solve_lower_triangular(&lx.transpose())
                    .ok_or_else(|| "the condensed structural mass matrix is singular".into())
            };
            let w = omega_max.max(f64::MIN_POSITIVE);
            let mut a = DMatrix::zeros(2 * n_f, 2 * n_f);
            a.view_mut((0, n_f), (n_f, n_f)).copy_from(&(DMatrix::identity(n_f, n_f) * w));
            a.view_mut((n_f, 0), (n_f, n_f)).copy_from(&(congruent(&rb.k_ff)? * (-1.0 / w)));
            if rb.effects.structural_damping {
                a.view_mut((n_f, n_f), (n_f, n_f)).copy_from(&-congruent(&rb.d_ff)?);
            }
            structural = a.complex_eigenvalues().iter().copied().collect();
        }
        let n_s = l.n_z;
        let thermal_rate_max = if n_s == 0 {
            0.0
        } else {
            let k = rb.k_tt.view((0, 0), (n_s, n_s)).into_owned();
            let c = rb.c_tt.view((0, 0), (n_s, n_s)).into_owned();
            largest_generalized(&k, &c, "the reduced heat capacity C̄_TT")?.max(0.0)
        };
        Ok(Spectrum { omega_max, structural, thermal_rate_max })
    }

    /// The structural eigenvalue of largest modulus (zero without structural coordinates).
    pub fn fastest_structural(&self) -> Complex<f64> {
        self.structural.iter().copied().fold(Complex::new(0.0, 0.0), |a, b| if b.norm() > a.norm() { b } else { a })
    }

    /// The largest |λ| of the linearised system, 1/s.
    pub fn fastest(&self) -> f64 {
        self.fastest_structural().norm().max(self.thermal_rate_max)
    }

    /// The structural eigenvalues that matter for a step limit: those that are not zero.
    fn nonzero(&self) -> impl Iterator<Item = Complex<f64>> + '_ {
        let scale = self.fastest();
        self.structural.iter().copied().filter(move |l| l.norm() > 1e-9 * scale)
    }

    /// The largest stable forward-Euler step, s (|1 + hλ| ≤ 1 for every eigenvalue:
    /// h ≤ 2 |Re λ| / |λ|²); `None` when an undamped vibration makes it unstable at any step.
    pub fn forward_euler_limit(&self) -> Option<f64> {
        let mut h = if self.thermal_rate_max > 0.0 { 2.0 / self.thermal_rate_max } else { f64::INFINITY };
        for l in self.nonzero() {
            if !(l.re < -1e-9 * l.norm()) {
                return None;
            }
            h = h.min(-2.0 * l.re / l.norm_sqr());
        }
        Some(h)
    }

    /// The largest stable classical RK4 step, s: for every eigenvalue the step up to which
    /// |R(hλ)| ≤ 1 along its ray, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 (2.785/r for a real
    /// decay, 2√2/ω for an undamped vibration).
    pub fn rk4_limit(&self) -> f64 {
        let thermal = if self.thermal_rate_max > 0.0 {
            Complex::new(-self.thermal_rate_max, 0.0)
        } else {
            Complex::new(0.0, 0.0)
        };
        self.nonzero()
            .chain((self.thermal_rate_max > 0.0).then_some(thermal))
            .map(rk4_ray_limit)
            .fold(f64::INFINITY, f64::min)
    }
}

/// The first h > 0 at which |R(hλ)| exceeds 1 (R the RK4 stability polynomial): a scan in
/// steps of 0.001/|λ| up to 4/|λ| (the region reaches at most 2.9/|λ| along any ray), then
/// bisection. A tolerance of 1e-12 on |R| lets an undamped λ (|R| ≤ 1 up to 2√2 exactly)
/// through its round-off.
fn rk4_ray_limit(lambda: Complex<f64>) -> f64 {
    let r = |h: f64| {
        let z = lambda * h;
        (Complex::new(1.0, 0.0) + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0).norm()
    };
    let unit = 1.0 / lambda.norm();
    let stable = |h: f64| r(h) <= 1.0 + 1e-12;
    let mut lo = 0.0;
    let mut hi = 4.0 * unit;
    for k in 1..=4000 {
        let h = k as f64 * 1e-3 * unit;
        if !stable(h) {
            hi = h;
            break;
        }
        lo = h;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// The largest λ of K v = λ M v (K, M symmetric, M positive definite): the largest
/// eigenvalue of L⁻¹ K L⁻ᵀ with M = L Lᵀ.
fn largest_generalized(k: &DMatrix<f64>, m: &DMatrix<f64>, what: &str) -> Result<f64, String> {
    let chol = m.clone().cholesky().ok_or_else(|| format!("{what} is not positive definite"))?;
    let l = chol.l();
    let lk = l.solve_lower_triangular(k).ok_or_else(|| format!("{what} is singular"))?;
    let a = l.solve_lower_triangular(&lk.transpose()).ok_or_else(|| format!("{what} is singular"))?;
    Ok(((&a + a.transpose()) * 0.5).symmetric_eigenvalues().max())
}

/// A number with 4 significant digits.
fn num(v: f64) -> String {
    if v == 0.0 { "0".into() } else { format!("{v:.3e}") }
}

/// The documentation of the FMU of `model` over the reduced body `rb`, named `name`, with
/// the one-line `summary` of its model description.
pub fn documentation(
    model: &Model,
    rb: &ReducedBody,
    name: &str,
    summary: &str,
    version: FmiVersion,
) -> Result<String, String> {
    let spectrum = Spectrum::of(model, rb)?;
    let l = model.layout();
    let e = &rb.effects;
    let mut h = String::new();
    let w = &mut h;
    let n = escape(name);
    let _ = writeln!(w, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{n}</title>");
    let _ = writeln!(
        w,
        "<style>body{{font-family:sans-serif;max-width:60em}}td,th{{padding:0 .6em;text-align:left;vertical-align:top}}</style></head><body>"
    );
    let _ = writeln!(w, "<h1>{n}</h1>\n<p>{}.</p>", escape(summary));
    let _ = writeln!(
        w,
        "<p>A thermoflex FMU (FMI {v}, Model Exchange and Co-Simulation in one; thermoflex {tool}): a flexible body \
in the floating frame of reference, reduced with a Craig-Bampton basis extended to thermal coordinates. Its states are \
the frame position <code>R</code>, the Euler parameters <code>theta</code>, the structural coordinates <code>p_f</code>, \
their velocities and the thermal states <code>z</code>. Co-Simulation integrates them with a 2-stage L-stable SDIRK at the \
internal step <code>solver.step</code>, the last internal step shortened to land on the communication point. No output \
depends on a force or moment input (no direct feedthrough); through thermal expansion they depend on the prescribed \
patch temperatures.</p>",
        v = version.number(),
        tool = env!("CARGO_PKG_VERSION")
    );

    let _ = writeln!(w, "<h2>Validity</h2>\n<ul>");
    for item in [
        "Linear elastic, isotropic material with constant properties; small elastic deformation relative to the body's \
moving frame (the frame itself may translate and rotate without limit). Strains, and displacements beyond a few per cent \
of the body's size, are outside the model: it has no geometric stiffening and no plasticity."
            .to_string(),
        "Linear heat conduction with constant conductivity and heat capacity; linear thermal expansion about the \
reference temperature; temperatures where the material constants hold."
            .to_string(),
        format!(
            "The reduced basis represents vibration up to about its highest retained fixed-interface mode ({} Hz) and \
thermal transients down to about its shortest time scale; faster loads are not resolved.",
            rb.frequencies_hz.iter().copied().fold(0.0, f64::max).round()
        ),
        format!(
            "Effects: elasticity {}, heat conduction {}, thermal expansion {}, thermal inertia coupling {}, \
thermoelastic heating {}, structural damping {}, gravity {} (an effect that is off has no term and, for gravity, no \
parameters).",
            on(e.elasticity),
            on(e.heat_conduction),
            on(e.thermal_expansion),
            on(e.thermal_inertia_coupling),
            on(e.thermoelastic_heating),
            on(e.structural_damping),
            on(e.gravity)
        ),
    ] {
        let _ = writeln!(w, "<li>{}</li>", escape(&item));
    }
    let _ = writeln!(w, "</ul>");

    let _ = writeln!(w, "<h2>Scene and reduction</h2>\n<ul>");
    let scene = rb
        .source
        .as_ref()
        .and_then(|s| crate::model::source::recorded_scene(s).ok())
        .map_or("not recorded in the body".to_string(), |s| format!("`{}`", s.name));
    let m = &rb.material;
    let items = [
        format!("Body `{}` of the scene {scene}.", rb.name),
        format!(
            "Mesh: {} nodes, {} elements; mass {} kg.",
            rb.field.nodes.len(),
            rb.field.cells.len(),
            num(model.free_body().body().mass())
        ),
        format!(
            "Material: E = {} Pa, ν = {}, ρ = {} kg/m³, k = {} W/(m K), c = {} J/(kg K), α = {} 1/K, T_ref = {} K.",
            num(m.youngs_modulus),
            m.poisson_ratio,
            num(m.density),
            num(m.conductivity),
            num(m.specific_heat),
            num(m.expansion),
            m.reference_temperature
        ),
        format!(
            "Structural coordinates: {} = {} fixed-interface modes (eigenfrequencies {} Hz) + {} interface coordinates.",
            rb.n_f,
            rb.n_f_modes,
            rb.frequencies_hz.iter().map(|f| format!("{f:.1}")).collect::<Vec<_>>().join(", "),
            rb.n_f - rb.n_f_modes
        ),
        format!(
            "Thermal coordinates: {} = {} modal ({} fixed-interface eigenmodes, time constants {} s; {} shifted thermal \
constraint modes) + {} free patch coordinates + {} prescribed patch coordinates (inputs); {} thermal states.",
            rb.n_t,
            rb.n_t_modes,
            rb.time_constants_s.len(),
            rb.time_constants_s.iter().map(|t| num(*t)).collect::<Vec<_>>().join(", "),
            rb.n_t_modes - rb.time_constants_s.len().min(rb.n_t_modes),
            rb.n_t - rb.n_t_modes - rb.n_t_inputs,
            rb.n_t_inputs,
            l.n_z
        ),
        format!(
            "Interfaces (markers): {}.",
            rb.interfaces.iter().map(|i| format!("`{}`", i.name)).collect::<Vec<_>>().join(", ")
        ),
        format!(
            "Thermal patches: {}.",
            if rb.patches.is_empty() {
                "none".to_string()
            } else {
                rb.patches.iter().map(|p| format!("`{}` ({:?})", p.name, p.kind)).collect::<Vec<_>>().join(", ")
            }
        ),
    ];
    for item in items {
        let _ = writeln!(w, "<li>{}</li>", escape(&item));
    }
    let _ = writeln!(w, "</ul>");

    let _ = writeln!(w, "<h2>Fastest eigenvalues and explicit solvers</h2>");
    let top = spectrum.fastest_structural();
    let _ = writeln!(
        w,
        "<p>Linearised at rest (undeformed, at T_ref, no motion) the model's fastest eigenvalue is \
<b>|λ|<sub>max</sub> = {} 1/s</b>. Structural: undamped highest angular frequency ω<sub>max</sub> = {} rad/s ({} Hz); \
with the body's structural damping ({}) the fastest structural eigenvalue is {} ± {} i 1/s. Thermal: highest decay rate \
r<sub>max</sub> = {} 1/s, a real eigenvalue −r.</p>",
        num(spectrum.fastest()),
        num(spectrum.omega_max),
        num(spectrum.omega_max / (2.0 * std::f64::consts::PI)),
        on(e.structural_damping),
        num(top.re),
        num(top.im.abs()),
        num(spectrum.thermal_rate_max)
    );
    let _ = writeln!(w, "<ul>");
    if spectrum.omega_max > 0.0 {
        let euler = match spectrum.forward_euler_limit() {
            Some(h) => format!(
                "With this body's damping it is stable only for h ≤ 2|Re λ|/|λ|² = {} s over all eigenvalues, far \
below the vibration's period.",
                num(h)
            ),
            None => "This body has no structural damping: forward Euler is unstable at every step.".into(),
        };
        let _ = writeln!(
            w,
            "<li>Forward Euler is unstable for an undamped vibration at any step (its stability region does not \
contain the imaginary axis): do not integrate this FMU with it. {euler}</li>"
        );
        let _ = writeln!(
            w,
            "<li>RK4: for the undamped vibration h ≤ 2√2/ω<sub>max</sub> ≈ {} s; over all eigenvalues of the \
linearised model (damped vibration and heat equation) h ≤ {} s.</li>",
            num(RK4_IMAGINARY_LIMIT / spectrum.omega_max),
            num(spectrum.rk4_limit())
        );
    }
    if spectrum.thermal_rate_max > 0.0 {
        let _ = writeln!(
            w,
            "<li>The thermal part alone: forward Euler h ≤ 2/r<sub>max</sub> = {} s, RK4 h ≤ 2.785/r<sub>max</sub> = {} s.</li>",
            num(2.0 / spectrum.thermal_rate_max),
            num(2.785 / spectrum.thermal_rate_max)
        );
    }
    let _ = writeln!(
        w,
        "<li>Implicit solvers (CVode BDF, the FMU's own Co-Simulation SDIRK) have no such limit; their step is set \
by accuracy. Joints and stiff couplings added by the host raise |λ|<sub>max</sub>.</li>\n</ul>"
    );

    let _ = writeln!(w, "<h2>Variables</h2>");
    let _ = writeln!(
        w,
        "<p>As in <code>modelDescription.xml</code>. Units are SI; the display unit a tool may show is in brackets. \
Start values of parameters and inputs are in the model description.</p>"
    );
    let _ = writeln!(w, "<table>\n<tr><th>name</th><th>causality</th><th>unit</th><th>meaning</th></tr>");
    let vars = model.variables();
    let row = |w: &mut String, name: &str, dims: &str, v: &Variable, description: &str| {
        let unit = v.unit.map_or(String::new(), |u| match display_unit(u) {
            Some(d) => format!("{u} [{d}]"),
            None => u.to_string(),
        });
        let _ = writeln!(
            w,
            "<tr><td><code>{}</code>{dims}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(name),
            causality(v.causality),
            escape(&unit),
            escape(description)
        );
    };
    match version {
        FmiVersion::V2 => {
            for v in vars {
                row(w, &v.name, "", v, &v.description);
            }
        }
        FmiVersion::V3 => {
            let _ = writeln!(
                w,
                "<tr><td><code>time</code></td><td>independent</td><td>s</td><td>simulation time</td></tr>"
            );
            for a in &Arrays::of(vars).variables {
                let elems = &vars[a.first as usize..a.first as usize + a.len];
                let dims = a.dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(" × ");
                let dims = if dims.is_empty() { dims } else { format!(" ({dims})") };
                row(w, &a.name, &dims, &elems[0], &array_description(elems));
            }
        }
    }
    let _ = writeln!(w, "</table>\n</body></html>");
    Ok(h)
}

fn on(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}
