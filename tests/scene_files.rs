//! The scene files in scenes/ parse and validate, round-trip through TOML, and their effects
//! are inferred as docs/scenes.md (`[effects]`) says.

use std::path::{Path, PathBuf};
use thermoflex::scene::{
    Effect, EffectOrigin, Effects, MeshSource, PatchLoad, Scene, SceneFile, Signal, default_scene, from_toml_str, load,
    load_any, system_from_toml_str, to_toml_string,
};

fn scene_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenes/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(format!("{name}.toml"));
    load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_scene_file_parses_validates_and_round_trips() {
    let files = scene_files();
    let names: Vec<String> = files.iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for expected in [
        "commented_example",
        "free_rod",
        "slider_crank_elastic",
        "slider_crank_heat_flux",
        "slider_crank_heated",
        "slider_crank_rigid",
    ] {
        assert!(names.iter().any(|n| n == expected), "scenes/{expected}.toml is missing");
    }
    for path in &files {
        let s = match load_any(path).unwrap_or_else(|e| panic!("{e}")).0 {
            SceneFile::Single(s) => s,
            SceneFile::System(s) => {
                assert_eq!(Some(s.name.as_str()), path.file_stem().and_then(|x| x.to_str()), "{}", path.display());
                let text = toml::to_string(&s).expect("serialise");
                let back = system_from_toml_str(&text, "round trip").unwrap_or_else(|e| panic!("{e}\n{text}"));
                assert_eq!(back, s, "round trip of {}", path.display());
                // A command that reads format 1 only says what the file is.
                let e = load(path).unwrap_err().to_string();
                assert!(e.contains("format = 2"), "{e}");
                continue;
            }
        };
        // The scene's name is its file's stem, so output folders are predictable.
        assert_eq!(Some(s.name.as_str()), path.file_stem().and_then(|x| x.to_str()), "{}", path.display());
        let text = to_toml_string(&s).expect("serialise");
        let back = from_toml_str(&text, "round trip").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, s, "round trip of {}", path.display());
    }
}

#[test]
fn built_in_default_scene_is_the_paper_case() {
    let s = default_scene();
    assert_eq!(s, scene("slider_crank_heated"));
    let MeshSource::RoundBar { length, radius, .. } = s.body.mesh else { panic!("round bar expected") };
    assert_eq!((length, radius), (0.30, 0.003));
    assert_eq!(s.body.material, thermoflex::scene::Material::steel());
    let Some(thermoflex::scene::MechanismSpec::SliderCrank { crank_length, crank_speed, offset, slider_mass, .. }) =
        s.mechanism
    else {
        panic!("slider-crank expected")
    };
    assert_eq!((crank_length, crank_speed, offset, slider_mass), (0.15, 150.0, 0.10, None));
    let PatchLoad::Temperature { temperature } = &s.body.patches[0].load else { panic!("temperature patch") };
    // Ramp T_ref → 693.15 K over 0.1 s: exact at the knots, linear between, held after.
    assert_eq!(temperature.at(-1.0), 293.15);
    assert!((temperature.at(0.05) - 493.15).abs() < 1e-9);
    assert_eq!(temperature.at(0.3), 693.15);
}

#[test]
fn signal_interpolation() {
    let s = Signal::Table { time: vec![0.0, 1.0, 3.0], value: vec![0.0, 10.0, 30.0] };
    // Piecewise linear: the tolerance is round-off of one interpolation.
    for (t, v) in [(-1.0, 0.0), (0.5, 5.0), (1.0, 10.0), (2.0, 20.0), (5.0, 30.0)] {
        assert!((s.at(t) - v).abs() < 1e-12, "at({t})");
    }
    assert_eq!(Signal::Constant(4.0).at(7.0), 4.0);
    assert!(Signal::Table { time: vec![], value: vec![] }.at(0.0).is_nan());
}

fn on(s: &Scene) -> Vec<Effect> {
    let fx = Effects::resolve(s);
    Effect::ALL.into_iter().filter(|e| fx.is_on(*e)).collect()
}

