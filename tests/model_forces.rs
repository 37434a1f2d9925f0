//! Force elements in general scenes: a block on a rail held by a spring-damper against the
//! damped oscillator's closed form (and its energy with the damping off), and a load on a
//! marker against the motion it prescribes; errors for bad force references.

use thermoflex::model::{Recorder, build_system, simulate};
use thermoflex::scene::{SceneFile, any_from_toml_str};

/// A 2 kg block on a rail along x through the origin, its centre marker `c` starting at
/// x = 0.6 m; `extra` adds forces and probes.
fn scene(extra: &str, step: f64, end: f64) -> String {
    format!(
        r#"format = 2
name = "block"

[ground.points]
anchor = [0.0, 0.0, 0.0]

[[bodies]]
name = "block"
kind = "rigid"
mass = 2.0
inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]
markers = [{{ name = "c", position = [0.0, 0.0, 0.0] }}]
position = [0.6, 0.0, 0.0]

[[joints]]
name = "rail"
kind = "prismatic"
a = "ground.anchor"
b = "block.c"
axis = "x"

[[probes]]
name = "x"
kind = "position"
marker = "block.c"
component = "x"

[[probes]]
name = "kinetic_energy"
kind = "kinetic_energy"

{extra}

[solver]
end_time = {end}
step = {step}
newton_rtol = 1e-12
newton_atol = 1e-14

[output]
every = 1
"#
    )
}

fn run(text: &str) -> Recorder {
    let SceneFile::System(s) = any_from_toml_str(text, "block.toml").unwrap_or_else(|e| panic!("{e}")) else {
        panic!("a general scene")
    };
    let mut rec = Recorder::default();
    let report = simulate(&build_system(&s, &[]).unwrap_or_else(|e| panic!("{e}")), &mut rec);
    assert!(report.completed(), "{:?}", report.failure);
    rec
}

const SPRING: &str = r#"
[[forces]]
name = "spring"
kind = "spring_damper"
a = "ground.anchor"
b = "block.c"
stiffness = 200.0
damping = DAMPING
free_length = 0.5

[[probes]]
name = "tension"
kind = "spring_tension"
force = "spring"

[[probes]]
name = "spring_energy"
kind = "spring_energy"
force = "spring"
"#;

