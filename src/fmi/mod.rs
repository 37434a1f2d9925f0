//! The FMI unit: FMI 2.0 (Model Exchange and Co-Simulation) C ABI kept thin over a model
//! core, plus the model-description writer and FMU packaging. FMI 3.0 comes next.
//!
//! * [`core`] — the model over `body::FreeBody` (variable table, implicit CS integrator,
//!   snapshots), no FMI types;
//! * [`fmi2`] — the 44 exported `fmi2…` functions and the FMI 2 state machine;
//! * [`description`] — `modelDescription.xml` from the variable table;
//! * [`resources`] — the reduced-body file an FMU carries and the GUID derived from it;
//! * [`package`] — writes the `.fmu` zip;
//! * [`host`] — a host that loads an FMU library and drives it (used by `thermoflex check`).

pub mod core;
pub mod description;
pub mod fmi2;
pub mod host;
pub(crate) mod instance;
pub mod package;
pub mod resources;

pub use package::{package, package_body};

/// The FMI model identifier: the library name (`binaries/linux64/thermoflex.so`).
pub const MODEL_IDENTIFIER: &str = "thermoflex";

/// Errors of the offline FMI tools (packaging).
#[derive(Debug, thiserror::Error)]
pub enum FmiError {
    /// The body in the resources could not be loaded or modelled.
    #[error("body: {0}")]
    Body(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io { path: std::path::PathBuf, source: std::io::Error },
    /// The zip archive could not be written.
    #[error("{path}: zip: {source}")]
    Zip { path: std::path::PathBuf, source: zip::result::ZipError },
}
