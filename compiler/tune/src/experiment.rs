//! A TUNE block as a [`Problem`]: every evaluation simulates the tuned controller on every
//! scenario (roads × speeds × seeds) with the same seeds (common random numbers), so the
//! sampled objective is a smooth function of the parameters and finite differences work.
//!
//! The reference (passive) runs do not depend on the parameters and are simulated once.
//! When a function block's numbers are varied, each point's controller is re-lowered once
//! from the edited block ([`super::term::FunctionBlockEdit`]) and cloned into its runs.
//! `evaluate_many` spreads points × scenarios over the rayon pool and then reduces each
//! point's runs sequentially, in scenario order, so results do not depend on scheduling.

use std::sync::Mutex;

use rayon::prelude::*;

use fcl_runtime::metrics::Metrics;
use fcl_runtime::road::RoadSpec;
use fcl_runtime::sim::{Scenario, simulate};

use super::block::{Bound, Goal, Limit, TuneSpec, Varied};
use super::problem::{Evaluation, Objective, Parameter, Problem, Residual};
use super::term::FunctionBlockEdit;
use fcl_experiment::Cell;
use fcl_experiment::overrides::{Tunable, with_overrides};
use fcl_lq::equal_constraints;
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
    labels: Vec<ScenarioLabel>,
    reference: Option<Vec<Metrics>>,
    lq: Vec<f64>,
}

