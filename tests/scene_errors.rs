//! Every scene error names the file, the position, the key path and what was expected.
//! Each case edits the built-in default scene so exactly one thing is wrong.

use thermoflex::scene::{
    DEFAULT_SCENE, PatchLoad, SceneError, Signal, default_scene, from_toml_str, load_with_dir, validate,
};

/// Replace `from` (which must occur) in the default scene and return the error text.
fn error_of(from: &str, to: &str) -> String {
    assert!(DEFAULT_SCENE.contains(from), "test setup: `{from}` not in the default scene");
    let text = DEFAULT_SCENE.replacen(from, to, 1);
    match from_toml_str(&text, "case.toml") {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(e) => e.to_string(),
    }
}

/// Assert the message names the file, a line/column, the key and contains each phrase.
fn check(msg: &str, key: &str, phrases: &[&str]) {
    assert!(msg.starts_with("case.toml: "), "no file name in: {msg}");
    assert!(msg.contains("line ") && msg.contains(", column "), "no position in: {msg}");
    assert!(msg.contains(&format!("key `{key}`")), "no key `{key}` in: {msg}");
    for p in phrases {
        assert!(msg.contains(p), "no `{p}` in: {msg}");
    }
}

/// Line number reported in a message (the first one).
fn line_of(msg: &str) -> usize {
    let rest = &msg[msg.find("line ").expect("a line") + 5..];
    rest.split(',').next().and_then(|s| s.parse().ok()).expect("a line number")
}

/// Line of the first occurrence of `s` in `text`, 1-based.
fn line_in(text: &str, s: &str) -> usize {
    text[..text.find(s).expect("present")].matches('\n').count() + 1
}

#[test]
fn unknown_key_names_key_valid_keys_and_position() {
    let msg = error_of("youngs_modulus = 200e9", "youngs_modulu = 200e9");
    check(
        &msg,
        "body.material.youngs_modulu",
        &["unknown field `youngs_modulu`", "`youngs_modulus`", "`poisson_ratio`"],
    );
    assert_eq!(line_of(&msg), line_in(DEFAULT_SCENE, "material = {"));
    // Inside an internally tagged enum (the mechanism) the key is still located.
    let msg = error_of("crank_speed = 150.0", "crank_sped = 150.0");
    check(&msg, "mechanism.crank_sped", &["unknown field `crank_sped`", "`crank_speed`"]);
    assert_eq!(line_of(&msg), line_in(DEFAULT_SCENE, "crank_speed"));
    // And inside a signal inside a tagged enum inside an array of tables.
    let msg = error_of("temperature = { time", "temperature = { tyme = 1, time");
    check(&msg, "body.patches[0].load.temperature.tyme", &["unknown field `tyme`", "`time` or `value`"]);
    let msg = error_of("[solver]", "[solver]\nsubsteps = 3");
    check(&msg, "solver.substeps", &["unknown field `substeps`", "`rho_inf`"]);
    check(&error_of("[solver]", "[reduction.x]\n[solver]"), "reduction.x", &["unknown field `x`"]);
}

#[test]
fn wrong_types_and_variants_say_what_was_expected() {
    let msg = error_of("rho_inf = 0.8", "rho_inf = \"high\"");
    check(&msg, "solver.rho_inf", &["expected f64"]);
    let msg = error_of("kind = \"temperature\"", "kind = \"temperatur\"");
    check(&msg, "body.patches[0].load.kind", &["unknown variant `temperatur`", "`heat_flux`"]);
    let msg = error_of("temperature = { time = [0.0, 0.1], value = [293.15, 693.15] }", "temperature = \"hot\"");
    check(&msg, "body.patches[0].load", &["a number (a constant) or a table { time"]);
    let msg = error_of("axial_divisions = 30", "axial_divisions = -3");
    check(&msg, "body.mesh", &["-3"]);
}

#[test]
fn syntax_error_has_position() {
    let msg = error_of("step = 1e-4", "step = 1e-4 oops");
    assert!(msg.starts_with("case.toml: line "), "{msg}");
    assert_eq!(line_of(&msg), line_in(DEFAULT_SCENE, "step = 1e-4"));
}

