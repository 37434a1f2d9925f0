//! `thermoflex check`: the rod FMU driven through its C ABI in the external crank-slider loop
//! agrees with the monolithic solver on the default (heated) scene, and the command fails
//! (exit code 2) when the tolerance is made impossible — so the check can fail.
//!
//! Tolerances (stated by `check` itself and written to check.json): slider position and
//! mid-span deflection within 3 δ + 1e-3 × excursion, δ = (max|F_pin| + max|F_slider|)/k the
//! stretch of the spring-damper joints of stiffness k; temperatures within 1e-3 × excursion
//! (the heat equation does not see the joints). Here we also check that the errors are not
//! suspiciously zero (the two runs really are different computations).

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
    // 10 ms: a quarter of a crank revolution at 150 rad/s, 100 steps of the scene's 1e-4 s.
    let (code, text) = check(&["--end-time", "0.01", "--out", &d]);
    assert_eq!(code, 0, "check should pass:\n{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("check.json")).expect("check.json")).expect("valid JSON");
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
    let (code, text) = check(&["--end-time", "0.01", "--out", &d, "--fmu", &fmu, "--tolerance-scale", "1e-6"]);
    assert_eq!(code, 2, "an impossible tolerance must fail:\n{text}");
    assert!(text.contains("FAIL"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
