//! Flexible bodies in general scenes: a heated cantilever against the closed form of a bar
//! bowed by a linear temperature profile, a bar alone at rest against the conduction series,
//! the heated four-bar against Freudenstein's equation with its links' current chord lengths
//! and the motor's work against the change of kinetic and strain energy, and the body cache
//! and body-file checks.

use crate::model_four_bar::{angle_difference, freudenstein_with};
use std::path::{Path, PathBuf};
use thermoflex::model::cache::{BodyCache, Cached};
use thermoflex::model::{BodyOrigin, Model, Recorder, build_system, load_bodies, simulate};
use thermoflex::reduction::{ReducedBody, file};
use thermoflex::scene::{SceneFile, SystemScene, any_from_toml_str};

fn scene_text(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)).unwrap()
}

fn parse(text: &str) -> SystemScene {
    match any_from_toml_str(text, "<test scene>").unwrap_or_else(|e| panic!("{e}")) {
        SceneFile::System(s) => s,
        SceneFile::Single(_) => panic!("a general scene"),
    }
}

/// A fresh folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("thermoflex-model-flexible-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bodies(s: &mut SystemScene, cache: &Path) -> Vec<(ReducedBody, BodyOrigin)> {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    load_bodies(s, &base, &BodyCache::new(cache), &mut |_, _, _, _| {}).unwrap_or_else(|e| panic!("{e}"))
}

fn model(text: &str, cache: &Path) -> Model {
    let mut s = parse(text);
    let reduced: Vec<ReducedBody> = bodies(&mut s, cache).into_iter().map(|(rb, _)| rb).collect();
    build_system(&s, &reduced).unwrap_or_else(|e| panic!("{e}"))
}

fn run(model: &Model) -> Recorder {
    let mut rec = Recorder::default();
    let report = simulate(model, &mut rec);
    assert!(report.completed(), "the run failed: {:?}", report.failure);
    rec
}

fn last(rec: &Recorder, column: &str) -> f64 {
    *rec.column(column).expect("a history column").last().unwrap()
}

/// The cantilever with its top face at T_ref + ΔT and its bottom face at T_ref: at steady
/// state the temperature is linear across the height h, the bar takes the stress-free
/// curvature κ = α ΔT / h, and the mid-span bow from the weld–tip chord is κ L² / 8, the
/// tip deflection κ L² / 2.
#[test]
fn cantilever_bows_as_a_linear_temperature_profile_bends_it() {
    let text = scene_text("cantilever_heated.toml")
        .replace("temperature = { time = [0.0, 1.0], value = [293.15, 393.15] } }", "temperature = 393.15 }")
        .replace(
            "[[joints]]",
            "[[bodies.patches]]\nname = \"cold_face\"\nfaces = { set = \"lateral\", within = { min = [-1.0, -1.0, \
             -1.0], max = [1.0, -0.0099, 1.0] } }\nload = { kind = \"temperature\", temperature = 293.15 }\n\n[[joints]]",
        )
        .replace("end_time = 20.0", "end_time = 40.0")
        .replace("point = [0.2, 0.01, 0.0]", "point = [0.2, 0.0037, 0.0013]");
    let rec = run(&model(&text, &temp_dir("cantilever")));
    let (alpha, dt, h, l) = (1.2e-5, 100.0, 0.02, 0.4);
    let kappa = alpha * dt / h;
    let bow = last(&rec, "bow");
    let tip = last(&rec, "tip.y");
    println!(
        "cantilever: bow {bow:.6e} m (κL²/8 = {:.6e}), tip {tip:.6e} m (−κL²/2 = {:.6e})",
        kappa * l * l / 8.0,
        -kappa * l * l / 2.0
    );
    // The bow is measured from the chord between the two end faces, so the rigid (RBE2)
    // end faces, which hold their cross-sections from expanding unevenly, hardly touch it.
    assert!((bow / (kappa * l * l / 8.0) - 1.0).abs() < 5e-3, "bow {bow} m");
    // The tip deflection also carries the weld face's restraint (measured 1.7 % more).
    assert!((tip / (-kappa * l * l / 2.0) - 1.0).abs() < 0.025, "tip deflection {tip} m");
    // The linear profile is in the quadratic elements' span, so a point between nodes
    // interpolates it exactly (to the run's distance from steady state).
    let expected = 293.15 + dt * (0.0037 + 0.01) / h;
    let t_point = last(&rec, "T_heated_face");
    assert!((t_point - expected).abs() < 0.01, "T at (0.2, 0.0037, 0.0013) = {t_point}, expected {expected}");
    assert!((last(&rec, "T_centre") - 343.15).abs() < 0.01);
    assert!((last(&rec, "T_mean") - 343.15).abs() < 0.01);
    let e = rec.column("strain_energy").expect("a history column");
    assert!(e.iter().all(|&x| x >= -1e-9), "strain energy is non-negative");
}

