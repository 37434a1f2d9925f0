//! `thermoflex check [SCENE]`: the monolithic self-check. The scene's rod FMU is packaged
//! (or reused), loaded like any host would (`thermoflex::fmi::host`, libloading, the fmi2 C
//! symbols) and run in the *external* crank-slider loop; the monolithic solver runs the
//! same scene; the two are compared per quantity (max error, tolerance, verdict), printed,
//! saved to `DIR/check.json`, and the command fails when any quantity disagrees.
//!
//! The external loop (docs/theory.md, "External loop"): the host owns the driven crank (pin at
//! (0, −r sin φ, r cos φ), φ = Ω t) and the slider (states x_s, v_s on the rail y = −e,
//! z = 0, mass from the scene). Stiff spring-dampers stand in for the joints: a 3D one
//! between the rod's marker 1 and the pin (spherical joint), a 3D one between marker 2 and
//! the slider point plus a rotational one on the universal joint's constraint
//! g = (rod-side axis) · (slider-side axis) (without it the rod's spin about its own axis is
//! free). Forces and moments go in as FMU inputs, marker kinematics come out; FMU states and
//! slider states are integrated together by an L-stable 2-stage SDIRK with modified Newton on
//! a finite-difference Jacobian.
//!
//! Tolerance. A joint of stiffness k carrying a force F is stretched by F/k, which the rigid
//! joint of the monolithic model does not allow; the slider position and the rod's mid-span
//! deflection therefore differ by about δ = (max|F_pin| + max|F_slider|)/k. The tolerance is
//! 3 δ plus a time-discretization allowance (two different second-order integrators at the
//! same step). The rod temperature does not depend on the mechanics (one-way coupling), so
//! its tolerance is the time-discretization allowance alone.

use crate::common;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use thermoflex::fmi::host::{self, ModelExchange};
use thermoflex::model::monolithic::{self, QUANTITIES};
use thermoflex::reduction::{PatchKind, ReducedBody};
use thermoflex::scene::{MechanismSpec, PatchLoad, Scene, Signal};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Reuse this FMU of the scene instead of packaging one.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Simulated time, s (default: the scene's end time).
    #[arg(long)]
    end_time: Option<f64>,
    /// Joint stiffness k of the external loop's spring-dampers, N/m (rotational: k L² N m).
    #[arg(long, default_value_t = 1e8)]
    joint_stiffness: f64,
    /// Multiplies every tolerance (a tiny value makes the check fail: a test of the test).
    #[arg(long, default_value_t = 1.0)]
    tolerance_scale: f64,
}

/// The external loop's result: one [`QUANTITIES`] row per step and the largest joint forces.
struct LoopRun {
    rows: Vec<[f64; 8]>,
    max_force_pin: f64,
    max_force_slider: f64,
    seconds: f64,
}

/// Crank-slider geometry, the host's joint constants, and where the loop starts.
struct Rig {
    /// The monolithic model's consistent initial state as FMU start values.
    start: monolithic::LoopStart,
    r: f64,
    omega: f64,
    e: f64,
    slider_mass: f64,
    k: f64,
    c: f64,
    k_rot: f64,
    c_rot: f64,
}

impl Rig {
    fn pin(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let phi = self.omega * t;
        let (s, c) = phi.sin_cos();
        (
            Vector3::new(0.0, -self.r * s, self.r * c),
            Vector3::new(0.0, -self.r * self.omega * c, -self.r * self.omega * s),
        )
    }
}

/// Value references of the FMU variables the loop uses.
struct Vrs {
    /// Per marker: position (3), velocity (3), angular velocity (3), rotation (9, row-major).
    kinematics: [Vec<u32>; 2],
    /// Per marker: force (3), moment (3).
    loads: [Vec<u32>; 2],
    midspan: [u32; 2],
    t_max: Option<u32>,
    t_mean: Option<u32>,
    /// Thermal inputs: value reference and its signal (absolute K or W/m²).
    thermal: Vec<(u32, Signal)>,
    /// State indices of the Euler parameters (renormalised after each step).
    theta: Vec<usize>,
}

