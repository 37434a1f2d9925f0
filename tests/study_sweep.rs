//! The study on the small scene (scenes/study_small.toml), quick sweep: the reference has
//! zero error against itself, errors fall as the basis grows and the step shrinks, dropping
//! the thermally induced modes raises the static thermal-deformation error against the full
//! FE model, and the quick study writes its outputs. The quick study runs once and is shared.

use std::path::Path;
use std::sync::OnceLock;
use thermoflex::study::{self, Basis, Study};

fn quick() -> &'static Study {
    static S: OnceLock<Study> = OnceLock::new();
    S.get_or_init(|| {
        let scene = thermoflex::scene::load(Path::new("scenes/study_small.toml")).expect("scene loads");
        let options = study::sweep(&scene, true);
        study::run(&scene, Path::new("scenes"), &options, &|_, _, _| {}).expect("quick study runs")
    })
}

/// The index of probe column `name` among the study's compared quantities.
fn q(s: &Study, name: &str) -> usize {
    s.quantities
        .iter()
        .position(|x| x == name)
        .unwrap_or_else(|| panic!("no compared column {name}: {:?}", s.quantities))
}

fn find(s: &Study, b: Basis, h: f64) -> usize {
    s.runs
        .iter()
        .position(|r| r.settings.basis == b && (r.settings.step - h).abs() < 1e-12)
        .unwrap_or_else(|| panic!("no run {b} h={h}"))
}

#[test]
fn reference_against_itself_is_zero() {
    let s = quick();
    let r = &s.runs[0];
    let e = study::errors(r, r, None, &s.quantities);
    // Exactly zero: the same samples subtracted. By default every probe column is compared.
    assert_eq!(s.quantities, study::default_quantities(&r.columns));
    assert!(s.quantities.len() >= 7 && s.quantities.iter().all(|c| c != "time"), "{:?}", s.quantities);
    assert!(e.quantities.iter().all(|x| *x == 0.0), "{:?}", e.quantities);
    assert!(s.errors[0].quantities.iter().all(|x| *x == 0.0));
}

#[test]
fn errors_fall_as_the_basis_grows() {
    let s = quick();
    let reference = s.options.bases[0];
    let h = s.options.steps.iter().copied().fold(f64::INFINITY, f64::min);
    // Structural modes: mid-span deflection error falls from 0 to 4 modes by a factor of at
    // least 3 (measured ~30 on this scene).
    let d = q(s, "rod_midspan_deflection_y");
    let e0 = s.errors[find(s, Basis { structural_modes: 0, ..reference }, h)].quantities[d];
    let e4 = s.errors[find(s, Basis { structural_modes: 4, ..reference }, h)].quantities[d];
    println!("deflection error: 0 modes {e0:.3e}, 4 modes {e4:.3e}");
    assert!(e4 * 3.0 < e0, "deflection error 0 modes {e0}, 4 modes {e4}");
    // Thermal modes: mean-temperature error falls monotonically 0 → 2 → 4.
    let tm = q(s, "rod_T_mean");
    let t: Vec<f64> = [0, 2, 4]
        .iter()
        .map(|&n| s.errors[find(s, Basis { thermal_modes: n, ..reference }, h)].quantities[tm])
        .collect();
    println!("T_mean error over 0, 2, 4 thermal modes: {t:?}");
    assert!(t[0] > t[1] && t[1] > t[2], "{t:?}");
}

#[test]
fn temperature_field_error_against_fe_falls_with_thermal_modes() {
    let s = quick();
    let reference = s.options.bases[0];
    let h = s.options.steps.iter().copied().fold(f64::INFINITY, f64::min);
    let f: Vec<f64> = [0, 2, 4]
        .iter()
        .map(|&n| s.errors[find(s, Basis { thermal_modes: n, ..reference }, h)].temperature_field_vs_fe)
        .collect();
    println!("T field vs FE over 0, 2, 4 thermal modes: {f:?}");
    // Monotone decrease (measured 0.78, 0.53, 0.24): the field error is the thermal basis's.
    assert!(f[0] > f[1] && f[1] > f[2], "{f:?}");
}

