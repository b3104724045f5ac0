//! A TUNE block as a [`Problem`]: every evaluation simulates the tuned controller on every
//! scenario (roads × speeds × seeds) with the same seeds (common random numbers), so the
//! sampled objective is a smooth function of the parameters and finite differences work.
//!
//! The reference (passive) runs do not depend on the parameters and are simulated once.
//! When a function block's numbers are varied, each point's controller is re-lowered once
//! from the edited block ([`super::term::FunctionBlockEdit`]) and cloned into its runs.
//! With `METHOD := STATIONARY` every run is replaced by the exact stationary analysis of
//! its road and speed ([`super::stationary`]), the reference's too, so both sides of every
//! ratio are computed the same way.
//! Each scenario's road is recorded once ([`RoadRecord`]) and replayed in every run: the
//! same bits as generating it again, without drawing the noise each time.
//! `evaluate_many` spreads points × scenarios over the rayon pool and then reduces each
//! point's runs sequentially, in scenario order, so results do not depend on scheduling.

use std::sync::Mutex;

use rayon::prelude::*;

use fcl_runtime::metrics::Metrics;
use fcl_runtime::road::RoadSpec;
use fcl_runtime::sim::{RoadRecord, Scenario, SimError, simulate, simulate_recorded};

use super::block::{Bound, Goal, Limit, Method, Target, Term, TuneSpec, Varied};
use super::metric::Metric;
use super::problem::{Evaluation, EvaluationError, Objective, Parameter, Problem, Residual};
use super::term::{EditError, FunctionBlockEdit};
use fcl_experiment::Cell;
use fcl_experiment::overrides::{OverrideError, Tunable, with_overrides};
use fcl_lq::{LqError, equal_constraints};
use fcl_runtime::analysis::AnalysisError;
use fcl_runtime::control::ControllerSpec;

/// What one scenario is: its road, speed and base seed (for reports).
#[derive(Clone, Debug)]
pub struct ScenarioLabel {
    /// ROAD block name.
    pub road: String,
    /// Speed (m/s).
    pub speed: f64,
    /// The base seed (the run's own seed is derived from it, the road and the speed).
    pub seed: u64,
}

/// Why a TUNE block's problem could not be set up: what does not depend on the
/// parameters failed, so no point can be evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// A run of the reference controller failed.
    #[error("reference run: {0}")]
    ReferenceRun(SimError),
    /// The stationary analysis of the reference controller failed.
    #[error("reference: {0}")]
    ReferenceAnalysis(AnalysisError),
    /// A bound uses `LQ` on a road that is not random.
    #[error("LQ is defined on random roads only")]
    LqRoad,
    /// The LQ optimum could not be computed at a speed.
    #[error("LQ optimum at {speed} m/s: {error}")]
    LqOptimum {
        /// The scenario's speed (m/s).
        speed: f64,
        /// Why.
        error: LqError,
    },
}

