//! `fcl reproduce`: the paper's Table 3, ours beside theirs, with results.csv and plots.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::common::plot::{Figure, Series, render_svg};
use fcl_experiment::run::{CellResult, Recording};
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
  fcl reproduce                         # models/paper2018.fcl (from any folder), results in results/
  fcl reproduce my-variant.fcl --out variant-results

Runs every EXPERIMENT of FILE (in parallel), prints each RMS and its reduction against the
`passive` controller of the same road and speed beside Chen & Zhou's Table 3 (\"—\" where
the paper has no value), and writes results.csv and SVG time histories into --out.
White-noise rows also show the statistical error of the RMS (batch means). The seed of the
random roads is printed first; set it with SEED in the SIMULATION block.")]
pub struct Args {
    /// The experiment file [default: models/paper2018.fcl in the current folder, else the
    /// one of the workspace fcl was built from].
    #[arg(value_name = "FILE")]
    file: Option<PathBuf>,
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
    let file = match args.file {
        Some(file) => file,
        None => match default_model(Path::new(".")) {
            Ok(file) => file,
            Err(message) => {
                STDERR.say(&message);
                return ExitCode::FAILURE;
            }
        },
    };
    let Some((program, inputs)) = load(&file, args.color, STDERR) else {
        return ExitCode::FAILURE;
    };
    if program.experiments.is_empty() {
        STDERR.say(&format!("{} has no EXPERIMENT block", file.display()));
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
        let results = run_with_progress(
            &program.experiments,
            Some(Recording {
                every: HISTORY_DECIMATION,
                window: PLOT_WINDOW,
                batches: BATCHES,
            }),
        );
        let lq_limit = lq.join().unwrap_or_else(|_| {
            "LQ limit: the solver thread panicked; run `fcl frontier` for the error\n".to_string()
        });
        (results, lq_limit)
    });
    let elapsed = started.elapsed().as_secs_f64();
    let failed = report_failures(&results, STDERR);
    print!("{}", table(&results));
    print!("{TABLE_NOTE}");
    if !lq_limit.is_empty() {
        print!("{lq_limit}{LQ_NOTE}");
    }
    println!(
        "{} runs and the LQ limits in {elapsed:.2} s wall on {} threads.",
        results.len(),
        rayon::current_num_threads()
    );
    match write_outputs(&args.out, &inputs, &program.experiments, &results) {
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

/// The paper's model, relative to a workspace root.
const DEFAULT_MODEL: &str = "models/paper2018.fcl";

/// The model `fcl reproduce` runs without a FILE: `models/paper2018.fcl` under `cwd`,
/// else the one in the workspace this binary was built from (found at build time), else
/// an error naming both places and how to pass a file.
fn default_model(cwd: &Path) -> Result<PathBuf, String> {
    // compiler/cli is two folders below the workspace root.
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .unwrap_or(Path::new("."));
    let candidates = [cwd.join(DEFAULT_MODEL), workspace.join(DEFAULT_MODEL)];
    candidates
        .iter()
        .find(|p| p.is_file())
        .map(|p| p.components().collect::<PathBuf>())
        .ok_or_else(|| {
            format!(
                "no FILE given, and the default model is in neither {} nor {}; \
                 pass one: fcl reproduce path/to/paper2018.fcl",
                candidates[0].display(),
                candidates[1].display()
            )
        })
}

/// Why the table's absolute values are not the paper's, printed under it.
const TABLE_NOTE: &str = "\
Absolute values differ from the paper's: it leaves the road's noise convention and several
car and controller settings open, and no single road roughness matches all three of its
columns; compare the changes against passive. Why, cell by cell: docs/paper2018.md.
";

/// Why the passive value of the LQ lines is not the table's passive row.
const LQ_NOTE: &str = "\
The passive value above is exact and stationary (Lyapunov equation); the table's passive
row is simulated over a finite road, so it differs by about its statistical error (stat.
err column).
";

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
fn table(results: &[CellResult]) -> String {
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
        let err = statistical_error(r);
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
fn statistical_error(r: &CellResult) -> Option<f64> {
    if r.label.input != RoadKind::WhiteNoise {
        return None;
    }
    let (_, Some(h)) = r.outcome.as_ref().ok()? else {
        return None;
    };
    (0..3)
        .map(|k| {
            let means: Vec<f64> = h.batch_mean_squares.iter().map(|m| m[k]).collect();
            stats::rms_relative_error_of_batches(&means)
        })
        .try_fold(0.0f64, |acc, e| e.map(|e| acc.max(e)))
}

/// Writes results.csv and one SVG per (experiment, road, speed, quantity) into `dir`;
/// returns the number of plots.
fn write_outputs(
    dir: &Path,
    inputs: &[PathBuf],
    experiments: &[Experiment],
    results: &[CellResult],
) -> Result<usize, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut outputs = Outputs::reading(inputs);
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
                    let title = format!(
                        "{}: {quantity}, {} at {speed} m/s, same road for every controller",
                        e.name, road.name
                    );
                    // The active controllers overlap: a lower panel shows the others
                    // minus the first of them.
                    let first_active = lines.iter().position(|(mode, _)| *mode != "passive");
                    let figure = Figure {
                        title: &title,
                        x_label: "time (s)",
                        y_label: unit,
                        series: lines
                            .iter()
                            .map(|(label, points)| Series::line(label, points))
                            .collect(),
                        difference_from: first_active,
                    };
                    let svg = render_svg(&figure, 900, 560).map_err(|e| e.to_string())?;
                    write(&format!("{stem}_{quantity}.svg"), &svg)?;
                    plots += 1;
                }
            }
        }
    }
    Ok(plots)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_model_is_found_from_any_folder() {
        let elsewhere = tempfile::tempdir().unwrap();
        let found = default_model(elsewhere.path()).unwrap();
        assert!(found.ends_with(DEFAULT_MODEL), "{}", found.display());
        assert!(found.is_file(), "{}", found.display());
        let here = tempfile::tempdir().unwrap();
        std::fs::create_dir(here.path().join("models")).unwrap();
        std::fs::write(here.path().join(DEFAULT_MODEL), "").unwrap();
        assert_eq!(
            default_model(here.path()).unwrap(),
            here.path().join(DEFAULT_MODEL),
            "the current folder's model comes first"
        );
    }
}
