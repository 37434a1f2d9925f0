//! `thermoflex simulate` end to end: the built binary on short runs of real scenes.

use std::path::Path;
use std::process::Command;
use thermoflex::output::csv::read_history;

fn simulate(args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_thermoflex"))
        .arg("simulate")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("runs the binary")
}

fn temp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("thermoflex-cli-simulate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn default_scene_writes_history_vtk_plots_contours_and_summary() {
    let out = temp("default");
    // 0.045 s: past θ = 3π/2 of the first revolution (0.0314 s) so all four contour panels exist.
    let run = simulate(&["--end-time", "0.045"], &out);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let h = read_history(&out.join("history.csv")).unwrap();
    for col in [
        "time",
        "crank_angle",
        "slider_position",
        "rod_midspan_deflection_y",
        "rod_midspan_deflection_z",
        "rod_elongation",
        "rod_T_max",
        "rod_T_mean",
    ] {
        assert!(h.column(col).is_some(), "column {col}");
    }
    let t = h.column("time").unwrap();
    assert!((t.last().unwrap() - 0.045).abs() < 1e-9);
    // The band is ramped from 293.15 K to 693.15 K over 0.1 s: T_max follows the prescribed
    // patch temperature (the hottest nodes are on the patch); the truncated thermal modes
    // overshoot it slightly next to the patch (measured 0.4 K of a 180 K rise), so 1 % of
    // the rise is allowed.
    let t_max = *h.column("rod_T_max").unwrap().last().unwrap();
    let rise = 400.0 * 0.045 / 0.1;
    assert!((t_max - (293.15 + rise)).abs() < 0.01 * rise, "T_max {t_max}");
    // Slider position stays on the stroke of the rigid mechanism, to within the rod's
    // deformation (well under a millimetre).
    let x = h.column("slider_position").unwrap();
    let (r, l, e) = (0.15_f64, 0.30_f64, 0.10_f64);
    for (xs, phi) in x.iter().zip(h.column("crank_angle").unwrap()) {
        let rigid = (l * l - e * e - r * r + 2.0 * e * r * phi.sin()).sqrt();
        assert!((xs - rigid).abs() < 1e-3, "x_s {xs} vs rigid {rigid} at φ = {phi}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], true);
    assert_eq!(summary["steps"], 450);
    assert!(summary["newton"]["iterations"].as_u64().unwrap() >= 450);
    let frames = thermoflex::output::vtk::read_pvd(&out.join("rod.pvd")).unwrap();
    assert!(frames.len() > 10);
    let grid = thermoflex::output::vtk::read_vtu(&out.join(&frames.last().unwrap().file)).unwrap();
    // The default rod's mesh: 30 layers graded towards the band's edges, two section divisions.
    let scene = thermoflex::scene::default_scene();
    let mesh = thermoflex::fe::build_mesh(&scene.body.graded_mesh(), std::path::Path::new("scenes")).unwrap();
    assert!(mesh.nodes.len() > 10_000, "{} nodes", mesh.nodes.len());
    assert_eq!(grid.points.len(), mesh.nodes.len());
    assert!(grid.field("temperature").is_some() && grid.field("displacement").is_some());
    // One plot per probe, and the rod's temperature contours.
    for png in [
        "slider_position.png",
        "rod_midspan_deflection_y.png",
        "rod_elongation.png",
        "rod_T_max.png",
        "rod_temperature.png",
    ] {
        let bytes = std::fs::read(out.join(png)).unwrap_or_else(|_| panic!("{png} written"));
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
    }
}

#[test]
fn rigid_rod_slider_follows_the_closed_form() {
    let out = temp("rigid");
    let run = simulate(&["scenes/slider_crank_rigid.toml", "--end-time", "0.05"], &out);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let h = read_history(&out.join("history.csv")).unwrap();
    let (r, l, e) = (0.15_f64, 0.30_f64, 0.10_f64);
    let x = h.column("slider_position").unwrap();
    let phi = h.column("crank_angle").unwrap();
    let worst = x
        .iter()
        .zip(&phi)
        .map(|(xs, p)| (xs - (l * l - e * e - r * r + 2.0 * e * r * p.sin()).sqrt()).abs())
        .fold(0.0, f64::max);
    // Index-3 position constraints hold to the Newton tolerance (1e-11 m + 1e-9 relative).
    assert!(worst < 1e-8, "slider position error {worst}");
}

#[test]
fn a_failing_run_reports_the_time_and_keeps_its_output() {
    let out = temp("fail");
    // A step of 0.7 crank revolutions: Newton cannot converge.
    let run = simulate(&["scenes/slider_crank_rigid.toml", "--step", "0.03", "--end-time", "0.09"], &out);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("history.csv"), "{err}");
    let h = read_history(&out.join("history.csv")).unwrap();
    assert!(!h.column("time").unwrap().is_empty());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], false);
    assert!(summary["error"].as_str().unwrap().len() > 10);
}

