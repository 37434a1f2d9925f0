//! The `thermoflex` command-line tool: one subcommand per job, each in its own file.
//!
//! * `thermoflex reduce [SCENE] [--out DIR]` — build and save the reduced body, with a report.
//! * `thermoflex study [SCENE] [--out DIR] [--quick]` — what accuracy costs in time.
//!
//! With no SCENE every command uses the built-in default scene (the spatial slider-crank
//! with a heated connecting rod, `scenes/slider_crank_heated.toml`).

mod common;
mod reduce;
mod study;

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
    /// What accuracy costs in time: sweep basis and step, errors against a reference and the full FE model.
    Study(study::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Reduce(args) => reduce::run(args),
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