fn vrs(fmu: &ModelExchange, scene: &Scene, rb: &ReducedBody) -> Result<Vrs, String> {
    let v = |n: String| fmu.vr(&n).map_err(|e| e.to_string());
    let mut kinematics = [Vec::new(), Vec::new()];
    let mut loads = [Vec::new(), Vec::new()];
    for (m, (kin, ld)) in kinematics.iter_mut().zip(loads.iter_mut()).enumerate() {
        let k = m + 1;
        for what in ["position", "velocity", "angular_velocity"] {
            for i in 1..=3 {
                kin.push(v(format!("marker[{k}].{what}[{i}]"))?);
            }
        }
        for i in 1..=3 {
            for j in 1..=3 {
                kin.push(v(format!("marker[{k}].rotation[{i},{j}]"))?);
            }
        }
        for what in ["force", "moment"] {
            for i in 1..=3 {
                ld.push(v(format!("marker[{k}].{what}[{i}]"))?);
            }
        }
    }
    let midspan = [v("body.midspan_deflection[1]".into())?, v("body.midspan_deflection[2]".into())?];
    let heat = rb.effects.heat_conduction && rb.n_t > 0;
    let (t_max, t_mean) =
        if heat { (Some(v("body.T_max".into())?), Some(v("body.T_mean".into())?)) } else { (None, None) };
    let mut thermal = Vec::new();
    if heat {
        for p in &rb.patches {
            let spec = scene
                .body
                .patches
                .iter()
                .find(|s| s.name == p.name)
                .ok_or_else(|| format!("patch `{}` is not in the scene", p.name))?;
            let (suffix, signal) = match (&p.kind, &spec.load) {
                (PatchKind::Temperature, PatchLoad::Temperature { temperature }) => ("temperature", temperature),
                (PatchKind::HeatFlux, PatchLoad::HeatFlux { flux }) => ("flux", flux),
                (PatchKind::Convection, PatchLoad::Convection { ambient, .. }) => ("ambient", ambient),
                _ => return Err(format!("patch `{}`: reduced kind does not match the scene's load", p.name)),
            };
            thermal.push((v(format!("patch.{}.{suffix}", p.name))?, signal.clone()));
        }
    }
    let theta = fmu
        .description
        .state_names
        .iter()
        .enumerate()
        .filter(|(_, n)| n.starts_with("theta["))
        .map(|(i, _)| i)
        .collect();
    Ok(Vrs { kinematics, loads, midspan, t_max, t_mean, thermal, theta })
}

/// The host side of the loop: joint forces from the FMU outputs, slider dynamics.
struct Loop<'a> {
    fmu: ModelExchange,
    vrs: Vrs,
    rig: &'a Rig,
    n_x: usize,
    /// Slider-side universal-joint axis (global z) and the rod-side axis in marker-2 axes.
    axis_slider: Vector3<f64>,
    axis_rod_marker: Vector3<f64>,
    kin: Vec<f64>,
    max_force: [f64; 2],
}

