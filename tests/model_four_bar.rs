//! The rigid four-bar (scenes/four_bar_rigid.toml) as a general scene: the rocker angle
//! against Freudenstein's closed form, the driver's power against the change of kinetic
//! energy, bounded constraint residual, and errors for bad references.

use std::path::Path;
use thermoflex::model::{Model, Recorder, build_system, simulate};
use thermoflex::scene::{SceneFile, SystemScene, any_from_toml_str, load_any};

const SCENE: &str = "scenes/four_bar_rigid.toml";
/// Crank a, coupler b, rocker c, ground d, m.
const A: f64 = 0.10;
const B: f64 = 0.35;
const C: f64 = 0.30;
const D: f64 = 0.40;

fn scene() -> SystemScene {
    match load_any(&Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE)).expect("the four-bar scene loads").0 {
        SceneFile::System(s) => s,
        SceneFile::Single(_) => panic!("{SCENE} is a general (format 2) scene"),
    }
}

fn run(model: &Model) -> Recorder {
    let mut rec = Recorder::default();
    let report = simulate(model, &mut rec);
    assert!(report.completed(), "the run failed: {:?}", report.failure);
    rec
}

/// The rocker angle θ4 of the open assembly for crank angle θ2, from Freudenstein's
/// equation K1 cos θ4 − K2 cos θ2 + K3 = cos(θ2 − θ4), written as
/// P cos θ4 + Q sin θ4 = R and solved by the half-angle substitution.
fn freudenstein(theta2: f64) -> f64 {
    freudenstein_with([A, B, C, D], theta2)
}

/// As [`freudenstein`] for link lengths `[a, b, c, d]` (crank, coupler, rocker, ground).
pub fn freudenstein_with([a, b, c, d]: [f64; 4], theta2: f64) -> f64 {
    let (k1, k2, k3) = (d / a, d / c, (a * a - b * b + c * c + d * d) / (2.0 * a * c));
    let p = k1 - theta2.cos();
    let q = -theta2.sin();
    let r = k2 * theta2.cos() - k3;
    // (R + P) u² − 2 Q u + (R − P) = 0 with u = tan(θ4 / 2); the open branch takes the root
    // with θ4 in (0, π) at θ2 = 0.
    let disc = (q * q + p * p - r * r).sqrt();
    let u = (q + disc) / (r + p);
    2.0 * u.atan()
}

/// `x − y` wrapped into (−π, π].
pub fn angle_difference(x: f64, y: f64) -> f64 {
    (x - y + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

#[test]
fn rocker_angle_follows_freudenstein() {
    let s = scene();
    let model = build_system(&s, &[]).expect("the four-bar assembles");
    let rec = run(&model);
    let (t, crank, rocker) = (
        rec.column("time").expect("a history column"),
        rec.column("crank_angle").expect("a history column"),
        rec.column("rocker_angle").expect("a history column"),
    );
    assert_eq!(t.len(), 1001, "every step is sampled over 1 s");
    // The closed form at t = 0 is the scene's placement (108.63°).
    assert!((freudenstein(0.0) - 1.8959394827657874).abs() < 1e-12, "{}", freudenstein(0.0));
    let mut worst: f64 = 0.0;
    for k in 0..t.len() {
        // The crank angle is the driver's: 10 t, continuous over turns.
        assert!((crank[k] - 10.0 * t[k]).abs() < 1e-9, "crank angle {} at t = {}", crank[k], t[k]);
        let expected = freudenstein(crank[k]);
        // The rocker angle is unwrapped; the closed form is in (0, π).
        worst = worst.max(angle_difference(rocker[k], expected).abs());
    }
    // Index-3 generalized-α holds the position constraints to the Newton tolerance, so
    // the configuration is exact up to it: 1e-6 rad is the bound.
    assert!(worst < 1e-6, "rocker angle off Freudenstein's by {worst:e} rad");
    println!("four-bar: rocker angle within {worst:.2e} rad of Freudenstein's closed form over 1 s");
}

#[test]
fn driver_power_equals_rate_of_kinetic_energy() {
    // Torque × speed integrated over the run equals the change of kinetic energy (no
    // gravity, no damping). The integrator's own error in this balance is O(h²): the
    // defect must fall about 4× when h halves, and be small against the energy swing.
    let defect = |h: f64| {
        let mut s = scene();
        s.solver.step = h;
        s.solver.end_time = 0.7;
        let rec = run(&build_system(&s, &[]).unwrap());
        let (t, p, e) = (
            rec.column("time").expect("a history column"),
            rec.column("motor_power").expect("a history column"),
            rec.column("kinetic_energy").expect("a history column"),
        );
        let (mut work, mut worst) = (0.0, 0.0_f64);
        for k in 1..t.len() {
            work += 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]);
            worst = worst.max((work - (e[k] - e[0])).abs());
        }
        let swing =
            e.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - e.iter().cloned().fold(f64::INFINITY, f64::min);
        (worst, swing)
    };
    let (d1, swing) = defect(1e-3);
    let (d2, _) = defect(5e-4);
    println!("four-bar energy balance: defect {d1:.3e} J (h = 1e-3), {d2:.3e} J (h = 5e-4), KE swing {swing:.3e} J");
    assert!(swing > 1e-3, "the kinetic energy varies over a turn ({swing} J)");
    assert!(d1 < 1e-3 * swing, "driver work and kinetic energy differ by {d1} J of a {swing} J swing");
    // Measured 3.2× (trapezoidal power and the integrator, both second order).
    assert!(d2 < 0.4 * d1, "the defect falls by more than 2.5× when h halves: {d1} -> {d2}");
}

