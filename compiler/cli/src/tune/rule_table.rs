//! `fcl tune` on a TUNE block that varies rule-table cells: the seeded coordinate descent
//! of [`fcl_tune::ruletable::search`] under a progress bar, then the tuned table written
//! into the model (only the cells' terms change), a plot of the best objective per
//! evaluation and the JSON report.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use serde_json::json;

use super::{ConstraintRow, STDERR, constraint_status};
use crate::common::output::Destination;
use crate::common::plot::{Figure, Series, render_svg};
use crate::common::progress::bar;
use crate::common::stderr::Failure;
use fcl_tune::block::TuneSpec;
use fcl_tune::experiment::ExperimentProblem;
use fcl_tune::ruletable::TableTune;
use fcl_tune::ruletable::edit::tuned_source;
use fcl_tune::ruletable::problem::TableProblem;
use fcl_tune::ruletable::search::{SearchOutcome, SearchSettings, search};

/// Where the search's results go, planned (and checked) before it starts.
pub(super) struct Destinations<'a> {
    /// The tuned model.
    pub(super) model: &'a Destination,
    /// Its path, for messages and for the IMPORTs rewritten to resolve from its folder.
    pub(super) model_path: &'a Path,
    /// The file tuned, whose folder its IMPORTs resolve from.
    pub(super) input: &'a Path,
    /// The plot of the best objective per evaluation.
    pub(super) plot: &'a Destination,
    /// The JSON report, when asked for.
    pub(super) report: Option<&'a Destination>,
}

/// Runs the rule-table search of `spec` (whose table is `table`, search seed `seed`) on
/// `problem`, and writes the results.
pub(super) fn run(
    spec: &TuneSpec,
    table: &TableTune,
    problem: &ExperimentProblem,
    source: &str,
    out: &Destinations<'_>,
) -> Result<ExitCode, Failure> {
    let started = Instant::now();
    STDERR.say(&format!(
        "rule-table search: {} cells of `{}`, at most {} evaluations, search seed {} (SEARCH_SEED or --search-seed)",
        table.edit.cells.len(),
        table.edit.block,
        table.evaluations,
        table.seed
    ));
    let settings = SearchSettings {
        evaluations: table.evaluations,
        seed: table.seed,
        constraint_tolerance: spec.settings.constraint_tolerance,
    };
    let bar = bar(
        table.evaluations as u64,
        "{msg} [{bar:30}] {pos}/{len} evaluations {elapsed_precise}",
    );
    let outcome = search(
        &TableProblem {
            experiment: problem,
            edit: &table.edit,
            at: &[],
        },
        &settings,
        &mut |p| {
            bar.set_position(p.evaluations as u64);
            bar.set_message(format!(
                "sweep {} objective {:.4e} violation {:.2e}",
                p.sweep, p.best.objective, p.best.violation
            ));
        },
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let status = constraint_status(problem, spec, &outcome.evaluation);
    let feasible = outcome.evaluation.max_violation() <= spec.settings.constraint_tolerance;
    print_summary(spec, table, &outcome, &status, elapsed);
    let cells = tuned_source(source, &table.edit.cells, &outcome.best)
        .map_err(|d| format!("the tuned model does not parse: {}", d.message))?;
    // The import spans are found in the edited text, so that the cell edits cannot move them.
    let moved = super::imports::rewrites(&cells, out.input, out.model_path)?;
    let text = fcl_tune::edit::tuned_source(&cells, &[], &[], &moved)
        .map_err(|d| format!("the tuned model does not parse: {}", d.message))?;
    out.model.write(text.as_bytes())?;
    STDERR.say(&format!("wrote {}", out.model_path.display()));
    out.plot.write(plot(spec, &outcome)?.as_bytes())?;
    STDERR.say(&format!("wrote {}", out.plot.path().display()));
    if let Some(report_out) = out.report {
        let report = report(spec, table, &outcome, &status, feasible, elapsed);
        super::write_report(report_out, &report)?;
    }
    if feasible {
        Ok(ExitCode::SUCCESS)
    } else {
        STDERR.say("infeasible: the best table found violates a constraint");
        Ok(ExitCode::from(2))
    }
}

/// The summary on stdout: stop reason, objective, the changed cells, the constraints.
fn print_summary(
    spec: &TuneSpec,
    table: &TableTune,
    outcome: &SearchOutcome,
    status: &[ConstraintRow],
    elapsed: f64,
) {
    println!(
        "TUNE {}: {} after {} evaluations ({} sweeps), {elapsed:.1} s, search seed {}",
        spec.name,
        outcome.stop.describe(),
        outcome.evaluations,
        outcome.sweeps,
        table.seed
    );
    println!(
        "objective {:.6e} -> {:.6e}; largest violation {:.3e} -> {:.3e}",
        outcome.start.objective.value(),
        outcome.evaluation.objective.value(),
        outcome.start.max_violation(),
        outcome.evaluation.max_violation()
    );
    let changed: Vec<_> = changed_cells(table, outcome).collect();
    println!(
        "{} of {} cells changed",
        changed.len(),
        table.edit.cells.len()
    );
    for (path, from, to) in changed {
        println!("  {path:<32} {from:>4} -> {to}");
    }
    super::print_constraints(spec, status);
}

/// The cells whose term changed: path, written term, tuned term.
fn changed_cells<'a>(
    table: &'a TableTune,
    outcome: &'a SearchOutcome,
) -> impl Iterator<Item = (&'a str, &'a str, &'a str)> {
    (table.edit.cells.iter().zip(&outcome.best))
        .filter(|(c, b)| c.start != **b)
        .map(|(c, b)| {
            (
                c.path.as_str(),
                c.choices[c.start].as_str(),
                c.choices[*b].as_str(),
            )
        })
}