#[test]
fn lengths_divisions_and_material() {
    check(&error_of("radius = 0.003", "radius = -0.003"), "body.mesh.radius", &["positive", "-0.003"]);
    check(&error_of("length = 0.30", "length = 0.0"), "body.mesh.length", &["positive"]);
    check(&error_of("section_divisions = 2", "section_divisions = 0"), "body.mesh.section_divisions", &["at least 1"]);
    check(&error_of("youngs_modulus = 200e9", "youngs_modulus = 0.0"), "body.material.youngs_modulus", &["positive"]);
    check(
        &error_of("poisson_ratio = 0.3", "poisson_ratio = 0.5"),
        "body.material.poisson_ratio",
        &["-1 < ν < 0.5", "0.5"],
    );
    check(&error_of("poisson_ratio = 0.3", "poisson_ratio = -1.0"), "body.material.poisson_ratio", &["-1 < ν < 0.5"]);
    check(&error_of("density = 7870.0", "density = -1.0"), "body.material.density", &["positive"]);
    check(&error_of("conductivity = 45.0", "conductivity = 0.0"), "body.material.conductivity", &["positive"]);
    check(&error_of("specific_heat = 460.0", "specific_heat = 0.0"), "body.material.specific_heat", &["positive"]);
    check(
        &error_of("reference_temperature = 293.15", "reference_temperature = 0.0"),
        "body.material.reference_temperature",
        &["positive", "absolute"],
    );
    check(&error_of("expansion = 1.2e-5", "expansion = nan"), "body.material.expansion", &["finite", "NaN"]);
    check(&error_of("density = 7870.0", "density = inf"), "body.material.density", &["finite", "inf"]);
}

#[test]
fn signal_tables() {
    check(
        &error_of("value = [293.15, 693.15]", "value = [293.15, 693.15, 700.0]"),
        "body.patches[0].load.temperature",
        &["equal length", "2 times and 3 values"],
    );
    let msg = error_of("time = [0.0, 0.1]", "time = [0.1, 0.1]");
    check(&msg, "body.patches[0].load.temperature.time", &["strictly increasing", "time[1] = 0.1"]);
    assert_eq!(line_of(&msg), line_in(DEFAULT_SCENE, "time = [0.0, 0.1]"));
    check(
        &error_of("value = [293.15, 693.15]", "value = [293.15, -5.0]"),
        "body.patches[0].load.temperature.value[1]",
        &["positive", "absolute temperature"],
    );
    check(
        &error_of("time = [0.0, 0.1], value = [293.15, 693.15]", "time = [], value = []"),
        "body.patches[0].load.temperature.time",
        &["at least one entry"],
    );
}

#[test]
fn names_interfaces_and_boxes() {
    check(&error_of("name = \"end1\"", "name = \"end0\""), "body.interfaces[1].name", &["unique", "end0"]);
    let msg = error_of("[[body.interfaces]]\nname = \"end1\"\nfaces = { set = \"end1\" }\n", "");
    check(&msg, "body.interfaces", &["at least two interfaces", "got 1"]);
    check(
        &error_of("min = [0.12, -1.0, -1.0]", "min = [0.2, -1.0, -1.0]"),
        "body.patches[0].faces.within",
        &["min <= max", "min[0] = 0.2 > max[0] = 0.18"],
    );
    check(&error_of("name = \"slider_crank_heated\"", "name = \"slider crank\""), "name", &["model identifier"]);
    // Duplicate patch names, on a scene built in code (no position to give).
    let mut scene = default_scene();
    let mut p = scene.body.patches[0].clone();
    p.load = PatchLoad::HeatFlux { flux: Signal::Constant(1.0) };
    scene.body.patches.push(p);
    let msg = validate(&scene).expect_err("duplicate patch names").to_string();
    let key = format!("key `body.patches[{}].name`", scene.body.patches.len() - 1);
    assert!(msg.contains(&key) && msg.contains("unique"), "{msg}");
}