#[test]
fn spring_damper_block_follows_the_damped_oscillator() {
    // m = 2 kg, k = 200 N/m, c = 4 N s/m: ω₀ = 10 rad/s, ζ = c / (2 m ω₀) = 0.1.
    let (m, k, c, x0): (f64, f64, f64, f64) = (2.0, 200.0, 4.0, 0.1);
    let rec = run(&scene(&SPRING.replace("DAMPING", "4.0"), 1e-3, 2.0));
    let (w0, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let exact = |t: f64| 0.5 + x0 * (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin());
    let (t, x) = (rec.column("time").unwrap(), rec.column("x").unwrap());
    let worst = t.iter().zip(&x).map(|(t, x)| (x - exact(*t)).abs()).fold(0.0, f64::max);
    println!("spring-damper block: max |x − closed form| = {worst:.3e} m of a {x0} m amplitude");
    // Generalized-α's phase and amplitude error over 3 periods at ω h = 0.01, second order:
    // measured 3.2e-5 of the amplitude.
    assert!(worst < 1e-4 * x0, "off the closed form by {worst} m");
    // The tension at the start: k (L − L₀) = 200 · 0.1 = 20 N.
    assert!((rec.column("tension").unwrap()[0] - 20.0).abs() < 1e-9);
}

#[test]
fn undamped_spring_keeps_the_energy() {
    let rec = run(&scene(&SPRING.replace("DAMPING", "0.0"), 1e-3, 2.0));
    let (ke, pe) = (rec.column("kinetic_energy").unwrap(), rec.column("spring_energy").unwrap());
    let e0 = ke[0] + pe[0];
    assert!((e0 - 0.5 * 200.0 * 0.1 * 0.1).abs() < 1e-12, "initial energy {e0} J");
    let drift = ke.iter().zip(&pe).map(|(a, b)| (a + b - e0).abs()).fold(0.0, f64::max);
    println!("undamped spring: energy within {drift:.3e} J of {e0} J");
    // Generalized-α (ρ∞ = 0.8) dissipates little at ω h = 0.01: measured 3e-7 of the energy
    // over 2 s (about 3 periods).
    assert!(drift < 1e-5 * e0, "energy drift {drift} J of {e0} J");
}

#[test]
fn a_load_on_a_marker_moves_the_block_as_prescribed() {
    // F_x = 3 t (a table ramp): x = x₀ + (3 / m) t³ / 6.
    let load = r#"
[[forces]]
name = "push"
kind = "load"
marker = "block.c"
force = [{ time = [0.0, 1.0], value = [0.0, 3.0] }, 0.0, 0.0]
"#;
    let rec = run(&scene(load, 1e-3, 1.0));
    let (t, x) = (rec.column("time").unwrap(), rec.column("x").unwrap());
    let worst = t.iter().zip(&x).map(|(t, x)| (x - (0.6 + 3.0 / 2.0 * t.powi(3) / 6.0)).abs()).fold(0.0, f64::max);
    println!("load on the block: max |x − x₀ − F t³/(6 m)| = {worst:.3e} m");
    assert!(worst < 1e-6, "off by {worst} m");
    // In the marker's axes: the block is turned by 90° about z, so its x axis is global y and
    // a force along marker x pushes it across the rail, where the rail takes it: no motion.
    let turned = scene(&load.replace("force = [", "axes = \"marker\"\nforce = ["), 1e-3, 1.0).replace(
        "position = [0.6, 0.0, 0.0]",
        "position = [0.6, 0.0, 0.0]\norientation = { axis = [0.0, 0.0, 1.0], angle = 1.5707963267948966 }",
    );
    let x = run(&turned).column("x").unwrap();
    assert!(x.iter().all(|v| (v - 0.6).abs() < 1e-9), "the rail holds a push across it");
}

#[test]
fn bad_forces_name_the_key() {
    let cases: [(&str, &[&str]); 5] = [
        (
            "[[forces]]\nname = \"s\"\nkind = \"spring_damper\"\na = \"ground.anchor\"\nb = \"block.q\"\nstiffness = 1.0",
            &["forces[0].b", "no marker `q`", "`c`"],
        ),
        (
            "[[forces]]\nname = \"s\"\nkind = \"spring_damper\"\na = \"ground.anchor\"\nb = \"block.c\"\nstiffness = -1.0",
            &["forces[0].stiffness", ">= 0"],
        ),
        (
            "[[forces]]\nname = \"p\"\nkind = \"load\"\nmarker = \"block.c\"",
            &["forces[0].force", "needs `force` or `torque`"],
        ),
        (
            "[[forces]]\nname = \"p\"\nkind = \"load\"\nmarker = \"block.c\"\nforce = [1.0, 0.0, 0.0]\nstiffness = 3.0",
            &["forces[0].stiffness", "does not use"],
        ),
        (
            "[[probes]]\nname = \"t\"\nkind = \"spring_tension\"\nforce = \"nothing\"",
            &["probes[2].force", "no force `nothing`"],
        ),
    ];
    for (extra, expected) in cases {
        let e = match any_from_toml_str(&scene(extra, 1e-3, 0.1), "block.toml") {
            Ok(_) => panic!("accepted: {extra}"),
            Err(e) => e.to_string(),
        };
        for x in expected {
            assert!(e.contains(x), "`{x}` in: {e}");
        }
    }
}

/// A translation driver with a signal moves the block along its rail as the signal says,
/// and its force is what holds the spring: the block moves at constant speed, so the driver
/// force is the spring's tension k s(t) (a closed form).
#[test]
fn translation_driver_follows_its_signal_and_holds_the_spring() {
    let extra = r#"
[[drivers]]
name = "actuator"
joint = "rail"
kind = "translation"
signal = { time = [0.0, 1.0], value = [0.0, 0.05] }

[[forces]]
name = "spring"
kind = "spring_damper"
a = "ground.anchor"
b = "block.c"
stiffness = 200.0

[[probes]]
name = "s"
kind = "driver_position"
driver = "actuator"

[[probes]]
name = "push"
kind = "driver_force"
driver = "actuator"

[[probes]]
name = "tension"
kind = "spring_tension"
force = "spring"

[[probes]]
name = "rail_travel"
kind = "joint_translation"
joint = "rail"
"#;
    let rec = run(&scene(extra, 1e-3, 1.0));
    // The rail's translation is the block's position along it (the rail's ground point is
    // the origin).
    let (x, travel) = (rec.column("x").unwrap(), rec.column("rail_travel").unwrap());
    assert!(x.iter().zip(&travel).all(|(a, b)| (a - b).abs() < 1e-12), "joint translation = x");
    let col = |n: &str| rec.column(n).unwrap();
    let (t, x, s, push, tension) = (col("time"), col("x"), col("s"), col("push"), col("tension"));
    let mut worst: [f64; 3] = [0.0; 3];
    for k in 0..t.len() {
        worst[0] = worst[0].max((x[k] - (0.6 + 0.05 * t[k])).abs());
        worst[1] = worst[1].max((s[k] - 0.05 * t[k]).abs());
        // The spring's free length is the initial distance (0.6 m): tension k s.
        worst[2] = worst[2].max((push[k] - 200.0 * 0.05 * t[k]).abs().max((tension[k] - push[k]).abs()));
    }
    println!(
        "translation driver: position {:.2e} m, law {:.2e} m, force {:.2e} N off the closed form",
        worst[0], worst[1], worst[2]
    );
    assert!(worst[0] < 1e-9 && worst[1] < 1e-15, "{worst:?}");
    // The force comes from the multipliers, converged to the Newton tolerance of the scene.
    assert!(worst[2] < 1e-6 * 10.0, "{worst:?}");
}
