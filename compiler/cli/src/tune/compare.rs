//! `fcl tune FILE` on a file with a COMPARE block: every listed TUNE block tuned under the
//! same rules (one progress bar per controller), validated on fresh roads, a comparison
//! table on stdout, one tuned file with every controller's values, and a JSON report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use fcl_lang::ast::Span;
use fcl_runtime::control::ControllerSpec;
use fcl_tune::block::TuneSpec;
use fcl_tune::block::TunedParameter;
use fcl_tune::compare::CompareSpec;
use fcl_tune::compare::run::{Progress, Search, Tuned, run};
use fcl_tune::compare::validation::{Estimate, estimate};
use fcl_tune::edit::{tuned_source_with_terms, written_values};
use indicatif::{MultiProgress, ProgressBar};
use serde_json::json;

use super::{STDERR, imports};
use crate::common::output::Outputs;
use crate::common::progress::bar;
use crate::common::stderr::Failure;

/// What the comparison needs from the command line.
pub struct Request<'a> {
    /// The file holding the COMPARE block.
    pub file: &'a Path,
    /// Every file the model read (its IMPORTs and data files), which no output may be.
    pub read: Vec<PathBuf>,
    /// Its text.
    pub source: &'a str,
    /// The tuned model's path.
    pub output: PathBuf,
    /// Write into FILE itself.
    pub in_place: bool,
    /// The JSON report's path.
    pub report: Option<&'a Path>,
    /// Replaces every TUNE block's SEEDS by `N, N+1, ...`.
    pub seed: Option<u64>,
    /// Replaces the COMPARE block's START_SEED.
    pub start_seed: Option<u64>,
}

/// Runs the comparison `compare` of the file's lowered `tunes`.
pub fn compare(
    request: &Request<'_>,
    mut compare: CompareSpec,
    mut tunes: Vec<TuneSpec>,
) -> Result<ExitCode, Failure> {
    if let Some(seed) = request.seed {
        for t in &mut tunes {
            t.seeds = (0..t.seeds.len() as u64)
                .map(|i| seed.wrapping_add(i))
                .collect();
        }
        let tuning = &tunes[compare.tunes[0]].seeds;
        if let Some(s) = compare.validation_seeds.iter().find(|s| tuning.contains(s)) {
            return Err(format!(
                "--seed {seed} makes validation seed {s} a tuning seed; choose another"
            )
            .into());
        }
    }
    if let Some(s) = request.start_seed {
        compare.start_seed = s;
    }
    let mut inputs = vec![request.file.to_path_buf()];
    inputs.extend(request.read.iter().cloned());
    let mut outputs = Outputs::reading(&inputs);
    let model_out = if request.in_place {
        outputs.plan_in_place(&request.output)
    } else {
        outputs
            .plan(&request.output)
            .map_err(|e| super::in_place_hint(e, request.file))
    }?;
    let report_out = request.report.map(|p| outputs.plan(p)).transpose()?;
    let moved_imports = imports::rewrites(request.source, request.file, &request.output)?;
    super::references::check(
        request.source,
        &moved_imports,
        &request.read,
        request.file,
        &request.output,
    )?;
    let first = &tunes[compare.tunes[0]];
    STDERR.say(&format!(
        "COMPARE `{}`: {} controllers, {} starts each (START_SEED {}), {} scenarios (seeds {:?}); \
         validation on seeds {:?}, {} s runs",
        compare.name,
        compare.tunes.len(),
        compare.starts,
        compare.start_seed,
        first.experiment.roads.len() * first.experiment.speeds.len() * first.seeds.len(),
        first.seeds,
        compare.validation_seeds,
        compare.validation_duration
    ));
    let started = Instant::now();
    let tuned = with_bars(&compare, &tunes)?;
    let elapsed = started.elapsed().as_secs_f64();
    let written: Vec<Written<'_>> = tuned.iter().map(|t| Written::of(t, &tunes)).collect();
    let params: Vec<TunedParameter> = written
        .iter()
        .flat_map(|w| w.params.iter().cloned())
        .collect();
    let values: Vec<f64> = written
        .iter()
        .flat_map(|w| w.values.iter().copied())
        .collect();
    let terms: Vec<(Span, String)> = written
        .iter()
        .flat_map(|w| w.cells.iter().filter(|c| c.changed()))
        .map(|c| (c.span, c.end.clone()))
        .collect();
    let text = tuned_source_with_terms(request.source, &params, &values, &moved_imports, &terms)
        .map_err(|d| format!("the tuned model does not parse: {}", d.message))?;
    print_table(&compare, &tunes, &tuned, elapsed);
    model_out.write(text.as_bytes())?;
    STDERR.say(&format!("wrote {}", request.output.display()));
    if let Some(out) = &report_out {
        let report = report(&compare, &tunes, &tuned, &written, elapsed);
        super::write_report(out, &report)?;
    }
    let feasible = tuned
        .iter()
        .all(|t| t.feasible(tunes[t.tune].settings.constraint_tolerance));
    if feasible {
        Ok(ExitCode::SUCCESS)
    } else {
        STDERR.say("infeasible: a controller's best compromise violates a constraint");
        Ok(ExitCode::from(2))
    }
}

