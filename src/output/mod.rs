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
pub mod vtk;

pub use body_files::{TemperatureContours, VtkSeries};
pub use contour::{ContourPanel, Projection, temperature_contours};
pub use csv::{History, HistoryWriter, read_history};
pub use plot::{PLOT_SIZE, Series, line_plot, loglog_plot, pareto_front};
pub use run_files::RunFiles;
pub use vtk::{
    CellBlock, Encoding, FieldValues, PointField, PvdEntry, UnstructuredGrid, read_pvd, read_vtu, write_pvd, write_vtu,
};

use std::path::Path;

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
