//! `fcl fmt`: rewrite an .fcl file in canonical form, atomically.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fcl fmt`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl fmt models/paper2018.fcl           # rewrites the file in place
  fcl fmt --check models/paper2018.fcl   # exit 1 if it is not formatted

Only .fcl files are formatted; use `fcl convert` for .fll and .fis.")]
pub struct Args {
    /// The .fcl files to format.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Do not write; exit with 1 if any file would change.
    #[arg(long)]
    check: bool,
}

/// Runs `fcl fmt`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl fmt: not implemented yet");
    ExitCode::FAILURE
}