#[test]
fn constraints_and_euler_parameters_stay_bounded() {
    let rec = run(&build_system(&scene(), &[]).unwrap());
    let phi = rec.column("constraint_residual").expect("a history column").into_iter().fold(0.0, f64::max);
    let q = rec.column("euler_norm_error").expect("a history column").into_iter().fold(0.0, f64::max);
    assert!(phi < 1e-10, "max |Φ| = {phi}");
    assert!(q < 1e-12, "max |‖q‖ − 1| = {q}");
    // Vector probes give one column per component.
    let z = rec.column("coupler_rocker_pin.z").expect("a history column").iter().fold(0.0_f64, |m, z| m.max(z.abs()));
    assert!(z < 1e-9, "the linkage stays in its plane: |z| up to {z}");
}

fn error_of(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE)).unwrap();
    assert!(text.contains(from), "the scene contains `{from}`");
    match any_from_toml_str(&text.replacen(from, to, 1), "four_bar.toml") {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_references_name_the_key_and_the_valid_names() {
    let cases: [(&str, &str, &[&str]); 8] = [
        ("b = \"crank.o\"", "b = \"crank.x\"", &["four_bar.toml", "joints[0].b", "no marker `x`", "`o`, `a`"]),
        (
            "b = \"crank.o\"",
            "b = \"crnk.o\"",
            &["joints[0].b", "no body `crnk`", "`ground`, `crank`, `coupler`, `rocker`"],
        ),
        ("a = \"ground.o2\"", "a = \"ground.o3\"", &["joints[0].a", "no point `o3`", "`origin`, `o2`, `o4`"]),
        (
            "joint = \"crank_pivot\"",
            "joint = \"crank_pivo\"",
            &["drivers[0].joint", "no joint `crank_pivo`", "`crank_pivot`"],
        ),
        ("joint = \"crank_pivot\"", "joint = \"crank_coupler\"", &["drivers[0].joint", "needs a revolute joint"]),
        ("driver = \"motor\"", "driver = \"motr\"", &["probes[3].driver", "no driver `motr`", "`motor`"]),
        ("axis_b = \"z\"", "axis_b = \"w\"", &["joints[2].axis_b", "no ground axis `w`", "`x`, `y`, `z`"]),
        ("name = \"rocker\"", "name = \"crank\"", &["bodies[2].name", "unique", "bodies[0].name"]),
    ];
    for (from, to, expected) in cases {
        let e = error_of(from, to);
        for x in expected {
            assert!(e.contains(x), "error for `{to}` should mention `{x}`:\n{e}");
        }
        assert!(e.contains("line "), "error for `{to}` has a position: {e}");
    }
    // A joint kind that needs an axis, and a rigid body's keys on a flexible body.
    let e = error_of("kind = \"spherical\"", "kind = \"revolute\"");
    assert!(e.contains("joints[1].axis") && e.contains("needs its axis"), "{e}");
    let e = error_of("kind = \"rigid\"", "kind = \"flexible\"");
    for x in ["bodies[0].mass", "does not take `mass`", "bodies[0].markers", "its interfaces", "bodies[0].mesh"] {
        assert!(e.contains(x), "a rigid body's keys on a flexible body: `{x}` in\n{e}");
    }
}

/// Joint reactions against Newton–Euler: the forces the joints apply to the coupler sum to
/// its mass times the acceleration of its centre (Newton), and the torques about the rocker's
/// pivot of the forces on the rocker sum to its inertia about the pivot times its angular
/// acceleration (Euler). The accelerations come from the recorded motion by central
/// differences, O(h²).
#[test]
fn joint_reactions_obey_newton_euler() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE)).unwrap();
    let text = text
        .replace(
            "markers = [{ name = \"a\", position = [0.0, 0.0, 0.0] }, { name = \"b\", position = [0.35, 0.0, 0.0] }]",
            "markers = [{ name = \"a\", position = [0.0, 0.0, 0.0] }, { name = \"b\", position = [0.35, 0.0, 0.0] }, \
             { name = \"mid\", position = [0.175, 0.0, 0.0] }]",
        )
        .replace(
            "[solver]",
            "[[probes]]\nname = \"coupler_mid_v\"\nkind = \"velocity\"\nmarker = \"coupler.mid\"\n\n\
[[probes]]\nname = \"pin_a\"\nkind = \"joint_force\"\njoint = \"crank_coupler\"\n\n\
[[probes]]\nname = \"pin_b\"\nkind = \"joint_force\"\njoint = \"coupler_rocker\"\n\n\
[[probes]]\nname = \"pin_b_torque\"\nkind = \"joint_torque\"\njoint = \"coupler_rocker\"\ncomponent = \"z\"\n\n\
[[probes]]\nname = \"pivot\"\nkind = \"joint_force\"\njoint = \"rocker_pivot\"\n\n\
[[probes]]\nname = \"pivot_torque\"\nkind = \"joint_torque\"\njoint = \"rocker_pivot\"\ncomponent = \"z\"\n\n[solver]",
        );
    let s = match any_from_toml_str(&text, "four_bar_reactions.toml").unwrap_or_else(|e| panic!("{e}")) {
        SceneFile::System(s) => s,
        SceneFile::Single(_) => unreachable!(),
    };
    // The multipliers are converged only as far as Newton's test on the position increment
    // takes them: at the default tolerances the reactions carry up to 2e-3 of their scale of
    // Newton error (measured), so the check tightens the tolerances to see the integrator's.
    let mut s = s;
    s.solver.newton_rtol = Some(1e-13);
    s.solver.newton_atol = Some(1e-15);
    let (newton, euler) = newton_euler_defects(&s);
    let mut fine = s.clone();
    fine.solver.step = 5e-4;
    let (newton2, euler2) = newton_euler_defects(&fine);
    println!(
        "four-bar reactions vs Newton-Euler (relative): {newton:.2e}, {euler:.2e} at h = 1e-3; {newton2:.2e}, {euler2:.2e} at h = 5e-4"
    );
    // Measured 8.0e-5 and 1.2e-4 at h = 1e-3, 5x less at half the step: O(h²).
    assert!(newton < 3e-4 && euler < 3e-4, "Newton {newton}, Euler {euler} of their scales");
    assert!(newton2 < 0.4 * newton && euler2 < 0.4 * euler, "the defects fall with h²: {newton2}, {euler2}");
}

