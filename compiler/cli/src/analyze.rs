//! `fcl analyze`: exact stationary RMS (Lyapunov equation) beside a simulation.

use std::path::PathBuf;
use std::process::ExitCode;

use fcl_experiment::Experiment;
use fcl_experiment::run::CellResult;
use fcl_runtime::analysis::{StationaryRms, stationary_rms};
use fcl_runtime::metrics::Metrics;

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
stationary RMS of the body accelerations, the suspension deflection, the dynamic tyre load
and the actuator force, and prints each beside the simulated RMS and their difference
(deflection, tyre load and force: the largest of the four corners); other cells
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
    let Some((experiments, _)) =
        load_selected(&args.file, &args.experiment, args.color, args.limit, STDERR)
    else {
        return ExitCode::FAILURE;
    };
    let exact = analyses(&experiments);
    let simulated = run_with_progress(&experiments, None);
    print!("{}", tables(&exact, &simulated));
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

/// One quantity of the analysis tables: its header and how to read it from the exact
/// solution and from the simulation's metrics.
struct Quantity {
    /// Column header with the unit.
    header: &'static str,
    /// From the Lyapunov solution.
    exact: fn(&StationaryRms) -> f64,
    /// From the simulated run.
    simulated: fn(&Metrics) -> f64,
}

/// The body accelerations, the paper's comfort measures.
const ACCELERATIONS: [Quantity; 3] = [
    Quantity {
        header: "vertical m/s^2",
        exact: |r| r.vertical_accel,
        simulated: |m| m.vertical_accel_rms,
    },
    Quantity {
        header: "pitch rad/s^2",
        exact: |r| r.pitch_accel,
        simulated: |m| m.pitch_accel_rms,
    },
    Quantity {
        header: "roll rad/s^2",
        exact: |r| r.roll_accel,
        simulated: |m| m.roll_accel_rms,
    },
];

/// The suspension's constraints: travel, road holding, actuator effort (each the largest
/// of the four corners).
const SUSPENSION: [Quantity; 3] = [
    Quantity {
        header: "deflection mm",
        exact: |r| 1e3 * largest(r.deflection),
        simulated: |m| 1e3 * largest(m.corners.map(|c| c.deflection_rms)),
    },
    Quantity {
        header: "tyre load N",
        exact: |r| largest(r.tyre_load),
        simulated: |m| largest(m.corners.map(|c| c.tyre_load_rms)),
    },
    Quantity {
        header: "force N",
        exact: |r| largest(r.force),
        simulated: |m| largest(m.corners.map(|c| c.force_rms)),
    },
];

/// The largest of the four corners' values.
fn largest(corners: [f64; 4]) -> f64 {
    corners.into_iter().fold(0.0, f64::max)
}

/// Both tables: the accelerations, then deflection, tyre load and force.
fn tables(exact: &[Result<StationaryRms, String>], simulated: &[CellResult]) -> String {
    let mut out = String::from("RMS body accelerations, exact (Lyapunov) and simulated:\n");
    out.push_str(&table(exact, simulated, &ACCELERATIONS));
    out.push_str(
        "\nRMS suspension deflection, dynamic tyre load and actuator force, each the largest of\n\
         the four corners, exact and simulated:\n",
    );
    out.push_str(&table(exact, simulated, &SUSPENSION));
    out
}

/// One table of `quantities`: per cell, exact, simulated and their difference.
fn table(
    exact: &[Result<StationaryRms, String>],
    simulated: &[CellResult],
    quantities: &[Quantity],
) -> String {
    let mut out = format!(
        "{:<20} {:<12} {:>4} {:<10} |",
        "experiment", "road", "m/s", "mode"
    );
    for q in quantities {
        out.push_str(&format!(" {:^26} |", q.header));
    }
    out.push_str(&format!(
        "\n{:<20} {:<12} {:>4} {:<10} |{}\n",
        "",
        "",
        "",
        "",
        format!(" {:>8} {:>8} {:>7} |", "exact", "sim", "diff").repeat(quantities.len())
    ));
    for (a, s) in exact.iter().zip(simulated) {
        let l = &s.label;
        out.push_str(&format!(
            "{:<20} {:<12} {:>4} {:<10} |",
            l.experiment, l.road, l.speed, l.mode
        ));
        let sim = s.outcome.as_ref().ok().map(|(m, _)| m);
        let ex = a.as_ref().ok();
        for q in quantities {
            let e = ex.map(q.exact);
            let s = sim.map(q.simulated);
            let cell = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4}"));
            let diff = match (e, s) {
                (Some(e), Some(s)) if e > 0.0 => format!("{:+.1}%", 100.0 * (s / e - 1.0)),
                _ => "—".to_string(),
            };
            out.push_str(&format!(" {:>8} {:>8} {:>7} |", cell(e), cell(s), diff));
        }
        if let Err(why) = a {
            out.push_str(&format!(" {why}"));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_experiment::RoadKind;
    use fcl_experiment::run::CellLabel;
    use fcl_runtime::metrics::CornerMetrics;

    #[test]
    fn the_suspension_table_reads_deflection_tyre_load_and_force() {
        let corner = |k: f64| CornerMetrics {
            deflection_rms: 0.01 * k,
            tyre_load_rms: 100.0 * k,
            force_rms: 10.0 * k,
            ..CornerMetrics::default()
        };
        let metrics = Metrics {
            corners: [corner(1.0), corner(2.0), corner(1.0), corner(1.0)],
            ..Metrics::default()
        };
        let simulated = [CellResult {
            label: CellLabel {
                experiment: "e".into(),
                input: RoadKind::WhiteNoise,
                road: "r".into(),
                speed: 20.0,
                mode: "passive".into(),
            },
            outcome: Ok((metrics, None)),
        }];
        let exact = [Ok(StationaryRms {
            vertical_accel: 1.0,
            pitch_accel: 1.0,
            roll_accel: 1.0,
            weighted_vertical_accel: 1.0,
            deflection: [0.02, 0.01, 0.01, 0.01],
            tyre_load: [100.0, 100.0, 250.0, 100.0],
            force: [10.0, 10.0, 10.0, 25.0],
        })];
        let text = tables(&exact, &simulated);
        let row = text
            .lines()
            .filter(|l| l.starts_with("e "))
            .nth(1)
            .expect("a row in the second table");
        let (_, cells) = row.split_once('|').expect("the row has cells");
        let numbers: Vec<&str> = cells.split_whitespace().filter(|w| *w != "|").collect();
        assert_eq!(
            numbers,
            [
                "20.0000", "20.0000", "+0.0%", "250.0000", "200.0000", "-20.0%", "25.0000",
                "20.0000", "-20.0%"
            ],
            "{text}"
        );
        assert!(
            text.contains("deflection mm") && text.contains("tyre load N"),
            "{text}"
        );
    }
}
