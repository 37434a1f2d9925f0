//! What the subcommands share: reading the scene, the output folder, progress bars.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use thermoflex::reduction::{self, ReducedBody, ReductionReport, Stage};
use thermoflex::scene::{self, Override, Scene, SceneFile};

/// The scene named on the command line, or the built-in default, with the `--set`
/// overrides; with the directory that relative paths in it are resolved against.
pub fn read_scene(path: Option<&Path>, overrides: &[Override]) -> Result<(Scene, PathBuf), String> {
    match scene::load_with_overrides(path, overrides).map_err(|e| e.to_string())? {
        (SceneFile::Single(s), dir) => Ok((s, dir)),
        (SceneFile::System(s), _) => Err(format!(
            "scene `{}` is a general scene (format = 2); this command takes a one-body scene (format 1)",
            s.name
        )),
    }
}

/// The scene and, when `--body` names one, the reduced-body file to use for it. The file must
/// have been reduced from the scene's body section (the difference is named otherwise);
/// without a scene on the command line, the scene the file records is used.
pub fn scene_and_body(
    scene: Option<&Path>,
    body: Option<&Path>,
    overrides: &[Override],
) -> Result<(Scene, PathBuf, Option<ReducedBody>), String> {
    let Some(body_path) = body else {
        let (s, dir) = read_scene(scene, overrides)?;
        return Ok((s, dir, None));
    };
    if scene.is_none() && !overrides.is_empty() {
        return Err("--set with --body: give the scene the overrides apply to".into());
    }
    let rb = reduction::file::load(body_path).map_err(|e| e.to_string())?;
    let (s, dir) = match (scene, &rb.source) {
        (None, Some(src)) => {
            let recorded = thermoflex::model::source::recorded_scene(src)
                .map_err(|e| format!("--body {}: {e}", body_path.display()))?;
            scene::validate(&recorded)
                .map_err(|e| format!("--body {}: the recorded scene: {e}", body_path.display()))?;
            (recorded, PathBuf::from("."))
        }
        _ => read_scene(scene, overrides)?,
    };
    thermoflex::model::source::check_matches(&rb, &s).map_err(|e| {
        format!(
            "--body {}: {e}\n(reduce the scene again with `thermoflex reduce`, or give the scene it was reduced from)",
            body_path.display()
        )
    })?;
    Ok((s, dir, Some(rb)))
}

/// The output folder: the one given, or `out/<scene name>`; created if missing.
pub fn out_dir(given: Option<&Path>, scene: &Scene) -> Result<PathBuf, String> {
    let dir = given.map(Path::to_path_buf).unwrap_or_else(|| Path::new("out").join(&scene.name));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create output folder {}: {e}", dir.display()))?;
    Ok(dir)
}

/// A progress bar of `len` steps (hidden when stderr is not a terminal).
pub fn progress_bar(len: u64, what: &str) -> ProgressBar {
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(len) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:30}] {pos}/{len} {msg} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix(what.to_string());
    bar
}

/// Progress of a job made of named stages, some of which report a fraction (e.g. the
/// eigensolver's converged pairs): `[stage k/n] label` and, inside a stage that reports
/// one, a bar of its fraction. Hidden when stderr is not a terminal.
pub struct StageBar {
    bar: ProgressBar,
    stages: usize,
    what: String,
    started: std::time::Instant,
}

impl StageBar {
    pub fn new(stages: usize, what: &str) -> StageBar {
        let bar = progress_bar(1, what);
        bar.set_style(
            ProgressStyle::with_template("{prefix:>10} {msg} [{bar:30}] {pos}/{len} ({elapsed})")
                .expect("valid template")
                .progress_chars("=> "),
        );
        StageBar { bar, stages, what: what.to_string(), started: std::time::Instant::now() }
    }

    /// Stage `index` (0-based) named `label` has started; its fraction is unknown. Without a
    /// terminal (a log, a batch job) the stage is a line on stderr, so a long reduction is
    /// never silent.
    pub fn stage(&self, index: usize, label: &str) {
        if self.bar.is_hidden() {
            let t = self.started.elapsed().as_secs_f64();
            eprintln!("{} [{}/{}] {label} (at {t:.1} s)", self.what, index + 1, self.stages);
        }
        self.bar.set_message(format!("[{}/{}] {label}", index + 1, self.stages));
        self.bar.set_length(1);
        self.bar.set_position(0);
    }

    /// Inside the current stage: `done` of `total`, with a note (e.g. the iteration).
    pub fn fraction(&self, index: usize, label: &str, done: u64, total: u64, note: &str) {
        self.bar.set_message(format!("[{}/{}] {label} {note}", index + 1, self.stages));
        self.bar.set_length(total.max(1));
        self.bar.set_position(done.min(total));
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Reduce the scene's body with a progress bar (stages, and the eigensolver's converged
/// pairs inside the eigen stages); every command that reduces goes through here.
pub fn reduce_with_bar(scene: &Scene, base: &Path) -> Result<(ReducedBody, ReductionReport), String> {
    let bar = StageBar::new(Stage::ALL.len(), "reduce");
    let result = thermoflex::model::reduce_scene(scene, base, &mut |stage, detail| {
        let index = Stage::ALL.iter().position(|s| *s == stage).unwrap_or(0);
        match detail {
            None => bar.stage(index, stage.label()),
            Some(p) => bar.fraction(
                index,
                stage.label(),
                p.converged as u64,
                p.requested as u64,
                &format!("(iteration {}, pairs converged)", p.iteration),
            ),
        }
    });
    bar.finish();
    result.map_err(|e| e.to_string())
}

/// The signal of the first Ctrl-C (SIGINT) or SIGTERM (a batch system's or `kill`'s stop),
/// 0 before one; a run checks it after every step and stops cleanly, so that what it computed
/// is written (a second signal kills the process as usual).
static INTERRUPTED: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);

extern "C" fn on_stop_signal(signal: libc::c_int) {
    INTERRUPTED.store(signal, std::sync::atomic::Ordering::SeqCst);
    // SAFETY: restoring the default action is async-signal-safe.
    unsafe {
        libc::signal(signal, libc::SIG_DFL);
    }
}

/// Catch the first SIGINT and SIGTERM (see [`interruption`]).
pub fn catch_interrupt() {
    // SAFETY: the handler only stores an atomic and resets the disposition.
    unsafe {
        for signal in [libc::SIGINT, libc::SIGTERM] {
            libc::signal(signal, on_stop_signal as extern "C" fn(libc::c_int) as libc::sighandler_t);
        }
    }
}

/// The stop signal received, as the words a report uses ("Ctrl-C (SIGINT)"), if any.
pub fn interruption() -> Option<&'static str> {
    match INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst) {
        0 => None,
        libc::SIGINT => Some("Ctrl-C (SIGINT)"),
        _ => Some("SIGTERM"),
    }
}
