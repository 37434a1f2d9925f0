//! The body cache: reduced bodies stored under their content key
//! ([`super::source::content_key`]), so that an unchanged body is loaded instead of reduced
//! again and two bodies with the same section share one file.

use super::source::{content_key, recorded_scene};
use crate::reduction::eigen::EigenProgress;
use crate::reduction::{ReducedBody, ReductionError, ReductionReport, Stage, file};
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// A folder of reduced bodies named by content key.
#[derive(Clone, Debug)]
pub struct BodyCache {
    dir: PathBuf,
}

/// How a body came out of the cache.
#[derive(Debug)]
pub enum Cached {
    /// Loaded from this file.
    Loaded(PathBuf),
    /// Reduced now (and stored in this file).
    Reduced(PathBuf, ReductionReport),
}

impl BodyCache {
    /// The cache in `dir` (created when a body is first stored).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        BodyCache { dir: dir.into() }
    }

    /// The cache folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file a body with content key `key` is stored in.
    pub fn path_for(&self, key: &str) -> PathBuf {
        self.dir.join(format!("body-{}.tfbody", &key[..key.len().min(24)]))
    }

    /// The body of `scene` from the cache, or reduced (with `progress` as in
    /// [`crate::reduction::reduce_with_progress`]) and stored. A cached file that cannot be read, or that
    /// records another key, is reduced again and replaced. The returned body is named after
    /// `scene`.
    pub fn get_or_reduce(
        &self,
        scene: &Scene,
        base: &Path,
        progress: &mut dyn FnMut(Stage, Option<EigenProgress>),
    ) -> Result<(ReducedBody, Cached), ReductionError> {
        let setup = ReductionError::Cache;
        let key = content_key(scene, base).map_err(setup)?;
        let path = self.path_for(&key);
        if let Ok(mut rb) = file::load(&path) {
            if rb.source.as_ref().is_some_and(|s| s.key == key) {
                rb.name = scene.name.clone();
                return Ok((rb, Cached::Loaded(path)));
            }
        }
        let (rb, report) = super::reduce_scene(scene, base, progress)?;
        std::fs::create_dir_all(&self.dir)
            .map_err(|e| setup(format!("cannot create the body cache {}: {e}", self.dir.display())))?;
        file::save(&rb, &path).map_err(|e| setup(e.to_string()))?;
        debug_assert!(rb.source.as_ref().is_some_and(|s| recorded_scene(s).is_ok()));
        Ok((rb, Cached::Reduced(path, report)))
    }
}
