//! `fcl check` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl check`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl check`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl check: not implemented yet");
    ExitCode::FAILURE
}
