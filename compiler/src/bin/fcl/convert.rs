//! `fcl convert`: translate a model between .fcl, .fll (fuzzylite) and .fis (MATLAB).

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fcl convert`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl convert tipper.fll tipper.fcl
  fcl convert tipper.fcl tipper.fis

The formats come from the extensions. OUT is written atomically: if anything fails, an
existing OUT is left as it was.")]
pub struct Args {
    /// The model to read: .fcl, .fll or .fis.
    input: PathBuf,
    /// Where to write it: .fcl, .fll or .fis.
    output: PathBuf,
}

/// Runs `fcl convert`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl convert: not implemented yet");
    ExitCode::FAILURE
}