/// 1-D conduction in a bar of length L insulated at x = L whose end x = 0 is raised by ΔT at
/// t = 0: T = T0 + ΔT (1 − Σ 4/((2n+1)π) sin(k_n x) e^{−a k_n² t}), k_n = (2n+1)π/(2L).
fn conduction_series(x: f64, t: f64) -> f64 {
    let (a, l) = (45.0 / (7870.0 * 460.0), 0.1);
    let s: f64 = (0..400)
        .map(|n| {
            let m = (2 * n + 1) as f64 * std::f64::consts::PI;
            let k = m / (2.0 * l);
            4.0 / m * (k * x).sin() * (-a * k * k * t).exp()
        })
        .sum();
    293.15 + 100.0 * (1.0 - s)
}

#[test]
fn bar_alone_at_rest_follows_the_conduction_series() {
    let rec = run(&model(&scene_text("bar_heat_conduction.toml"), &temp_dir("bar")));
    let t = rec.column("time").expect("a history column");
    let mut worst: f64 = 0.0;
    for (x, name) in [(0.025, "T_25mm"), (0.05, "T_50mm"), (0.1, "T_far_end")] {
        let col = rec.column(name).expect("a history column");
        for k in 0..t.len() {
            // After the first seconds: the step at t = 0 is resolved by the basis's time
            // scales from 3 s on (at 5 s the error is 0.03 K).
            if t[k] >= 20.0 {
                worst = worst.max((col[k] - conduction_series(x, t[k])).abs());
            }
        }
    }
    println!("bar alone: temperatures within {worst:.2e} K of the series from t = 20 s to 600 s");
    // Measured 1.2e-3 K: the basis's time scales follow the transient.
    assert!(worst < 0.01, "off the conduction series by {worst} K");
    // At rest, it stays at rest.
    assert!(rec.column("kinetic_energy").expect("a history column").iter().all(|&e| e == 0.0));
    // The stored heat is m c (T_mean − T_ref).
    let m_c = 7870.0 * 0.1 * 0.01 * 0.01 * 460.0;
    assert!((last(&rec, "heat_stored") - m_c * (last(&rec, "T_mean") - 293.15)).abs() < 1e-6 * m_c * 100.0);
}

/// θ(x, t) of the same bar (insulated at x = L, at rest from T_ref) whose end x = 0 follows
/// T_ref + A sin ωt: θ = A sin ωt + Σ b_n(t) sin(λ_n x), λ_n = (2n − 1)π / 2L, with
/// b_n' = −α λ_n² b_n − A ω cos(ωt) c_n, c_n = 4 / ((2n − 1)π) (the series of 1), b_n(0) = 0:
/// b_n = −A ω c_n (k cos ωt + ω sin ωt − k e^{−kt}) / (k² + ω²), k = α λ_n².
fn sine_end_series(x: f64, t: f64, amplitude: f64, omega: f64) -> f64 {
    let (a, l) = (45.0 / (7870.0 * 460.0), 0.1);
    let w = omega;
    let s: f64 = (0..2000)
        .map(|n| {
            let m = (2 * n + 1) as f64 * std::f64::consts::PI;
            let lam = m / (2.0 * l);
            let k = a * lam * lam;
            let b = -amplitude * w * (4.0 / m) * (k * (w * t).cos() + w * (w * t).sin() - k * (-k * t).exp())
                / (k * k + w * w);
            b * (lam * x).sin()
        })
        .sum();
    293.15 + amplitude * (w * t).sin() + s
}

