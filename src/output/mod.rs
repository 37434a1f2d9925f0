//! Output writers: CSV time histories, VTK (VTU + PVD) series, PNG/SVG plots, temperature
//! contours.
//!
//! The writers are independent of the physics: they take plain data (column names and rows,
//! points and cells, `(x, y)` series, node positions and temperatures), so every stage can
//! use them and tests can check them on small hand-made inputs. [`RunFiles`] is the
//! observer that writes a model run's history, plots and summary with them; [`VtkSeries`]
//! and [`TemperatureContours`] write the flexible bodies' pictures.

mod body_files;
pub mod contour;
pub mod csv;
pub mod plot;
mod run_files;
mod run_folder;
pub mod vtk;

pub use body_files::{TemperatureContours, VtkSeries};
pub use contour::{ContourPanel, Projection, temperature_contours};
pub use csv::{History, HistoryWriter, read_history};
pub use plot::{PLOT_SIZE, Series, line_plot, loglog_plot, pareto_front};
pub use run_files::RunFiles;
pub use run_folder::RunFolder;
pub use vtk::{
    CellBlock, Encoding, FieldValues, PointField, PvdEntry, UnstructuredGrid, read_pvd, read_vtu, write_pvd, write_vtu,
};

use std::path::{Path, PathBuf};

/// The name a file is written under before it is renamed into place (see
/// [`write_atomic`]): hidden, in the same folder (a rename within one file system is atomic),
/// with the same extension (the plot backends choose the format by it).
pub fn partial_path(path: &Path) -> PathBuf {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = path.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    path.with_file_name(format!(".{stem}.partial{ext}"))
}

/// Write `path` whole or not at all: the data goes to its [`partial_path`], which is then
/// renamed over `path`, so that a reader (or a run killed mid-write) never sees half a file.
pub fn write_atomic(path: &Path, data: impl AsRef<[u8]>) -> Result<(), OutputError> {
    produce_atomic(path, |tmp| std::fs::write(tmp, data).map_err(|e| OutputError::io(tmp, e)))
}

/// [`write_atomic`] for a writer that takes a path: `make` writes the partial file, which
/// is renamed over `path` when it succeeds and removed when it fails.
pub fn produce_atomic(path: &Path, make: impl FnOnce(&Path) -> Result<(), OutputError>) -> Result<(), OutputError> {
    let tmp = partial_path(path);
    if let Err(e) = make(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).map_err(|e| OutputError::io(path, e))
}

/// Why an output could not be written (or read back).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// A file read back is not in the expected format.
    #[error("{path}: {message}")]
    Format { path: String, message: String },
    /// The data given to a writer is inconsistent (wrong lengths, bad indices, ...).
    #[error("invalid output data: {0}")]
    Data(String),
    /// The plotting backend failed.
    #[error("{path}: cannot draw: {message}")]
    Plot { path: String, message: String },
}

impl OutputError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        OutputError::Io { path: path.display().to_string(), source }
    }
    pub(crate) fn format(path: &Path, message: impl Into<String>) -> Self {
        OutputError::Format { path: path.display().to_string(), message: message.into() }
    }
    pub(crate) fn plot(path: &Path, e: impl std::fmt::Display) -> Self {
        OutputError::Plot { path: path.display().to_string(), message: e.to_string() }
    }
}

/// The embedded font (DejaVu Sans subset, assets/README.md), registered with plotters once
/// under the family name [`FONT`].
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Font family name used by the plot writers.
pub(crate) const FONT: &str = "sans-serif";

/// Register the embedded font with plotters (idempotent, thread-safe).
pub(crate) fn ensure_font() -> Result<(), OutputError> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FONT, plotters::style::FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        Err(OutputError::Data("the embedded font assets/DejaVuSans.ttf is not a valid font".into()))
    }
}
