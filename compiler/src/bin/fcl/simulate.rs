//! `fcl simulate` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl simulate`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl simulate`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl simulate: not implemented yet");
    ExitCode::FAILURE
}