/// The standard 1D transient conduction benchmark at default reduction settings: the bar's
/// end follows a sine (period 100 s, 20 K, as a 1 s table; the bar's slowest time constant
/// is 330 s), the other end insulated, over three periods. No reduction table: 6 thermal modes and the inferred time scales.
#[test]
fn sine_end_temperature_follows_its_series_at_default_reduction_settings() {
    let (amplitude, period, end, dt) = (20.0, 100.0, 300.0, 1.0);
    let omega = 2.0 * std::f64::consts::PI / period;
    let n = (end / dt) as usize;
    let times: Vec<String> = (0..=n).map(|k| format!("{}", dt * k as f64)).collect();
    let values: Vec<String> =
        (0..=n).map(|k| format!("{}", 293.15 + amplitude * (omega * dt * k as f64).sin())).collect();
    let text = scene_text("bar_heat_conduction.toml")
        .replace("reduction = { thermal_modes = 6, thermal_time_scales = [3.0, 10.0, 30.0, 100.0, 300.0] }\n", "")
        .replace(
            "temperature = 393.15",
            &format!("temperature = {{ time = [{}], value = [{}] }}", times.join(", "), values.join(", ")),
        )
        .replace("end_time = 600.0", &format!("end_time = {end}"));
    assert!(!text.contains("thermal_time_scales") && text.contains("end_time = 300"), "test setup");
    let worst_of = |text: &str, dir: &str| {
        let rec = run(&model(text, &temp_dir(dir)));
        let t = rec.column("time").expect("a history column");
        let mut worst: f64 = 0.0;
        for (x, name) in [(0.025, "T_25mm"), (0.05, "T_50mm"), (0.1, "T_far_end")] {
            let col = rec.column(name).expect("a history column");
            for k in 0..t.len() {
                worst = worst.max((col[k] - sine_end_series(x, t[k], amplitude, omega)).abs());
            }
        }
        worst
    };
    let worst = worst_of(&text, "sine-end");
    // The same with the static constraint modes only (no time scales).
    let static_only = worst_of(
        &text.replace("effects = {", "reduction = { thermal_time_scales = [] }\neffects = {"),
        "sine-end-static",
    );
    println!(
        "sine end, default reduction: interior temperatures within {worst:.3e} K of the series ({:.3} % of the \
         amplitude); static constraint modes only: {static_only:.3e} K ({:.2} %)",
        100.0 * worst / amplitude,
        100.0 * static_only / amplitude
    );
    // The target: 0.5 % of the amplitude (the 1 s table's own interpolation error is 0.05 %).
    assert!(worst < 5e-3 * amplitude, "off the series by {worst} K");
    assert!(static_only > 5e-3 * amplitude, "the static basis was expected to miss the target: {static_only} K");
}

/// The four-bar's kinematics depend only on its pin-to-pin distances: with the coupler's and
/// the rocker's current chord lengths (their elongation probes, heating and elastic
/// stretch included) Freudenstein's equation gives the rocker angle exactly.
#[test]
fn heated_four_bar_closes_with_its_current_chord_lengths() {
    let rec = run(&model(&scene_text("four_bar_heated.toml"), &temp_dir("four-bar")));
    let (crank, rocker) =
        (rec.column("crank_angle").expect("a history column"), rec.column("rocker_angle").expect("a history column"));
    let (ec, er) = (
        rec.column("coupler_elongation").expect("a history column"),
        rec.column("rocker_elongation").expect("a history column"),
    );
    let (mut worst, mut rigid): (f64, f64) = (0.0, 0.0);
    for k in 0..crank.len() {
        let exact = freudenstein_with([0.10, 0.35 + ec[k], 0.30 + er[k], 0.40], crank[k]);
        worst = worst.max(angle_difference(rocker[k], exact).abs());
        rigid = rigid.max(angle_difference(rocker[k], freudenstein_with([0.10, 0.35, 0.30, 0.40], crank[k])).abs());
    }
    let grown = ec.last().unwrap();
    println!(
        "heated four-bar: rocker angle within {worst:.2e} rad of Freudenstein with the chord lengths (the rigid lengths: {rigid:.2e} rad); coupler grew {grown:.3e} m"
    );
    assert!(worst < 1e-8, "rocker angle off Freudenstein (current lengths) by {worst} rad");
    // The heating matters: the coupler grows by ~0.2 mm, which turns the rocker measurably.
    assert!(*grown > 1e-4 && rigid > 100.0 * worst, "growth {grown} m, rigid-length error {rigid} rad");
    let phi = rec.column("constraint_residual").expect("a history column").into_iter().fold(0.0, f64::max);
    let q = rec.column("euler_norm_error").expect("a history column").into_iter().fold(0.0, f64::max);
    assert!(phi < 1e-10 && q < 1e-12, "max |Φ| = {phi}, max |‖q‖ − 1| = {q}");
    assert!(last(&rec, "coupler_T_max") <= 593.15 + 1e-6, "no temperature above the band's");
}