fn newton_euler_defects(s: &SystemScene) -> (f64, f64) {
    let rec = run(&build_system(s, &[]).unwrap());
    let col = |n: &str| rec.column(n).unwrap_or_else(|| panic!("column {n}"));
    let t = col("time");
    let h = t[1] - t[0];
    let (m_c, i_o) = (0.35, 2.25e-3 + 0.30 * 0.15 * 0.15);
    let (mut newton, mut euler, mut f_scale, mut t_scale): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    let rocker = col("rocker_angle");
    let (pin_x, pin_y) = (col("coupler_rocker_pin.x"), col("coupler_rocker_pin.y"));
    // After the integrator's start-up transient: generalized-α's multipliers carry an O(h)
    // error at the first steps that its numerical damping removes.
    let start = t.iter().position(|&x| x >= 0.05).unwrap_or(1).max(1);
    for k in start..t.len() - 1 {
        for (c, axis) in ["x", "y"].iter().enumerate() {
            let v = col(&format!("coupler_mid_v.{axis}"));
            let a = (v[k + 1] - v[k - 1]) / (2.0 * h);
            // On the coupler: the crank pin's reaction (coupler is its side b) and minus the
            // rocker pin's (the rocker is that joint's side b).
            let f = col(&format!("pin_a.{axis}"))[k] - col(&format!("pin_b.{axis}"))[k];
            newton = newton.max((f - m_c * a).abs());
            f_scale = f_scale.max((m_c * a).abs());
            let _ = c;
        }
        let alpha = (rocker[k + 1] - 2.0 * rocker[k] + rocker[k - 1]) / (h * h);
        // Torques about the pivot O4 = (0.40, 0, 0): the pivot's own (about the pivot marker),
        // and the pin's force at the pin plus its torque.
        let (fx, fy) = (col("pin_b.x")[k], col("pin_b.y")[k]);
        let moment = col("pivot_torque")[k] + col("pin_b_torque")[k] + (pin_x[k] - 0.40) * fy - pin_y[k] * fx;
        euler = euler.max((moment - i_o * alpha).abs());
        t_scale = t_scale.max((i_o * alpha).abs());
    }
    (newton / f_scale, euler / t_scale)
}

