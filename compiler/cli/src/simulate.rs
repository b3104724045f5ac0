//! `fcl simulate`: run the experiments of a file on the 7-DOF car and print their metrics.
//!
//! Also home of what `analyze` and `reproduce` share: reading a file with its imports from
//! disk, rendering its diagnostics, and running grids with a progress bar on stderr.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_experiment::program::{self, FileDiagnostics, Program};
use fcl_experiment::run::{CellResult, run_all};
use fcl_experiment::{Experiment, SourceLoader, report};
use fcl_runtime::road::RoadSpec;
use indicatif::{ProgressBar, ProgressStyle};

use crate::check::{Color, read_text, render_for_stderr};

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
    let Some(program) = load(&args.file, args.color) else {
        return ExitCode::FAILURE;
    };
    let experiments = match select(program.experiments, &args.experiment) {
        Ok(e) => e,
        Err(message) => {
            eprintln!("fcl simulate: {message}");
            return ExitCode::FAILURE;
        }
    };
    eprint!("{}", seed_notice(&experiments));
    let results = run_with_progress(&experiments, None);
    let text = match args.format {
        Format::Table => report::table(&results),
        Format::Csv => report::csv(&results),
        Format::Json => report::json(&results),
    };
    print!("{text}");
    if report_failures(&results) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// One line per experiment with a random road, naming the seed its noise is drawn from:
/// a run is reproducible only if the reader can see (and set) the seed.
pub fn seed_notice(experiments: &[Experiment]) -> String {
    experiments
        .iter()
        .filter(|e| {
            e.roads
                .iter()
                .any(|r| matches!(r.value, RoadSpec::Random(_)))
        })
        .map(|e| {
            format!(
                "{}: random roads drawn from seed {} (SEED in its SIMULATION block, mixed with each cell's road and speed)\n",
                e.name, e.settings.seed
            )
        })
        .collect()
}

/// Keeps the experiments named in `names` (all when empty), in source order.
pub fn select(experiments: Vec<Experiment>, names: &[String]) -> Result<Vec<Experiment>, String> {
    if let Some(missing) = names
        .iter()
        .find(|n| !experiments.iter().any(|e| &e.name == *n))
    {
        let known: Vec<&str> = experiments.iter().map(|e| e.name.as_str()).collect();
        return Err(format!(
            "no EXPERIMENT named `{missing}`; the file has: {}",
            if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            }
        ));
    }
    let chosen: Vec<Experiment> = experiments
        .into_iter()
        .filter(|e| names.is_empty() || names.contains(&e.name))
        .collect();
    if chosen.is_empty() {
        return Err("the file has no EXPERIMENT block".to_string());
    }
    Ok(chosen)
}

/// Reads files relative to the directory of the main file.
pub struct FsLoader {
    dir: PathBuf,
}

impl FsLoader {
    /// A loader for files beside `main`.
    pub fn beside(main: &Path) -> Self {
        FsLoader {
            dir: main.parent().map(Path::to_path_buf).unwrap_or_default(),
        }
    }
}

impl SourceLoader for FsLoader {
    fn load(&self, path: &str) -> std::io::Result<String> {
        std::fs::read_to_string(self.dir.join(path))
    }
}

/// Loads `path` with its imports; prints its diagnostics (warnings too) to stderr, and
/// returns `None` if there were errors.
pub fn load(path: &Path, color: Color) -> Option<Program> {
    if let Some(format) = fuzzy_only_format(path) {
        eprintln!(
            "error: {} is a {format} model: it holds one fuzzy system and no EXPERIMENT. \
             Experiments are written in .fcl; to use this system in one, run \
             `fcl convert {} SYSTEM.fcl` and IMPORT \"SYSTEM.fcl\" from the experiment file.",
            path.display(),
            path.display()
        );
        return None;
    }
    let source = match read_text(path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("fcl: {e}");
            return None;
        }
    };
    let name = path.display().to_string();
    match program::load(&name, &source, &FsLoader::beside(path)) {
        Ok(p) => {
            print_diagnostics(path, &p.warnings, color);
            Some(p)
        }
        Err(files) => {
            print_diagnostics(path, &files, color);
            None
        }
    }
}

/// The name of the foreign format of `path` (.fll, .fis), which cannot hold experiments.
fn fuzzy_only_format(path: &Path) -> Option<&'static str> {
    let extension = path.extension()?.to_str()?.to_ascii_lowercase();
    match extension.as_str() {
        "fll" => Some("fuzzylite (.fll)"),
        "fis" => Some("MATLAB (.fis)"),
        _ => None,
    }
}

/// Renders the diagnostics of a file and its imports on stderr, each under its own name.
pub fn print_diagnostics(main: &Path, files: &[FileDiagnostics], color: Color) {
    let dir = main.parent().unwrap_or(Path::new(""));
    for f in files {
        // Imported files are named relative to the main file; show them as found.
        let shown = if f.name == main.display().to_string() {
            main.to_path_buf()
        } else {
            dir.join(&f.name)
        };
        eprint!(
            "{}",
            render_for_stderr(&shown, &f.source, &f.diagnostics, color)
        );
    }
}

/// Runs every cell of `experiments` with a progress bar on stderr.
pub fn run_with_progress(
    experiments: &[Experiment],
    history_decimation: Option<usize>,
) -> Vec<CellResult> {
    let cells: usize = experiments.iter().map(|e| e.cells().len()).sum();
    let bar = ProgressBar::new(100);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {elapsed_precise}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(format!("simulating {cells} runs"));
    let results = run_all(experiments, history_decimation, &|done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    results
}

/// Prints every failed cell to stderr; true if there was one.
pub fn report_failures(results: &[CellResult]) -> bool {
    let mut failed = false;
    for r in results {
        if let Err(e) = &r.outcome {
            failed = true;
            let l = &r.label;
            eprintln!(
                "fcl: {} / {} at {} m/s / {}: {e}",
                l.experiment, l.road, l.speed, l.mode
            );
        }
    }
    failed
}