/// With the band held at T_ref and no damping, the motor's work is the change of kinetic
/// and strain energy (no gravity); the defect is the integrator's, O(h²). The crank runs at
/// 40 rad/s so that the links' inertia loads strain them enough for the strain energy to
/// count (at 10 rad/s it is below the integrator's defect).
#[test]
fn flexible_four_bar_motor_work_is_the_change_of_energy() {
    let cache = temp_dir("four-bar-energy");
    let defect = |h: f64| {
        let text = scene_text("four_bar_heated.toml")
            .replace("value = [293.15, 593.15]", "value = [293.15, 293.15]")
            .replace("speed = 10.0", "speed = 40.0")
            .replace("end_time = 1.0", "end_time = 0.25")
            .replace("step = 1e-3", &format!("step = {h:e}"));
        let rec = run(&model(&text, &cache));
        let (t, p) =
            (rec.column("time").expect("a history column"), rec.column("motor_power").expect("a history column"));
        let (ke, uc, ur) = (
            rec.column("kinetic_energy").expect("a history column"),
            rec.column("coupler_strain_energy").expect("a history column"),
            rec.column("rocker_strain_energy").expect("a history column"),
        );
        let e: Vec<f64> = (0..t.len()).map(|k| ke[k] + uc[k] + ur[k]).collect();
        let (mut work, mut worst, mut without_u) = (0.0, 0.0_f64, 0.0_f64);
        for k in 1..t.len() {
            work += 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]);
            worst = worst.max((work - (e[k] - e[0])).abs());
            without_u = without_u.max((work - (ke[k] - ke[0])).abs());
        }
        let swing =
            ke.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - ke.iter().cloned().fold(f64::INFINITY, f64::min);
        let u = (0..t.len()).map(|k| uc[k] + ur[k]).fold(0.0, f64::max);
        (worst, swing, u, without_u)
    };
    let (d1, swing, u1, without_u) = defect(2.5e-4);
    let (d2, _, _, _) = defect(1.25e-4);
    println!(
        "flexible four-bar at 40 rad/s: energy defect {d1:.3e} J (h = 2.5e-4), {d2:.3e} J (h = 1.25e-4), KE swing {swing:.3e} J, \
         strain energy up to {u1:.3e} J (the balance without it is off by {without_u:.3e} J)"
    );
    // Measured 3.4e-4 of the swing at h = 2.5e-4 and 4.2x less at half the step:
    // generalized-α's second-order error.
    assert!(d1 < 1e-3 * swing, "motor work and energy differ by {d1} J of a {swing} J swing");
    assert!(d2 < 0.4 * d1, "the defect falls when h halves: {d1} -> {d2}");
    // The strain energy is part of the balance, not a rounding term.
    assert!(without_u > 3.0 * d1, "without the strain energy the defect is {without_u} J, with it {d1} J");
}

#[test]
fn unchanged_bodies_are_loaded_and_changed_ones_reduced() {
    let cache = temp_dir("cache");
    let text = scene_text("four_bar_heated.toml");
    let mut s = parse(&text);
    let first = bodies(&mut s, &cache);
    assert!(first.iter().all(|(_, o)| matches!(o, BodyOrigin::Cache(Cached::Reduced(..)))));
    let again = bodies(&mut parse(&text), &cache);
    for ((a, _), (b, o)) in first.iter().zip(&again) {
        assert!(matches!(o, BodyOrigin::Cache(Cached::Loaded(_))), "`{}` is loaded the second time", b.name);
        assert_eq!(a, b, "the loaded body is the reduced one");
    }
    // A patch signal is an online input: the same body.
    let hotter = bodies(&mut parse(&text.replace("value = [293.15, 593.15]", "value = [293.15, 693.15]")), &cache);
    assert!(hotter.iter().all(|(_, o)| matches!(o, BodyOrigin::Cache(Cached::Loaded(_)))));
    // A thicker rocker is a different body; the coupler is unchanged.
    let thicker = text.replacen("length = 0.30, radius = 0.004", "length = 0.30, radius = 0.005", 1);
    let changed = bodies(&mut parse(&thicker), &cache);
    assert!(matches!(changed[0].1, BodyOrigin::Cache(Cached::Loaded(_))));
    assert!(matches!(changed[1].1, BodyOrigin::Cache(Cached::Reduced(..))));
}

