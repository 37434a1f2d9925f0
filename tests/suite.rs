//! The whole Rust integration suite as one test binary, one module per file.
//!
//! One binary instead of one per file: every integration test links the crate and all of its
//! dependencies, so 30-odd binaries cost gigabytes of disk and minutes of linking. Run one
//! file's tests with `cargo test --test suite fe_beam::`.

mod body_common;
mod eigen_common;
mod fe_common;
mod fmi_common;
mod header_gen;
mod mech_common;
mod mech_rod_common;

mod body_effects;
mod body_ffrf_lagrange;
mod body_free;
mod body_markers;
mod body_thermal;
mod cli_check;
mod cli_fmu;
mod cli_reduce;
mod cli_simulate;
mod eigen_linalg;
mod eigen_solver;
mod fe_beam;
mod fe_errors;
mod fe_heat;
mod fe_mesh;
mod fe_patch;
mod fmi3_abi;
mod fmi_abi;
mod fmi_c_example;
mod fmi_core;
mod fmi_documentation;
mod fmi_header;
mod fmi_model_description;
mod gmsh_import;
mod input_fuzz;
mod mech_first_order;
mod mech_joints;
mod mech_rigid;
mod mech_rod_hard;
mod mech_rod_rigid;
mod mech_rod_static_thermal;
mod mech_slider_crank;
mod model_flexible;
mod model_forces;
mod model_four_bar;
mod model_shorthand;
mod output_csv_vtk;
mod output_plots;
mod reduction_cb;
mod reduction_distributing;
mod reduction_file;
mod reduction_thermal_shifted;
mod scene_errors;
mod scene_files;
mod solver_sdirk;
mod study_sweep;
mod thermal_bounds;
