//! The effects' price list: for a scene, each effect switched on and off
//! (through `scene.effects`), with the coordinates it adds, the cost of one derivative
//! evaluation of the flexible body (mass matrix and generalized forces), the wall time per
//! simulated second of the monolithic run, and how much each answer moves when the effect
//! is off. An effect the scene does not call for is off in the scene as given, so the
//! scene pays the "off" price: no coordinates, no terms evaluated.

use super::{RunResult, RunSettings, StudyError, errors, run_monolithic};
use crate::body::{Config, FlexibleBody};
use crate::reduction::{self, ReducedBody};
use crate::scene::{Effect, EffectSwitches, Effects, Scene};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One variant of the scene (an effect forced on or off) and what it cost.
#[derive(Clone, Debug)]
pub struct Variant {
    pub effects: Effects,
    /// n_f + n_t of the reduced body.
    pub coordinates: usize,
    /// Wall time of one `evaluate_into` (mass matrix + forces), s.
    pub eval_seconds: f64,
    /// Wall time per simulated second of the monolithic run.
    pub wall_per_sim_second: f64,
    pub run: RunResult,
}

/// One line of the price list.
#[derive(Clone, Debug)]
pub struct EffectPrice {
    pub effect: Effect,
    /// On in the scene as given, and why.
    pub in_scene: bool,
    pub reason: String,
    /// (on, off) variants; Err: why that variant cannot be built.
    pub on: Result<Variant, String>,
    pub off: Result<Variant, String>,
    /// Error of the off run against the on run, per probe column (name, relative error).
    pub shift: Option<Vec<(String, f64)>>,
}

fn set_switch(sw: &mut EffectSwitches, e: Effect, v: bool) {
    let slot = match e {
        Effect::Elasticity => &mut sw.elasticity,
        Effect::HeatConduction => &mut sw.heat_conduction,
        Effect::ThermalExpansion => &mut sw.thermal_expansion,
        Effect::ThermalInertiaCoupling => &mut sw.thermal_inertia_coupling,
        Effect::ThermoelasticHeating => &mut sw.thermoelastic_heating,
        Effect::StructuralDamping => &mut sw.structural_damping,
        Effect::Gravity => &mut sw.gravity,
    };
    *slot = Some(v);
}

/// Time one derivative evaluation of the rod at a deformed, heated, moving configuration.
pub fn eval_seconds(rb: &ReducedBody) -> Result<f64, String> {
    let body = FlexibleBody::try_new(rb).map_err(|e| e.to_string())?;
    let n_f = rb.n_f;
    let p_f: Vec<f64> = (0..n_f).map(|i| 1e-6 * (i as f64 + 1.0)).collect();
    let p_t: Vec<f64> = (0..rb.n_t).map(|i| 10.0 + i as f64).collect();
    let p_f_dot: Vec<f64> = (0..n_f).map(|i| 1e-4 * (i as f64 + 1.0)).collect();
    let c = Config {
        r: Vector3::new(0.1, -0.05, 0.02),
        rot: UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1),
        p_f: &p_f,
        p_t: &p_t,
        r_dot: Vector3::new(1.0, 2.0, 0.5),
        omega: Vector3::new(10.0, 150.0, 5.0),
        p_f_dot: &p_f_dot,
    };
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut ws = body.workspace();
    let n_vel = 6 + n_f;
    let mut m = DMatrix::zeros(n_vel, n_vel);
    let mut h = DVector::zeros(n_vel);
    // Enough repetitions for ~20 ms of timing, after a warm-up.
    body.evaluate_into(&c, &g, &mut ws, &mut m, &mut h);
    let mut reps = 1usize;
    loop {
        let t0 = Instant::now();
        for _ in 0..reps {
            body.evaluate_into(&c, &g, &mut ws, &mut m, &mut h);
        }
        let dt = t0.elapsed().as_secs_f64();
        if dt > 0.02 || reps > 1 << 22 {
            return Ok(dt / reps as f64);
        }
        reps *= 4;
    }
}

fn variant(
    scene: &Scene,
    base_dir: &Path,
    end_time: f64,
    cache: &mut Vec<(Effects, Result<Variant, String>)>,
) -> Result<Variant, String> {
    crate::scene::validate(scene).map_err(|e| e.to_string())?;
    let effects = Effects::resolve(scene);
    if let Some((_, v)) = cache.iter().find(|(e, _)| *e == effects) {
        return v.clone();
    }
    let v = (|| {
        let (rb, _) = reduction::reduce(&scene.body_input(), base_dir, &mut |_| {}).map_err(|e| e.to_string())?;
        let eval = eval_seconds(&rb)?;
        let h = scene.solver.step;
        let interval = 10.0 * h;
        let settings = RunSettings { basis: super::fmu::scene_basis(scene), step: h, path: super::RunPath::Monolithic };
        let t0 = Instant::now();
        let run = run_monolithic(scene, &rb, settings, end_time, interval).map_err(|e: StudyError| e.to_string())?;
        let wall = t0.elapsed().as_secs_f64();
        Ok(Variant {
            effects,
            coordinates: rb.n_f + rb.n_t,
            eval_seconds: eval,
            wall_per_sim_second: wall / end_time,
            run,
        })
    })();
    cache.push((effects, v.clone()));
    v
}

