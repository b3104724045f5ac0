//! `fcl check`: parse and check models, printing diagnostics with file:line:col and a caret.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fcl check`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl check models/paper2018.fcl
  fcl check tipper.fll tipper.fis      # imported, then checked like .fcl

Exits with 1 if any file has an error (warnings do not fail). Diagnostics are coloured on
a terminal and plain otherwise; --color overrides.")]
pub struct Args {
    /// The files to check: .fcl, .fll (fuzzylite) or .fis (MATLAB).
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// When `fcl check` colours its output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Color {
    /// Colour when stderr is a terminal.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

/// Runs `fcl check`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("fcl check: not implemented yet");
    ExitCode::FAILURE
}
