//! `fcl simulate`: run the experiments of a file on the 7-DOF car and print their metrics.

use std::path::PathBuf;
use std::process::ExitCode;

use fcl_experiment::report;

use crate::common::diagnostics::Color;
use crate::common::experiments::{load_selected, seed_notice};
use crate::common::failures::report_failures;
use crate::common::progress::run_with_progress;
use crate::common::run_length::RunLimit;
use crate::common::stderr::Stderr;

/// What `fcl simulate` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("simulate");

/// Arguments of `fcl simulate`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl simulate models/paper2018.fcl
  fcl simulate models/paper2018.fcl --experiment table3_sinusoidal --format csv > sine.csv

Runs every cell (road x speed x controller) of the chosen EXPERIMENT blocks in parallel.
Each cell draws its road noise from a seed derived from the SEED of the SIMULATION block
(printed on stderr; default 2018) and the cell's road and speed, so the controllers of
one road and speed drive over the same road, and results do not depend on the number of
threads. Progress goes to stderr; results to stdout.
Exits with 1 if the file has errors or any run fails (for example, diverges).")]
pub struct Args {
    /// The .fcl file holding the EXPERIMENT blocks.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Run only this EXPERIMENT (repeat for several); default: all, in source order.
    #[arg(long, value_name = "NAME")]
    experiment: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// The step limit and its flag.
    #[command(flatten)]
    limit: RunLimit,
}

/// How `fcl simulate` prints its results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// An aligned table of the main metrics.
    Table,
    /// `input,speed,mode,vertical,pitch,roll,...,experiment,road`, every metric.
    Csv,
    /// One object per cell, every metric, or the error.
    Json,
}

/// Runs `fcl simulate`.
pub fn run(args: Args) -> ExitCode {
    let Some((experiments, _)) =
        load_selected(&args.file, &args.experiment, args.color, args.limit, STDERR)
    else {
        return ExitCode::FAILURE;
    };
    STDERR.say(&seed_notice(&experiments));
    let results = run_with_progress(&experiments, None);
    let text = match args.format {
        Format::Table => report::table(&results),
        Format::Csv => report::csv(&results),
        Format::Json => report::json(&results),
    };
    print!("{text}");
    if report_failures(&results, STDERR) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