#[test]
fn errors_fall_as_the_step_shrinks() {
    let s = quick();
    let reference = s.options.bases[0];
    let mut steps = s.options.steps.clone();
    steps.sort_by(f64::total_cmp);
    // Runs on the reference basis at 2h₀ and 4h₀ against the reference at h₀ (error 0).
    // The mid-span deflection and the mean temperature errors fall by
    // at least 2 when h halves (second order would give 4; measured 2026-12-18: deflection
    // 0.31 → 0.068, T_mean 6.8e-7 → 1.4e-7). The slider position and the elongation are not
    // tested here: their error (3e-5 of the slider's excursion at both steps) is the
    // amplitude of the rod's axial vibration (2.9 kHz, h ω = 1.8 and 3.6), which neither
    // step resolves and ρ∞ damps at its own rate.
    let e: Vec<Vec<f64>> = steps[1..].iter().map(|&h| s.errors[find(s, reference, h)].quantities.clone()).collect();
    println!("errors at steps {:?}: {e:?}", &steps[1..]);
    assert!(e.iter().flatten().all(|x| x.is_finite()), "a step run failed: {e:?}");
    for i in [q(s, "rod_midspan_deflection_y"), q(s, "rod_T_mean")] {
        assert!(e[1][i] > 2.0 * e[0][i], "quantity {i}: {:e} at 2h₀, {:e} at h₀", e[1][i], e[0][i]);
    }
}

#[test]
fn dropping_thermally_induced_modes_raises_thermal_deformation_error() {
    let s = quick();
    let reference = s.options.bases[0];
    let h = s.options.steps.iter().copied().fold(f64::INFINITY, f64::min);
    let with = s.errors[find(s, reference, h)].thermal_deformation_vs_fe;
    let without = s.errors[find(s, Basis { thermally_induced_modes: false, ..reference }, h)].thermal_deformation_vs_fe;
    println!("static thermal deformation vs FE: with TIM {with:.3e}, without {without:.3e}");
    // With the thermally induced modes the static thermal deformation is exact for fields
    // in the thermal basis; the remaining error is the thermal basis's. Without them the
    // structural modes must represent it: at least 3× worse (a minimum factor the issue
    // asks for; measured factor is printed).
    assert!(without > 3.0 * with, "with {with}, without {without}");
}

#[test]
fn quick_study_writes_its_outputs() {
    let s = quick();
    let dir = std::env::temp_dir().join(format!("thermoflex_study_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    study::report::write(s, &dir, "thermoflex study scenes/study_small.toml --quick").unwrap();
    let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), s.runs.len() + 1, "header plus one row per run");
    assert_eq!(csv.lines().next().unwrap().split(',').count(), study::report::csv_columns(&s.quantities).len());
    for f in ["study.md", "study.png", "study.svg"] {
        assert!(std::fs::metadata(dir.join(f)).map(|m| m.len() > 0).unwrap_or(false), "{f} missing");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fmu_path_without_python_is_reported_as_skipped() {
    // A Python that does not exist: the FMU path is skipped, and the reason names it.
    let bad = Path::new("/nonexistent/python3");
    let scene = Path::new("scenes/study_small.toml");
    let script = Path::new("examples/study_fmu_cvode.py");
    let programs = study::fmu::Programs { python: Some(bad), python_fallback: None, script };
    match study::fmu::configure(Some(scene), &programs, &std::env::temp_dir(), vec![1e-3], 1e8) {
        study::FmuPath::Skip(why) => assert!(why.contains("/nonexistent/python3"), "{why}"),
        study::FmuPath::Run(_) => panic!("a missing Python must skip the FMU path"),
    }
    // The quick study runs without it; its report says so instead of leaving the rows out
    // silently.
    let s = quick();
    assert_eq!(s.fmu_skipped.as_deref(), Some("not requested"));
    assert!(s.runs.iter().all(|r| r.settings.path == study::RunPath::Monolithic));
    let md = study::report::markdown(s, "test");
    assert!(md.contains("FMU path (fmpy CVode): skipped — not requested"), "{md}");
}
