//! `fcl`: check, evaluate, format, convert, simulate and reproduce fuzzy-control models.
//!
//! Only this package touches files, the terminal, progress bars and plots; every command
//! module turns validated arguments into calls on the fcl libraries (`fcl_compiler`,
//! `fcl_codegen`, `fcl_experiment`, `fcl_lq`, `fcl_tune`).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod analyze;
mod check;
mod compile;
mod conformance;
mod convert;
mod eval;
mod fmt;
mod frontier;
mod output;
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check(args) => check::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Fmt(args) => fmt::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Conformance(args) => conformance::run(args),
        Command::Compile(args) => compile::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Frontier(args) => frontier::run(args),
    }
}