/// What a compared controller writes into the tuned file.
struct Written<'a> {
    /// Its TUNE block.
    spec: &'a TuneSpec,
    /// The CONTROLLER settings written (a table's: the gains it ran at).
    params: Vec<TunedParameter>,
    /// Their values, as written.
    values: Vec<f64>,
    /// A rule-table search's cells (none for a block over numbers).
    cells: Vec<Cell>,
}

/// One rule-table cell of a search's result.
struct Cell {
    /// `gains.dKp.CELL(NB, PS)`.
    path: String,
    /// The written term's span.
    span: Span,
    /// The term written in the file.
    start: String,
    /// The term found.
    end: String,
}

impl Cell {
    /// Whether the search changed it.
    fn changed(&self) -> bool {
        self.start != self.end
    }
}

impl<'a> Written<'a> {
    /// What `t` (one of the comparison's results; `tunes` the file's TUNE blocks) writes.
    fn of(t: &Tuned, tunes: &'a [TuneSpec]) -> Self {
        let spec = &tunes[t.tune];
        match (&t.search, &spec.rule_table) {
            (Search::Table(run), Some(table)) => Written {
                spec,
                params: run.gains.clone(),
                values: run.values.clone(),
                cells: (table.edit.cells.iter().zip(&run.outcome.best))
                    .map(|(c, b)| Cell {
                        path: c.path.clone(),
                        span: c.span,
                        start: c.choices[c.start].clone(),
                        end: c.choices[*b].clone(),
                    })
                    .collect(),
            },
            _ => Written {
                spec,
                params: spec.parameters.clone(),
                values: t
                    .outcome()
                    .map(|o| written_values(&spec.parameters, &o.x))
                    .unwrap_or_default(),
                cells: Vec::new(),
            },
        }
    }
}

/// Runs the comparison with one progress bar per controller.
fn with_bars(compare: &CompareSpec, tunes: &[TuneSpec]) -> Result<Vec<Tuned>, Failure> {
    let bars = MultiProgress::new();
    // Every name in full, the bars aligned (rule-table blocks' names run long).
    let width = (compare.tunes.iter())
        .map(|&t| tunes[t].name.chars().count())
        .max()
        .unwrap_or(0);
    let template =
        format!("{{prefix:<{width}}} {{msg}} [{{bar:24}}] {{pos}}/{{len}} {{elapsed_precise}}");
    let per: Vec<ProgressBar> = compare
        .tunes
        .iter()
        .map(|&t| {
            let length = match &tunes[t].rule_table {
                Some(table) => table.evaluations as u64,
                None => (compare.starts * (tunes[t].settings.max_iterations + 1)) as u64,
            };
            let b = bars.add(bar(length, &template));
            b.set_prefix(tunes[t].name.clone());
            b.set_message("waiting");
            b
        })
        .collect();
    // The start each controller validates (its best), once its tuning is done.
    let mut best: Vec<Option<usize>> = vec![None; per.len()];
    let mut started = vec![false; per.len()];
    let result = run(compare, tunes, &mut |p: Progress<'_>| {
        let b = &per[p.position];
        if !started[p.position] {
            // Controllers run in TUNES order: the first event of this one means the one
            // before has been validated. Its clock starts now, not at the first bar's.
            started[p.position] = true;
            if let Some(previous) = p.position.checked_sub(1) {
                finish(&per[previous], best[previous]);
            }
            b.reset_elapsed();
        }
        let steps = (tunes[compare.tunes[p.position]].settings.max_iterations + 1) as u64;
        match (p.iteration, p.table) {
            (_, Some(t)) => {
                b.set_position(t.evaluations as u64);
                b.set_message(format!(
                    "sweep {} objective {:.4} violation {:.1e}",
                    t.sweep, t.best.objective, t.best.violation
                ));
            }
            (Some(it), None) => {
                // Iteration 0 is the start point: steps done, not the step's index.
                b.set_position(p.start as u64 * steps + it.iteration as u64 + 1);
                b.set_message(format!(
                    "start {} objective {:.4} violation {:.1e}",
                    p.start + 1,
                    it.objective,
                    it.max_violation
                ));
            }
            (None, None) => {
                // The search is over (a start that converged, or a table search at a
                // local optimum, ends before its budget): the bar is full.
                b.set_position(b.length().unwrap_or(0));
                // A rule-table search has one run, no starts to choose from.
                let multi_start = tunes[compare.tunes[p.position]].rule_table.is_none();
                best[p.position] = multi_start.then_some(p.start);
                b.set_message(match best[p.position] {
                    Some(s) => format!("validating (best: start {})", s + 1),
                    None => "validating".to_string(),
                });
            }
        }
    });
    for b in &per {
        b.finish_and_clear();
    }
    result.map_err(|e| Failure::from(e.to_string()))
}

