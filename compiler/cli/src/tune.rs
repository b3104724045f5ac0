//! `fcl tune`: tune a controller's settings (and its function block's numbers) against the
//! targets and constraints of a TUNE block, and write the tuned model, a JSON report and a
//! plot of the objective.

mod compare;
mod imports;
mod references;
mod rule_table;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::common::plot::{Figure, Series, render_svg};
use fcl_tune::block::{Goal, Method, TuneSpec};
use fcl_tune::edit::{tuned_source, written_values};
use fcl_tune::experiment::ExperimentProblem;
use fcl_tune::problem::{Evaluation, Objective};
use fcl_tune::sqp::{Iteration, Outcome, solve};
use serde_json::json;

use crate::common::diagnostics::{Color, print_diagnostics};
use crate::common::files::read_text;
use crate::common::loader::FsLoader;
use crate::common::output::{Destination, Outputs};
use crate::common::progress::bar;
use crate::common::run_length::RunLimit;
use crate::common::stderr::{Failure, Stderr};

/// What `fcl tune` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("tune");

/// Arguments of `fcl tune`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl tune models/paper2018-tune.fcl -o tuned.fcl --report tune.json
  fcl tune models/paper2018-tune.fcl --tune comfort --seed 7
  fcl tune models/damper-tune.fcl -o damper-tuned.fcl   # membership-function peaks
  fcl tune models/paper2018-compare.fcl -o compared.fcl --report compare.json

Runs the TUNE block's SQP (trust region, clarabel subproblems) on simulations of every
scenario (roads x speeds x seeds, the same seeds at every evaluation). Writes the tuned
model (FILE with only the varied numbers replaced, every comment and space kept; never
FILE itself unless --in-place), the objective per iteration as an SVG plot beside it,
and, with --report, a JSON report. A file with a COMPARE block tunes each of its TUNE
blocks under the same rules (multi-start, nested starts), validates every result on fresh
roads and prints a comparison table (--tune NAME still tunes one block). Exit code 0 when every target and constraint is met, 2 when the best
compromise still misses a target or violates a constraint, 1 on errors.")]
pub struct Args {
    /// The .fcl file holding the TUNE block.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// The TUNE block to run; default: the only one in the file.
    #[arg(long, value_name = "NAME")]
    tune: Option<String>,
    /// Where to write the tuned model; default: FILE with `-tuned` before `.fcl`.
    #[arg(short, long, value_name = "TUNED.fcl")]
    output: Option<PathBuf>,
    /// Write the tuned values into FILE itself.
    #[arg(long, conflicts_with = "output")]
    in_place: bool,
    /// Write a JSON report: start and end values, every iteration, constraint status.
    #[arg(long, value_name = "REPORT.json")]
    report: Option<PathBuf>,
    /// Base seed: replaces the TUNE block's SEEDS by N, N+1, ... (same count).
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// The rule-table search's seed (the order cells are visited in): replaces SEARCH_SEED.
    #[arg(long, value_name = "N")]
    search_seed: Option<u64>,
    /// The COMPARE block to run; default: the only one in the file.
    #[arg(long, value_name = "NAME", conflicts_with = "tune")]
    compare: Option<String>,
    /// Replaces the COMPARE block's START_SEED (the seed of the multi-start's points).
    #[arg(long, value_name = "N")]
    start_seed: Option<u64>,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// The step limit and its flag.
    #[command(flatten)]
    limit: RunLimit,
}

/// `e` with a hint to pass `--in-place` when what it refuses is writing over `file`, the
/// model itself (not one of its imports, and not a folder or permission problem).
fn in_place_hint(e: String, file: &Path) -> String {
    if e.ends_with(&format!("it is the input {}", file.display())) {
        format!("{e} (pass --in-place to rewrite it)")
    } else {
        e
    }
}

/// Runs `fcl tune`.
pub fn run(args: Args) -> ExitCode {
    tune(&args).unwrap_or_else(|failure| STDERR.fail(&failure))
}