impl Loop<'_> {
    /// ẏ = f(t, y) for y = (FMU states, x_s, v_s); sets the FMU inputs on the way.
    fn rate(&mut self, t: f64, y: &[f64], dy: &mut [f64], record: bool) -> Result<(), String> {
        let n = self.n_x;
        self.fmu.set_time(t).map_err(|e| e.to_string())?;
        self.fmu.set_states(&y[..n]).map_err(|e| e.to_string())?;
        let (x_s, v_s) = (y[n], y[n + 1]);
        let rig = self.rig;
        let (pin, pin_v) = rig.pin(t);
        let slider = Vector3::new(x_s, -rig.e, 0.0);
        let slider_v = Vector3::new(v_s, 0.0, 0.0);
        let mut f_slider_on_host = 0.0;
        for m in 0..2 {
            self.kin.resize(self.vrs.kinematics[m].len(), 0.0);
            self.fmu.get_reals(&self.vrs.kinematics[m], &mut self.kin).map_err(|e| e.to_string())?;
            let p = Vector3::from_column_slice(&self.kin[0..3]);
            let v = Vector3::from_column_slice(&self.kin[3..6]);
            let w = Vector3::from_column_slice(&self.kin[6..9]);
            let rot = Matrix3::from_row_slice(&self.kin[9..18]);
            let (target, target_v) = if m == 0 { (pin, pin_v) } else { (slider, slider_v) };
            let force = -rig.k * (p - target) - rig.c * (v - target_v);
            let mut moment = Vector3::zeros();
            if m == 1 {
                // Universal joint: g = a_rod · a_slider = 0; δg = δφ · (a_rod × a_slider).
                let a_rod = rot * self.axis_rod_marker;
                let lever = a_rod.cross(&self.axis_slider);
                let g = a_rod.dot(&self.axis_slider);
                let g_dot = w.dot(&lever);
                moment = -(rig.k_rot * g + rig.c_rot * g_dot) * lever;
                f_slider_on_host = -force.x;
            }
            if record {
                self.max_force[m] = self.max_force[m].max(force.norm());
            }
            let loads = [force.x, force.y, force.z, moment.x, moment.y, moment.z];
            self.fmu.set_reals(&self.vrs.loads[m], &loads).map_err(|e| e.to_string())?;
        }
        for (vr, signal) in &self.vrs.thermal {
            self.fmu.set_reals(&[*vr], &[signal.at(t)]).map_err(|e| e.to_string())?;
        }
        self.fmu.derivatives(&mut dy[..n]).map_err(|e| e.to_string())?;
        dy[n] = v_s;
        dy[n + 1] = f_slider_on_host / rig.slider_mass;
        Ok(())
    }

    /// The sampled quantities at (t, y).
    fn sample(&mut self, t: f64, y: &[f64], t_ref: f64) -> Result<[f64; 8], String> {
        let mut dy = vec![0.0; y.len()];
        self.rate(t, y, &mut dy, true)?;
        let mut d = [0.0; 2];
        self.fmu.get_reals(&self.vrs.midspan, &mut d).map_err(|e| e.to_string())?;
        let get = |vr: Option<u32>| -> Result<f64, String> {
            let Some(vr) = vr else { return Ok(t_ref) };
            let mut o = [0.0];
            self.fmu.get_reals(&[vr], &mut o).map_err(|e| e.to_string())?;
            Ok(o[0])
        };
        let (t_max, t_mean) = (get(self.vrs.t_max)?, get(self.vrs.t_mean)?);
        Ok([t, self.rig.omega * t, y[self.n_x], d[0], d[1], f64::NAN, t_max, t_mean])
    }
}

/// y ← y + h Σ b_i k_i by the 2-stage L-stable SDIRK (γ = 1 − 1/√2, stiffly accurate), with
/// modified Newton on `lu` = LU(I − h γ J).
fn sdirk_step(
    lp: &mut Loop,
    t: f64,
    h: f64,
    y: &mut Vec<f64>,
    lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    scale: &[f64],
) -> Result<bool, String> {
    let gamma = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
    let n = y.len();
    let mut stages: Vec<Vec<f64>> = Vec::new();
    for (c, a) in [(gamma, vec![]), (1.0, vec![1.0 - gamma])] {
        // Stage value Y = y + h Σ a_j k_j + h γ k, solve Y − h γ f(t + c h, Y) = base.
        let mut base = y.clone();
        for (aj, kj) in a.iter().zip(&stages) {
            for i in 0..n {
                base[i] += h * aj * kj[i];
            }
        }
        let mut stage = base.clone();
        if let Some(k_prev) = stages.last() {
            for i in 0..n {
                stage[i] += h * gamma * k_prev[i];
            }
        }
        let mut k = vec![0.0; n];
        let mut converged = false;
        for _ in 0..12 {
            lp.rate(t + c * h, &stage, &mut k, false)?;
            let res = DVector::from_fn(n, |i, _| base[i] + h * gamma * k[i] - stage[i]);
            let delta = lu.solve(&res).ok_or("singular Newton matrix in the external loop")?;
            let mut worst: f64 = 0.0;
            for i in 0..n {
                stage[i] += delta[i];
                worst = worst.max(delta[i].abs() / scale[i]);
            }
            if !worst.is_finite() {
                return Ok(false);
            }
            if worst < 1e-9 {
                converged = true;
                break;
            }
        }
        if !converged {
            return Ok(false);
        }
        lp.rate(t + c * h, &stage, &mut k, false)?;
        stages.push(k);
        if c == 1.0 {
            *y = stage;
        }
    }
    Ok(true)
}

