//! `fcl analyze`: exact stationary RMS (Lyapunov equation) beside a simulation.

use std::path::PathBuf;
use std::process::ExitCode;

use fcl_experiment::Experiment;
use fcl_experiment::run::CellResult;
use fcl_runtime::analysis::{StationaryRms, stationary_rms};

use crate::common::diagnostics::Color;
use crate::common::experiments::load_selected;
use crate::common::failures::report_failures;
use crate::common::progress::run_with_progress;
use crate::common::run_length::RunLimit;
use crate::common::stderr::Stderr;

/// What `fcl analyze` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("analyze");

/// Arguments of `fcl analyze`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl analyze models/paper2018.fcl --experiment table3_white_noise

For every cell whose controller is linear (passive, PID, skyhook, LQ) on a random road with a
Padé rear model, solves the continuous Lyapunov equation of the closed loop for the exact
stationary RMS and prints it beside the simulated RMS and their difference; other cells
show \"—\" and the reason. The difference is the simulation's statistical error (and the
1 kHz sample-and-hold, well under 1 %).")]
pub struct Args {
    /// The .fcl file holding the EXPERIMENT blocks.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Analyse only this EXPERIMENT (repeat for several); default: all.
    #[arg(long, value_name = "NAME")]
    experiment: Vec<String>,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// The step limit and its flag.
    #[command(flatten)]
    limit: RunLimit,
}

/// Runs `fcl analyze`.
pub fn run(args: Args) -> ExitCode {
    let Some(experiments) =
        load_selected(&args.file, &args.experiment, args.color, args.limit, STDERR)
    else {
        return ExitCode::FAILURE;
    };
    let exact = analyses(&experiments);
    let simulated = run_with_progress(&experiments, None);
    print!("{}", table(&exact, &simulated));
    if report_failures(&simulated, STDERR) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// The exact analysis of every cell, in grid order, or why there is none.
fn analyses(experiments: &[Experiment]) -> Vec<Result<StationaryRms, String>> {
    experiments
        .iter()
        .flat_map(|e| {
            e.cells()
                .into_iter()
                .map(|cell| stationary_rms(&e.scenario(cell)).map_err(|err| err.to_string()))
        })
        .collect()
}

fn table(exact: &[Result<StationaryRms, String>], simulated: &[CellResult]) -> String {
    let mut out = format!(
        "{:<20} {:<12} {:>4} {:<10} | {:^26} | {:^26} | {:^26}\n",
        "experiment", "road", "m/s", "mode", "vertical m/s^2", "pitch rad/s^2", "roll rad/s^2"
    );
    out.push_str(&format!(
        "{:<20} {:<12} {:>4} {:<10} |{}\n",
        "",
        "",
        "",
        "",
        format!(" {:>8} {:>8} {:>7} |", "exact", "sim", "diff").repeat(3)
    ));
    for (a, s) in exact.iter().zip(simulated) {
        let l = &s.label;
        out.push_str(&format!(
            "{:<20} {:<12} {:>4} {:<10} |",
            l.experiment, l.road, l.speed, l.mode
        ));
        let sim = s
            .outcome
            .as_ref()
            .ok()
            .map(|(m, _)| [m.vertical_accel_rms, m.pitch_accel_rms, m.roll_accel_rms]);
        let ex = a
            .as_ref()
            .ok()
            .map(|r| [r.vertical_accel, r.pitch_accel, r.roll_accel]);
        for k in 0..3 {
            let cell = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4}"));
            let diff = match (ex, sim) {
                (Some(e), Some(s)) if e[k] > 0.0 => format!("{:+.1}%", 100.0 * (s[k] / e[k] - 1.0)),
                _ => "—".to_string(),
            };
            out.push_str(&format!(
                " {:>8} {:>8} {:>7} |",
                cell(ex.map(|e| e[k])),
                cell(sim.map(|s| s[k])),
                diff
            ));
        }
        if let Err(why) = a {
            out.push_str(&format!(" {why}"));
        }
        out.push('\n');
    }
    out
}
