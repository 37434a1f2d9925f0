//! The output folder of one run: held by one process at a time, and never a mix of two
//! runs' files.
//!
//! [`RunFolder::claim`] locks the folder (`.thermoflex-run.lock` with the process id,
//! created exclusively; a lock left by a process that no longer runs is taken over) and
//! looks at what is in it:
//! * nothing, or only the body cache (`bodies/`): the run starts;
//! * the output of an earlier run of the same scene (its `summary.json` names the scene): its
//!   files are removed and the run starts, so rerunning a command replaces its output;
//! * another scene's output, or output without a summary (a killed run): refused, unless
//!   `overwrite`, which removes those files first;
//! * files thermoflex does not write: always refused (they are the user's, not ours to
//!   delete or to mix with).

use std::path::{Path, PathBuf};

const LOCK: &str = ".thermoflex-run.lock";

/// A claimed output folder; the lock is released when it drops.
#[derive(Debug)]
pub struct RunFolder {
    lock: PathBuf,
}

impl RunFolder {
    /// Claim `dir` (created if missing) for a run of scene `scene` (see the module docs).
    pub fn claim(dir: &Path, scene: &str, overwrite: bool) -> Result<RunFolder, String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create output folder {}: {e}", dir.display()))?;
        let folder = RunFolder { lock: take_lock(dir)? };
        let entries = std::fs::read_dir(dir).map_err(|e| format!("cannot list {}: {e}", dir.display()))?;
        let mut ours = Vec::new();
        let mut foreign = Vec::new();
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name == LOCK || name == "bodies" {
                continue;
            }
            let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
            if is_output(&name, is_dir, &entry.path()) {
                ours.push(entry.path());
            } else {
                foreign.push(name);
            }
        }
        if !foreign.is_empty() {
            foreign.sort();
            foreign.truncate(3);
            return Err(format!(
                "--out {}: the folder holds files thermoflex did not write ({}); give an empty or new folder",
                dir.display(),
                foreign.join(", ")
            ));
        }
        if ours.is_empty() {
            return Ok(folder);
        }
        let earlier = earlier_scene(dir);
        if earlier.as_deref() != Some(scene) && !overwrite {
            let what = match &earlier {
                Some(s) => format!("the output of a run of scene `{s}`"),
                None => "the output of a run that did not finish (no summary.json)".into(),
            };
            return Err(format!(
                "--out {}: the folder holds {what}; give another --out, or --overwrite to remove those files first",
                dir.display()
            ));
        }
        for path in ours {
            let removed = if path.is_dir() { std::fs::remove_dir_all(&path) } else { std::fs::remove_file(&path) };
            removed.map_err(|e| format!("cannot remove {}: {e}", path.display()))?;
        }
        Ok(folder)
    }
}

impl Drop for RunFolder {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.lock);
    }
}

/// Whether `name` is a file (or folder) a thermoflex run writes.
fn is_output(name: &str, is_dir: bool, path: &Path) -> bool {
    if is_dir {
        // The VTK frames' folder, when it holds frames only.
        return name == "vtk"
            && std::fs::read_dir(path).is_ok_and(|d| {
                d.flatten().all(|e| {
                    let f = e.file_name().to_string_lossy().into_owned();
                    f.ends_with(".vtu") || f.contains(".partial")
                })
            });
    }
    let partial = name.starts_with('.') && name.contains(".partial");
    let ext = Path::new(name).extension().and_then(|e| e.to_str()).unwrap_or("");
    partial || matches!(ext, "csv" | "json" | "png" | "svg" | "pvd")
}

/// The scene named by the folder's `summary.json`, if there is one.
fn earlier_scene(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json["scene"].as_str().map(str::to_string)
}

/// Create the lock file exclusively, taking over one whose process has gone.
fn take_lock(dir: &Path) -> Result<PathBuf, String> {
    let path = dir.join(LOCK);
    for _ in 0..2 {
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(mut f) => {
                use std::io::Write;
                let _ = write!(f, "{}", std::process::id());
                return Ok(path);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let pid: Option<i32> = std::fs::read_to_string(&path).ok().and_then(|t| t.trim().parse().ok());
                // SAFETY: signal 0 only asks whether the process exists.
                let alive = pid.is_some_and(|p| p > 0 && unsafe { libc::kill(p, 0) } == 0);
                if alive {
                    return Err(format!(
                        "another thermoflex run (process {}) is writing to {}: wait for it, or give another --out",
                        pid.unwrap_or(0),
                        dir.display()
                    ));
                }
                let _ = std::fs::remove_file(&path);
            }
            Err(e) => return Err(format!("cannot lock {}: {e}", dir.display())),
        }
    }
    Err(format!("cannot lock {}", dir.display()))
}
