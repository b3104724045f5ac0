//! `fcl conformance`: run the conformance corpus and write the Markdown report.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fcl conformance`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl conformance                                  # ../shared/conformance, to stdout
  fcl conformance ../shared/conformance -o docs/conformance.md

Lists every corpus file with pass/fail, the largest error and the bound it is held to;
exits with 1 if any file fails.")]
pub struct Args {
    /// The corpus root (holding fuzzylite/ and jfuzzylogic/).
    #[arg(default_value = "../shared/conformance", value_name = "DIR")]
    dir: PathBuf,
    /// Write the report here (atomically) instead of to stdout.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Runs `fcl conformance`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl conformance: not implemented yet");
    ExitCode::FAILURE
}
