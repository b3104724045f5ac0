//! `fcl fmt` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl fmt`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl fmt`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl fmt: not implemented yet");
    ExitCode::FAILURE
}
