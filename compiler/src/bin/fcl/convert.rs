//! `fcl convert` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl convert`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl convert`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl convert: not implemented yet");
    ExitCode::FAILURE
}