fn tune(args: &Args) -> Result<ExitCode, Failure> {
    let source = read_text(&args.file)?;
    let loader = FsLoader::beside(&args.file);
    let loaded = load(args, &source, &loader)?;
    let output = match (&args.output, args.in_place) {
        (_, true) => args.file.clone(),
        (Some(o), false) => o.clone(),
        (None, false) => sibling(&args.file, "-tuned.fcl"),
    };
    if args.tune.is_none() && (args.compare.is_some() || !loaded.comparisons.is_empty()) {
        return run_compare(args, &source, &loader, loaded, output);
    }
    let spec = chosen_tune(args, loaded.tunes)?;
    // Every iteration (every evaluation of a rule-table search) simulates each scenario.
    let rounds = (spec.rule_table.as_ref()).map_or(spec.settings.max_iterations, |t| t.evaluations);
    // The stationary analysis simulates nothing, so the step limits do not apply to it.
    if spec.method == Method::Simulation {
        args.limit
            .check([&spec.experiment], spec.seeds.len() as f64 * rounds as f64)?;
    }
    let files = Planned::of(args, &loader, output)?;
    let moved_imports = imports::rewrites(&source, &args.file, &files.model_path)?;
    references::check(
        &source,
        &moved_imports,
        &loader.paths(),
        &args.file,
        &files.model_path,
    )?;
    STDERR.say(&describe(&spec));
    let started = Instant::now();
    let problem = ExperimentProblem::new(&spec).map_err(|e| e.to_string())?;
    if let Some(table) = &spec.rule_table {
        let out = rule_table::Destinations {
            model: &files.model,
            model_path: &files.model_path,
            input: &args.file,
            plot: &files.plot,
            report: files.report.as_ref(),
        };
        return rule_table::run(&spec, table, &problem, &source, &out);
    }
    let outcome = solve_with_progress(&problem, &spec)?;
    let elapsed = started.elapsed().as_secs_f64();
    let values = written_values(&spec.parameters, &outcome.x);
    let text = tuned_source(&source, &spec.parameters, &values, &moved_imports)
        .map_err(|d| format!("the tuned model does not parse: {}", d.message))?;
    let feasible = outcome.feasible(spec.settings.constraint_tolerance);
    let status = constraint_status(&problem, &spec, &outcome.evaluation);
    print_summary(
        &problem, &spec, &outcome, &values, &status, feasible, elapsed,
    );
    files.model.write(text.as_bytes())?;
    STDERR.say(&format!("wrote {}", files.model_path.display()));
    write_objective_plot(&spec, &outcome, &files.plot)?;
    if let Some(report_out) = &files.report {
        let targets = target_status(&problem, &spec, &outcome);
        let report = report(
            &spec, &outcome, &values, &status, &targets, feasible, elapsed,
        );
        write_report(report_out, &report)?;
    }
    if feasible {
        Ok(ExitCode::SUCCESS)
    } else {
        STDERR.say("infeasible: the best compromise misses a target or violates a constraint");
        Ok(ExitCode::from(2))
    }
}

/// The file with its imports, lowered; its warnings printed, its errors reported.
fn load(args: &Args, source: &str, loader: &FsLoader) -> Result<fcl_tune::Loaded, Failure> {
    let name = args.file.display().to_string();
    match fcl_tune::load_all(&name, source, loader) {
        Ok(loaded) => {
            print_diagnostics(&args.file, &loaded.program.warnings, args.color);
            Ok(loaded)
        }
        Err(files) => {
            print_diagnostics(&args.file, &files, args.color);
            Err(Failure::Reported)
        }
    }
}

/// Runs the chosen COMPARE block: every TUNE block it names under the same rules.
fn run_compare(
    args: &Args,
    source: &str,
    loader: &FsLoader,
    loaded: fcl_tune::Loaded,
    output: PathBuf,
) -> Result<ExitCode, Failure> {
    let chosen = select_compare(loaded.comparisons, args.compare.as_deref())?;
    args.limit.check(
        chosen.tunes.iter().map(|&t| &loaded.tunes[t].experiment),
        (chosen.starts * loaded.tunes[chosen.tunes[0]].settings.max_iterations) as f64,
    )?;
    let request = compare::Request {
        file: &args.file,
        read: loader.paths(),
        source,
        output,
        in_place: args.in_place,
        report: args.report.as_deref(),
        seed: args.seed,
        start_seed: args.start_seed,
    };
    compare::compare(&request, chosen, loaded.tunes)
}

/// The TUNE block to run, with the command line's seeds applied; the flags that apply
/// only to other kinds of run are refused here, before any work.
fn chosen_tune(args: &Args, tunes: Vec<TuneSpec>) -> Result<TuneSpec, Failure> {
    if args.start_seed.is_some() {
        return Err(
            "--start-seed applies to a COMPARE block, and this run tunes one TUNE block"
                .to_string()
                .into(),
        );
    }
    let mut spec = select(tunes, args.tune.as_deref())?;
    if let Some(seed) = args.seed {
        let count = spec.seeds.len() as u64;
        spec.seeds = (0..count).map(|i| seed.wrapping_add(i)).collect();
    }
    match (args.search_seed, spec.rule_table.as_mut()) {
        (Some(seed), Some(table)) => table.seed = seed,
        (Some(_), None) => {
            return Err(String::from(
                "--search-seed applies to a TUNE block that varies rule-table cells",
            )
            .into());
        }
        _ => {}
    }
    Ok(spec)
}

