//! The FMI unit: the FMI 2.0 and FMI 3.0 (Model Exchange and Co-Simulation) C ABIs, both
//! kept thin over one model core, plus the model-description writers and FMU packaging.
//!
//! * [`core`] — the model over `body::FreeBody` (variable table, implicit CS integrator,
//!   snapshots), no FMI types;
//! * [`instance`] — what both ABIs share: the instance, its state machine, the entry frame,
//!   FMU-state snapshots;
//! * [`fmi2`] — the 44 exported `fmi2…` functions;
//! * [`fmi3`] — the exported `fmi3…` functions;
//! * [`arrays`] — the FMI 3 array view of the variable table;
//! * [`description`] — `modelDescription.xml` (FMI 2.0 or 3.0) from the variable table;
//! * [`documentation`] — the FMU's `documentation/index.html` from the same table, with the
//!   model's fastest eigenvalues;
//! * [`resources`] — the reduced-body file an FMU carries and the GUID derived from it;
//! * [`package`] — writes the `.fmu` zip;
//! * [`host`] — a host that loads an FMU library and drives it (used by `thermoflex check`).

pub mod arrays;
pub mod core;
pub mod description;
pub mod documentation;
pub mod fmi2;
pub mod fmi3;
pub mod host;
pub(crate) mod instance;
pub mod package;
pub mod resources;

pub use package::{package, package_body};

/// The FMI model identifier: the library name (`binaries/linux64/thermoflex.so`).
pub const MODEL_IDENTIFIER: &str = "thermoflex";

/// The FMI version of a packaged FMU (the library exports both function sets; each `.fmu`
/// carries one model description).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0: scalar `Real` variables.
    #[default]
    V2,
    /// FMI 3.0: `Float64` variables, vectors, matrices and modal coordinates as arrays.
    V3,
}

impl FmiVersion {
    /// The `fmiVersion` attribute.
    pub fn number(self) -> &'static str {
        match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        }
    }
    /// The folder under `binaries/` for 64-bit Linux.
    pub fn platform(self) -> &'static str {
        match self {
            FmiVersion::V2 => "linux64",
            FmiVersion::V3 => "x86_64-linux",
        }
    }
}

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
