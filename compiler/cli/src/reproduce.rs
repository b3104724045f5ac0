//! `fcl reproduce`: the paper's Table 3, ours beside theirs, with results.csv and plots.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::plot::{Figure, Series, render_svg};
use fcl_experiment::run::CellResult;
use fcl_experiment::{Experiment, RoadKind, paper, report, stats};
use fcl_runtime::sim::History;

use crate::common::diagnostics::Color;
use crate::common::experiments::{load, seed_notice};
use crate::common::failures::report_failures;
use crate::common::lq_limit::{lq_cells, lq_limit_summary};
use crate::common::output::Outputs;
use crate::common::progress::run_with_progress;
use crate::common::run_length::RunLimit;
use crate::common::stderr::Stderr;

/// What `fcl reproduce` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("reproduce");

/// Arguments of `fcl reproduce`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl reproduce                         # models/paper2018.fcl, results in results/
  fcl reproduce my-variant.fcl --out variant-results

Runs every EXPERIMENT of FILE (in parallel), prints each RMS and its reduction against the
`passive` controller of the same road and speed beside Chen & Zhou's Table 3 (\"—\" where
the paper has no value), and writes results.csv and SVG time histories into --out.
White-noise rows also show the statistical error of the RMS (batch means). The seed of the
random roads is printed first; set it with SEED in the SIMULATION block.")]
pub struct Args {
    /// The experiment file.
    #[arg(value_name = "FILE", default_value = "models/paper2018.fcl")]
    file: PathBuf,
    /// Folder for results.csv and the plots (created if missing).
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// The step limit and its flag.
    #[command(flatten)]
    limit: RunLimit,
}

/// History sample spacing, in plant steps: 5 ms at the default 0.5 ms step, fine enough
/// for plots up to 100 Hz and for batch means.
const HISTORY_DECIMATION: usize = 10;

/// Length of the plotted window after the discarded transient (s).
const PLOT_WINDOW: f64 = 10.0;

/// Batches for the batch-means error estimate.
const BATCHES: usize = 20;