/// Marks a controller's bar validated (once; `best` is the start it validated).
fn finish(bar: &ProgressBar, best: Option<usize>) {
    if !bar.is_finished() {
        let best = best.map_or(String::new(), |s| format!(" (best: start {})", s + 1));
        bar.finish_with_message(format!("validated{best}"));
    }
}

/// The controller kind the report names (a rule-table search's is its controller's, with
/// `rule_table: true` beside it in the report and `+table` in the terminal table).
fn kind(spec: &TuneSpec) -> &'static str {
    match &spec.experiment.controllers[spec.controller].value {
        ControllerSpec::Passive => "PASSIVE",
        ControllerSpec::Skyhook { .. } => "SKYHOOK",
        ControllerSpec::Pid(_) => "PID",
        ControllerSpec::Fuzzy(_) => "FUZZY",
        ControllerSpec::FuzzyPid(_) => "FUZZY_PID",
        ControllerSpec::Lq(_) => "LQ",
    }
}

/// `mean ± error` for a table cell.
fn pm(e: Estimate) -> String {
    format!("{:.4} ± {:.4}", e.mean, e.std_error)
}

fn print_table(compare: &CompareSpec, tunes: &[TuneSpec], tuned: &[Tuned], elapsed: f64) {
    println!(
        "COMPARE {}: {} controllers in {elapsed:.1} s; validation objective: mean ± standard \
         error across {} seeds",
        compare.name,
        tuned.len(),
        compare.validation_seeds.len()
    );
    let name = |t: &Tuned| {
        tunes[t.tune].experiment.controllers[tunes[t.tune].controller]
            .name
            .as_str()
    };
    // Columns as wide as the longest controller name, so that long names stay aligned.
    let width = tuned
        .iter()
        .map(|t| name(t).len())
        .fold("controller".len(), usize::max);
    let cell = width.max(19);
    println!(
        "{:<width$} {:<15} {:>6} {:>6} {:>10} {:>9} {:>19} {:>19}",
        "controller", "kind", "params", "start", "tuning", "feasible", "validation", "LQ fraction"
    );
    for t in tuned {
        let spec = &tunes[t.tune];
        let lq = t.validation.lq_fraction.as_slice();
        let (kind, params, start) = match &t.search {
            Search::Numbers { best, .. } => (
                kind(spec).to_string(),
                spec.parameters.len(),
                format!("{}", best + 1),
            ),
            Search::Table(_) => (
                format!("{}+table", kind(spec)),
                spec.rule_table.as_ref().map_or(0, |r| r.edit.cells.len()),
                "-".to_string(),
            ),
        };
        println!(
            "{:<width$} {:<15} {:>6} {:>6} {:>10.4} {:>9} {:>19} {:>19}",
            name(t),
            kind,
            params,
            start,
            t.objective(),
            if t.feasible(spec.settings.constraint_tolerance) {
                "yes"
            } else {
                "NO"
            },
            pm(t.validation.objective()),
            if lq.len() > 1 {
                pm(estimate(lq))
            } else {
                "-".into()
            },
        );
    }
    if let Some(t) = tuned.first() {
        match &t.validation.lq_limit {
            Ok(m) => println!(
                "LQ fraction: of the reduction attainable by LQ under the same constraints ({}; \
                 force: {}; not constrained: {})",
                m.mapped.join(", "),
                m.force,
                if m.unconstrained.is_empty() {
                    "nothing".to_string()
                } else {
                    m.unconstrained.join(", ")
                }
            ),
            Err(why) => println!("LQ fraction: none, {why}"),
        }
    }
    println!("paired differences of the validation objective (row − column), same roads:");
    print!("{:<width$}", "");
    for t in tuned {
        print!(" {:>cell$}", name(t));
    }
    println!();
    for a in tuned {
        print!("{:<width$}", name(a));
        for b in tuned {
            if a.tune == b.tune {
                print!(" {:>cell$}", "-");
            } else {
                print!(" {:>cell$}", pm(a.validation.difference(&b.validation)));
            }
        }
        println!();
    }
}

