//! Build the default scene (the heated slider-crank of docs/theory.md, "The slider-crank builder") in Rust code, check
//! it is the same scene as `scenes/slider_crank_heated.toml`, and print a summary line.
//!
//! Run with `cargo run --example build_scene`.

use thermoflex::scene::{
    BodySpec, BoxRegion, EffectSwitches, Effects, ElementKind, FaceSelection, FrameSpec, InterfaceSpec, Loads,
    Material, MechanismSpec, MeshSource, OutputSettings, PatchLoad, PatchSpec, ReductionSettings, Scene, Signal,
    SolverSettings, default_scene, validate,
};

fn main() {
    let face_set = |set: &str| FaceSelection { set: set.into(), within: None };
    let interface = |name: &str| InterfaceSpec {
        name: name.into(),
        faces: face_set(name),
        master: None,
        coupling: Default::default(),
    };
    let scene = Scene {
        name: "slider_crank_heated".into(),
        body: BodySpec {
            mesh: MeshSource::RoundBar {
                length: 0.30,
                radius: 0.003,
                axial_divisions: 30,
                section_divisions: 1,
                element: ElementKind::Hex20,
                refine: None,
            },
            material: Material::steel(),
            interfaces: vec![interface("end0"), interface("end1")],
            patches: vec![
                PatchSpec {
                    name: "hot_band".into(),
                    faces: FaceSelection {
                        set: "lateral".into(),
                        within: Some(BoxRegion { min: [0.12, -1.0, -1.0], max: [0.18, 1.0, 1.0] }),
                    },
                    load: PatchLoad::Temperature {
                        temperature: Signal::Table { time: vec![0.0, 0.1], value: vec![293.15, 693.15] },
                    },
                    nodal: false,
                },
                air("air_left", 0.0, 0.12),
                air("air_right", 0.18, 0.30),
            ],
            frame: FrameSpec::Chord,
            rigid: false,
        },
        mechanism: Some(MechanismSpec::SliderCrank {
            crank_length: 0.15,
            crank_speed: 150.0,
            offset: 0.10,
            slider_mass: None,
            crank_mass: 0.5,
        }),
        loads: Loads::default(),
        effects: EffectSwitches::default(),
        reduction: ReductionSettings { structural_modes: 8, thermal_modes: 6, ..ReductionSettings::default() },
        solver: SolverSettings { end_time: 0.2, step: 1e-4, rho_inf: 0.8, ..SolverSettings::default() },
        output: OutputSettings::default(),
    };
    if let Err(e) = validate(&scene) {
        eprintln!("{e}");
        std::process::exit(1);
    }
    assert_eq!(scene, default_scene(), "the scene built in code differs from scenes/slider_crank_heated.toml");
    let on: Vec<&str> = Effects::report(&scene).iter().filter(|s| s.on).map(|s| s.effect.name()).collect();
    println!(
        "scene `{}` built in code equals scenes/slider_crank_heated.toml; effects on: {}",
        scene.name,
        on.join(", ")
    );
}

/// Forced convection (h = 50 W/(m² K)) to 293.15 K air on the side surface between x0 and x1.
fn air(name: &str, x0: f64, x1: f64) -> PatchSpec {
    PatchSpec {
        name: name.into(),
        faces: FaceSelection {
            set: "lateral".into(),
            within: Some(BoxRegion { min: [x0, -1.0, -1.0], max: [x1, 1.0, 1.0] }),
        },
        load: PatchLoad::Convection { film_coefficient: 50.0, ambient: Signal::Constant(293.15) },
        nodal: false,
    }
}
