//! Running a comparison: each TUNE block in `TUNES` order, from every start of its
//! multi-start (the written or nested start, then Latin-hypercube points), keeping the best
//! result — or, for a block over rule-table cells, one seeded search from the written table
//! at the gains of the block it starts from —; then every tuned controller re-simulated on
//! the validation seeds and durations.

use fcl_runtime::metrics::Metrics;
use fcl_runtime::road::RoadSpec;

use super::CompareSpec;
use super::lq_limit::{self, Mapping, NoLimit};
use super::starts::latin_hypercube;
use super::validation::{Estimate, estimate, paired, per_seed};
use crate::block::{Goal, Method, TuneSpec, TunedParameter, Varied};
use crate::edit::written_values;
use crate::experiment::{ExperimentProblem, PointError, SetupError};
use crate::metric::{Metric, Signal, Statistic};
use crate::problem::{Evaluation, EvaluationError, Parameter, Problem};
use crate::ruletable::TableTune;
use crate::ruletable::problem::TableProblem;
use crate::ruletable::search::{
    Progress as TableProgress, SearchError, SearchOutcome, SearchSettings, search,
};
use crate::sqp::{Iteration, Outcome, TuneError, solve};
use crate::term::EditError;
use fcl_runtime::control::ControllerSpec;

/// Why a comparison could not be run.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// Setting up a TUNE block's scenarios failed (a reference run, the LQ optimum).
    #[error("TUNE `{tune}`: {error}")]
    Setup {
        /// The TUNE block.
        tune: String,
        /// What failed.
        error: SetupError,
    },
    /// The solver failed (e.g. the start point could not be evaluated).
    #[error("TUNE `{tune}`, start {start}: {error}")]
    Solve {
        /// The TUNE block.
        tune: String,
        /// Which start (0 = the written or nested one).
        start: usize,
        /// What failed.
        error: TuneError,
    },
    /// The rule-table search failed (the written table could not be evaluated).
    #[error("TUNE `{tune}`: {error}")]
    Search {
        /// The TUNE block.
        tune: String,
        /// What failed.
        error: SearchError,
    },
    /// A validation run of a tuned controller failed.
    #[error("TUNE `{tune}`, validation: {error}")]
    Validation {
        /// The TUNE block.
        tune: String,
        /// What failed.
        error: PointError,
    },
}

/// Where one SQP run of a multi-start began and where it ended.
#[derive(Clone, Debug)]
pub struct StartRun {
    /// The start point (SI).
    pub start: Vec<f64>,
    /// `written`, `nested from NAME` or `latin hypercube k`.
    pub kind: String,
    /// The run's result.
    pub outcome: Outcome,
}

/// One tuned controller of a comparison.
#[derive(Clone, Debug)]
pub struct Tuned {
    /// Index of the TUNE block among the file's.
    pub tune: usize,
    /// How it was tuned, and the result.
    pub search: Search,
    /// Its validation on fresh roads.
    pub validation: Validation,
}

/// How a compared controller was tuned.
#[derive(Clone, Debug)]
pub enum Search {
    /// The SQP over numbers, from every start of the multi-start.
    Numbers {
        /// Every start's run, in order.
        runs: Vec<StartRun>,
        /// Which run is the result: the feasible one with the lowest objective, else the
        /// one with the smallest violation.
        best: usize,
    },
    /// The rule-table search: one run from the written table (a discrete search has no
    /// Latin-hypercube starts, so `STARTS` does not apply).
    Table(TableRun),
}

/// A rule-table search of a comparison.
#[derive(Clone, Debug)]
pub struct TableRun {
    /// The CONTROLLER settings it ran at (a nested start's gains; empty for the written
    /// gains), in the table's own controller.
    pub gains: Vec<TunedParameter>,
    /// Their values (SI), as the block started from tuned them.
    pub values: Vec<f64>,
    /// The search's result.
    pub outcome: SearchOutcome,
}