#[test]
fn general_scene_writes_probe_history_plots_and_summary() {
    let out = temp("four-bar");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/four_bar_rigid.toml");
    let run = simulate(&[scene.to_str().unwrap(), "--end-time", "0.1"], &out);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let h = read_history(&out.join("history.csv")).unwrap();
    // `time` and the probe names; a vector probe without a component gives three columns.
    for col in ["time", "crank_angle", "rocker_angle", "coupler_rocker_pin.x", "coupler_rocker_pin.z", "motor_torque"] {
        assert!(h.column(col).is_some(), "column {col}");
    }
    assert_eq!(h.column("time").unwrap().len(), 101);
    for png in ["crank_angle.png", "rocker_angle.png", "coupler_rocker_pin.png"] {
        assert!(out.join(png).is_file(), "{png}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let bodies: Vec<(String, String)> = summary["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["name"].as_str().unwrap().to_string(), b["kind"].as_str().unwrap().to_string()))
        .collect();
    let rigid = |n: &str| (n.to_string(), "rigid".to_string());
    assert_eq!(bodies, vec![rigid("crank"), rigid("coupler"), rigid("rocker")]);
    assert_eq!(summary["completed"], true);
    assert_eq!(summary["probes"]["rocker_angle"]["unit"], "rad");
    // A bad override names the option.
    let bad = simulate(&[scene.to_str().unwrap(), "--step=-1"], &temp("four-bar-bad"));
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--step"), "{}", String::from_utf8_lossy(&bad.stderr));
}

#[test]
fn general_scene_with_flexible_bodies_writes_their_pictures_and_reuses_them() {
    let out = temp("four-bar-heated");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/four_bar_heated.toml");
    let args = [scene.to_str().unwrap(), "--end-time", "0.05"];
    let first = simulate(&args, &out);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let said = String::from_utf8_lossy(&first.stdout);
    assert!(said.contains("coupler") && said.contains("reduced in"), "{said}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let kinds: Vec<(&str, &str)> = summary["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["name"].as_str().unwrap(), b["kind"].as_str().unwrap()))
        .collect();
    assert_eq!(kinds, vec![("crank", "rigid"), ("coupler", "flexible"), ("rocker", "flexible")]);
    assert_eq!(summary["bodies"][1]["coordinates"]["p_f"], 12);
    for body in ["coupler", "rocker"] {
        let frames = thermoflex::output::vtk::read_pvd(&out.join(format!("{body}.pvd"))).unwrap();
        let grid = thermoflex::output::vtk::read_vtu(&out.join(&frames.last().unwrap().file)).unwrap();
        assert!(grid.field("temperature").is_some(), "{body}");
    }
    assert!(out.join("coupler_temperature.png").is_file(), "the heated coupler's contours");
    assert!(!out.join("rocker_temperature.png").exists(), "the rocker is not heated");
    // The second run loads both bodies from the cache in the output folder.
    let second = simulate(&args, &out);
    assert!(second.status.success());
    let said = String::from_utf8_lossy(&second.stdout);
    assert_eq!(said.matches("unchanged, loaded").count(), 2, "{said}");
}

#[test]
fn a_tiny_step_is_refused_and_a_long_run_reports_progress_without_a_terminal() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/four_bar_rigid.toml");
    let run = simulate(&[scene.to_str().unwrap(), "--step", "1e-12"], &temp("tiny-step"));
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("--step") && err.contains("1.00e12 steps"), "{err}");
    // 10 000 steps with stderr not a terminal: a progress line every tenth.
    let run = simulate(&[scene.to_str().unwrap(), "--step", "1e-4"], &temp("progress"));
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("simulate four_bar_rigid: 50%") && err.contains("100%"), "{err}");
}

/// Ctrl-C (SIGINT) or SIGTERM during a run keeps its output: the history so far (renamed
/// into place, no partial files left), the summary (not completed, the signal named) and the
/// flexible bodies' PVD over the frames written. A second run into the same folder leaves no
/// frames of the first beside its own.
#[test]
fn an_interrupted_run_keeps_its_output_and_a_rerun_leaves_no_stale_frames() {
    interrupted_run(libc::SIGINT, "Ctrl-C (SIGINT)");
}

#[test]
fn a_run_stopped_by_sigterm_keeps_its_output() {
    interrupted_run(libc::SIGTERM, "SIGTERM");
}

