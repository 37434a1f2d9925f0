//! `thermoflex reduce` end to end: the built binary on the default rod scene writes a
//! report whose frequencies and time constants match closed-form solutions, and a body
//! file that loads back; a malformed scene fails with a message naming file and key.

use std::path::{Path, PathBuf};
use std::process::Command;

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_thermoflex"))
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A fresh folder under cargo's per-target temporary directory.
fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_reduce_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn default_rod_report_and_body_file() {
    let out = temp_dir("rod");
    let run = binary()
        .args(["reduce"])
        .arg(repo("scenes/slider_crank_heated.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run thermoflex");
    assert!(run.status.success(), "reduce failed: {}", String::from_utf8_lossy(&run.stderr));
    // stderr is not a terminal here: no progress bar is drawn into it, but each stage is a
    // line, so that a long reduction in a log is not silent.
    let err = String::from_utf8_lossy(&run.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines.first().is_some_and(|l| l.starts_with("reduce [1/7] mesh")), "{err}");
    assert!(lines.iter().all(|l| l.starts_with("reduce [")), "only stage lines: {err}");
    assert!(!err.contains('\r') && !err.contains('\u{1b}'), "no bar drawn: {err:?}");

    let text = std::fs::read_to_string(out.join("report.json")).expect("report.json");
    let report: serde_json::Value = serde_json::from_str(&text).expect("report.json is JSON");
    let numbers = |key: &str| -> Vec<f64> {
        let (a, b) = key.split_once('.').expect("dotted key");
        report[a][b]
            .as_array()
            .unwrap_or_else(|| panic!("{key} missing in {text}"))
            .iter()
            .map(|v| v.as_f64().expect("a number"))
            .collect()
    };
    let f = numbers("structural.frequencies_hz");
    let tau = numbers("thermal.time_constants_s");
    assert_eq!(f.len(), 8, "scene asks for 8 structural modes");
    assert_eq!(tau.len(), 6, "scene asks for 6 thermal modes");

    // Clamped-clamped Euler-Bernoulli (the interfaces are rigid end couplings, the body
    // frame fixes end0, the fixed-interface modes fix end1): f₁ = (β₁L)² / (2π L²) ·
    // √(EI/ρA), β₁L = 4.730041, round section EI/ρA = E r² / (4ρ). 1 %: the Hex20 mesh
    // (30 axial elements) and shear (L/r = 100, Timoshenko ≈ 0.1 %) move it by less.
    let (e, rho, r, l): (f64, f64, f64, f64) = (200e9, 7870.0, 0.003, 0.30);
    let beta_l: f64 = 4.730_040_7;
    let f1 = beta_l.powi(2) / (2.0 * std::f64::consts::PI * l * l) * (e * r * r / (4.0 * rho)).sqrt();
    assert!((f[0] - f1).abs() < 0.01 * f1, "first frequency {} Hz, Euler-Bernoulli {f1} Hz", f[0]);
    // A round bar has repeated bending pairs.
    assert!((f[1] - f[0]).abs() < 1e-6 * f[0], "bending pair {} / {}", f[0], f[1]);

    // Slowest thermal mode: the 0.12 m segment between the insulated end and the hot band
    // (held at zero), cooled by convection h = 50 W/m²K on its side: a quarter-wave fin,
    // 1/τ = a (π / 2ℓ)² + h P / (ρ c A) with a = k/(ρc), P/A = 2/r. The section is thin
    // (Biot h r / k = 3e-3), so the 1D fin is exact to well under 1 %.
    let (k, c, h, seg) = (45.0, 460.0, 50.0, 0.12);
    let rate = k / (rho * c) * (std::f64::consts::PI / (2.0 * seg)).powi(2) + h * 2.0 / (rho * c * r);
    let tau1 = 1.0 / rate;
    assert!((tau[0] - tau1).abs() < 0.01 * tau1, "slowest time constant {} s, fin solution {tau1} s", tau[0]);
    assert!(tau.windows(2).all(|w| w[0] >= w[1] * (1.0 - 1e-9)), "time constants descending: {tau:?}");

    // The body file loads back and agrees with the report.
    let body = thermoflex::reduction::file::load(&out.join("body.tfbody")).expect("body loads");
    // (JSON numbers read back to within an ulp or two: serde_json's parser is not exact.)
    let close =
        |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-14 * x.abs());
    assert!(close(&body.frequencies_hz, &f), "{:?} vs {f:?}", body.frequencies_hz);
    assert!(close(&body.time_constants_s, &tau), "{:?} vs {tau:?}", body.time_constants_s);
    assert_eq!(report["coordinates"]["p_f"].as_u64(), Some(body.n_f as u64));
    assert_eq!(report["coordinates"]["p_T"].as_u64(), Some(body.n_t as u64));
    let mass = std::f64::consts::PI * r * r * l * rho;
    // The mapped mesh section approximates the circle (measured 0.08 % low); 2 % catches a
    // wrong density or volume, not the discretisation.
    assert!((body.invariants.mass - mass).abs() < 0.02 * mass, "mass {} kg, πr²Lρ = {mass} kg", body.invariants.mass);
}

#[test]
fn malformed_scene_names_file_and_key() {
    let dir = temp_dir("bad");
    let scene = std::fs::read_to_string(repo("scenes/slider_crank_heated.toml")).expect("scene");
    let bad = scene.replacen("structural_modes = 8", "structural_modez = 8", 1);
    assert_ne!(bad, scene, "test setup: the key must be in the scene");
    let path = dir.join("broken_scene.toml");
    std::fs::write(&path, bad).expect("write scene");
    let run = binary().arg("reduce").arg(&path).arg("--out").arg(dir.join("out")).output().expect("run");
    assert!(!run.status.success(), "a malformed scene was accepted");
    let msg = String::from_utf8_lossy(&run.stderr);
    assert!(msg.contains("broken_scene.toml"), "no file name in: {msg}");
    assert!(msg.contains("structural_modez"), "no key in: {msg}");
    assert!(!dir.join("out").join("body.tfbody").exists(), "a body was written for a bad scene");
}

/// A reduction estimated to need more memory than the limit is refused before any work,
/// with both figures and the way on; `--force` goes on; a malformed limit is named.
#[test]
fn a_reduction_over_the_memory_limit_is_refused_unless_forced() {
    let out = temp_dir("budget");
    let reduce = |limit: &str, force: bool| {
        let mut c = binary();
        c.args(["reduce"]).arg(repo("scenes/slider_crank_elastic.toml")).arg("--out").arg(&out);
        if force {
            c.arg("--force");
        }
        c.env("THERMOFLEX_MEMORY_LIMIT", limit).output().expect("runs")
    };
    let refused = reduce("50M", false);
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    // 1905 nodes at 100 kB each.
    assert!(err.contains("1905 nodes") && err.contains("0.19 GB") && err.contains("0.05 GB"), "{err}");
    assert!(err.contains("--force"), "{err}");
    assert!(!out.join("body.tfbody").exists());
    let forced = reduce("50M", true);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    assert!(out.join("body.tfbody").exists());
    let bad = reduce("lots", false);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("THERMOFLEX_MEMORY_LIMIT = `lots`"));
}