/// The files one TUNE run writes, all checked before the run (none is an input, none is
/// planned twice), so that a refusal costs no simulation.
struct Planned {
    /// The tuned model.
    model: Destination,
    /// Its path as given (or derived from FILE).
    model_path: PathBuf,
    /// The objective-per-iteration plot beside the tuned model.
    plot: Destination,
    /// The JSON report, when asked for.
    report: Option<Destination>,
}

impl Planned {
    fn of(args: &Args, loader: &FsLoader, model_path: PathBuf) -> Result<Planned, String> {
        let mut inputs = vec![args.file.clone()];
        inputs.extend(loader.paths());
        let mut outputs = Outputs::reading(&inputs);
        let model = if args.in_place {
            outputs.plan_in_place(&model_path)
        } else {
            outputs
                .plan(&model_path)
                .map_err(|e| in_place_hint(e, &args.file))
        }?;
        let plot = outputs.plan(&sibling(&model_path, "-objective.svg"))?;
        let report = args.report.as_ref().map(|p| outputs.plan(p)).transpose()?;
        Ok(Planned {
            model,
            model_path,
            plot,
            report,
        })
    }
}

/// The line that says what the run will vary and simulate.
fn describe(spec: &TuneSpec) -> String {
    let (count, what) = match &spec.rule_table {
        Some(table) => (table.edit.cells.len(), "rule-table cells"),
        None => (spec.parameters.len(), "parameters"),
    };
    let roads = spec.experiment.roads.len();
    let speeds = spec.experiment.speeds.len();
    format!(
        "`{}`: {count} {what}, {} scenarios ({roads} roads x {speeds} speeds x seeds {:?}){}",
        spec.name,
        roads * speeds * spec.seeds.len(),
        spec.seeds,
        match spec.method {
            Method::Simulation => "",
            Method::Stationary => ", from the exact stationary analysis (no runs)",
        }
    )
}

/// The SQP run with a progress bar of its iterations.
fn solve_with_progress(problem: &ExperimentProblem, spec: &TuneSpec) -> Result<Outcome, String> {
    let bar = bar(
        spec.settings.max_iterations as u64,
        "{msg} [{bar:30}] {pos}/{len} {elapsed_precise}",
    );
    let outcome = solve(problem, &spec.settings, &mut |it: &Iteration| {
        bar.set_position(it.iteration as u64);
        bar.set_message(format!(
            "iteration {} objective {:.4e} violation {:.2e}",
            it.iteration, it.objective, it.max_violation
        ));
    })
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    Ok(outcome)
}

/// Writes a JSON report (pretty-printed, ending in a newline) and says where: one format
/// for every kind of run (a TUNE block, a rule-table search, a COMPARE block).
fn write_report(out: &Destination, report: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string_pretty(report).map_err(|e| e.to_string())? + "\n";
    out.write(text.as_bytes())?;
    STDERR.say(&format!("wrote {}", out.path().display()));
    Ok(())
}

/// The objective per iteration, as SVG.
fn write_objective_plot(
    spec: &TuneSpec,
    outcome: &Outcome,
    plot: &Destination,
) -> Result<(), String> {
    let points: Vec<(f64, f64)> = outcome
        .history
        .iter()
        .map(|i| (i.iteration as f64, i.objective))
        .collect();
    let svg = render_svg(
        &Figure {
            title: &format!("fcl tune {}: objective per iteration", spec.name),
            x_label: "iteration",
            y_label: "objective",
            series: vec![Series::line("objective", &points)],
            difference_from: None,
        },
        800,
        500,
    )
    .map_err(|e| e.to_string())?;
    plot.write(svg.as_bytes())?;
    STDERR.say(&format!("wrote {}", plot.path().display()));
    Ok(())
}