impl Tuned {
    /// The best run's outcome, for a controller tuned over numbers.
    pub fn outcome(&self) -> Option<&Outcome> {
        match &self.search {
            Search::Numbers { runs, best } => Some(&runs[*best].outcome),
            Search::Table(_) => None,
        }
    }

    /// The result's evaluation on the tuning scenarios.
    pub fn evaluation(&self) -> &Evaluation {
        match &self.search {
            Search::Numbers { runs, best } => &runs[*best].outcome.evaluation,
            Search::Table(t) => &t.outcome.evaluation,
        }
    }

    /// The result's objective on the tuning scenarios.
    pub fn objective(&self) -> f64 {
        self.evaluation().objective.value()
    }

    /// Whether the result meets every constraint within `tolerance`.
    pub fn feasible(&self, tolerance: f64) -> bool {
        self.evaluation().max_violation() <= tolerance
    }
}

/// A tuned controller re-simulated on the validation seeds, per seed (means over roads and
/// speeds), so that statistics are taken across independent roads.
#[derive(Clone, Debug)]
pub struct Validation {
    /// The objective per validation seed.
    pub objective: Vec<f64>,
    /// Per metric of the objective and constraints (label, per-seed mean over scenarios of
    /// the metric over the reference's, or the metric itself without a reference).
    pub metrics: Vec<(String, Vec<f64>)>,
    /// Per constraint (label, per-seed worst value over its limit).
    pub constraints: Vec<(String, Vec<f64>)>,
    /// Per seed, the fraction of the attainable reduction of RMS(vertical) from the
    /// reference to the LQ optimum under the same constraints ([`super::lq_limit`]),
    /// `(P − C) / (P − LQ)`; empty when there is no such limit (`lq_limit` says why).
    pub lq_fraction: Vec<f64>,
    /// Which constraints the LQ limit maps, or why there is none.
    pub lq_limit: Result<Mapping, NoLimit>,
}

impl Validation {
    /// The objective's mean across seeds and its standard error.
    pub fn objective(&self) -> Estimate {
        estimate(&self.objective)
    }

    /// The paired difference of this objective to `other`'s (same roads).
    pub fn difference(&self, other: &Validation) -> Estimate {
        paired(&self.objective, &other.objective)
    }
}

/// What a comparison reports while it runs.
pub struct Progress<'a> {
    /// Position in `TUNES`.
    pub position: usize,
    /// Which start of the multi-start.
    pub start: usize,
    /// The solver's latest iteration (`None` while validating or searching a table).
    pub iteration: Option<&'a Iteration>,
    /// The rule-table search's progress (`None` while validating or running the SQP).
    pub table: Option<&'a TableProgress>,
}