#[test]
fn solver_and_reduction_settings() {
    check(&error_of("step = 1e-4", "step = 0.0"), "solver.step", &["positive"]);
    check(&error_of("end_time = 0.2", "end_time = -1.0"), "solver.end_time", &["positive"]);
    check(&error_of("step = 1e-4", "step = 0.5"), "solver.step", &["step <= end_time"]);
    check(&error_of("rho_inf = 0.8", "rho_inf = 1.5"), "solver.rho_inf", &["0 <= ρ∞ <= 1", "1.5"]);
    check(
        &error_of("rho_inf = 0.8", "rho_inf = 0.8\nnewton_rtol = 0.01"),
        "solver.newton_rtol",
        &["newton_rtol <= 1e-3", "0.01"],
    );
    check(&error_of("rho_inf = 0.8", "rho_inf = 0.8\nnewton_rtol = 0.0"), "solver.newton_rtol", &["0 < newton_rtol"]);
    check(
        &error_of("rho_inf = 0.8", "rho_inf = 0.8\nnewton_atol = 1e-3"),
        "solver.newton_atol",
        &["newton_atol <= 1e-6"],
    );
    check(
        &error_of("thermal_modes = 6", "thermal_modes = 6\ndamping_ratio = -0.1"),
        "reduction.damping_ratio",
        &[">= 0"],
    );
    check(
        &error_of("thermal_modes = 6\n", "thermal_modes = 6\nthermal_time_scales = [0.01, -0.03]\n"),
        "reduction.thermal_time_scales[1]",
        &["positive", "time scale", "-0.03"],
    );
}

#[test]
fn mechanism_geometry() {
    check(
        &error_of("crank_length = 0.15", "crank_length = 0.25"),
        "mechanism.crank_length",
        &["full revolution", "0.35"],
    );
    check(&error_of("crank_length = 0.15", "crank_length = 0.0"), "mechanism.crank_length", &["positive"]);
}

#[test]
fn prescribed_temperature_needs_thermal_constraint_modes() {
    let msg = error_of("thermal_modes = 6", "thermal_modes = 6\nthermal_constraint_modes = false");
    check(&msg, "body.patches[0].load", &["thermal_constraint_modes = true", "interface coordinate"]);
}

#[test]
fn forced_effects() {
    let force = |k: &str| error_of("[reduction]", &format!("[effects]\n{k} = true\n\n[reduction]"));
    check(&force("thermoelastic_heating"), "effects.thermoelastic_heating", &["not implemented yet"]);
    check(&force("gravity"), "effects.gravity", &["loads.gravity"]);
    let msg = error_of("[reduction]", "[effects]\nheat_conduction = false\nthermal_expansion = true\n\n[reduction]");
    check(&msg, "effects.thermal_expansion", &["cannot be forced on", "heat conduction"]);
    let text = DEFAULT_SCENE.replacen("[[body.interfaces]]", "rigid = true\n\n[[body.interfaces]]", 1).replacen(
        "[reduction]",
        "[effects]\nelasticity = true\n\n[reduction]",
        1,
    );
    let msg = from_toml_str(&text, "case.toml").expect_err("contradiction").to_string();
    check(&msg, "effects.elasticity", &["cannot be forced on", "rigid"]);
}

#[test]
fn all_issues_are_listed_and_code_built_scenes_are_checked() {
    let mut scene = default_scene();
    scene.solver.step = -1.0;
    scene.body.material.density = 0.0;
    let e = validate(&scene).expect_err("two issues");
    assert!(matches!(e, SceneError::Invalid { .. }));
    let msg = e.to_string();
    assert!(msg.contains("key `solver.step`") && msg.contains("key `body.material.density`"), "{msg}");
    assert_eq!(msg.lines().count(), 2, "{msg}");
}