fn interrupted_run(signal: libc::c_int, named: &str) {
    let out = temp(&format!("interrupted-{signal}"));
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/cantilever_heated.toml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_thermoflex"))
        .args(["simulate", scene.to_str().unwrap(), "--end-time", "1000", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run is stepping (its first VTK frame is written), then interrupt it.
    let first = out.join("vtk").join("bar_0000.vtu");
    let t0 = std::time::Instant::now();
    while !first.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    // SAFETY: sending a signal to our own child process.
    unsafe { libc::kill(child.id() as libc::pid_t, signal) };
    let status = child.wait().unwrap();
    assert!(!status.success(), "an interrupted run exits non-zero");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary written")).unwrap();
    assert_eq!(summary["completed"], false);
    let error = summary["error"].as_str().unwrap();
    assert!(error.contains("interrupted") && error.contains(named), "{summary}");
    let partial: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .chain(std::fs::read_dir(out.join("vtk")).unwrap())
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial"))
        .collect();
    assert!(partial.is_empty(), "files left under their partial names: {partial:?}");
    let h = read_history(&out.join("history.csv")).unwrap();
    assert!(h.column("time").unwrap().len() > 1);
    let frames = thermoflex::output::vtk::read_pvd(&out.join("bar.pvd")).unwrap();
    assert!(!frames.is_empty());
    // A short rerun into the same folder: its frames only.
    let rerun = simulate(&[scene.to_str().unwrap(), "--end-time", "0.1"], &out);
    assert!(rerun.status.success(), "{}", String::from_utf8_lossy(&rerun.stderr));
    let frames = thermoflex::output::vtk::read_pvd(&out.join("bar.pvd")).unwrap();
    let files = std::fs::read_dir(out.join("vtk")).unwrap().count();
    assert_eq!(files, frames.len(), "the vtk folder holds this run's frames only");
}

/// Two runs into one folder at once: the second is refused while the first runs, naming it.
#[test]
fn two_runs_into_one_folder_at_once_are_refused() {
    let out = temp("two-at-once");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/cantilever_heated.toml");
    let mut first = Command::new(env!("CARGO_BIN_EXE_thermoflex"))
        .args(["simulate", scene.to_str().unwrap(), "--end-time", "1000", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !out.join(".thermoflex-run.lock").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let second = simulate(&[scene.to_str().unwrap(), "--end-time", "0.1"], &out);
    // SAFETY: stopping our own child process.
    unsafe { libc::kill(first.id() as libc::pid_t, libc::SIGINT) };
    let _ = first.wait();
    assert!(!second.status.success());
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(err.contains("another thermoflex run") && err.contains(&first.id().to_string()), "{err}");
    // Once the first has stopped, the folder is free again.
    assert!(!out.join(".thermoflex-run.lock").exists(), "the lock is removed when the run ends");
    assert!(simulate(&[scene.to_str().unwrap(), "--end-time", "0.1"], &out).status.success());
}

/// A body deformed far beyond the small-deformation range says so (stderr and summary); the
/// default scene does not.
#[test]
fn a_body_outside_the_linear_range_is_warned_about() {
    let dir = temp("soft-rod");
    std::fs::create_dir_all(&dir).unwrap();
    let text = thermoflex::scene::DEFAULT_SCENE.replacen("youngs_modulus = 200e9", "youngs_modulus = 1e5", 1);
    let scene = dir.join("soft_rod.toml");
    std::fs::write(&scene, text.replacen("name = \"slider_crank_heated\"", "name = \"soft_rod\"", 1)).unwrap();
    let out = dir.join("out");
    let run = simulate(&[scene.to_str().unwrap(), "--end-time", "0.02"], &out);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("warning: body `rod`") && err.contains("small-deformation range"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["warnings"].as_array().map(|w| w.len()), Some(1), "{summary}");
    let stiff = temp("stiff-rod");
    assert!(simulate(&["--end-time", "0.01"], &stiff).status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(stiff.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["warnings"].as_array().map(|w| w.len()), Some(0), "{summary}");
}

/// An output folder holding another scene's run is refused unless --overwrite (which clears
/// it: none of the old run's files stay); rerunning the same scene replaces its own output;
/// a folder with files thermoflex did not write is refused even with --overwrite.
#[test]
fn a_folder_holding_another_runs_output_is_refused_unless_overwrite() {
    let out = temp("another-run");
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let (cantilever, four_bar) = (scenes.join("cantilever_heated.toml"), scenes.join("four_bar_rigid.toml"));
    let first = simulate(&[cantilever.to_str().unwrap(), "--end-time", "0.02"], &out);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    assert!(out.join("bar.pvd").exists());
    let again = simulate(&[cantilever.to_str().unwrap(), "--end-time", "0.02"], &out);
    assert!(
        again.status.success(),
        "the same scene reruns into its folder: {}",
        String::from_utf8_lossy(&again.stderr)
    );
    let other = simulate(&[four_bar.to_str().unwrap(), "--end-time", "0.02"], &out);
    assert!(!other.status.success());
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(err.contains("scene `cantilever_heated`") && err.contains("--overwrite"), "{err}");
    assert!(out.join("bar.pvd").exists(), "a refused run touches nothing");
    let forced = simulate(&[four_bar.to_str().unwrap(), "--end-time", "0.02", "--overwrite"], &out);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    assert!(!out.join("bar.pvd").exists() && !out.join("vtk").exists() && !out.join("tip.png").exists());
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("four_bar_rigid"), "{summary}");
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let mixed = simulate(&[four_bar.to_str().unwrap(), "--end-time", "0.02", "--overwrite"], &out);
    assert!(!mixed.status.success());
    assert!(String::from_utf8_lossy(&mixed.stderr).contains("notes.txt"));
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
}

/// A run whose body deforms by more than its own size has diverged: it stops with an error
/// saying so (not a "completed" run with metres of deflection), and keeps its output.
#[test]
fn a_diverged_run_stops_and_says_so() {
    let dir = temp("diverged");
    std::fs::create_dir_all(&dir).unwrap();
    let elastic =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/slider_crank_elastic.toml"))
            .unwrap()
            .replacen("youngs_modulus = 200e9", "youngs_modulus = 1e3", 1);
    let scene = dir.join("jelly_rod.toml");
    std::fs::write(&scene, elastic).unwrap();
    let out = dir.join("out");
    let run = simulate(&[scene.to_str().unwrap(), "--end-time", "0.05"], &out);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("more than its size") && err.contains("body `rod`"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], false);
    assert!(out.join("history.csv").exists());
}

/// `--set KEY=VALUE` runs the scene with the key changed: the same history, value for value,
/// as a copy of the file with the key edited; a bad value or path is named with the option.
#[test]
fn set_overrides_a_scene_key_like_editing_the_file() {
    let dir = temp("set");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/four_bar_rigid.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(text.contains("speed = 10.0"), "the scene's driver speed");
    let edited = dir.join("four_bar_rigid.toml");
    std::fs::write(&edited, text.replacen("speed = 10.0", "speed = 14.5", 1)).unwrap();
    let a = simulate(&[edited.to_str().unwrap(), "--end-time", "0.1"], &dir.join("edited"));
    let b =
        simulate(&[scene.to_str().unwrap(), "--end-time", "0.1", "--set", "drivers[0].speed=14.5"], &dir.join("set"));
    assert!(a.status.success() && b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let (ha, hb) =
        (read_history(&dir.join("edited/history.csv")).unwrap(), read_history(&dir.join("set/history.csv")).unwrap());
    assert_eq!(ha, hb);
    let unchanged = simulate(&[scene.to_str().unwrap(), "--end-time", "0.1"], &dir.join("plain"));
    assert!(unchanged.status.success());
    assert_ne!(read_history(&dir.join("plain/history.csv")).unwrap(), ha, "the key did change the run");
    let bad = simulate(&[scene.to_str().unwrap(), "--set", "drivers[0].speed=fast"], &dir.join("bad"));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && err.contains("--set drivers[0].speed=fast") && err.contains("drivers[0].speed"),
        "{err}"
    );
    let missing = simulate(&[scene.to_str().unwrap(), "--set", "drivers[7].speed=1"], &dir.join("bad"));
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(!missing.status.success() && err.contains("there is no [7]"), "{err}");
}

/// Output piped into a reader that has gone (`| head`) ends the run quietly, not in a panic.
#[test]
fn a_closed_stdout_pipe_is_not_a_panic() {
    let out = temp("pipe");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/four_bar_rigid.toml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_thermoflex"))
        .args(["simulate", scene.to_str().unwrap(), "--end-time", "0.05", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

/// `--bodies-only` prepares the flexible bodies in the cache and runs nothing; a one-body
/// scene given a cache loads its rod from it on the next run.
#[test]
fn bodies_only_fills_the_cache_that_the_next_run_loads() {
    let dir = temp("bodies-only");
    let cache = dir.join("cache");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/slider_crank_elastic.toml");
    let cache_arg = cache.to_str().unwrap();
    let prep = simulate(&[scene.to_str().unwrap(), "--cache", cache_arg, "--bodies-only"], &dir.join("out"));
    assert!(prep.status.success(), "{}", String::from_utf8_lossy(&prep.stderr));
    assert!(String::from_utf8_lossy(&prep.stdout).contains("reduced in"));
    assert!(!dir.join("out").join("history.csv").exists(), "nothing was run");
    let run = simulate(&[scene.to_str().unwrap(), "--cache", cache_arg, "--end-time", "0.002"], &dir.join("out"));
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(String::from_utf8_lossy(&run.stdout).contains("unchanged, loaded"));
    assert!(dir.join("out").join("history.csv").exists());
}