impl ExperimentProblem {
    /// Builds the scenarios and simulates the reference controller on each (in parallel).
    /// `Err` when a reference run fails.
    pub fn new(spec: &TuneSpec) -> Result<Self, String> {
        let e = &spec.experiment;
        let mut scenarios = Vec::new();
        let mut labels = Vec::new();
        let mut reference_runs = Vec::new();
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
                    scenarios.push(seeded.scenario(cell));
                    if let Some(reference) = spec.reference {
                        reference_runs.push(seeded.scenario(Cell {
                            controller: reference,
                            ..cell
                        }));
                    }
                    labels.push(ScenarioLabel {
                        road: r.name.clone(),
                        speed: *v,
                        seed,
                    });
                }
            }
        }
        let reference = if spec.reference.is_some() {
            let runs: Vec<Result<Metrics, String>> = reference_runs
                .into_par_iter()
                .map(|s| {
                    simulate(&s, &mut |_| {})
                        .map(|r| r.metrics)
                        .map_err(|e| e.to_string())
                })
                .collect();
            Some(
                runs.into_iter()
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| format!("reference run: {e}"))?,
            )
        } else {
            None
        };
        let lq = lq_optima(spec, &scenarios)?;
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
        Ok(ExperimentProblem {
            goal: spec.goal.clone(),
            constraints: spec.constraints.clone(),
            error_sign: spec.error_sign,
            params,
            settings,
            function_block: spec.function_block.clone(),
            scenarios: scenarios.into_iter().map(Mutex::new).collect(),
            labels,
            reference,
            lq,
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
    pub fn metrics(&self, x: &[f64]) -> Result<Vec<Metrics>, String> {
        self.run(&[x.to_vec()])
            .pop()
            .unwrap_or_else(|| Err("no result".into()))
    }

    /// Each point's controller re-lowered from the edited function block (`None` without
    /// one), built once per point in parallel.
    fn rebuilt(&self, points: &[Vec<f64>]) -> Vec<Option<Result<Mutex<ControllerSpec>, String>>> {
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

    fn run(&self, points: &[Vec<f64>]) -> Vec<Result<Vec<Metrics>, String>> {
        let s = self.scenarios.len();
        let rebuilt = self.rebuilt(points);
        let jobs: Vec<(usize, usize)> = (0..points.len())
            .flat_map(|p| (0..s).map(move |k| (p, k)))
            .collect();
        let runs: Vec<Result<Metrics, String>> = jobs
            .par_iter()
            .map(|&(p, k)| {
                let overrides: Vec<(Tunable, f64)> = self
                    .settings
                    .iter()
                    .zip(points[p].iter().copied())
                    .filter_map(|(s, v)| match s {
                        Varied::Controller(t) => Some((*t, v)),
                        Varied::FunctionBlock(_) => None,
                    })
                    .collect();
                let mut scenario = self.scenarios[k]
                    .lock()
                    .map_err(|_| "a scenario lock was poisoned".to_string())?
                    .clone();
                if let Some(spec) = &rebuilt[p] {
                    let spec = spec.as_ref().map_err(Clone::clone)?;
                    scenario.controller = spec
                        .lock()
                        .map_err(|_| "a controller lock was poisoned".to_string())?
                        .clone();
                }
                scenario.controller =
                    with_overrides(&scenario.controller, &overrides, self.error_sign)
                        .map_err(|e| e.to_string())?;
                simulate(&scenario, &mut |_| {})
                    .map(|r| r.metrics)
                    .map_err(|e| {
                        format!(
                            "{} at {} m/s: {e}",
                            self.labels[k].road, self.labels[k].speed
                        )
                    })
            })
            .collect();
        let mut runs = runs.into_iter();
        (0..points.len())
            .map(|_| runs.by_ref().take(s).collect::<Result<Vec<_>, _>>())
            .collect()
    }

    /// The evaluation of a point from its runs' metrics.
    pub fn evaluation(&self, metrics: &[Metrics]) -> Result<Evaluation, String> {
        let reference = |k: usize| self.reference.as_ref().map(|r| &r[k]);
        let bound = |b: Bound,
                     m: super::metric::Metric,
                     k: usize,
                     corner: Option<usize>|
         -> Result<f64, String> {
            let r = match (b.passive != 0.0, reference(k)) {
                (false, _) => 0.0,
                (true, Some(r)) => match corner {
                    Some(c) => m.values(r)[c],
                    None => m.value(r),
                },
                (true, None) => return Err("no reference run".into()),
            };
            let v = b.value(r, self.lq.get(k).copied().unwrap_or(0.0));
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err(format!("the bound on {} is {v}, not positive", m.label()))
            }
        };
        let objective = match &self.goal {
            Goal::Targets(targets) => {
                let mut residuals = Vec::new();
                for t in targets {
                    for (k, m) in metrics.iter().enumerate() {
                        let b = bound(t.bound, t.metric, k, None)?;
                        residuals.push(Residual {
                            value: t.weight.sqrt() * (t.metric.value(m) / b - 1.0),
                            one_sided: !t.two_sided,
                        });
                    }
                }
                Objective::LeastSquares(residuals)
            }
            Goal::Minimize(terms) => {
                let mut sum = 0.0;
                for t in terms {
                    for (k, m) in metrics.iter().enumerate() {
                        let v = t.metric.value(m);
                        let denominator = match (t.relative, reference(k)) {
                            (false, _) => 1.0,
                            (true, Some(r)) => t.metric.value(r),
                            (true, None) => return Err("no reference run".into()),
                        };
                        sum += t.coefficient * v / denominator;
                    }
                }
                Objective::Sum(sum / metrics.len() as f64)
            }
        };
        let mut constraints = Vec::new();
        for l in &self.constraints {
            for (k, m) in metrics.iter().enumerate() {
                let values = l.metric.values(m);
                let per_corner = values.len() > 1;
                for (c, v) in values.iter().enumerate() {
                    let b = bound(l.bound, l.metric, k, per_corner.then_some(c))?;
                    constraints.push(v / b - 1.0);
                }
            }
        }
        Ok(Evaluation {
            objective,
            constraints,
        })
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

/// The equal-constraints LQ optimum of RMS(vertical) per scenario (empty when no bound
/// uses `LQ`), computed once per road and speed.
fn lq_optima(spec: &TuneSpec, scenarios: &[Scenario]) -> Result<Vec<f64>, String> {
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
            return Err("LQ is defined on random roads only".into());
        };
        let e = equal_constraints(&s.vehicle, road, s.speed, force_rms)
            .map_err(|e| format!("LQ optimum at {} m/s: {e}", s.speed))?;
        out.push(e.optimum.vertical());
    }
    Ok(out)
}

impl Problem for ExperimentProblem {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        self.evaluate_many(&[x.to_vec()])
            .pop()
            .unwrap_or_else(|| Err("no result".into()))
    }

    fn evaluate_many(&self, points: &[Vec<f64>]) -> Vec<Result<Evaluation, String>> {
        self.run(points)
            .into_iter()
            .map(|m| m.and_then(|m| self.evaluation(&m)))
            .collect()
    }
}