/// The best objective after each evaluation, as an SVG line.
fn plot(spec: &TuneSpec, outcome: &SearchOutcome) -> Result<String, String> {
    let mut best = outcome.start.objective.value();
    let mut points = vec![(1.0, best)];
    for step in &outcome.history {
        if step.accepted
            && let Ok(s) = &step.score
        {
            best = s.objective;
        }
        points.push((step.evaluations as f64, best));
    }
    render_svg(
        &Figure {
            title: &format!("fcl tune {}: best table's objective", spec.name),
            x_label: "evaluations",
            y_label: "objective",
            series: vec![Series::line("best objective", &points)],
            difference_from: None,
        },
        800,
        500,
    )
    .map_err(|e| e.to_string())
}

/// The JSON report.
fn report(
    spec: &TuneSpec,
    table: &TableTune,
    outcome: &SearchOutcome,
    status: &[ConstraintRow],
    feasible: bool,
    elapsed: f64,
) -> serde_json::Value {
    json!({
        "tune": spec.name,
        "experiment": spec.experiment.name,
        "controller": spec.experiment.controllers[spec.controller].name,
        "function_block": table.edit.block,
        "seeds": spec.seeds,
        "search_seed": table.seed,
        "feasible": feasible,
        "stop": outcome.stop.describe(),
        "sweeps": outcome.sweeps,
        "evaluations": outcome.evaluations,
        "evaluation_budget": table.evaluations,
        "seconds": elapsed,
        "objective": {
            "start": outcome.start.objective.value(),
            "end": outcome.evaluation.objective.value(),
        },
        "max_violation": {
            "start": outcome.start.max_violation(),
            "end": outcome.evaluation.max_violation(),
        },
        "cells": table.edit.cells.iter().zip(&outcome.best).map(|(c, b)| json!({
            "path": c.path, "start": c.choices[c.start], "end": c.choices[*b],
            "changed": c.start != *b,
        })).collect::<Vec<_>>(),
        "constraints": status.iter().map(|r| r.json(spec)).collect::<Vec<_>>(),
        "history": outcome.history.iter().map(|s| json!({
            "sweep": s.sweep, "cell": table.edit.cells[s.cell].path,
            "term": table.edit.cells[s.cell].choices[s.choice],
            "objective": s.score.as_ref().ok().map(|s| s.objective),
            "violation": s.score.as_ref().ok().map(|s| s.violation),
            "failure": s.score.as_ref().err(),
            "accepted": s.accepted, "evaluations": s.evaluations,
        })).collect::<Vec<_>>(),
    })
}