#[test]
fn body_files_must_match_their_section() {
    let dir = temp_dir("body-file");
    let text = scene_text("four_bar_heated.toml");
    let coupler = bodies(&mut parse(&text), &dir).remove(0).0;
    let path = dir.join("coupler.tfbody");
    file::save(&coupler, &path).unwrap();
    let with_file = |t: &str| {
        t.replacen(
            "name = \"coupler\"\nkind = \"flexible\"",
            &format!("name = \"coupler\"\nkind = \"flexible\"\nbody_file = {:?}", path.display().to_string()),
            1,
        )
    };
    // The file with its own section: accepted (and not reduced).
    let mut s = parse(&with_file(&text));
    let loaded = bodies(&mut s, &dir);
    assert!(matches!(loaded[0].1, BodyOrigin::File(_)));
    assert_eq!(loaded[0].0, coupler);
    // An elastic section (no patches) with the heated body's file: refused, naming the keys.
    let elastic =
        with_file(&text).replace("[[bodies.patches]]\nname = \"hot_band\"", "[[bodies.patches_unused]]\nname = \"x\"");
    assert!(elastic.contains("patches_unused"));
    let mut cold = parse(&with_file(&text));
    cold.bodies[1].patches.clear();
    let err =
        load_bodies(&mut cold, Path::new("."), &BodyCache::new(&dir), &mut |_, _, _, _| {}).unwrap_err().to_string();
    for x in ["bodies[1].body_file", "different body section", "body.patches", "the body file has"] {
        assert!(err.contains(x), "`{x}` in: {err}");
    }
    let mut thin = parse(&with_file(&text.replacen("radius = 0.004", "radius = 0.003", 1)));
    let err =
        load_bodies(&mut thin, Path::new("."), &BodyCache::new(&dir), &mut |_, _, _, _| {}).unwrap_err().to_string();
    assert!(err.contains("body.mesh.radius: the body file has 0.004, the scene 0.003"), "{err}");
    // A file alone: its recorded section is used, and references to it are checked.
    let alone = with_file(&text);
    let start = alone.find("position = [0.10, 0.0, 0.0]\norientation").unwrap();
    let end = alone.find("[[bodies]]\nname = \"rocker\"").unwrap();
    let keep = "position = [0.10, 0.0, 0.0]\norientation = { axis = [0.0, 0.0, 1.0], angle = 0.9479697413828936 }\n\n";
    let alone = format!("{}{keep}{}", &alone[..start], &alone[end..]);
    let mut s = parse(&alone);
    assert!(s.bodies[1].mesh.is_none());
    let loaded = bodies(&mut s, &dir);
    assert_eq!(loaded[0].0, coupler);
    assert_eq!(s.bodies[1].interfaces.len(), 2, "the section is filled from the file");
    let mut bad = parse(&alone.replace("a = \"coupler.b\"", "a = \"coupler.c\""));
    let err =
        load_bodies(&mut bad, Path::new("."), &BodyCache::new(&dir), &mut |_, _, _, _| {}).unwrap_err().to_string();
    assert!(err.contains("joints[2].a") && err.contains("no marker `c`") && err.contains("`a`, `b`"), "{err}");
}