fn select(tunes: Vec<TuneSpec>, name: Option<&str>) -> Result<TuneSpec, String> {
    let names: Vec<String> = tunes.iter().map(|t| t.name.clone()).collect();
    let mut tunes = tunes;
    match name {
        Some(n) => match tunes.iter().position(|t| t.name == n) {
            Some(i) => Ok(tunes.swap_remove(i)),
            None => Err(format!(
                "no TUNE block named `{n}`; the file has: {}",
                if names.is_empty() {
                    "none".into()
                } else {
                    names.join(", ")
                }
            )),
        },
        None if tunes.len() == 1 => Ok(tunes.remove(0)),
        None if tunes.is_empty() => Err("the file has no TUNE block".into()),
        None => Err(format!(
            "the file has several TUNE blocks ({}): choose one with --tune",
            names.join(", ")
        )),
    }
}

fn select_compare(
    comparisons: Vec<fcl_tune::compare::CompareSpec>,
    name: Option<&str>,
) -> Result<fcl_tune::compare::CompareSpec, String> {
    let names: Vec<String> = comparisons.iter().map(|c| c.name.clone()).collect();
    let mut comparisons = comparisons;
    match name {
        Some(n) => match comparisons.iter().position(|c| c.name == n) {
            Some(i) => Ok(comparisons.swap_remove(i)),
            None => Err(format!(
                "no COMPARE block named `{n}`; the file has: {}",
                if names.is_empty() {
                    "none".into()
                } else {
                    names.join(", ")
                }
            )),
        },
        None if comparisons.len() == 1 => Ok(comparisons.remove(0)),
        None => Err(format!(
            "the file has several COMPARE blocks ({}): choose one with --compare, or a TUNE \
             block with --tune",
            names.join(", ")
        )),
    }
}

/// `dir/stem{suffix}` for `dir/stem.fcl`.
fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(|| "tune".into(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}{suffix}"))
}

/// One row per constraint and scenario: the worst value over corners against its bound.
struct ConstraintRow {
    label: String,
    road: String,
    speed: f64,
    seed: u64,
    ratio: f64,
    binding: bool,
}

impl ConstraintRow {
    /// The row in the JSON report.
    fn json(&self, spec: &TuneSpec) -> serde_json::Value {
        json!({
            "metric": self.label, "road": self.road, "speed": self.speed, "seed": self.seed,
            "value_over_limit": self.ratio, "binding": self.binding,
            "met": self.ratio <= 1.0 + spec.settings.constraint_tolerance,
        })
    }
}

fn constraint_status(
    problem: &ExperimentProblem,
    spec: &TuneSpec,
    evaluation: &Evaluation,
) -> Vec<ConstraintRow> {
    let labels = problem.constraint_labels();
    let mut rows: Vec<ConstraintRow> = Vec::new();
    let tol = spec.settings.constraint_tolerance;
    for ((limit, scenario, _), c) in labels.iter().zip(&evaluation.constraints) {
        let s = &problem.scenarios()[*scenario];
        let label = spec.constraints[*limit].metric.label();
        let ratio = 1.0 + c;
        match rows.iter_mut().find(|r| {
            r.label == label && r.road == s.road && r.speed == s.speed && r.seed == s.seed
        }) {
            Some(r) if ratio > r.ratio => {
                r.ratio = ratio;
                r.binding = *c >= -10.0 * tol;
            }
            Some(_) => {}
            None => rows.push(ConstraintRow {
                label,
                road: s.road.clone(),
                speed: s.speed,
                seed: s.seed,
                ratio,
                binding: *c >= -10.0 * tol,
            }),
        }
    }
    rows
}

fn print_summary(
    problem: &ExperimentProblem,
    spec: &TuneSpec,
    outcome: &Outcome,
    values: &[f64],
    status: &[ConstraintRow],
    feasible: bool,
    elapsed: f64,
) {
    println!(
        "TUNE {}: {} after {} iterations, {} evaluations, {elapsed:.1} s",
        spec.name,
        outcome.stop.describe(),
        outcome.history.len() - 1,
        outcome.evaluations
    );
    println!(
        "objective {:.6e} -> {:.6e}",
        outcome.start.objective.value(),
        outcome.objective
    );
    println!(
        "{:<28} {:>14} {:>14}   bounds",
        "parameter", "start", "tuned"
    );
    for (p, v) in spec.parameters.iter().zip(values) {
        println!(
            "{:<28} {:>14.6} {:>14.6}   [{}, {}]",
            p.path, p.start, v, p.lower, p.upper
        );
    }
    print_constraints(spec, status);
    let targets = target_status(problem, spec, outcome);
    if !targets.is_empty() {
        println!(
            "{:<22} {:<14} {:>8} {:>6} {:>10}",
            "target", "road", "speed", "seed", "value/bound"
        );
        for t in &targets {
            println!(
                "{:<22} {:<14} {:>8} {:>6} {:>10.4}{}",
                t.label,
                t.road,
                t.speed,
                t.seed,
                t.ratio,
                if t.met { "" } else { "  MISSED" }
            );
        }
    }
    if let (Goal::Targets(_), false) = (&spec.goal, feasible) {
        println!("targets not all met: this is the best compromise found");
    }
}

