//! # thermoflex
//!
//! Reduced-order **thermomechanical flexible bodies** for system simulation.
//!
//! A finite element model of a body is reduced with a Craig-Bampton basis extended to
//! thermal coordinates (thermal modes, thermal constraint modes, thermally induced
//! deformation modes) and run in the floating frame of reference formulation (FFRF) with
//! continuous states `R`, `θ`, `p_f` and `p_T`.
//!
//! The pipeline, one module per stage, data flowing one way:
//!
//! | stage | module | what it is for |
//! |---|---|---|
//! | scene | [`scene`] | the TOML scene: body, mechanism, loads, effects, settings |
//! | FE | [`fe`] | meshes, 3D solid elements, assembly of M, K, K_uT, C, K_T, H |
//! | reduction | [`reduction`] | thermomechanical Craig-Bampton, eigensolver, invariants, reduced-body file |
//! | body | [`body`] | the FFRF flexible body and the rigid body |
//! | mechanism | [`mechanism`] | joints, drivers, the monolithic constrained system |
//! | solver | [`solver`] | time integrators |
//! | model | [`model`] | scene + reduced bodies → one runnable, named system; probes; the monolithic run |
//! | FMI | [`fmi`] | FMI 2 / FMI 3 C ABI over a model core, model description, FMU packaging |
//! | output | [`output`] | CSV, VTK, plots |
//! | study | [`study`] | what accuracy costs in time: work-precision sweep, effects' price list |
//!
//! See `docs/theory.md` for the equations, with the same symbols as the code.

pub mod body;
pub mod check;
pub mod fe;
pub mod fmi;
mod kernels;
pub mod mechanism;
pub mod model;
pub mod output;
pub mod reduction;
pub mod scene;
pub mod solver;
pub mod study;