/// Why one point could not be evaluated; the solver rejects the point.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PointError {
    /// The evaluation of a batch came back without this point (a tuner bug).
    #[error("no result")]
    NoResult,
    /// Another run panicked while holding a scenario.
    #[error("a scenario lock was poisoned")]
    ScenarioLock,
    /// Another run panicked while holding the point's rebuilt controller.
    #[error("a controller lock was poisoned")]
    ControllerLock,
    /// The varied function-block numbers give no controller.
    #[error(transparent)]
    FunctionBlock(#[from] EditError),
    /// The varied settings give no valid controller (the overrides' message).
    #[error(transparent)]
    Settings(#[from] OverrideError),
    /// A run of the tuned controller failed.
    #[error("{road} at {speed} m/s: {error}")]
    Run {
        /// The scenario's ROAD block.
        road: String,
        /// Its speed (m/s).
        speed: f64,
        /// Why.
        error: SimError,
    },
    /// The stationary analysis of the tuned controller failed (e.g. an unstable loop).
    #[error("{road} at {speed} m/s: {error}")]
    Analysis {
        /// The scenario's ROAD block.
        road: String,
        /// Its speed (m/s).
        speed: f64,
        /// Why.
        error: AnalysisError,
    },
    /// A bound or a term uses `PASSIVE` but no reference was run.
    #[error("no reference run")]
    NoReference,
    /// A bound came out zero, negative or not finite, so no residual can be normalised.
    #[error("the bound on {metric} is {value}, not positive")]
    Bound {
        /// The metric's label, `RMS(vertical)`.
        metric: String,
        /// The bound's value.
        value: f64,
    },
}

/// A TUNE block ready to evaluate.
///
/// Scenarios own their evaluators, which are `Send` but not `Sync`; each is kept behind a
/// mutex that a run holds only while cloning it.
pub struct ExperimentProblem {
    goal: Goal,
    constraints: Vec<Limit>,
    error_sign: f64,
    params: Vec<Parameter>,
    settings: Vec<Varied>,
    function_block: Option<FunctionBlockEdit>,
    scenarios: Vec<Mutex<Scenario>>,
    /// Each scenario's road, recorded once and replayed in every run (`None` where the
    /// road cannot be recorded, or with `METHOD := STATIONARY`, which simulates nothing).
    roads: Vec<Option<RoadRecord>>,
    labels: Vec<ScenarioLabel>,
    reference: Option<Vec<Metrics>>,
    lq: Vec<f64>,
    method: Method,
}

impl ExperimentProblem {
    /// Builds the scenarios and simulates the reference controller on each (in parallel).
    /// `Err` when a reference run fails.
    pub fn new(spec: &TuneSpec) -> Result<Self, SetupError> {
        let scenarios = Scenarios::of(spec);
        let reference = match spec.reference {
            Some(_) => Some(reference_metrics(scenarios.reference, spec.method)?),
            None => None,
        };
        let lq = lq_optima(spec, &scenarios.tuned)?;
        let params = spec
            .parameters
            .iter()
            .map(|p| Parameter {
                name: p.path.clone(),
                lower: p.lower,
                upper: p.upper,
                start: p.start,
            })
            .collect();
        let settings = spec.parameters.iter().map(|p| p.setting).collect();
        let roads = match spec.method {
            // An invalid scenario gets no record; its runs then fail with the reason.
            Method::Simulation => scenarios
                .tuned
                .iter()
                .map(|s| RoadRecord::new(s).ok().flatten())
                .collect(),
            Method::Stationary => vec![None; scenarios.tuned.len()],
        };
        Ok(ExperimentProblem {
            goal: spec.goal.clone(),
            constraints: spec.constraints.clone(),
            error_sign: spec.error_sign,
            params,
            settings,
            function_block: spec.function_block.clone(),
            scenarios: scenarios.tuned.into_iter().map(Mutex::new).collect(),
            roads,
            labels: scenarios.labels,
            reference,
            lq,
            method: spec.method,
        })
    }

    /// The scenarios, in evaluation order.
    pub fn scenarios(&self) -> &[ScenarioLabel] {
        &self.labels
    }

    /// The reference's metrics per scenario, if there is a reference.
    pub fn reference(&self) -> Option<&[Metrics]> {
        self.reference.as_deref()
    }

    /// Simulates the tuned controller at `x` on every scenario (in parallel).
    pub fn metrics(&self, x: &[f64]) -> Result<Vec<Metrics>, PointError> {
        self.run(&[x.to_vec()])
            .pop()
            .unwrap_or(Err(PointError::NoResult))
    }

    /// Each point's controller re-lowered from the edited function block (`None` without
    /// one), built once per point in parallel.
    fn rebuilt(
        &self,
        points: &[Vec<f64>],
    ) -> Vec<Option<Result<Mutex<ControllerSpec>, EditError>>> {
        points
            .par_iter()
            .map(|x| {
                let edit = self.function_block.as_ref()?;
                let values: Vec<f64> = self
                    .settings
                    .iter()
                    .zip(x)
                    .filter_map(|(s, v)| matches!(s, Varied::FunctionBlock(_)).then_some(*v))
                    .collect();
                Some(edit.controller(&values).map(Mutex::new))
            })
            .collect()
    }

    /// Every point's metrics on every scenario: points × scenarios spread over the pool,
    /// then gathered per point in scenario order.
    fn run(&self, points: &[Vec<f64>]) -> Vec<Result<Vec<Metrics>, PointError>> {
        self.run_rebuilt(points, self.rebuilt(points))
    }

    /// Evaluates each of `controllers` (built elsewhere, e.g. from candidate rule tables)
    /// on every scenario, with the varied CONTROLLER settings at `x` (one value per
    /// parameter; none when the block varies only the table, or the gains a COMPARE's
    /// nested start hands a rule-table search): the rule-table search's hook.
    pub fn evaluate_controllers(
        &self,
        x: &[f64],
        controllers: Vec<Result<ControllerSpec, EditError>>,
    ) -> Vec<Result<Evaluation, EvaluationError>> {
        self.controllers_metrics(x, controllers)
            .into_iter()
            .map(|m| {
                m.and_then(|m| self.evaluation(&m))
                    .map_err(EvaluationError::from)
            })
            .collect()
    }

    /// Every one of `controllers`' metrics on every scenario, with the varied CONTROLLER
    /// settings at `x`: a tuned rule table's validation runs.
    pub fn controllers_metrics(
        &self,
        x: &[f64],
        controllers: Vec<Result<ControllerSpec, EditError>>,
    ) -> Vec<Result<Vec<Metrics>, PointError>> {
        let points = vec![x.to_vec(); controllers.len()];
        let rebuilt = controllers
            .into_iter()
            .map(|c| Some(c.map(Mutex::new)))
            .collect();
        self.run_rebuilt(&points, rebuilt)
    }

    /// [`Self::run`] with each point's controller given (`None`: the scenario's own).
    fn run_rebuilt(
        &self,
        points: &[Vec<f64>],
        rebuilt: Vec<Option<Result<Mutex<ControllerSpec>, EditError>>>,
    ) -> Vec<Result<Vec<Metrics>, PointError>> {
        let s = self.scenarios.len();
        let jobs: Vec<(usize, usize)> = (0..points.len())
            .flat_map(|p| (0..s).map(move |k| (p, k)))
            .collect();
        let runs: Vec<Result<Metrics, PointError>> = jobs
            .par_iter()
            .map(|&(p, k)| self.run_one(&points[p], rebuilt[p].as_ref(), k))
            .collect();
        let mut runs = runs.into_iter();
        (0..points.len())
            .map(|_| runs.by_ref().take(s).collect::<Result<Vec<_>, _>>())
            .collect()
    }

    /// Simulates scenario `k` at the point `x`, whose controller is `rebuilt` when a
    /// function block is varied.
    fn run_one(
        &self,
        x: &[f64],
        rebuilt: Option<&Result<Mutex<ControllerSpec>, EditError>>,
        k: usize,
    ) -> Result<Metrics, PointError> {
        let overrides = self.overrides(x);
        let base = self.scenarios[k]
            .lock()
            .map_err(|_| PointError::ScenarioLock)?;
        // The run's controller is the overridden copy of the scenario's (or the rebuilt)
        // one, made straight from the borrowed original: each copy clones the evaluator
        // (for the engine, its whole cell plan), and the simulation clones it once more
        // per corner.
        let controller = match rebuilt {
            Some(spec) => {
                let spec = spec.as_ref().map_err(Clone::clone)?;
                let spec = spec.lock().map_err(|_| PointError::ControllerLock)?;
                with_overrides(&spec, &overrides, self.error_sign)
            }
            None => with_overrides(&base.controller, &overrides, self.error_sign),
        }
        .map_err(PointError::Settings)?;
        let scenario = Scenario {
            vehicle: base.vehicle.clone(),
            road: base.road.clone(),
            speed: base.speed,
            controller,
            settings: base.settings.clone(),
        };
        drop(base);
        let (road, speed) = (self.labels[k].road.clone(), self.labels[k].speed);
        match self.method {
            Method::Simulation => match &self.roads[k] {
                Some(road) => simulate_recorded(&scenario, road, &mut |_| {}),
                None => simulate(&scenario, &mut |_| {}),
            }
            .map(|r| r.metrics)
            .map_err(|error| PointError::Run { road, speed, error }),
            Method::Stationary => super::stationary::metrics(&scenario)
                .map_err(|error| PointError::Analysis { road, speed, error }),
        }
    }

    /// The CONTROLLER settings varied at `x`, as overrides.
    fn overrides(&self, x: &[f64]) -> Vec<(Tunable, f64)> {
        self.settings
            .iter()
            .zip(x.iter().copied())
            .filter_map(|(s, v)| match s {
                Varied::Controller(t) => Some((*t, v)),
                Varied::FunctionBlock(_) => None,
            })
            .collect()
    }

    /// The evaluation of a point from its runs' metrics.
    pub fn evaluation(&self, metrics: &[Metrics]) -> Result<Evaluation, PointError> {
        let objective = match &self.goal {
            Goal::Targets(targets) => Objective::LeastSquares(self.residuals(targets, metrics)?),
            Goal::Minimize(terms) => Objective::Sum(self.sum(terms, metrics)?),
        };
        Ok(Evaluation {
            objective,
            constraints: self.constraint_values(metrics)?,
        })
    }

    /// The reference's metrics in scenario `k`, if there is a reference.
    fn reference_at(&self, k: usize) -> Option<&Metrics> {
        self.reference.as_ref().map(|r| &r[k])
    }

    /// The value of bound `b` on metric `m` in scenario `k` (at one corner of a
    /// per-corner metric, or over the corners), which must be positive.
    fn bound(
        &self,
        b: Bound,
        m: Metric,
        k: usize,
        corner: Option<usize>,
    ) -> Result<f64, PointError> {
        let r = match (b.passive != 0.0, self.reference_at(k)) {
            (false, _) => 0.0,
            (true, Some(r)) => match corner {
                Some(c) => m.values(r)[c],
                None => m.value(r),
            },
            (true, None) => return Err(PointError::NoReference),
        };
        let v = b.value(r, self.lq.get(k).copied().unwrap_or(0.0));
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(PointError::Bound {
                metric: m.label(),
                value: v,
            })
        }
    }

    /// The weighted, normalised residuals of every target, target by target, scenario by
    /// scenario.
    fn residuals(
        &self,
        targets: &[Target],
        metrics: &[Metrics],
    ) -> Result<Vec<Residual>, PointError> {
        let mut residuals = Vec::new();
        for t in targets {
            for (k, m) in metrics.iter().enumerate() {
                let b = self.bound(t.bound, t.metric, k, None)?;
                residuals.push(Residual {
                    value: t.weight.sqrt() * (t.metric.value(m) / b - 1.0),
                    one_sided: !t.two_sided,
                });
            }
        }
        Ok(residuals)
    }

    /// The weighted sum to minimise, averaged over the scenarios.
    fn sum(&self, terms: &[Term], metrics: &[Metrics]) -> Result<f64, PointError> {
        let sums = self.sums(terms, metrics)?;
        Ok(sums.iter().sum::<f64>() / metrics.len() as f64)
    }

    /// The weighted sum to minimise in each scenario.
    fn sums(&self, terms: &[Term], metrics: &[Metrics]) -> Result<Vec<f64>, PointError> {
        let mut sums = vec![0.0; metrics.len()];
        for t in terms {
            for (k, m) in metrics.iter().enumerate() {
                let v = t.metric.value(m);
                let denominator = match (t.relative, self.reference_at(k)) {
                    (false, _) => 1.0,
                    (true, Some(r)) => t.metric.value(r),
                    (true, None) => return Err(PointError::NoReference),
                };
                sums[k] += t.coefficient * v / denominator;
            }
        }
        Ok(sums)
    }

    /// The objective's share of each scenario, from the runs' `metrics`: the weighted sum
    /// of a MINIMIZE (whose mean over the scenarios is the objective), or a target's
    /// `½ Σ r²` over the targets; for validation statistics across seeds.
    pub fn scenario_objectives(&self, metrics: &[Metrics]) -> Result<Vec<f64>, PointError> {
        match &self.goal {
            Goal::Minimize(terms) => self.sums(terms, metrics),
            Goal::Targets(targets) => {
                let residuals = self.residuals(targets, metrics)?;
                let mut out = vec![0.0; metrics.len()];
                for (i, r) in residuals.iter().enumerate() {
                    out[i % metrics.len()] += 0.5 * r.effective().powi(2);
                }
                Ok(out)
            }
        }
    }

    /// The worst constraint value over corners, `value / bound`, of every limit (outer)
    /// in every scenario (inner), from the runs' `metrics`.
    pub fn scenario_constraints(&self, metrics: &[Metrics]) -> Result<Vec<Vec<f64>>, PointError> {
        let values = self.constraint_values(metrics)?;
        let labels = self.constraint_labels();
        let mut out = vec![vec![f64::NEG_INFINITY; metrics.len()]; self.constraints.len()];
        for ((limit, k, _), c) in labels.iter().zip(values) {
            out[*limit][*k] = out[*limit][*k].max(1.0 + c);
        }
        Ok(out)
    }

    /// The equal-constraints LQ optimum of the body vertical RMS per scenario, when a bound
    /// uses `LQ` (empty otherwise).
    pub fn lq_optima(&self) -> &[f64] {
        &self.lq
    }

    /// The normalised constraints `value / bound − 1`, limit by limit, scenario by
    /// scenario, corner by corner (the order of [`Self::constraint_labels`]).
    fn constraint_values(&self, metrics: &[Metrics]) -> Result<Vec<f64>, PointError> {
        let mut constraints = Vec::new();
        for l in &self.constraints {
            for (k, m) in metrics.iter().enumerate() {
                let values = l.metric.values(m);
                let per_corner = values.len() > 1;
                for (c, v) in values.iter().enumerate() {
                    let b = self.bound(l.bound, l.metric, k, per_corner.then_some(c))?;
                    constraints.push(v / b - 1.0);
                }
            }
        }
        Ok(constraints)
    }

    /// What each constraint value of an [`Evaluation`] is: limit index, scenario, corner.
    pub fn constraint_labels(&self) -> Vec<(usize, usize, Option<usize>)> {
        let mut out = Vec::new();
        for (i, l) in self.constraints.iter().enumerate() {
            for k in 0..self.scenarios.len() {
                if l.metric.per_corner() {
                    out.extend((0..4).map(|c| (i, k, Some(c))));
                } else {
                    out.push((i, k, None));
                }
            }
        }
        out
    }
}

