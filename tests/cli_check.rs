//! `thermoflex check`: each flexible body's FMU driven through its C ABI in a host that joins
//! the bodies by penalty spring-dampers agrees with the monolithic solver, probe by probe, on
//! the default (heated) slider-crank and on general scenes with one and two FMUs; and the
//! command fails (exit code 2) when the tolerance is made impossible — so the check can fail.
//!
//! Tolerances (stated by `check` itself and written to check.json, see thermoflex::check):
//! length probes within 3 δ + allowance, δ the joints' largest penalty stretch summed, angle
//! probes 3 δ / arm + allowance, temperatures the allowance alone (the heat equation does not
//! see the joints); the allowance is 1e-3 of the probe's range plus 5× the monolithic run's
//! own step-halving difference. Here we also check that the errors are not suspiciously zero
//! (the two runs really are different computations).

use std::path::Path;
use std::process::Command;

fn check(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_thermoflex")).arg("check").args(args).output().expect("run thermoflex");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn external_loop_agrees_with_monolithic_and_can_fail() {
    let dir = std::env::temp_dir().join(format!("thermoflex-cli-check-{}", std::process::id()));
    let d = dir.to_string_lossy().into_owned();
    // 20 ms (200 steps of the scene's 1e-4 s) at the default joint stiffness, 1e8 N/m.
    let (code, text) = check(&["--end-time", "0.02", "--out", &d]);
    assert_eq!(code, 0, "check should pass:\n{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("check.json")).expect("check.json"))
            .expect("valid JSON");
    assert_eq!(json["agree"], true);
    let q = json["quantities"].as_array().expect("quantities");
    let names: Vec<&str> = q.iter().filter_map(|e| e["quantity"].as_str()).collect();
    for want in ["slider_position", "rod_midspan_deflection_y", "rod_midspan_deflection_z", "rod_T_max", "rod_T_mean"] {
        assert!(names.contains(&want), "{want} missing from check.json");
    }
    let slider = q.iter().find(|e| e["quantity"] == "slider_position").expect("slider_position");
    let err = slider["max_error"].as_f64().expect("number");
    assert!(err > 0.0 && err <= slider["tolerance"].as_f64().expect("number"));

    // Reuse the packaged FMU; a tolerance a million times tighter must fail with exit code 2.
    let fmu = json["fmu"].as_str().expect("fmu path").to_string();
    assert!(Path::new(&fmu).is_file());
    let (code, text) = check(&["--end-time", "0.02", "--out", &d, "--fmu", &fmu, "--tolerance-scale", "1e-6"]);
    assert_eq!(code, 2, "an impossible tolerance must fail:\n{text}");
    assert!(text.contains("FAIL"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// General scenes: the welded cantilever (one FMU, a fixed joint to the ground) and the
/// heated four-bar (two FMUs, a rigid crank in the host, a motor): every compared probe
/// agrees, and the temperatures and pin positions are really compared.
#[test]
fn general_scenes_agree_probe_by_probe() {
    for (scene, end, fmus, compared) in [
        ("cantilever_heated", "0.05", 1, &["tip.y", "bow", "T_centre"][..]),
        ("four_bar_heated", "0.02", 2, &["rocker_angle", "coupler_rocker_pin.x", "band_temperature"][..]),
    ] {
        let dir = std::env::temp_dir().join(format!("thermoflex-cli-check-{scene}-{}", std::process::id()));
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{scene}.toml"));
        let (code, text) = check(&[path.to_str().unwrap(), "--end-time", end, "--out", dir.to_str().unwrap()]);
        assert_eq!(code, 0, "{scene}: check should pass:\n{text}");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("check.json")).unwrap()).unwrap();
        assert_eq!(json["agree"], true);
        assert_eq!(json["fmus"].as_array().unwrap().len(), fmus, "{scene}: one FMU per flexible body");
        let q = json["quantities"].as_array().unwrap();
        for want in compared {
            let e = q.iter().find(|e| e["quantity"] == *want).unwrap_or_else(|| panic!("{scene}: {want}"));
            assert_eq!(e["compared"], true, "{scene}: {want} is compared");
            assert!(e["max_error"].as_f64().unwrap() <= e["tolerance"].as_f64().unwrap());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The host alone (`thermoflex::fmi::host`) on the default rod FMU: it loads the packaged
/// library, finds variables and states by name, and its calls reach the model. Closed form:
/// a free, undeformed rod translating uniformly at Ṙ = (1, 2, 3) m/s with no loads (the
/// default scene has no gravity) has ẋ = (Ṙ, 0, …, 0) exactly, and explicit Euler through
/// the host's set-states / get-derivatives loop keeps the marker at R0 + Ṙ t (round-off
/// tolerance 1e-12 m).
#[test]
fn host_drives_the_rod_fmu() {
    use thermoflex::fmi::host::{ModelExchange, unpack};
    let dir = std::env::temp_dir().join(format!("thermoflex-host-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let scene = thermoflex::scene::default_scene();
    let (rb, _) = thermoflex::reduction::reduce(&scene.body_input(), Path::new("."), &mut |_| {}).expect("reduce");
    let lib = thermoflex::fmi::package::find_library().expect("libthermoflex.so built next to the test");
    let fmu = dir.join("rod.fmu");
    thermoflex::fmi::package_body(&rb, &lib, "rod", &fmu, thermoflex::fmi::FmiVersion::V2).expect("package");
    let unz = dir.join("unz");
    unpack(&fmu, &unz).expect("unpack");
    let mut me = ModelExchange::instantiate(&unz, "host-test").expect("instantiate");
    let v0 = [1.0, 2.0, 3.0];
    for (i, v) in v0.iter().enumerate() {
        let vr = me.vr(&format!("R_dot0[{}]", i + 1)).unwrap();
        me.set_reals(&[vr], &[*v]).unwrap();
    }
    me.setup_experiment(0.0).unwrap();
    me.enter_initialization_mode().unwrap();
    me.exit_initialization_mode().unwrap();
    let n = me.n_states();
    let names = me.description.state_names.clone();
    assert_eq!(names.iter().filter(|s| s.starts_with("p_f[")).count(), rb.n_f);
    let idx = |s: &str| names.iter().position(|n| n == s).expect("state name");
    let mut dx = vec![0.0; n];
    me.derivatives(&mut dx).unwrap();
    for i in 0..3 {
        assert!((dx[idx(&format!("R[{}]", i + 1))] - v0[i]).abs() < 1e-12, "{dx:?}");
    }
    let rest: f64 = dx
        .iter()
        .enumerate()
        .filter(|(j, _)| !(0..3).any(|i| *j == idx(&format!("R[{}]", i + 1))))
        .map(|(_, d)| d.abs())
        .fold(0.0, f64::max);
    assert!(rest < 1e-9, "derivatives other than Ṙ should vanish, max {rest}");
    let pos = [
        me.vr("marker[1].position[1]").unwrap(),
        me.vr("marker[1].position[2]").unwrap(),
        me.vr("marker[1].position[3]").unwrap(),
    ];
    let mut p0 = [0.0; 3];
    me.get_reals(&pos, &mut p0).unwrap();
    let h = 1e-3;
    let mut x = me.states().unwrap();
    for s in 0..100 {
        me.set_time(s as f64 * h).unwrap();
        me.set_states(&x).unwrap();
        me.derivatives(&mut dx).unwrap();
        for i in 0..n {
            x[i] += h * dx[i];
        }
        me.completed_integrator_step().unwrap();
    }
    me.set_states(&x).unwrap();
    let mut p = [0.0; 3];
    me.get_reals(&pos, &mut p).unwrap();
    for i in 0..3 {
        assert!((p[i] - p0[i] - v0[i] * 0.1).abs() < 1e-12, "marker drifted: {p:?} from {p0:?}");
    }
    assert!(me.set_reals(&[u32::MAX], &[0.0]).is_err(), "an unknown value reference must be an error");
    drop(me);
    let _ = std::fs::remove_dir_all(&dir);
}