/// Tunes and validates every TUNE block of `compare` (`tunes`: the file's lowered TUNE
/// blocks), in TUNES order.
pub fn run(
    compare: &CompareSpec,
    tunes: &[TuneSpec],
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<Tuned>, CompareError> {
    let mut out: Vec<Tuned> = Vec::new();
    for (position, &t) in compare.tunes.iter().enumerate() {
        let spec = &tunes[t];
        let tuned = match &spec.rule_table {
            Some(table) => tune_table(compare, position, tunes, table, &out, progress)?,
            None => tune_numbers(compare, position, tunes, &out, progress)?,
        };
        out.push(tuned);
    }
    Ok(out)
}

/// The SQP of the TUNE block at `position` from every start, then its validation; `done`
/// holds the entries tuned before it.
fn tune_numbers(
    compare: &CompareSpec,
    position: usize,
    tunes: &[TuneSpec],
    done: &[Tuned],
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Tuned, CompareError> {
    let t = compare.tunes[position];
    let spec = &tunes[t];
    let problem = ExperimentProblem::new(spec).map_err(|error| CompareError::Setup {
        tune: spec.name.clone(),
        error,
    })?;
    let nested = compare.start_from[position].and_then(|p| {
        let from = &done[p];
        let x = &from.outcome()?.x;
        Some((
            tunes[from.tune].name.clone(),
            nested_start(spec, &tunes[from.tune], x),
        ))
    });
    let starts = start_points(compare, position, spec, nested);
    let mut runs = Vec::new();
    for (start, (kind, x)) in starts.into_iter().enumerate() {
        let started = StartedAt::new(&problem, &x);
        let outcome = solve(&started, &spec.settings, &mut |it| {
            progress(Progress {
                position,
                start,
                iteration: Some(it),
                table: None,
            });
        })
        .map_err(|error| CompareError::Solve {
            tune: spec.name.clone(),
            start,
            error,
        })?;
        runs.push(StartRun {
            start: x,
            kind,
            outcome,
        });
    }
    let best = best(&runs, spec.settings.constraint_tolerance);
    progress(Progress {
        position,
        start: best,
        iteration: None,
        table: None,
    });
    let validation = validate(compare, spec, &runs[best].outcome.x, None)?;
    Ok(Tuned {
        tune: t,
        search: Search::Numbers { runs, best },
        validation,
    })
}

/// The rule-table search of the TUNE block at `position` (`spec`, over `table`), at the
/// gains of the block it starts from when it has a nested start, then its validation.
fn tune_table(
    compare: &CompareSpec,
    position: usize,
    tunes: &[TuneSpec],
    table: &TableTune,
    done: &[Tuned],
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Tuned, CompareError> {
    let spec = &tunes[compare.tunes[position]];
    let (gains, values) = inherited_gains(compare, position, tunes, done);
    let mut at = spec.clone();
    at.parameters = gains.clone();
    let problem = ExperimentProblem::new(&at).map_err(|error| CompareError::Setup {
        tune: spec.name.clone(),
        error,
    })?;
    let settings = SearchSettings {
        evaluations: table.evaluations,
        seed: table.seed,
        constraint_tolerance: spec.settings.constraint_tolerance,
    };
    let tables = TableProblem {
        experiment: &problem,
        edit: &table.edit,
        at: &values,
    };
    let outcome = search(&tables, &settings, &mut |p| {
        progress(Progress {
            position,
            start: 0,
            iteration: None,
            table: Some(p),
        });
    })
    .map_err(|error| CompareError::Search {
        tune: spec.name.clone(),
        error,
    })?;
    progress(Progress {
        position,
        start: 0,
        iteration: None,
        table: None,
    });
    let controller = table.edit.controller(&outcome.best);
    let validation = validate(compare, &at, &values, Some(controller))?;
    Ok(Tuned {
        tune: compare.tunes[position],
        search: Search::Table(TableRun {
            gains,
            values,
            outcome,
        }),
        validation,
    })
}

/// The gains the rule-table search at `position` runs at: the CONTROLLER settings
/// [`CompareSpec::gains`] locates, at the tuned values of the block it starts from (as
/// they are written into the tuned file, so that re-simulating it reproduces the search);
/// none without a nested start.
fn inherited_gains(
    compare: &CompareSpec,
    position: usize,
    tunes: &[TuneSpec],
    done: &[Tuned],
) -> (Vec<TunedParameter>, Vec<f64>) {
    let from = compare.start_from[position].map(|p| &done[p]);
    let Some((from, x)) = from.and_then(|f| Some((&tunes[f.tune], &f.outcome()?.x))) else {
        return (Vec::new(), Vec::new());
    };
    let raw: Vec<f64> = from
        .parameters
        .iter()
        .zip(x)
        .filter(|(p, _)| matches!(p.setting, Varied::Controller(_)))
        .map(|(_, v)| *v)
        .collect();
    let gains: Vec<TunedParameter> = compare.gains[position]
        .iter()
        .zip(&raw)
        .map(|(g, v)| TunedParameter {
            lower: *v,
            upper: *v,
            start: *v,
            ..g.clone()
        })
        .collect();
    let values = written_values(&gains, &raw);
    (gains, values)
}

/// The start points of the TUNE block at `position`: its written start (with the gains
/// of a nested start replaced), then `STARTS − 1` Latin-hypercube points in its bounds,
/// seeded by `START_SEED` and the position.
fn start_points(
    compare: &CompareSpec,
    position: usize,
    spec: &TuneSpec,
    nested: Option<(String, Vec<f64>)>,
) -> Vec<(String, Vec<f64>)> {
    let first = match nested {
        Some((from, x)) => (format!("nested from {from}"), x),
        None => (
            "written".to_string(),
            spec.parameters.iter().map(|p| p.start).collect(),
        ),
    };
    let seed = compare.start_seed.wrapping_add(position as u64);
    let lhs = latin_hypercube(compare.starts - 1, spec.parameters.len(), seed);
    std::iter::once(first)
        .chain(lhs.into_iter().enumerate().map(|(k, u)| {
            let x = spec
                .parameters
                .iter()
                .zip(u)
                .map(|(p, u)| p.lower + u * (p.upper - p.lower))
                .collect();
            (format!("latin hypercube {}", k + 1), x)
        }))
        .collect()
}

/// The written start of `spec` with every CONTROLLER setting that `from` also varies set
/// to `from`'s optimum `x` (clamped into this block's bounds): the fuzzy-PID starts at the
/// PID's tuned gains (with its α as written, e.g. `FROM 0`).
fn nested_start(spec: &TuneSpec, from: &TuneSpec, x: &[f64]) -> Vec<f64> {
    spec.parameters
        .iter()
        .map(|p| {
            let theirs = from.parameters.iter().zip(x).find(|(q, _)| {
                matches!(p.setting, Varied::Controller(_)) && q.setting == p.setting
            });
            theirs.map_or(p.start, |(_, v)| v.clamp(p.lower, p.upper))
        })
        .collect()
}

/// The index of the best run: feasible with the lowest objective, else the smallest
/// violation (the first on ties, so that the result is deterministic).
fn best(runs: &[StartRun], tolerance: f64) -> usize {
    let key = |r: &StartRun| {
        let o = &r.outcome;
        if o.feasible(tolerance) {
            (0.0, o.objective)
        } else {
            (o.evaluation.max_violation(), f64::INFINITY)
        }
    };
    let mut best = 0;
    for (i, r) in runs.iter().enumerate().skip(1) {
        if key(r) < key(&runs[best]) {
            best = i;
        }
    }
    best
}

/// The tuned controller at `x` on the validation seeds and duration; `controller` is the
/// controller to run (a tuned rule table's), or `None` for the spec's own.
fn validate(
    compare: &CompareSpec,
    spec: &TuneSpec,
    x: &[f64],
    controller: Option<Result<ControllerSpec, EditError>>,
) -> Result<Validation, CompareError> {
    let mut v = spec.clone();
    // Validation is re-simulation, also for a controller tuned on the stationary analysis.
    v.method = Method::Simulation;
    v.seeds = compare.validation_seeds.clone();
    v.experiment.settings.duration = compare.validation_duration;
    let failed = |error| CompareError::Validation {
        tune: spec.name.clone(),
        error,
    };
    let problem = ExperimentProblem::new(&v).map_err(|error| CompareError::Setup {
        tune: spec.name.clone(),
        error,
    })?;
    let metrics = match controller {
        None => problem.metrics(x),
        Some(c) => {
            (problem.controllers_metrics(x, vec![c]).pop()).unwrap_or(Err(PointError::NoResult))
        }
    }
    .map_err(failed)?;
    let seeds = v.seeds.len();
    let objective = per_seed(
        &problem.scenario_objectives(&metrics).map_err(failed)?,
        seeds,
    );
    let constraints = problem
        .scenario_constraints(&metrics)
        .map_err(failed)?
        .into_iter()
        .zip(&v.constraints)
        .map(|(values, l)| (l.metric.label(), worst_per_seed(&values, seeds)))
        .collect();
    let (lq_limit, lq_fraction) = match same_constraints_lq(&v) {
        Ok((mapping, lq)) => (Ok(mapping), lq_fraction(&problem, &lq, &metrics)),
        Err(why) => (Err(why), Vec::new()),
    };
    Ok(Validation {
        objective,
        metrics: metric_values(&v, problem.reference(), &metrics),
        constraints,
        lq_fraction,
        lq_limit,
    })
}

/// The largest of each seed's values.
fn worst_per_seed(values: &[f64], seeds: usize) -> Vec<f64> {
    let mut out = vec![f64::NEG_INFINITY; seeds];
    for (k, v) in values.iter().enumerate() {
        out[k % seeds] = out[k % seeds].max(*v);
    }
    out
}

/// Every metric the objective and constraints use, per seed: over the reference's value
/// when there is a reference.
fn metric_values(
    spec: &TuneSpec,
    reference: Option<&[Metrics]>,
    metrics: &[Metrics],
) -> Vec<(String, Vec<f64>)> {
    let mut used: Vec<Metric> = match &spec.goal {
        Goal::Minimize(terms) => terms.iter().map(|t| t.metric).collect(),
        Goal::Targets(targets) => targets.iter().map(|t| t.metric).collect(),
    };
    used.extend(spec.constraints.iter().map(|l| l.metric));
    let mut out: Vec<(String, Vec<f64>)> = Vec::new();
    for m in used {
        let label = match reference {
            Some(_) => format!("{} / PASSIVE", m.label()),
            None => m.label(),
        };
        if out.iter().any(|(l, _)| *l == label) {
            continue;
        }
        let values: Vec<f64> = metrics
            .iter()
            .enumerate()
            .map(|(k, r)| match reference {
                Some(p) => m.value(r) / m.value(&p[k]),
                None => m.value(r),
            })
            .collect();
        out.push((label, per_seed(&values, spec.seeds.len())));
    }
    out
}

/// The LQ optimum of RMS(vertical) under `spec`'s constraints per scenario (computed
/// once per road and speed; seeds are innermost), and which constraints it maps.
fn same_constraints_lq(spec: &TuneSpec) -> Result<(Mapping, Vec<f64>), NoLimit> {
    let mapping = lq_limit::mapping(spec)?;
    let e = &spec.experiment;
    let mut out = Vec::new();
    for r in &e.roads {
        let RoadSpec::Random(road) = &r.value else {
            return Err(NoLimit::Road(r.name.clone()));
        };
        for &speed in &e.speeds {
            let v = lq_limit::optimum(spec, &e.vehicle.value, road, speed)?;
            out.extend(std::iter::repeat_n(v, spec.seeds.len()));
        }
    }
    Ok((mapping, out))
}

/// `(P − C) / (P − LQ)` of RMS(vertical) per seed, with `lq` the LQ optimum per scenario.
fn lq_fraction(problem: &ExperimentProblem, lq: &[f64], metrics: &[Metrics]) -> Vec<f64> {
    let Some(reference) = problem.reference() else {
        return Vec::new();
    };
    if lq.len() != metrics.len() {
        return Vec::new();
    }
    let seeds = problem
        .scenarios()
        .iter()
        .map(|s| s.seed)
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let vertical = Metric {
        statistic: Statistic::Rms,
        signal: Signal::Vertical,
    };
    let fractions: Vec<f64> = metrics
        .iter()
        .zip(reference)
        .zip(lq)
        .map(|((c, p), l)| {
            let p = vertical.value(p);
            (p - vertical.value(c)) / (p - l)
        })
        .collect();
    per_seed(&fractions, seeds)
}

/// A problem seen from another start point: the same evaluations (and the reference runs
/// made once), other `start` values.
struct StartedAt<'a> {
    inner: &'a ExperimentProblem,
    params: Vec<Parameter>,
}

impl<'a> StartedAt<'a> {
    fn new(inner: &'a ExperimentProblem, start: &[f64]) -> Self {
        let params = inner
            .parameters()
            .iter()
            .zip(start)
            .map(|(p, s)| Parameter {
                start: *s,
                ..p.clone()
            })
            .collect();
        StartedAt { inner, params }
    }
}

impl Problem for StartedAt<'_> {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvaluationError> {
        self.inner.evaluate(x)
    }

    fn evaluate_many(&self, points: &[Vec<f64>]) -> Vec<Result<Evaluation, EvaluationError>> {
        self.inner.evaluate_many(points)
    }
}
