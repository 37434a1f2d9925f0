//! The model layer: a scene and its reduced bodies turned into one runnable system — the
//! mechanism (bodies, joints, drivers, thermal states) with a name for every body, marker,
//! joint and driver, and the scene's named probes evaluated from the solver state.
//!
//! The monolithic run ([`simulate`]) steps the model and hands every sample to an
//! [`Observer`]; the command line, the study and the tests compose observers (CSV, VTK,
//! plots, an in-memory [`Recorder`]) on top of the same run.

pub mod monolithic;
mod slider_crank;

pub use slider_crank::{CRANK, ROD, SLIDER, slider_crank};