/// The scenarios of a TUNE block, roads × speeds × seeds with seeds innermost: the tuned
/// controller's runs, the reference's (empty without one) and their labels.
struct Scenarios {
    tuned: Vec<Scenario>,
    reference: Vec<Scenario>,
    labels: Vec<ScenarioLabel>,
}

impl Scenarios {
    fn of(spec: &TuneSpec) -> Self {
        let e = &spec.experiment;
        let mut out = Scenarios {
            tuned: Vec::new(),
            reference: Vec::new(),
            labels: Vec::new(),
        };
        for (road, r) in e.roads.iter().enumerate() {
            for (speed, v) in e.speeds.iter().enumerate() {
                for &seed in &spec.seeds {
                    let mut seeded = e.clone();
                    seeded.settings.seed = seed;
                    let cell = Cell {
                        road,
                        speed,
                        controller: spec.controller,
                    };
                    out.tuned.push(seeded.scenario(cell));
                    if let Some(reference) = spec.reference {
                        out.reference.push(seeded.scenario(Cell {
                            controller: reference,
                            ..cell
                        }));
                    }
                    out.labels.push(ScenarioLabel {
                        road: r.name.clone(),
                        speed: *v,
                        seed,
                    });
                }
            }
        }
        out
    }
}

/// The reference controller's metrics on each of its `runs` (simulated in parallel, or
/// analysed); the first failure in scenario order when any fails.
fn reference_metrics(runs: Vec<Scenario>, method: Method) -> Result<Vec<Metrics>, SetupError> {
    match method {
        Method::Simulation => {
            let runs: Vec<Result<Metrics, SimError>> = runs
                .into_par_iter()
                .map(|s| simulate(&s, &mut |_| {}).map(|r| r.metrics))
                .collect();
            runs.into_iter()
                .collect::<Result<Vec<_>, _>>()
                .map_err(SetupError::ReferenceRun)
        }
        Method::Stationary => (runs.iter())
            .map(|s| super::stationary::metrics(s).map_err(SetupError::ReferenceAnalysis))
            .collect(),
    }
}