/// The constraint rows, with VIOLATED and binding marks.
fn print_constraints(spec: &TuneSpec, status: &[ConstraintRow]) {
    if !status.is_empty() {
        println!(
            "{:<22} {:<14} {:>8} {:>6} {:>10}",
            "constraint", "road", "speed", "seed", "value/limit"
        );
        for r in status {
            println!(
                "{:<22} {:<14} {:>8} {:>6} {:>10.4}{}",
                r.label,
                r.road,
                r.speed,
                r.seed,
                r.ratio,
                if r.ratio > 1.0 + spec.settings.constraint_tolerance {
                    "  VIOLATED"
                } else if r.binding {
                    "  binding"
                } else {
                    ""
                }
            );
        }
    }
}

/// One row per target and scenario: the metric over its bound at the end.
struct TargetRow {
    label: String,
    road: String,
    speed: f64,
    seed: u64,
    ratio: f64,
    met: bool,
}

/// Target rows from the final residuals `r = √w (m/b − 1)`, in the order the problem
/// builds them (targets outer, scenarios inner).
fn target_status(
    problem: &ExperimentProblem,
    spec: &TuneSpec,
    outcome: &Outcome,
) -> Vec<TargetRow> {
    let (Goal::Targets(targets), Objective::LeastSquares(residuals)) =
        (&spec.goal, &outcome.evaluation.objective)
    else {
        return Vec::new();
    };
    let scenarios = problem.scenarios();
    let tol = spec.settings.constraint_tolerance;
    residuals
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let t = &targets[i / scenarios.len()];
            let s = &scenarios[i % scenarios.len()];
            let ratio = 1.0 + r.value / t.weight.sqrt();
            TargetRow {
                label: format!(
                    "{} {}",
                    t.metric.label(),
                    if t.two_sided { "==" } else { "<=" }
                ),
                road: s.road.clone(),
                speed: s.speed,
                seed: s.seed,
                ratio,
                met: if t.two_sided {
                    (ratio - 1.0).abs() <= tol
                } else {
                    ratio <= 1.0 + tol
                },
            }
        })
        .collect()
}

fn report(
    spec: &TuneSpec,
    outcome: &Outcome,
    values: &[f64],
    status: &[ConstraintRow],
    targets: &[TargetRow],
    feasible: bool,
    elapsed: f64,
) -> serde_json::Value {
    let finite = |x: f64| if x.is_finite() { json!(x) } else { json!(null) };
    json!({
        "tune": spec.name,
        "experiment": spec.experiment.name,
        "controller": spec.experiment.controllers[spec.controller].name,
        "seeds": spec.seeds,
        "method": method_name(spec.method),
        "feasible": feasible,
        "stop": outcome.stop.describe(),
        "iterations": outcome.history.len() - 1,
        "evaluations": outcome.evaluations,
        "seconds": elapsed,
        "objective": { "start": outcome.start.objective.value(), "end": outcome.objective },
        "max_violation": { "start": outcome.start.max_violation(), "end": outcome.evaluation.max_violation() },
        "parameters": spec.parameters.iter().zip(values).map(|(p, v)| json!({
            "path": p.path, "start": p.start, "end": v, "lower": p.lower, "upper": p.upper,
        })).collect::<Vec<_>>(),
        "targets": targets.iter().map(|t| json!({
            "target": t.label, "road": t.road, "speed": t.speed, "seed": t.seed,
            "value_over_bound": t.ratio, "met": t.met,
        })).collect::<Vec<_>>(),
        "constraints": status.iter().map(|r| r.json(spec)).collect::<Vec<_>>(),
        "history": outcome.history.iter().map(|i| json!({
            "iteration": i.iteration, "x": i.x, "objective": i.objective,
            "max_violation": i.max_violation, "radius": i.radius, "step": i.step,
            "ratio": finite(i.ratio), "accepted": i.accepted, "kkt": finite(i.kkt),
            "evaluations": i.evaluations, "failure": i.failure,
        })).collect::<Vec<_>>(),
    })
}

/// The method as written in a TUNE block, for reports.
pub(crate) fn method_name(method: Method) -> &'static str {
    match method {
        Method::Simulation => "SIMULATION",
        Method::Stationary => "STATIONARY",
    }
}