/// A rotation driver's signal equal to its constant speed gives the same run (to Newton's
/// tolerance).
#[test]
fn a_driver_signal_reproduces_the_constant_speed() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE)).unwrap();
    let signal = text.replace("speed = 10.0", "signal = { time = [0.0, 2.0], value = [0.0, 20.0] }");
    assert_ne!(signal, text);
    let parse = |t: &str| match any_from_toml_str(t, "four_bar.toml").unwrap_or_else(|e| panic!("{e}")) {
        SceneFile::System(s) => s,
        SceneFile::Single(_) => unreachable!(),
    };
    let a = run(&build_system(&parse(&text), &[]).unwrap());
    let b = run(&build_system(&parse(&signal), &[]).unwrap());
    let (ra, rb) = (a.column("rocker_angle").unwrap(), b.column("rocker_angle").unwrap());
    let worst = ra.iter().zip(&rb).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    // The two laws agree to round-off; the runs then to Newton's tolerance (measured 3.9e-10).
    assert!(worst < 1e-8, "rocker angle differs by {worst} rad");
    // A speed and a signal together, or a signal not starting at 0, are refused.
    let both = text.replace("speed = 10.0", "speed = 10.0\nsignal = 0.0");
    let e = any_from_toml_str(&both, "four_bar.toml").unwrap_err().to_string();
    assert!(e.contains("drivers[0].signal") && e.contains("not both"), "{e}");
    let late = text.replace("speed = 10.0", "signal = { time = [0.0, 1.0], value = [0.5, 1.0] }");
    let e = any_from_toml_str(&late, "four_bar.toml").unwrap_err().to_string();
    assert!(e.contains("drivers[0].signal") && e.contains("starting at 0"), "{e}");
}

/// Joint angles and a marker's orientation: the crank pivot turns with the driver, the
/// rocker pivot by the rocker angle's change, and the coupler's Euler parameters describe a
/// turn about z by the coupler's direction angle.
#[test]
fn joint_angle_and_orientation_probes_follow_the_links() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE)).unwrap();
    let extra = "[[probes]]\nname = \"pivot2\"\nkind = \"joint_angle\"\njoint = \"crank_pivot\"\n\n\
[[probes]]\nname = \"pivot4\"\nkind = \"joint_angle\"\njoint = \"rocker_pivot\"\n\n\
[[probes]]\nname = \"coupler_q\"\nkind = \"orientation\"\nmarker = \"coupler.a\"\n\n\
[[probes]]\nname = \"coupler_angle\"\nkind = \"direction_angle\"\nfrom = \"coupler.a\"\nto = \"coupler.b\"\n\n[solver]";
    let SceneFile::System(s) = any_from_toml_str(&text.replace("[solver]", extra), "fb.toml").unwrap() else {
        unreachable!()
    };
    let rec = run(&build_system(&s, &[]).unwrap());
    let col = |n: &str| rec.column(n).unwrap_or_else(|| panic!("{n}"));
    let (crank, rocker, p2, p4) = (col("crank_angle"), col("rocker_angle"), col("pivot2"), col("pivot4"));
    let (qw, qz, coupler) = (col("coupler_q.w"), col("coupler_q.z"), col("coupler_angle"));
    let mut worst: f64 = 0.0;
    for k in 0..crank.len() {
        worst = worst.max((p2[k] - crank[k]).abs()).max((p4[k] - (rocker[k] - rocker[0])).abs());
        worst = worst.max(angle_difference(2.0 * qz[k].atan2(qw[k]), coupler[k]).abs());
    }
    // Both sides of each measure read the same solved configuration: round-off apart.
    assert!(worst < 1e-10, "joint angles / orientation off by {worst} rad");
    // A joint angle of a spherical joint is refused.
    let bad = text
        .replace("[solver]", "[[probes]]\nname = \"x\"\nkind = \"joint_angle\"\njoint = \"crank_coupler\"\n\n[solver]");
    let e = any_from_toml_str(&bad, "fb.toml").unwrap_err().to_string();
    assert!(e.contains("joint_angle") && e.contains("revolute or cylindrical") && e.contains("spherical"), "{e}");
}