#[test]
fn flexible_probe_errors_name_the_key() {
    let text = scene_text("four_bar_heated.toml");
    let err = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        match any_from_toml_str(&text.replacen(from, to, 1), "fb.toml") {
            Ok(_) => panic!("`{to}` accepted"),
            Err(e) => e.to_string(),
        }
    };
    let e = err("kind = \"elongation\"\nbody = \"coupler\"", "kind = \"elongation\"\nbody = \"crank\"");
    assert!(e.contains("body") && e.contains("`crank` is rigid") && e.contains("`coupler`, `rocker`"), "{e}");
    let e = err(
        "kind = \"temperature\"\nbody = \"coupler\"\npoint = [0.175, 0.0, 0.0]",
        "kind = \"temperature\"\nbody = \"coupler\"",
    );
    assert!(e.contains(".point") && e.contains("needs `point`"), "{e}");
    let e = err("b = \"coupler.a\"", "b = \"coupler.end0\"");
    assert!(e.contains("joints[1].b") && e.contains("no marker `end0`") && e.contains("`a`, `b`"), "{e}");
    let e = err("radius = 0.004", "radius = -0.004");
    assert!(e.contains("bodies[1].mesh.radius") && e.contains("positive"), "{e}");
    // A point outside the body is found when the model is built.
    let cache = temp_dir("probe-errors");
    let mut s = parse(&text.replace(
        "point = [0.175, 0.0, 0.0]\n\n[[probes]]\nname = \"coupler_T_max\"",
        "point = [0.175, 0.01, 0.0]\n\n[[probes]]\nname = \"coupler_T_max\"",
    ));
    let reduced: Vec<ReducedBody> = bodies(&mut s, &cache).into_iter().map(|(rb, _)| rb).collect();
    let e = match build_system(&s, &reduced) {
        Ok(_) => panic!("a point outside the bar was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("band_temperature") && e.contains("no element of the body contains it"), "{e}");
}

/// The twin slider-crank (five bodies, two flexible rods on one crank pin): each slider sits
/// where the closed form puts it for its rod's current chord length, the constraints hold,
/// and both rods share one reduced body.
#[test]
fn twin_slider_crank_sliders_follow_their_rods_chord_lengths() {
    let cache = temp_dir("twin");
    let mut s = parse(&scene_text("twin_slider_crank.toml"));
    let loaded = bodies(&mut s, &cache);
    let files: Vec<&Path> = loaded
        .iter()
        .map(|(_, o)| match o {
            BodyOrigin::Cache(Cached::Reduced(p, _)) | BodyOrigin::Cache(Cached::Loaded(p)) => p.as_path(),
            BodyOrigin::File(p) => p.as_path(),
        })
        .collect();
    assert_eq!(files[0], files[1], "the two rods share one body file");
    assert!(matches!(loaded[1].1, BodyOrigin::Cache(Cached::Loaded(_))), "the second rod is loaded, not reduced");
    let reduced: Vec<ReducedBody> = loaded.into_iter().map(|(rb, _)| rb).collect();
    let rec = run(&build_system(&s, &reduced).unwrap());
    let (r, e) = (0.15, 0.10);
    let phi = rec.column("crank_angle").expect("a history column");
    let (xa, xb) =
        (rec.column("slider_a_x").expect("a history column"), rec.column("slider_b_x").expect("a history column"));
    let (la, lb) = (
        rec.column("rod_a_length_change").expect("a history column"),
        rec.column("rod_b_length_change").expect("a history column"),
    );
    let mut worst: f64 = 0.0;
    for k in 0..phi.len() {
        let (a, b) = (0.30 + la[k], 0.30 + lb[k]);
        let xa_exact = (a * a - e * e - r * r + 2.0 * e * r * phi[k].sin()).sqrt();
        let xb_exact = (b * b - e * e - r * r - 2.0 * e * r * phi[k].cos()).sqrt();
        worst = worst.max((xa[k] - xa_exact).abs()).max((xb[k] - xb_exact).abs());
    }
    println!("twin slider-crank: sliders within {worst:.2e} m of the closed form with the rods' chord lengths");
    assert!(worst < 1e-10, "slider positions off the closed form by {worst} m");
    // The rods bend (inertia loads at 100 rad/s) and grow (their bands are heated).
    let bend = rec.column("rod_a_midspan.y").expect("a history column").iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(bend > 1e-4 && *la.last().unwrap() > 1e-4, "rod a bends {bend} m, grows {} m", la.last().unwrap());
    assert!(la.last().unwrap() > lb.last().unwrap(), "the hotter band lengthens its rod more");
    let phi_max = rec.column("constraint_residual").expect("a history column").into_iter().fold(0.0, f64::max);
    let q = rec.column("euler_norm_error").expect("a history column").into_iter().fold(0.0, f64::max);
    assert!(phi_max < 1e-10 && q < 1e-12, "max |Φ| = {phi_max}, max |‖q‖ − 1| = {q}");
}

/// The twin slider-crank with its bands held at T_ref (damping is off): the motor's work
/// is the change of kinetic and strain energy, to the integrator's O(h²) defect.
#[test]
fn twin_slider_crank_motor_work_is_the_change_of_energy() {
    let cache = temp_dir("twin-energy");
    let defect = |h: f64| {
        let text = scene_text("twin_slider_crank.toml")
            .replace("value = [293.15, 693.15]", "value = [293.15, 293.15]")
            .replace("value = [293.15, 493.15]", "value = [293.15, 293.15]")
            .replace("end_time = 0.2", "end_time = 0.1")
            .replace("every = 10", "every = 1")
            .replace("step = 1e-4", &format!("step = {h:e}"));
        let rec = run(&model(&text, &cache));
        let col = |n: &str| rec.column(n).expect("a history column");
        let (t, p, ke, ua, ub) = (
            col("time"),
            col("motor_power"),
            col("kinetic_energy"),
            col("rod_a_strain_energy"),
            col("rod_b_strain_energy"),
        );
        let (mut work, mut worst, mut without_u) = (0.0, 0.0_f64, 0.0_f64);
        for k in 1..t.len() {
            work += 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]);
            worst = worst.max((work - (ke[k] + ua[k] + ub[k] - ke[0] - ua[0] - ub[0])).abs());
            without_u = without_u.max((work - (ke[k] - ke[0])).abs());
        }
        let swing =
            ke.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - ke.iter().cloned().fold(f64::INFINITY, f64::min);
        (worst, swing, without_u)
    };
    let (d1, swing, without_u) = defect(1e-4);
    let (d2, _, _) = defect(5e-5);
    println!(
        "twin slider-crank: energy defect {d1:.3e} J (h = 1e-4), {d2:.3e} J (h = 5e-5), KE swing {swing:.3e} J, without the strain energy {without_u:.3e} J"
    );
    assert!(d1 < 1e-3 * swing, "motor work and energy differ by {d1} J of a {swing} J swing");
    assert!(d2 < 0.4 * d1, "the defect falls when h halves: {d1} -> {d2}");
    assert!(without_u > 3.0 * d1, "the strain energy counts: {without_u} J without it, {d1} J with it");
}