fn jacobian(lp: &mut Loop, t: f64, y: &[f64], scale: &[f64]) -> Result<DMatrix<f64>, String> {
    let n = y.len();
    let mut f0 = vec![0.0; n];
    lp.rate(t, y, &mut f0, false)?;
    let mut jac = DMatrix::zeros(n, n);
    let mut yp = y.to_vec();
    let mut f1 = vec![0.0; n];
    for j in 0..n {
        let eps = 1e-7 * scale[j].max(y[j].abs());
        yp[j] = y[j] + eps;
        lp.rate(t, &yp, &mut f1, false)?;
        for i in 0..n {
            jac[(i, j)] = (f1[i] - f0[i]) / eps;
        }
        yp[j] = y[j];
    }
    Ok(jac)
}

/// Run the external loop on the FMU unpacked at `unzipped`, from the monolithic model's
/// initial configuration, over `end` seconds at step `h`.
fn external_loop(
    unzipped: &Path,
    scene: &Scene,
    rb: &ReducedBody,
    model: &monolithic::SceneModel,
    rig: &Rig,
    end: f64,
    h: f64,
) -> Result<LoopRun, String> {
    let ls = &rig.start;
    let mut fmu = ModelExchange::instantiate(unzipped, "check").map_err(|e| e.to_string())?;
    let vrs = vrs(&fmu, scene, rb)?;
    for (name, v) in &ls.start_values {
        let vr = fmu.vr(name).map_err(|e| e.to_string())?;
        fmu.set_reals(&[vr], &[*v]).map_err(|e| e.to_string())?;
    }
    fmu.setup_experiment(0.0).map_err(|e| e.to_string())?;
    fmu.enter_initialization_mode().map_err(|e| e.to_string())?;
    for (vr, signal) in &vrs.thermal {
        fmu.set_reals(&[*vr], &[signal.at(0.0)]).map_err(|e| e.to_string())?;
    }
    fmu.exit_initialization_mode().map_err(|e| e.to_string())?;
    let n_x = fmu.n_states();
    let mut y = fmu.states().map_err(|e| e.to_string())?;
    let mut scale = fmu.nominals().map_err(|e| e.to_string())?;
    y.push(ls.slider[0]);
    y.push(ls.slider[1]);
    scale.push(0.1);
    scale.push(1.0);
    let mut lp = Loop {
        fmu,
        vrs,
        rig,
        n_x,
        axis_slider: Vector3::z(),
        axis_rod_marker: Vector3::zeros(),
        kin: Vec::new(),
        max_force: [0.0; 2],
    };
    // The rod-side axis is body y at t = 0 (slider_crank.rs); in marker-2 axes that is
    // Aᵀ (global y-axis of the rod) with A the marker rotation.
    let mut kin = vec![0.0; lp.vrs.kinematics[1].len()];
    lp.fmu.get_reals(&lp.vrs.kinematics[1], &mut kin).map_err(|e| e.to_string())?;
    let a_marker = Matrix3::from_row_slice(&kin[9..18]);
    lp.axis_rod_marker = a_marker.transpose() * Vector3::from(ls.rod_axis);

    let t0 = Instant::now();
    let steps = (end / h).round().max(1.0) as usize;
    let gamma = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
    let mut rows = vec![lp.sample(0.0, &y, model.reference_temperature)?];
    let mut lu = None;
    let mut age = 0;
    for s in 0..steps {
        let t = s as f64 * h;
        let mut tries = 0;
        loop {
            if lu.is_none() || age >= 20 {
                let jac = jacobian(&mut lp, t, &y, &scale)?;
                let m = DMatrix::identity(y.len(), y.len()) - jac * (h * gamma);
                lu = Some(m.lu());
                age = 0;
            }
            let mut trial = y.clone();
            let ok = match &lu {
                Some(lu) => sdirk_step(&mut lp, t, h, &mut trial, lu, &scale)?,
                None => false,
            };
            if ok {
                y = trial;
                age += 1;
                break;
            }
            tries += 1;
            if tries > 1 {
                return Err(format!("external loop: Newton did not converge at t = {t} s even with a fresh Jacobian"));
            }
            lu = None;
        }
        // Keep the Euler parameters on the unit sphere (the host may set any state).
        let norm = lp.vrs.theta.iter().map(|&i| y[i] * y[i]).sum::<f64>().sqrt();
        if norm > 0.0 {
            for &i in &lp.vrs.theta {
                y[i] /= norm;
            }
        }
        lp.fmu.completed_integrator_step().map_err(|e| e.to_string())?;
        rows.push(lp.sample((s + 1) as f64 * h, &y, model.reference_temperature)?);
    }
    let seconds = t0.elapsed().as_secs_f64();
    lp.fmu.terminate().map_err(|e| e.to_string())?;
    Ok(LoopRun { rows, max_force_pin: lp.max_force[0], max_force_slider: lp.max_force[1], seconds })
}

