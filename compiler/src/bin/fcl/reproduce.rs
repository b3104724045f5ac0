//! `fcl reproduce` (placeholder until its owner lands it).

use std::process::ExitCode;

/// Arguments of `fcl reproduce`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `fcl reproduce`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl reproduce: not implemented yet");
    ExitCode::FAILURE
}