/// A rigid body given by a mesh and a density: its mass, centre of mass and inertia are the
/// box's closed forms (the consistent mass integrates x xᵀ exactly), and the model runs.
#[test]
fn rigid_body_from_a_mesh_gets_the_box_mass_properties() {
    let text = r#"format = 2
name = "pendulum"

[loads]
gravity = [0.0, -9.81, 0.0]

[[bodies]]
name = "bar"
kind = "rigid"
mesh = { kind = "box_bar", length = 0.2, width = 0.02, height = 0.01, divisions = [10, 2, 1], element = "hex20" }
density = 7870.0
markers = [{ name = "pivot", position = [0.0, 0.0, 0.0] }]

[[joints]]
name = "hinge"
kind = "revolute"
a = "ground.origin"
b = "bar.pivot"
axis = "z"

[[probes]]
name = "angle"
kind = "joint_angle"
joint = "hinge"

[solver]
end_time = 0.2
step = 1e-3
"#;
    let mut s = parse(text);
    let loaded = bodies(&mut s, &temp_dir("rigid-mesh"));
    assert!(loaded.is_empty(), "no flexible body");
    let b = &s.bodies[0];
    let (l, w, h, rho) = (0.2, 0.02, 0.01, 7870.0);
    let m = rho * l * w * h;
    let expect = [m * (w * w + h * h) / 12.0, m * (l * l + h * h) / 12.0, m * (l * l + w * w) / 12.0];
    assert!((b.mass.unwrap() - m).abs() < 1e-12 * m, "mass {:?} vs {m}", b.mass);
    assert!((b.center_of_mass[0] - 0.1).abs() < 1e-12 && b.center_of_mass[1].abs() < 1e-12, "{:?}", b.center_of_mass);
    let j = b.inertia.unwrap();
    for i in 0..3 {
        assert!((j[i][i] - expect[i]).abs() < 1e-12 * expect[2], "I[{i}][{i}] = {} vs {}", j[i][i], expect[i]);
        for k in 0..3 {
            if k != i {
                assert!(j[i][k].abs() < 1e-12 * expect[2], "I[{i}][{k}] = {}", j[i][k]);
            }
        }
    }
    // It swings: a compound pendulum released horizontally falls (angle decreases).
    let rec = run(&build_system(&s, &[]).unwrap());
    assert!(*rec.column("angle").unwrap().last().unwrap() < -0.1);
}

