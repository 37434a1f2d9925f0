//! The `thermoflex` command-line tool: one subcommand per job, each in its own file.
//!
//! * `thermoflex reduce [SCENE] [--out DIR]` — build and save the reduced body, with a report.
//! * `thermoflex check [SCENE] [--out DIR]` — the rod FMU in an external crank-slider loop
//!   against the monolithic solver; exits non-zero when they disagree.
//! * `thermoflex fmu [SCENE] -o X.fmu [--body FILE]` — package the scene's body as an FMU.
//!
//! With no SCENE every command uses the built-in default scene (the spatial slider-crank
//! with a heated connecting rod, `scenes/slider_crank_heated.toml`).

mod check;
mod common;
mod fmu;
mod reduce;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "thermoflex", version, about = "Reduced-order thermomechanical flexible bodies: reduce, simulate, package as FMU")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build and save the reduced body of a scene and print a report.
    Reduce(reduce::Args),
    /// Run the scene's FMU in an external crank-slider loop and compare with the monolithic solver.
    Check(check::Args),
    /// Reduce a scene (or load a body file) and package it as an FMI 2.0 FMU.
    Fmu(fmu::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Reduce(args) => reduce::run(args),
        Command::Check(args) => match check::run(args) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(2),
            Err(e) => Err(e),
        },
        Command::Fmu(args) => fmu::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
