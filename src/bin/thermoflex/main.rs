//! The `thermoflex` command-line tool: one subcommand per job, each in its own file.
//!
//! * `thermoflex reduce [SCENE] [--out DIR]` — build and save the reduced body, with a report.
//! * `thermoflex simulate [SCENE] [--out DIR]` — the monolithic run: histories, VTK, plots.
//! * `thermoflex fmu [SCENE] -o X.fmu [--body FILE]` — package the scene's body as an FMU.
//! * `thermoflex check [SCENE] [--out DIR]` — each flexible body as its FMU in a host of
//!   penalty joints against the monolithic solver; exits non-zero when they disagree.
//! * `thermoflex study [SCENE] [--out DIR] [--quick]` — what accuracy costs in time.
//!
//! With no SCENE every command uses the built-in default scene (the spatial slider-crank
//! with a heated connecting rod, `scenes/slider_crank_heated.toml`).

mod check;
mod common;
mod fmu;
mod reduce;
mod simulate;
mod study;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "thermoflex",
    version,
    about = "Reduced-order thermomechanical flexible bodies: reduce, simulate, package as FMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Go on past the size checks: a reduction estimated to need more memory than the machine
    /// has available (or THERMOFLEX_MEMORY_LIMIT), a run of more than 1e9 steps.
    #[arg(long, global = true)]
    force: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Build and save the reduced body of a scene and print a report.
    Reduce(reduce::Args),
    /// Run the scene's mechanism with the monolithic solver: CSV, VTK, PNG plots, summary.
    Simulate(simulate::Args),
    /// Reduce a scene (or load a body file) and package it as an FMI 2.0 FMU.
    Fmu(fmu::Args),
    /// Run each flexible body as its FMU in a co-simulation host and compare with the monolithic solver.
    Check(check::Args),
    /// What accuracy costs in time: sweep basis and step, errors against a reference and the full FE model.
    Study(study::Args),
}

fn main() -> ExitCode {
    // Output piped into a reader that stops early (`| head`) ends the process quietly, as
    // for any Unix tool, instead of a panic in the next print (Rust ignores SIGPIPE).
    // SAFETY: restoring the default disposition before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    thermoflex::reduction::budget::allow_over_budget(cli.force);
    let result = match cli.command {
        Command::Reduce(args) => reduce::run(args),
        Command::Simulate(args) => simulate::run(args, cli.force),
        Command::Fmu(args) => fmu::run(args),
        Command::Check(args) => match check::run(args) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(2),
            Err(e) => Err(e),
        },
        Command::Study(args) => study::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
