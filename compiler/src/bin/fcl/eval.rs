//! `fcl eval` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl eval`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl eval`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl eval: not implemented yet");
    ExitCode::FAILURE
}