/// The equal-constraints LQ optimum of RMS(vertical) per scenario (empty when no bound
/// uses `LQ`), computed once per road and speed.
fn lq_optima(spec: &TuneSpec, scenarios: &[Scenario]) -> Result<Vec<f64>, SetupError> {
    let Some(force_rms) = spec.lq_force_rms else {
        return Ok(Vec::new());
    };
    let mut out: Vec<f64> = Vec::with_capacity(scenarios.len());
    for (k, s) in scenarios.iter().enumerate() {
        // Seeds are innermost: reuse the previous scenario's value on the same road and speed.
        if k % spec.seeds.len() != 0 {
            out.push(out[k - 1]);
            continue;
        }
        let RoadSpec::Random(road) = &s.road else {
            return Err(SetupError::LqRoad);
        };
        let e = equal_constraints(&s.vehicle, road, s.speed, force_rms).map_err(|error| {
            SetupError::LqOptimum {
                speed: s.speed,
                error,
            }
        })?;
        out.push(e.optimum.vertical());
    }
    Ok(out)
}

impl Problem for ExperimentProblem {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvaluationError> {
        self.evaluate_many(&[x.to_vec()])
            .pop()
            .unwrap_or_else(|| Err(PointError::NoResult.into()))
    }

    fn evaluate_many(&self, points: &[Vec<f64>]) -> Vec<Result<Evaluation, EvaluationError>> {
        self.run(points)
            .into_iter()
            .map(|m| {
                m.and_then(|m| self.evaluation(&m))
                    .map_err(EvaluationError::from)
            })
            .collect()
    }
}
