//! `fcl analyze` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl analyze`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl analyze`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl analyze: not implemented yet");
    ExitCode::FAILURE
}