/// The scene's FMU: the one given, or `out/<scene>.fmu` packaged from the reduced body `rb`
/// with the `libthermoflex.so` next to this executable.
fn scene_fmu(args: &Args, out: &Path, scene: &Scene, rb: &ReducedBody) -> Result<PathBuf, String> {
    if let Some(f) = &args.fmu {
        return Ok(f.clone());
    }
    let path = out.join(format!("{}.fmu", scene.name));
    let library = thermoflex::fmi::package::find_library().ok_or(
        "libthermoflex.so not found next to the thermoflex executable (build the crate's cdylib: cargo build)",
    )?;
    thermoflex::fmi::package_body(rb, &library, &scene.name, &path, thermoflex::fmi::FmiVersion::V2)
        .map_err(|e| e.to_string())?;
    Ok(path)
}

pub fn run(args: Args) -> Result<bool, String> {
    let (mut scene, base) = common::read_scene(args.scene.as_deref())?;
    if let Some(t) = args.end_time {
        if !(t > 0.0 && t.is_finite()) {
            return Err(format!("--end-time {t}: must be a positive number of seconds"));
        }
        scene.solver.end_time = t;
    }
    if !(args.joint_stiffness > 0.0 && args.joint_stiffness.is_finite()) {
        return Err(format!("--joint-stiffness {}: must be positive", args.joint_stiffness));
    }
    if !(args.tolerance_scale > 0.0 && args.tolerance_scale.is_finite()) {
        return Err(format!("--tolerance-scale {}: must be positive", args.tolerance_scale));
    }
    let out = common::out_dir(args.out.as_deref(), &scene)?;
    let Some(spec) = scene.mechanism.as_ref() else {
        return Err(format!("scene `{}` has no mechanism: `check` needs the slider-crank", scene.name));
    };
    let MechanismSpec::SliderCrank { crank_length, crank_speed, offset, .. } = *spec;

    let (rb, _) = common::reduce_with_bar(&scene, &base)?;
    let fmu_path = scene_fmu(&args, &out, &scene, &rb)?;
    let unzipped = out.join("check_fmu");
    let _ = std::fs::remove_dir_all(&unzipped);
    host::unpack(&fmu_path, &unzipped).map_err(|e| e.to_string())?;
    let model = monolithic::build(&scene, &rb).map_err(|e| e.to_string())?;
    let (end, h) = (scene.solver.end_time, scene.solver.step);

    // Monolithic run.
    let t0 = Instant::now();
    let mut solver = monolithic::solver(&scene, &model).map_err(|e| e.to_string())?;
    let mut mono = vec![monolithic::sample(&model, &solver)];
    let steps = (end / h).round().max(1.0) as usize;
    for _ in 0..steps {
        solver.step().map_err(|e| e.to_string())?;
        mono.push(monolithic::sample(&model, &solver));
    }
    let mono_s = t0.elapsed().as_secs_f64();

    // External loop. Joint damping: critical for the slider mass on the translational
    // springs (time constant τ = c/k); the rotational spring k_rot = 1e-4 k L² (some 500×
    // the torsional stiffness GJ/L of the default rod) gets the same τ.
    let ls = monolithic::loop_start(&scene, &rb, &model).map_err(|e| e.to_string())?;
    let m_s = ls.slider_mass;
    let l = Vector3::new(ls.slider[0], -offset, -crank_length).norm();
    let k = args.joint_stiffness;
    let c = 2.0 * (k * m_s).sqrt();
    let k_rot = 1e-4 * k * l * l;
    let rig = Rig {
        start: ls,
        r: crank_length,
        omega: crank_speed,
        e: offset,
        slider_mass: m_s,
        k,
        c,
        k_rot,
        c_rot: k_rot * c / k,
    };
    let ext = external_loop(&unzipped, &scene, &rb, &model, &rig, end, h)?;

    // Compare.
    let delta = (ext.max_force_pin + ext.max_force_slider) / k;
    let mut report = Vec::new();
    let mut all_ok = true;
    println!("check `{}`: {} s simulated, step {h} s, joint stiffness {k:.3e} N/m", scene.name, end);
    println!(
        "  joint stretch δ = (max|F_pin| + max|F_slider|)/k = ({:.3} + {:.3}) N / k = {delta:.3e} m",
        ext.max_force_pin, ext.max_force_slider
    );
    println!("  {:<28} {:>12} {:>12}  verdict", "quantity", "max error", "tolerance");
    for (col, name) in QUANTITIES.iter().enumerate() {
        let compliance = match *name {
            "slider_position" | "rod_midspan_deflection_y" | "rod_midspan_deflection_z" => 3.0 * delta,
            "rod_T_max" | "rod_T_mean" => 0.0,
            _ => continue,
        };
        let range = mono.iter().map(|r| r[col]).fold(f64::NEG_INFINITY, f64::max)
            - mono.iter().map(|r| r[col]).fold(f64::INFINITY, f64::min);
        // Time discretization: generalized-α and SDIRK are both second order; at the same
        // step their difference stays well below 1e-3 of the quantity's excursion.
        let discretization = 1e-3 * range;
        let tol = args.tolerance_scale * (compliance + discretization + 1e-12);
        let err = mono.iter().zip(&ext.rows).map(|(a, b)| (a[col] - b[col]).abs()).fold(0.0, f64::max);
        let ok = err <= tol;
        all_ok &= ok;
        println!("  {name:<28} {err:>12.3e} {tol:>12.3e}  {}", if ok { "ok" } else { "FAIL" });
        report.push(json!({ "quantity": name, "max_error": err, "tolerance": tol, "compliance_term": compliance, "discretization_term": discretization, "range": range, "ok": ok }));
    }
    println!("  wall time: external loop {:.3} s, monolithic {:.3} s", ext.seconds, mono_s);
    let json = json!({
        "scene": scene.name,
        "end_time": end,
        "step": h,
        "joint_stiffness": k,
        "joint_damping": c,
        "max_force_pin": ext.max_force_pin,
        "max_force_slider": ext.max_force_slider,
        "joint_stretch": delta,
        "tolerance_scale": args.tolerance_scale,
        "quantities": report,
        "wall_time_s": { "external_loop": ext.seconds, "monolithic": mono_s },
        "fmu": fmu_path.display().to_string(),
        "agree": all_ok,
    });
    let path = out.join("check.json");
    std::fs::write(&path, serde_json::to_string_pretty(&json).unwrap_or_default())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    println!("  {} -> {}", if all_ok { "AGREE" } else { "DISAGREE" }, path.display());
    Ok(all_ok)
}