/// The price list of `scene`, each run to `end_time` (shortened from the scene's).
pub fn price_list(scene: &Scene, base_dir: &Path, end_time: f64, progress: &mut dyn FnMut(&str)) -> Vec<EffectPrice> {
    let report = Effects::report(scene);
    let mut cache = Vec::new();
    let mut out = Vec::new();
    for e in Effect::ALL {
        progress(e.name());
        let status = report.iter().find(|s| s.effect == e);
        let mut on_scene = scene.clone();
        set_switch(&mut on_scene.effects, e, true);
        let mut off_scene = scene.clone();
        set_switch(&mut off_scene.effects, e, false);
        let on = variant(&on_scene, base_dir, end_time, &mut cache);
        let off = variant(&off_scene, base_dir, end_time, &mut cache);
        let shift = match (&on, &off) {
            (Ok(a), Ok(b)) => {
                let names = super::default_quantities(&a.run.columns);
                let e = errors(&b.run, &a.run, None, &names).quantities;
                Some(names.into_iter().zip(e).collect())
            }
            _ => None,
        };
        out.push(EffectPrice {
            effect: e,
            in_scene: status.map(|s| s.on).unwrap_or(false),
            reason: status.map(|s| s.reason.clone()).unwrap_or_default(),
            on,
            off,
            shift,
        });
    }
    out
}

/// The price list as a Markdown table.
pub fn markdown(scene: &str, prices: &[EffectPrice], end_time: f64, as_given: Option<&Variant>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Effects' price list of `{scene}`\n");
    let _ = writeln!(
        s,
        "Each effect forced on and forced off (`[effects]`), everything else as the scene infers it. Cost per derivative evaluation = one FlexibleBody mass matrix + generalized forces; wall time per simulated second of the monolithic run (run to {end_time} s). \"Answer moves\" = max-norm change when the effect is off, relative to the on run's range, per probe.\n"
    );
    let _ = writeln!(
        s,
        "| effect | in this scene | coordinates added | eval µs on / off | wall s per sim s on / off | answer moves when off |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for p in prices {
        let coords = match (&p.on, &p.off) {
            (Ok(a), Ok(b)) => format!("{}", a.coordinates as i64 - b.coordinates as i64),
            _ => "–".into(),
        };
        let pair = |f: &dyn Fn(&Variant) -> String| {
            let one = |v: &Result<Variant, String>| match v {
                Ok(v) => f(v),
                Err(_) => "n/a".into(),
            };
            format!("{} / {}", one(&p.on), one(&p.off))
        };
        let eval = pair(&|v| format!("{:.1}", v.eval_seconds * 1e6));
        let wall = pair(&|v| format!("{:.2}", v.wall_per_sim_second));
        let shift = match &p.shift {
            Some(q) => q
                .iter()
                .filter(|(n, _)| n != "crank_angle")
                .map(|(n, e)| format!("{n} {e:.1e}"))
                .collect::<Vec<_>>()
                .join(", "),
            None => {
                let why = [&p.on, &p.off].iter().find_map(|v| v.as_ref().err().cloned()).unwrap_or_default();
                format!("n/a ({})", why.lines().next().unwrap_or("").chars().take(90).collect::<String>())
            }
        };
        let _ = writeln!(
            s,
            "| {} | {} ({}) | {coords} | {eval} | {wall} | {shift} |",
            p.effect.name(),
            if p.in_scene { "on" } else { "off" },
            p.reason
        );
    }
    if let Some(v) = as_given {
        let _ = writeln!(
            s,
            "\nAs given, the scene runs with {} coordinates, {:.1} µs per evaluation, {:.2} s wall per simulated second: every effect it does not call for is at its \"off\" price.",
            v.coordinates,
            v.eval_seconds * 1e6,
            v.wall_per_sim_second
        );
    }
    s
}

/// The scene as given, priced like a variant (for the "does not pay" line).
pub fn as_given(scene: &Scene, base_dir: &Path, end_time: f64) -> Result<Variant, String> {
    variant(scene, base_dir, end_time, &mut Vec::new())
}