/// Runs `fcl reproduce`.
pub fn run(args: Args) -> ExitCode {
    let Some(program) = load(&args.file, args.color, STDERR) else {
        return ExitCode::FAILURE;
    };
    if program.experiments.is_empty() {
        STDERR.say(&format!("{} has no EXPERIMENT block", args.file.display()));
        return ExitCode::FAILURE;
    }
    if let Err(message) = args.limit.check(&program.experiments, 1.0) {
        STDERR.say(&message);
        return ExitCode::FAILURE;
    }
    print!("{}", seed_notice(&program.experiments));
    let started = Instant::now();
    // The LQ limits need no simulation: they are solved on a thread of their own while
    // the runs go on.
    let cells = lq_cells(&program.experiments);
    let (results, lq_limit) = std::thread::scope(|scope| {
        let lq = scope.spawn(|| lq_limit_summary(&cells, 2000.0));
        let results = run_with_progress(&program.experiments, Some(HISTORY_DECIMATION));
        let lq_limit = lq.join().unwrap_or_else(|_| {
            "LQ limit: the solver thread panicked; run `fcl frontier` for the error\n".to_string()
        });
        (results, lq_limit)
    });
    let elapsed = started.elapsed().as_secs_f64();
    let failed = report_failures(&results, STDERR);
    print!("{}", table(&program.experiments, &results));
    print!("{lq_limit}");
    println!(
        "{} runs and the LQ limits in {elapsed:.2} s wall on {} threads.",
        results.len(),
        rayon::current_num_threads()
    );
    match write_outputs(&args.out, &args.file, &program.experiments, &results) {
        Ok(n) => println!("wrote results.csv and {n} plots to {}", args.out.display()),
        Err(e) => {
            STDERR.say(&e);
            return ExitCode::FAILURE;
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// The passive cell of the same experiment, road and speed as `r`, if it ran.
fn passive_of<'a>(results: &'a [CellResult], r: &CellResult) -> Option<&'a CellResult> {
    results.iter().find(|p| {
        p.label.experiment == r.label.experiment
            && p.label.road == r.label.road
            && p.label.speed == r.label.speed
            && p.label.mode == "passive"
    })
}

fn rms3(r: &CellResult) -> Option<[f64; 3]> {
    r.outcome
        .as_ref()
        .ok()
        .map(|(m, _)| [m.vertical_accel_rms, m.pitch_accel_rms, m.roll_accel_rms])
}

/// The comparison table: ours and the paper's, each with its reduction against passive.
fn table(experiments: &[Experiment], results: &[CellResult]) -> String {
    let mut out = String::new();
    out.push_str(
        "Table 3: RMS body accelerations (vertical m/s^2, pitch and roll rad/s^2) and the change\n\
         against passive; ours beside Chen & Zhou (2018). \"—\": not in the paper.\n\n",
    );
    out.push_str(&format!(
        "{:<12} {:>4} {:<10} | {:^33} | {:^33} | {:^33} | {:>7}\n",
        "input", "m/s", "mode", "vertical", "pitch", "roll", "stat."
    ));
    out.push_str(&format!(
        "{:<12} {:>4} {:<10} | {:>7} {:>7}  {:>7} {:>7}  | {:>7} {:>7}  {:>7} {:>7}  | {:>7} {:>7}  {:>7} {:>7}  | {:>7}\n",
        "", "", "", "ours", "Δ", "paper", "Δ", "ours", "Δ", "paper", "Δ", "ours", "Δ", "paper",
        "Δ", "err"
    ));
    for r in results {
        let l = &r.label;
        let Some(ours) = rms3(r) else {
            out.push_str(&format!(
                "{:<12} {:>4} {:<10} | failed\n",
                l.input.name(),
                l.speed,
                l.mode
            ));
            continue;
        };
        let base = passive_of(results, r).and_then(rms3);
        let theirs = paper::table3(l.input.name(), l.speed, &l.mode);
        let theirs_base = paper::table3(l.input.name(), l.speed, "passive");
        out.push_str(&format!(
            "{:<12} {:>4} {:<10} |",
            l.input.name(),
            l.speed,
            l.mode
        ));
        for k in 0..3 {
            out.push_str(&format!(
                " {:>7.4} {:>7}  {:>7} {:>7}  |",
                ours[k],
                change(Some(ours[k]), base.map(|b| b[k]), &l.mode),
                theirs.map_or("—".to_string(), |t| format!("{:.4}", t[k])),
                change(theirs.map(|t| t[k]), theirs_base.map(|b| b[k]), &l.mode),
            ));
        }
        let err = statistical_error(experiments, r);
        out.push_str(&format!(
            " {:>7}\n",
            err.map_or("—".to_string(), |e| format!("±{:.1}%", 100.0 * e))
        ));
    }
    out
}

/// `-37.5%`, or "—" when either value is missing (or for passive itself).
fn change(value: Option<f64>, base: Option<f64>, mode: &str) -> String {
    match (value, base) {
        (Some(v), Some(b)) if mode != "passive" && b > 0.0 => {
            format!("{:+.1}%", 100.0 * (v / b - 1.0))
        }
        _ => "—".to_string(),
    }
}

/// The largest relative standard error of the three RMS values of a random-road cell,
/// from batch means over its history after the transient; `None` for deterministic roads.
fn statistical_error(experiments: &[Experiment], r: &CellResult) -> Option<f64> {
    if r.label.input != RoadKind::WhiteNoise {
        return None;
    }
    let e = experiments.iter().find(|e| e.name == r.label.experiment)?;
    let (_, Some(h)) = r.outcome.as_ref().ok()? else {
        return None;
    };
    let first = h.time.iter().position(|t| *t >= e.settings.discard)?;
    (0..3)
        .map(|k| {
            let x: Vec<f64> = h.body_accel[first..].iter().map(|a| a[k]).collect();
            stats::rms_relative_error(&x, BATCHES)
        })
        .try_fold(0.0f64, |acc, e| e.map(|e| acc.max(e)))
}

/// Writes results.csv and one SVG per (experiment, road, speed, quantity) into `dir`;
/// returns the number of plots.
fn write_outputs(
    dir: &Path,
    input: &Path,
    experiments: &[Experiment],
    results: &[CellResult],
) -> Result<usize, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut outputs = Outputs::reading(&[input]);
    let mut write = |name: &str, text: &str| outputs.plan(&dir.join(name))?.write(text.as_bytes());
    write("results.csv", &report::csv(results))?;
    let mut plots = 0;
    let mut used: Vec<String> = Vec::new();
    for e in experiments {
        for road in &e.roads {
            for &speed in &e.speeds {
                let cells: Vec<(&str, &History)> = results
                    .iter()
                    .filter(|r| {
                        r.label.experiment == e.name
                            && r.label.road == road.name
                            && r.label.speed == speed
                    })
                    .filter_map(|r| match &r.outcome {
                        Ok((_, Some(h))) => Some((r.label.mode.as_str(), h)),
                        _ => None,
                    })
                    .collect();
                if cells.is_empty() {
                    continue;
                }
                let mut stem = format!("{}_{speed}ms", road.name);
                if used.contains(&stem) {
                    stem = format!("{}_{stem}", e.name);
                }
                used.push(stem.clone());
                let (t0, t1) = (e.settings.discard, e.settings.discard + PLOT_WINDOW);
                for (k, (quantity, unit)) in [
                    ("vertical", "body vertical acceleration (m/s^2)"),
                    ("pitch", "pitch angular acceleration (rad/s^2)"),
                    ("roll", "roll angular acceleration (rad/s^2)"),
                ]
                .iter()
                .enumerate()
                {
                    let lines: Vec<(&str, Vec<(f64, f64)>)> = cells
                        .iter()
                        .map(|(mode, h)| {
                            let points = h
                                .time
                                .iter()
                                .zip(&h.body_accel)
                                .filter(|(t, _)| **t >= t0 && **t <= t1)
                                .map(|(t, a)| (*t, a[k]))
                                .collect();
                            (*mode, points)
                        })
                        .collect();
                    let title = format!("{}: {quantity}, {} at {speed} m/s", e.name, road.name);
                    let figure = Figure {
                        title: &title,
                        x_label: "time (s)",
                        y_label: unit,
                        series: lines
                            .iter()
                            .map(|(label, points)| Series { label, points })
                            .collect(),
                    };
                    let svg = render_svg(&figure, 900, 420).map_err(|e| e.to_string())?;
                    write(&format!("{stem}_{quantity}.svg"), &svg)?;
                    plots += 1;
                }
            }
        }
    }
    Ok(plots)
}