/// The largest |W_motor + W_heating − ΔE| over a run of `text` at step `h` (E = T + Σ U), the
/// swing of ΔE, and W_heating. The heating changes p_T, and with it the strain energy and
/// (thermal inertia coupling) the kinetic energy at fixed q and v: its work over a step is
/// E(q, v, p_T,k) − E(q, v, p_T,k−1), averaged over the step's two ends (second order).
fn motor_and_heating_defect(text: &str, h: f64, cache: &Path) -> (f64, f64, f64) {
    use thermoflex::mechanism::Pose;
    use thermoflex::model::{Flow, Observer};
    use thermoflex::solver::GeneralizedAlpha;
    /// Time (NaN for a sample), motor power (NaN for a step), poses, v, p_T.
    type Step = (f64, f64, Vec<Pose>, nalgebra::DVector<f64>, Vec<Vec<f64>>);
    struct Energy {
        steps: Vec<Step>,
        power: usize,
    }
    impl Observer for Energy {
        fn on_step(&mut self, _: &Model, s: &GeneralizedAlpha, _: usize) -> Result<Flow, String> {
            self.steps.push((
                s.time(),
                f64::NAN,
                s.poses().to_vec(),
                s.velocities().clone(),
                s.thermal_outputs().to_vec(),
            ));
            Ok(Flow::Continue)
        }
        fn on_sample(&mut self, row: &[f64]) -> Result<Flow, String> {
            // With every = 1 each step's sample comes just before its on_step.
            self.steps.push((f64::NAN, row[self.power], Vec::new(), nalgebra::DVector::zeros(0), Vec::new()));
            Ok(Flow::Continue)
        }
    }
    let text = text.replace("every = 10", "every = 1");
    let model = model(&text, cache);
    let mut model = model;
    model.settings.step = h;
    let power = model.columns().iter().position(|c| c == "motor_power").unwrap();
    let mut obs = Energy { steps: Vec::new(), power };
    assert!(simulate(&model, &mut obs).completed());
    let mut rows = Vec::new();
    let mut p = f64::NAN;
    for (t, pw, q, v, pt) in obs.steps {
        if t.is_nan() {
            p = pw;
        } else {
            rows.push((t, p, q, v, pt));
        }
    }
    let mech = &model.mechanism;
    let energy = |q: &[Pose], v: &nalgebra::DVector<f64>, pt: &[Vec<f64>]| {
        let strain: f64 = model.flexible.iter().map(|(b, f)| f.strain_energy(&mech.config(*b, q, v, pt))).sum();
        mech.kinetic_energy(q, v, pt) + strain
    };
    let (mut work, mut heat, mut worst, mut swing) = (0.0, 0.0, 0.0_f64, 0.0_f64);
    let e0 = energy(&rows[0].2, &rows[0].3, &rows[0].4);
    for k in 1..rows.len() {
        let (a, b) = (&rows[k - 1], &rows[k]);
        work += 0.5 * (a.1 + b.1) * (b.0 - a.0);
        let at_b = energy(&b.2, &b.3, &b.4) - energy(&b.2, &b.3, &a.4);
        let at_a = energy(&a.2, &a.3, &b.4) - energy(&a.2, &a.3, &a.4);
        heat += 0.5 * (at_a + at_b);
        let e = energy(&b.2, &b.3, &b.4);
        worst = worst.max((work + heat - (e - e0)).abs());
        swing = swing.max((e - e0).abs());
    }
    (worst, swing, heat)
}

/// The heated four-bar (c) and the heated twin slider-crank (e) with their heating on and
/// damping off: the motor's work plus the heating's work on the mechanics equals the change
/// of kinetic and strain energy, to the integrator's O(h²).
#[test]
fn heated_mechanisms_motor_and_heating_work_is_the_change_of_energy() {
    let cases = [
        // The four-bar's crank at 40 rad/s so that the links' inertia loads count.
        (
            scene_text("four_bar_heated.toml")
                .replace("speed = 10.0", "speed = 40.0")
                .replace("end_time = 1.0", "end_time = 0.5"),
            2.5e-4,
            "four-bar",
        ),
        (scene_text("twin_slider_crank.toml").replace("end_time = 0.2", "end_time = 0.1"), 1e-4, "twin slider-crank"),
    ];
    let cache = temp_dir("heat-work");
    for (text, h, name) in cases {
        let (d1, swing, heat) = motor_and_heating_defect(&text, h, &cache);
        let (d2, _, _) = motor_and_heating_defect(&text, 0.5 * h, &cache);
        println!(
            "{name}: energy defect {d1:.3e} J (h = {h:e}), {d2:.3e} J (h/2), swing {swing:.3e} J, work of the heating {heat:.3e} J"
        );
        assert!(heat.abs() > 10.0 * d1, "{name}: the heating does work ({heat} J) well above the defect ({d1} J)");
        assert!(d1 < 2e-3 * swing, "{name}: motor + heating work and energy differ by {d1} J of a {swing} J swing");
        assert!(d2 < 0.4 * d1, "{name}: the defect falls when h halves: {d1} -> {d2}");
    }
}