fn report(
    compare: &CompareSpec,
    tunes: &[TuneSpec],
    tuned: &[Tuned],
    written: &[Written<'_>],
    elapsed: f64,
) -> serde_json::Value {
    let est = |e: Estimate| json!({ "value": finite(e.mean), "std_error": finite(e.std_error) });
    let name = |t: &Tuned| {
        tunes[t.tune].experiment.controllers[tunes[t.tune].controller]
            .name
            .clone()
    };
    let controllers: Vec<serde_json::Value> = tuned
        .iter()
        .zip(written)
        .map(|(t, w)| {
            let spec = w.spec;
            let v = &t.validation;
            let objective = v.objective();
            json!({
                "name": name(t),
                "tune": spec.name,
                "kind": kind(spec),
                "rule_table": spec.rule_table.is_some(),
                "method": super::method_name(spec.method),
                "parameters": parameters(w),
                "objective": t.objective(),
                "feasible": t.feasible(spec.settings.constraint_tolerance),
                "max_violation": t.evaluation().max_violation(),
                "best_start": t.outcome().map(|_| best_start(t)),
                "starts": starts(t),
                "search": table_search(t, w),
                "validation": {
                    "objective": finite(objective.mean),
                    "std_error": finite(objective.std_error),
                    "per_seed": v.objective,
                    "metrics": v.metrics.iter().map(|(l, x)| (l.clone(), est(estimate(x))))
                        .collect::<serde_json::Map<_, _>>(),
                    "constraints": v.constraints.iter().map(|(l, x)| (l.clone(), est(estimate(x))))
                        .collect::<serde_json::Map<_, _>>(),
                    "paired_differences": tuned.iter().filter(|o| o.tune != t.tune)
                        .map(|o| (name(o), est(v.difference(&o.validation))))
                        .collect::<serde_json::Map<_, _>>(),
                },
                "lq_fraction": if v.lq_fraction.len() > 1 { est(estimate(&v.lq_fraction)) } else { json!(null) },
                "lq_limit": match &v.lq_limit {
                    Ok(m) => json!({
                        "constraints": m.mapped, "force": m.force, "unconstrained": m.unconstrained,
                    }),
                    Err(why) => json!({ "none": why.to_string() }),
                },
            })
        })
        .collect();
    let first = &tunes[compare.tunes[0]];
    json!({
        "compare": compare.name,
        "experiment": first.experiment.name,
        "seeds": first.seeds,
        "starts": compare.starts,
        "start_seed": compare.start_seed,
        "validation": {
            "seeds": compare.validation_seeds,
            "duration": compare.validation_duration,
            "errors": "standard error across validation seeds (independent roads); paired differences on the same roads",
        },
        "seconds": elapsed,
        "controllers": controllers,
    })
}

/// The index of the best start, for a controller tuned over numbers.
fn best_start(t: &Tuned) -> Option<usize> {
    match &t.search {
        Search::Numbers { best, .. } => Some(*best),
        Search::Table(_) => None,
    }
}

/// The report's `parameters`: every written CONTROLLER setting's value, then each rule-table
/// cell the search changed, with its term (`{"start": "PS", "end": "PM"}`).
fn parameters(w: &Written<'_>) -> serde_json::Map<String, serde_json::Value> {
    let numbers = (w.params.iter().zip(&w.values)).map(|(p, x)| (p.path.clone(), json!(x)));
    let cells = (w.cells.iter().filter(|c| c.changed()))
        .map(|c| (c.path.clone(), json!({ "start": c.start, "end": c.end })));
    numbers.chain(cells).collect()
}

/// The report's `starts`: every SQP start's run (empty for a rule-table search).
fn starts(t: &Tuned) -> Vec<serde_json::Value> {
    let Search::Numbers { runs, .. } = &t.search else {
        return Vec::new();
    };
    runs.iter()
        .map(|r| {
            json!({
                "kind": r.kind, "start": r.start, "end": r.outcome.x,
                "objective": r.outcome.objective,
                "max_violation": r.outcome.evaluation.max_violation(),
                "iterations": r.outcome.history.len() - 1,
                "evaluations": r.outcome.evaluations,
                "stop": r.outcome.stop.describe(),
            })
        })
        .collect()
}

/// The report's `search`: a rule-table search's budget, seed, stop and cells (null for a
/// block over numbers).
fn table_search(t: &Tuned, w: &Written<'_>) -> serde_json::Value {
    let (Search::Table(run), Some(table)) = (&t.search, &w.spec.rule_table) else {
        return json!(null);
    };
    let o = &run.outcome;
    json!({
        "search_seed": table.seed,
        "evaluation_budget": table.evaluations,
        "evaluations": o.evaluations,
        "sweeps": o.sweeps,
        "stop": o.stop.describe(),
        "objective": { "start": o.start.objective.value(), "end": o.evaluation.objective.value() },
        "max_violation": { "start": o.start.max_violation(), "end": o.evaluation.max_violation() },
        "cells_changed": w.cells.iter().filter(|c| c.changed()).count(),
        "cells": w.cells.len(),
    })
}

/// `x`, or null when it is not finite (JSON has no NaN).
fn finite(x: f64) -> serde_json::Value {
    if x.is_finite() { json!(x) } else { json!(null) }
}
