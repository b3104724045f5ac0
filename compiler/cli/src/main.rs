//! `fcl`: check, evaluate, format, convert, simulate and reproduce fuzzy-control models.
//!
//! Only this package touches files, the terminal, progress bars and plots; every command
//! module turns validated arguments into calls on the fcl libraries (`fcl_compiler`,
//! `fcl_codegen`, `fcl_experiment`, `fcl_lq`, `fcl_tune`). What the commands share is in
//! `common`; no command module imports another.

use std::process::ExitCode;

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser, Subcommand};

use crate::common::stderr::prefixed;

mod analyze;
mod check;
mod common;
mod compile;
mod conformance;
mod convert;
mod eval;
mod fmt;
mod frontier;
mod lsp;
mod plot;
mod reproduce;
mod simulate;
mod tune;

/// Fuzzy control from text to firmware.
#[derive(Parser)]
#[command(name = "fcl", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and check models; diagnostics with file:line:col; exit 1 on errors.
    Check(check::Args),
    /// Evaluate a fuzzy system on --input values or a --data table.
    Eval(eval::Args),
    /// Rewrite .fcl files in canonical form (atomically), or --check them.
    Fmt(fmt::Args),
    /// Convert a model between .fcl, .fll (fuzzylite) and .fis (MATLAB).
    Convert(convert::Args),
    /// Run the fuzzylite/jFuzzyLogic conformance corpus and write the report.
    Conformance(conformance::Args),
    /// Compile a fuzzy system to a lookup table or no_std Rust, with a measured error bound.
    Compile(compile::Args),
    /// Run the EXPERIMENT grids of a model on the 7-DOF car; table, CSV or JSON.
    Simulate(simulate::Args),
    /// Exact stationary RMS of linear controllers (Lyapunov) beside the simulated RMS.
    Analyze(analyze::Args),
    /// Reproduce Table 3 of Chen & Zhou (2018) beside the paper's values; CSV and SVG plots.
    Reproduce(reproduce::Args),
    /// Tune controller settings against a TUNE block's targets and constraints (SQP).
    Tune(tune::Args),
    /// The LQ ride-comfort limit per random road and speed, and each controller's distance.
    Frontier(frontier::Args),
    /// The language server for editors, on stdio (docs/editor.md).
    Lsp(lsp::Args),
    /// Plot every variable's terms and every output's control surface (SVG or PNG).
    Plot(plot::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => return usage_error(&error),
    };
    match cli.command {
        Command::Check(args) => check::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Fmt(args) => fmt::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Conformance(args) => conformance::run(args),
        Command::Compile(args) => compile::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Frontier(args) => frontier::run(args),
        Command::Lsp(args) => lsp::run(args),
    }
}

/// Help and version go out as clap writes them; a usage error (unknown flag, bad value,
/// missing argument) is said in the one error style, `fcl <command>: ` before each line
/// (`fcl: ` before a command is known), with clap's exit code (2).
fn usage_error(error: &clap::Error) -> ExitCode {
    if matches!(
        error.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        error.exit();
    }
    let text = error.render().to_string();
    let message = text.strip_prefix("error: ").unwrap_or(&text);
    let speaker = match command_named_in_arguments() {
        Some(command) => format!("fcl {command}"),
        None => "fcl".to_string(),
    };
    eprint!("{}", prefixed(&speaker, message));
    ExitCode::from(u8::try_from(error.exit_code()).unwrap_or(2))
}

/// The subcommand the arguments name: the first argument that is not a flag, when it is
/// one of the commands (`fcl` itself takes no option with a value).
fn command_named_in_arguments() -> Option<String> {
    let first = std::env::args_os()
        .skip(1)
        .find(|a| !a.to_string_lossy().starts_with('-'))?;
    let first = first.to_str()?;
    Cli::command()
        .get_subcommands()
        .any(|c| c.get_name() == first)
        .then(|| first.to_string())
}
