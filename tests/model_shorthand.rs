//! The slider-crank shorthand (format 1) and the general form: the shorthand expands into a
//! general scene (model::general_form) whose run reproduces the specialised slider-crank's
//! history, and the slider-crank written out by hand in scenes/slider_crank_general.toml is
//! that expansion exactly.

use crate::fmi_common::default_body;
use thermoflex::model::monolithic::{self, QUANTITIES};
use thermoflex::model::{Recorder, build_system, general_form, simulate};
use thermoflex::scene::{SceneFile, default_scene, load_any};

/// The default scene's history on the specialised path (model::monolithic) and on the
/// general one, over the whole run (0.2 s).
#[test]
fn expanded_shorthand_reproduces_the_specialised_history() {
    let scene = default_scene();
    let rb = default_body();
    // Specialised: every `every`-th step, as `simulate` samples.
    let m = monolithic::build(&scene, rb).unwrap();
    let mut solver = monolithic::solver(&scene, &m).unwrap();
    let every = scene.output.every;
    let n = (scene.solver.end_time / scene.solver.step).round() as usize;
    let mut old = vec![monolithic::sample(&m, &solver)];
    for k in 1..=n {
        solver.step().unwrap();
        if k % every == 0 || k == n {
            old.push(monolithic::sample(&m, &solver));
        }
    }
    // General.
    let general = general_form(&scene, rb).unwrap().expect("the default scene has a mechanism");
    let mut rod = rb.clone();
    rod.name = "rod".into();
    let model = build_system(&general, &[rod]).unwrap();
    assert_eq!(model.columns(), QUANTITIES.to_vec(), "the same columns, in order");
    let mut rec = Recorder::default();
    assert!(simulate(&model, &mut rec).completed());
    assert_eq!(rec.rows.len(), old.len(), "the same samples");
    for (j, name) in QUANTITIES.iter().enumerate() {
        // Relative to the column's magnitude; the elongation, a difference of two 0.3 m
        // lengths, relative to the rod length whose round-off it carries (the two paths
        // build the same joints with marker frames that differ in the last bits).
        let own = old.iter().fold(0.0_f64, |m, r| m.max(r[j].abs())).max(1e-300);
        let scale = if *name == "rod_elongation" { own.max(0.30) } else { own };
        let worst = old.iter().zip(&rec.rows).fold(0.0_f64, |m, (a, b)| m.max((a[j] - b[j]).abs()));
        println!("{name:<26} max |general − specialised| = {worst:.3e} ({:.3e} of its scale)", worst / scale);
        assert!(worst <= 1e-12 * scale, "{name}: general and specialised differ by {worst} (scale {scale})");
    }
}

#[test]
fn hand_written_general_slider_crank_is_the_expansion() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/slider_crank_general.toml");
    let SceneFile::System(hand) = load_any(&path).unwrap_or_else(|e| panic!("{e}")).0 else {
        panic!("a general scene")
    };
    let mut expanded = general_form(&default_scene(), default_body()).unwrap().unwrap();
    // Its own name (a scene's name is its file's stem), the rest value for value.
    expanded.name = "slider_crank_general".into();
    assert_eq!(hand, expanded, "scenes/slider_crank_general.toml is the default scene's general form");
    // And so its run is the shorthand's: the same model, step for step.
    let mut rod = default_body().clone();
    rod.name = "rod".into();
    let run = |s: &thermoflex::scene::SystemScene| {
        let mut short = s.clone();
        short.solver.end_time = 0.01;
        let mut rec = Recorder::default();
        assert!(simulate(&build_system(&short, std::slice::from_ref(&rod)).unwrap(), &mut rec).completed());
        rec.rows
    };
    assert_eq!(run(&hand), run(&expanded), "bit for bit");
}