#[test]
fn gmsh_path_is_resolved_against_the_scene_directory() {
    let dir = std::env::temp_dir().join(format!("thermoflex_scene_gmsh_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mesh_line = DEFAULT_SCENE.lines().find(|l| l.starts_with("mesh = ")).expect("mesh line");
    let text = DEFAULT_SCENE.replacen(mesh_line, "mesh = { kind = \"gmsh\", path = \"rod.msh\" }", 1);
    let path = dir.join("scene.toml");
    std::fs::write(&path, &text).expect("write");
    let msg = load_with_dir(&path).expect_err("missing mesh").to_string();
    let line = format!("line {}", line_in(&text, "mesh = "));
    assert!(msg.contains("key `body.mesh.path`") && msg.contains("rod.msh") && msg.contains(&line), "{msg}");
    std::fs::write(dir.join("rod.msh"), "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n").expect("write");
    let (scene, base) = load_with_dir(&path).expect("mesh present");
    assert_eq!(base, dir);
    assert_eq!(scene.body.mesh.gmsh_path(&base), Some(dir.join("rod.msh")));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn mode_counts_and_names_are_checked_where_they_are_written() {
    let e = error_of("thermal_modes = 6", "thermal_modes = 100000");
    check(&e, "reduction.thermal_modes", &["at most 1000", "100000"]);
    let e = error_of("structural_modes = 8", "structural_modes = 100000");
    check(&e, "reduction.structural_modes", &["at most 1000"]);
    // A name starts with a letter, as the docs say.
    let e = error_of("name = \"slider_crank_heated\"", "name = \"_hidden\"");
    check(&e, "name", &["starting with a letter", "`_hidden`"]);
}

#[test]
fn absurd_material_constants_are_refused_at_their_key() {
    let e = error_of("youngs_modulus = 200e9", "youngs_modulus = 1e300");
    check(&e, "body.material.youngs_modulus", &["at most 1e13"]);
    let e = error_of("density = 7870.0", "density = 1e300");
    check(&e, "body.material.density", &["at most 1e5"]);
}

#[test]
fn meshes_too_large_to_build_are_refused_before_building() {
    let t0 = std::time::Instant::now();
    let e = error_of("axial_divisions = 30", "axial_divisions = 1000000");
    check(&e, "body.mesh.axial_divisions", &["more than 2e6", "fewer divisions"]);
    // A refinement too fine for the bar is refused at its key, before anything is built.
    let e = error_of("element = \"hex20\" }", "element = \"hex20\", refine = { at = [0.12], size = 1e-9 } }");
    check(&e, "body.mesh.refine", &["below 1e-6 of the bar's length"]);
    let e = error_of("element = \"hex20\" }", "element = \"hex20\", refine = { at = [0.5] } }");
    check(&e, "body.mesh.refine", &["station x = 0.5 m is not inside the bar"]);
    let e = error_of(
        "element = \"hex20\" }",
        "element = \"hex20\", refine = { at = [0.12], size = 1e-6, growth = 1.001 } }",
    );
    assert!(e.contains("more than 2e6"), "{e}");
    let e = error_of("section_divisions = 2", "section_divisions = 300");
    assert!(e.contains("more than 2e6"), "{e}");
    assert!(t0.elapsed().as_secs_f64() < 1.0, "refused at once");
}

/// Counts and times at the edge of their types (found by tests/input_fuzz.rs) are refused
/// at their key, or harmless: never a panic.
#[test]
fn hostile_counts_and_times_are_refused_or_harmless() {
    let t0 = std::time::Instant::now();
    // 2 × section_divisions overflowed (a panic) in the graded mesh's element size.
    let e = error_of("section_divisions = 2", "section_divisions = 18446744073709551615");
    check(&e, "body.mesh.section_divisions", &["more than 2e6", "fewer divisions"]);
    // A denormal end time made τ_in / 50 zero, and the count of time scales overflowed (a
    // panic) when the scene was reduced.
    let text =
        DEFAULT_SCENE.replacen("end_time = 0.2", "end_time = 5e-324", 1).replacen("step = 1e-4", "step = 5e-324", 1);
    let scene = from_toml_str(&text, "case.toml").expect("a positive end time and step are valid");
    let (scales, why) = scene.thermal_time_scales();
    assert!(scales.is_empty() && why.contains("too short"), "{scales:?}: {why}");
    assert!(t0.elapsed().as_secs_f64() < 1.0, "refused at once");
}