#[test]
fn effects_inferred_for_each_scene() {
    use Effect::*;
    assert_eq!(
        on(&scene("slider_crank_heated")),
        [Elasticity, HeatConduction, ThermalExpansion, ThermalInertiaCoupling, StructuralDamping]
    );
    assert_eq!(on(&scene("slider_crank_heat_flux")), on(&scene("slider_crank_heated")));
    // No thermal patches: no thermal effects at all.
    assert_eq!(on(&scene("slider_crank_elastic")), [Elasticity, StructuralDamping]);
    // A rigid rod: nothing but (here absent) gravity.
    assert_eq!(on(&scene("slider_crank_rigid")), Vec::<Effect>::new());
    // Gravity is inferred from a non-zero gravity vector.
    let mut s = scene("slider_crank_rigid");
    s.loads.gravity = Some([0.0, 0.0, -9.81]);
    assert_eq!(on(&s), [Gravity]);
    s.loads.gravity = Some([0.0; 3]);
    assert_eq!(on(&s), Vec::<Effect>::new());
}

#[test]
fn effects_rules_and_forcing() {
    use Effect::*;
    // Rigid heated rod: heat conduction yes, but no thermal expansion (nothing can deform)
    // and so no thermal inertia coupling.
    let mut s = default_scene();
    s.body.rigid = true;
    assert_eq!(on(&s), [HeatConduction]);
    // Elasticity forced off on a flexible heated rod: the thermal deformation B_fT p_T
    // remains (quasi-static), with its inertia coupling; damping has nothing to damp.
    let mut s = default_scene();
    s.effects.elasticity = Some(false);
    assert_eq!(on(&s), [HeatConduction, ThermalExpansion, ThermalInertiaCoupling]);
    // Heat conduction forced off removes everything thermal.
    let mut s = default_scene();
    s.effects.heat_conduction = Some(false);
    assert_eq!(on(&s), [Elasticity, StructuralDamping]);
    // Thermal inertia coupling can be switched off alone.
    let mut s = default_scene();
    s.effects.thermal_inertia_coupling = Some(false);
    assert_eq!(on(&s), [Elasticity, HeatConduction, ThermalExpansion, StructuralDamping]);
    // No damping ratio, no damping.
    let mut s = default_scene();
    s.reduction.damping_ratio = 0.0;
    assert!(!Effects::resolve(&s).structural_damping);
    // Heat conduction forced on without patches (a body that only carries its initial field).
    let mut s = scene("slider_crank_elastic");
    s.effects.heat_conduction = Some(true);
    assert_eq!(on(&s), [Elasticity, HeatConduction, ThermalExpansion, ThermalInertiaCoupling, StructuralDamping]);
    // An unvalidated contradiction resolves to the physically possible state.
    let mut s = default_scene();
    s.body.rigid = true;
    s.effects.elasticity = Some(true);
    assert!(!Effects::resolve(&s).elasticity);
}

#[test]
fn effects_report_says_why() {
    let mut s = default_scene();
    s.effects.thermal_inertia_coupling = Some(false);
    let report = Effects::report(&s);
    assert_eq!(report.len(), 7);
    let fx = Effects::resolve(&s);
    for (line, e) in report.iter().zip(Effect::ALL) {
        assert_eq!(line.effect, e);
        assert_eq!(line.on, fx.is_on(e), "report and resolve agree on {e:?}");
    }
    let tic = &report[3];
    assert_eq!((tic.on, tic.origin), (false, EffectOrigin::Forced));
    assert!(tic.reason.contains("forced off"), "{}", tic.reason);
    let hc = &report[1];
    assert_eq!((hc.on, hc.origin), (true, EffectOrigin::Inferred));
    assert!(hc.reason.contains("3 thermal patches"), "{}", hc.reason);
    let text = tic.to_string();
    assert!(text.starts_with("thermal_inertia_coupling") && text.contains("off"), "{text}");
}

#[test]
fn minimal_scene_in_docs_parses_with_the_stated_effects() {
    use Effect::*;
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenes.md")).expect("docs");
    let section = doc.split("## A minimal scene").nth(1).expect("section");
    // The indented code block of the section.
    let text: String = section
        .lines()
        .skip_while(|l| !l.starts_with("    "))
        .take_while(|l| l.starts_with("    ") || l.is_empty())
        .map(|l| format!("{}\n", l.strip_prefix("    ").unwrap_or(l)))
        .collect();
    let s = from_toml_str(&text, "docs/scenes.md").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(on(&s), [Elasticity, HeatConduction, ThermalExpansion, ThermalInertiaCoupling, StructuralDamping]);
}
