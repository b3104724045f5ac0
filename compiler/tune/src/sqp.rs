//! Sequential quadratic programming with a trust region (Sℓ1QP), in scaled parameters.
//!
//! Parameters are scaled to `u ∈ [0, 1]` by their bounds, so one trust radius and one
//! finite-difference step fit them all. Each iteration:
//!
//! 1. builds a quadratic model at `u`: Gauss-Newton (`JᵀJ`) for least-squares targets, or a
//!    damped-BFGS Hessian of the Lagrangian for a weighted sum; the constraints linearised;
//! 2. solves the QP ([`super::qp`]) inside the box `[0, 1] ∩ [u − Δ, u + Δ]`;
//! 3. evaluates the trial point and compares the actual decrease of the merit function
//!    `φ = f + ρ Σ max(0, c)` with the model's predicted decrease; accepts the step when the
//!    ratio exceeds 0.1, and grows (ratio > 0.75 at the boundary) or shrinks (ratio < 0.25)
//!    the radius;
//! 4. on acceptance, recomputes forward-difference gradients (step `h` in scaled units,
//!    backwards at an upper bound), all points evaluated at once.
//!
//! Stopping tests, checked after every iteration, in this order:
//! - **targets met**: a least-squares objective is zero (every one-sided target met) and
//!   the constraints hold;
//! - **KKT**: the constraints hold within `constraint_tolerance` and the projected gradient
//!   of the Lagrangian, `‖u − P[0,1](u − ∇L)‖∞`, is at most `kkt_tolerance`;
//! - **objective change**: an accepted step changed `φ` by at most
//!   `objective_tolerance · max(1, |φ|)`;
//! - **step**: the trust radius fell below `step_tolerance` (scaled units);
//! - **iteration limit**.
//!
//! Everything is deterministic: evaluations come back in a fixed order, and every sum
//! runs sequentially over them.

use super::problem::{Evaluation, Objective, Problem, Residual};
use super::qp::Model;

/// Solver settings (the TUNE block's keys of the same names).
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Iteration limit.
    pub max_iterations: usize,
    /// Stop when the trust radius is smaller than this (scaled units).
    pub step_tolerance: f64,
    /// Stop when an accepted step changes the merit by less than this, relatively.
    pub objective_tolerance: f64,
    /// Stop when the projected Lagrangian gradient is smaller than this.
    pub kkt_tolerance: f64,
    /// A constraint counts as met when `c ≤` this.
    pub constraint_tolerance: f64,
    /// Initial trust radius (scaled units, at most 1).
    pub trust_radius: f64,
    /// Finite-difference step (scaled units).
    pub fd_step: f64,
    /// Central differences (2n evaluations per gradient, error O(h²)) instead of forward
    /// ones (n evaluations, error O(h)).
    pub central: bool,
}

impl Default for Settings {
    /// 30 iterations, step 1e-3, objective 1e-6, KKT 1e-4, constraints 1e-4, radius 0.2,
    /// central differences with step 0.01.
    fn default() -> Self {
        Settings {
            max_iterations: 30,
            step_tolerance: 1e-3,
            objective_tolerance: 1e-6,
            kkt_tolerance: 1e-4,
            constraint_tolerance: 1e-4,
            trust_radius: 0.2,
            fd_step: 0.01,
            central: true,
        }
    }
}

/// Why the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Every one-sided target met and every constraint held.
    TargetsMet,
    /// First-order optimality within the tolerance.
    Kkt,
    /// The merit stopped changing.
    ObjectiveChange,
    /// The trust region shrank below the step tolerance.
    Step,
    /// The iteration limit was reached.
    MaxIterations,
}

impl Stop {
    /// A short description for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Stop::TargetsMet => "all targets met",
            Stop::Kkt => "KKT residual below tolerance",
            Stop::ObjectiveChange => "objective change below tolerance",
            Stop::Step => "trust radius below step tolerance",
            Stop::MaxIterations => "iteration limit reached",
        }
    }
}

/// One iteration, for progress and the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Iteration {
    /// 0 for the start point, then 1, 2, ...
    pub iteration: usize,
    /// The current (accepted) point, physical units.
    pub x: Vec<f64>,
    /// Objective at `x`.
    pub objective: f64,
    /// Largest constraint violation at `x`.
    pub max_violation: f64,
    /// Trust radius after this iteration.
    pub radius: f64,
    /// `‖d‖∞` of the trial step (0 at the start).
    pub step: f64,
    /// Actual over predicted merit decrease of the trial (NaN at the start).
    pub ratio: f64,
    /// Whether the trial was accepted.
    pub accepted: bool,
    /// Projected Lagrangian gradient at the point the step was computed from.
    pub kkt: f64,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Why the trial point could not be evaluated (a failed run, or varied
    /// function-block numbers out of order), when it could not; it was then rejected.
    pub failure: Option<String>,
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The best point, physical units.
    pub x: Vec<f64>,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Its objective.
    pub objective: f64,
    /// The start point's evaluation.
    pub start: Evaluation,
    /// Every iteration, starting with iteration 0.
    pub history: Vec<Iteration>,
    /// Why it stopped.
    pub stop: Stop,
    /// Problem evaluations made.
    pub evaluations: usize,
    /// Multipliers of the constraints from the last subproblem.
    pub multipliers: Vec<f64>,
}

impl Outcome {
    /// Whether every constraint holds within `tolerance` and every one-sided least-squares
    /// target is met within it (two-sided targets need not be exactly zero).
    pub fn feasible(&self, tolerance: f64) -> bool {
        let targets_met = match &self.evaluation.objective {
            Objective::LeastSquares(r) => r.iter().all(|r| !r.one_sided || r.value <= tolerance),
            Objective::Sum(_) => true,
        };
        targets_met && self.evaluation.max_violation() <= tolerance
    }
}

/// Why tuning could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum TuneError {
    /// The problem is malformed (bounds, start, objective kinds); the message says how.
    Invalid(String),
    /// The start point, or both sides of a finite difference, could not be evaluated.
    Evaluation(String),
    /// clarabel failed on a subproblem.
    Subproblem(String),
}

impl std::fmt::Display for TuneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TuneError::Invalid(m) => write!(f, "invalid tuning problem: {m}"),
            TuneError::Evaluation(m) => write!(f, "evaluation failed: {m}"),
            TuneError::Subproblem(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for TuneError {}

/// Local derivative information at one point.
struct Linearisation {
    /// Residual Jacobian (row-major, residuals × n) for least squares.
    jacobian: Vec<f64>,
    /// Objective gradient for a sum.
    gradient: Vec<f64>,
    /// Constraint Jacobian (row-major, constraints × n).
    constraints: Vec<f64>,
    /// Evaluations it took.
    evaluations: usize,
}

/// The scaling between physical `x` and `u ∈ [0, 1]`.
struct Scaling {
    lower: Vec<f64>,
    width: Vec<f64>,
}

impl Scaling {
    fn to_x(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(&self.lower)
            .zip(&self.width)
            .map(|((u, l), w)| l + u.clamp(0.0, 1.0) * w)
            .collect()
    }
}

/// The largest ℓ1 penalty the steering rule uses.
const MAX_PENALTY: f64 = 1e6;

/// Minimises `problem` from its start point; `progress` sees every iteration (0 first).
pub fn solve(
    problem: &dyn Problem,
    settings: &Settings,
    progress: &mut dyn FnMut(&Iteration),
) -> Result<Outcome, TuneError> {
    let params = problem.parameters();
    let n = params.len();
    if n == 0 {
        return Err(TuneError::Invalid("no parameters to vary".into()));
    }
    for p in params {
        if !(p.lower.is_finite() && p.upper.is_finite() && p.lower < p.upper) {
            return Err(TuneError::Invalid(format!(
                "`{}` needs finite bounds with lower < upper",
                p.name
            )));
        }
        if !(p.start >= p.lower && p.start <= p.upper) {
            return Err(TuneError::Invalid(format!(
                "`{}` starts at {} outside its bounds [{}, {}]",
                p.name, p.start, p.lower, p.upper
            )));
        }
    }
    let scaling = Scaling {
        lower: params.iter().map(|p| p.lower).collect(),
        width: params.iter().map(|p| p.upper - p.lower).collect(),
    };
    let mut evaluations = 0usize;
    let mut u: Vec<f64> = params
        .iter()
        .map(|p| (p.start - p.lower) / (p.upper - p.lower))
        .collect();
    let start = problem
        .evaluate_many(&[scaling.to_x(&u)])
        .pop()
        .unwrap_or_else(|| Err("no result".into()))
        .map_err(|e| TuneError::Evaluation(format!("at the start point: {e}")))?;
    evaluations += 1;
    let least_squares = matches!(start.objective, Objective::LeastSquares(_));
    let shape = Shape::of(&start);
    let mut current = start.clone();
    let mut lin = linearise(problem, &scaling, &u, &current, settings, &shape)?;
    evaluations += lin.evaluations;
    let mut hessian = identity(n, 1.0);
    if !least_squares {
        let g = lin.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        hessian = identity(n, g.max(1e-6));
    }
    let mut penalty = 10.0;
    let mut radius = settings.trust_radius.clamp(1e-6, 1.0);
    let mut multipliers = vec![0.0; current.constraints.len()];
    let mut history = vec![Iteration {
        iteration: 0,
        x: scaling.to_x(&u),
        objective: current.objective.value(),
        max_violation: current.max_violation(),
        radius,
        step: 0.0,
        ratio: f64::NAN,
        accepted: true,
        kkt: f64::NAN,
        evaluations,
        failure: None,
    }];
    progress(&history[0]);
    let mut stop = Stop::MaxIterations;
    for iteration in 1..=settings.max_iterations {
        let (h, g, one_r, one_j) = smooth_model(&current, &lin, &hessian, n);
        let lower: Vec<f64> = u.iter().map(|u| (-radius).max(-u)).collect();
        let upper: Vec<f64> = u.iter().map(|u| radius.min(1.0 - u)).collect();
        // Steering rule for the penalty: raise it (×10) until the step achieves at least
        // 90 % of the reduction in linearised violation that any step in the trust region
        // could achieve (found with a very large penalty). Raising it only when needed
        // keeps the merit from being dominated by curvature of the constraints.
        let model_at = |penalty: f64| Model {
            n,
            hessian: &h,
            gradient: &g,
            one_sided: (&one_r, &one_j),
            constraints: (&current.constraints, &lin.constraints),
            penalty,
            lower: &lower,
            upper: &upper,
        };
        let mut model = model_at(penalty);
        let mut step = model.solve().map_err(TuneError::Subproblem)?;
        let v0 = linear_violation(&current.constraints, &lin.constraints, &vec![0.0; n], n);
        let mut v = linear_violation(&current.constraints, &lin.constraints, &step.d, n);
        if v > settings.constraint_tolerance && penalty < MAX_PENALTY {
            let best = model_at(MAX_PENALTY)
                .solve()
                .map_err(TuneError::Subproblem)?;
            let v_min = linear_violation(&current.constraints, &lin.constraints, &best.d, n);
            while v > v_min + 0.1 * (v0 - v_min) + 1e-12 && penalty < MAX_PENALTY {
                penalty *= 10.0;
                model = model_at(penalty);
                step = model.solve().map_err(TuneError::Subproblem)?;
                v = linear_violation(&current.constraints, &lin.constraints, &step.d, n);
            }
        }
        multipliers.clone_from(&step.multipliers);
        let mut full_gradient = g.clone();
        for (i, r) in one_r.iter().enumerate() {
            for k in 0..n {
                full_gradient[k] += r.max(0.0) * one_j[i * n + k];
            }
        }
        let kkt = kkt_residual(&u, &full_gradient, &lin.constraints, &step.multipliers, n);
        let merit_here = merit(&current, penalty);
        let predicted = model.value(&vec![0.0; n]) - model.value(&step.d);
        let step_norm = step.d.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let feasible_here = current.max_violation() <= settings.constraint_tolerance;
        if feasible_here && kkt <= settings.kkt_tolerance {
            stop = Stop::Kkt;
            break;
        }
        if predicted <= 1e-14 * merit_here.abs().max(1.0) {
            // The model sees no descent inside the trust region: first-order stationary
            // for the merit (possibly an infeasible compromise).
            stop = Stop::Kkt;
            break;
        }
        let trial_u: Vec<f64> = u.iter().zip(&step.d).map(|(u, d)| snap(u + d)).collect();
        let trial = problem
            .evaluate_many(&[scaling.to_x(&trial_u)])
            .pop()
            .unwrap_or_else(|| Err("no result".into()));
        evaluations += 1;
        let failure = trial.as_ref().err().cloned();
        let mut trial = trial.ok().filter(|t| shape.matches(t));
        let mut ratio = match &trial {
            Some(t) => (merit_here - merit(t, penalty)) / predicted,
            None => f64::NEG_INFINITY,
        };
        let mut trial_u = trial_u;
        // Second-order correction (the Maratos effect): when a step is rejected, re-solve
        // with the constraints linearised through their values at the trial point,
        // `c(u + d) + G (d' − d) ≤ 0`, and try `u + d'` once.
        if ratio < 0.1
            && let Some(t) = &trial
            && !t.constraints.is_empty()
        {
            let shifted: Vec<f64> = t
                .constraints
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    c - lin.constraints[i * n..(i + 1) * n]
                        .iter()
                        .zip(&step.d)
                        .map(|(a, b)| a * b)
                        .sum::<f64>()
                })
                .collect();
            let corrected = Model {
                constraints: (&shifted, &lin.constraints),
                ..model_at(penalty)
            }
            .solve()
            .map_err(TuneError::Subproblem)?;
            let soc_u: Vec<f64> = u
                .iter()
                .zip(&corrected.d)
                .map(|(u, d)| snap(u + d))
                .collect();
            let soc = problem
                .evaluate_many(&[scaling.to_x(&soc_u)])
                .pop()
                .unwrap_or_else(|| Err("no result".into()));
            evaluations += 1;
            if let Ok(e) = soc
                && shape.matches(&e)
            {
                let soc_ratio = (merit_here - merit(&e, penalty)) / predicted;
                if soc_ratio >= 0.1 {
                    ratio = soc_ratio;
                    trial = Some(e);
                    trial_u = soc_u;
                }
            }
        }
        let accepted = ratio >= 0.1;
        if ratio < 0.25 {
            radius = 0.25 * step_norm.max(1e-12).min(radius);
        } else if ratio > 0.75 && step_norm >= 0.99 * radius {
            radius = (2.0 * radius).min(1.0);
        }
        let mut change = f64::INFINITY;
        if let (true, Some(t)) = (accepted, trial) {
            change = (merit_here - merit(&t, penalty)).abs();
            let new_lin = linearise(problem, &scaling, &trial_u, &t, settings, &shape)?;
            evaluations += new_lin.evaluations;
            if !least_squares {
                let grad_l = |lin: &Linearisation| {
                    lagrangian_gradient(&lin.gradient, &lin.constraints, &step.multipliers, n)
                };
                let s: Vec<f64> = trial_u.iter().zip(&u).map(|(a, b)| a - b).collect();
                let y: Vec<f64> = grad_l(&new_lin)
                    .iter()
                    .zip(grad_l(&lin))
                    .map(|(a, b)| a - b)
                    .collect();
                damped_bfgs(&mut hessian, &s, &y, n);
            }
            u = trial_u;
            current = t;
            lin = new_lin;
        }
        let record = Iteration {
            iteration,
            x: scaling.to_x(&u),
            objective: current.objective.value(),
            max_violation: current.max_violation(),
            radius,
            step: step_norm,
            ratio,
            accepted,
            kkt,
            evaluations,
            failure,
        };
        progress(&record);
        history.push(record);
        let feasible = current.max_violation() <= settings.constraint_tolerance;
        if least_squares && feasible && current.objective.value() == 0.0 {
            stop = Stop::TargetsMet;
            break;
        }
        if accepted
            && change <= settings.objective_tolerance * merit(&current, penalty).abs().max(1.0)
        {
            stop = Stop::ObjectiveChange;
            break;
        }
        if radius < settings.step_tolerance {
            stop = Stop::Step;
            break;
        }
    }
    Ok(Outcome {
        x: scaling.to_x(&u),
        objective: current.objective.value(),
        evaluation: current,
        start,
        history,
        stop,
        evaluations,
        multipliers,
    })
}

/// The sizes every evaluation must share.
struct Shape {
    residuals: Option<Vec<bool>>,
    constraints: usize,
}

impl Shape {
    fn of(e: &Evaluation) -> Self {
        Shape {
            residuals: match &e.objective {
                Objective::LeastSquares(r) => Some(r.iter().map(|r| r.one_sided).collect()),
                Objective::Sum(_) => None,
            },
            constraints: e.constraints.len(),
        }
    }

    fn matches(&self, e: &Evaluation) -> bool {
        let residuals = match &e.objective {
            Objective::LeastSquares(r) => Some(r.iter().map(|r| r.one_sided).collect()),
            Objective::Sum(_) => None,
        };
        residuals == self.residuals && e.constraints.len() == self.constraints
    }
}

/// `u` clamped to `[0, 1]`, and onto a bound when within 1e-9 of it: interior-point steps
/// stop a hair short of an active bound, which would otherwise print as `0.000001`.
fn snap(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    if u < 1e-9 {
        0.0
    } else if u > 1.0 - 1e-9 {
        1.0
    } else {
        u
    }
}

fn merit(e: &Evaluation, penalty: f64) -> f64 {
    e.objective.value() + penalty * e.constraints.iter().map(|c| c.max(0.0)).sum::<f64>()
}

fn identity(n: usize, scale: f64) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = scale;
    }
    m
}

/// Finite differences at `u`, every point in one batch: central (`u ± h`, one-sided
/// where a side would leave `[0, 1]`) or forward (backward at the upper bound). A failed
/// side is replaced by the other one.
fn linearise(
    problem: &dyn Problem,
    scaling: &Scaling,
    u: &[f64],
    here: &Evaluation,
    settings: &Settings,
    shape: &Shape,
) -> Result<Linearisation, TuneError> {
    let n = u.len();
    let h = settings.fd_step;
    // Per parameter: the offsets tried, one or two of +h, −h.
    let offsets: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            let up = u[k] + h <= 1.0;
            let down = u[k] - h >= 0.0;
            match (settings.central, up, down) {
                (true, true, true) => vec![h, -h],
                (_, true, _) => vec![h],
                _ => vec![-h],
            }
        })
        .collect();
    let point = |k: usize, offset: f64| {
        let mut v = u.to_vec();
        v[k] += offset;
        scaling.to_x(&v)
    };
    let points: Vec<Vec<f64>> = offsets
        .iter()
        .enumerate()
        .flat_map(|(k, o)| o.iter().map(move |&off| point(k, off)))
        .collect();
    let mut results = problem.evaluate_many(&points).into_iter();
    let values = |e: &Evaluation| -> Vec<f64> {
        let mut v: Vec<f64> = match &e.objective {
            Objective::LeastSquares(r) => r.iter().map(|r: &Residual| r.value).collect(),
            Objective::Sum(v) => vec![*v],
        };
        v.extend_from_slice(&e.constraints);
        v
    };
    let v0 = values(here);
    let mut evaluations = points.len();
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(n);
    for (k, o) in offsets.iter().enumerate() {
        let mut sides: Vec<(f64, Vec<f64>)> = Vec::new();
        let mut failure = None;
        for &off in o {
            match results.next() {
                Some(Ok(e)) if shape.matches(&e) => sides.push((off, values(&e))),
                Some(Ok(_)) => {
                    return Err(TuneError::Invalid(
                        "evaluations returned different numbers of values".into(),
                    ));
                }
                Some(Err(e)) => failure = Some(e),
                None => failure = Some("no result".into()),
            }
        }
        if sides.is_empty() {
            // Try the other side once.
            let off = -o[0];
            evaluations += 1;
            match problem.evaluate_many(&[point(k, off)]).pop() {
                Some(Ok(e)) if shape.matches(&e) => sides.push((off, values(&e))),
                _ => {
                    return Err(TuneError::Evaluation(format!(
                        "finite difference of `{}`: {}",
                        problem.parameters()[k].name,
                        failure.unwrap_or_default()
                    )));
                }
            }
        }
        let column = match sides.as_slice() {
            [(a, va), (b, vb)] => va.iter().zip(vb).map(|(x, y)| (x - y) / (a - b)).collect(),
            [(a, va), ..] => va.iter().zip(&v0).map(|(x, y)| (x - y) / a).collect(),
            [] => unreachable!("at least one side was evaluated"),
        };
        columns.push(column);
    }
    let rows = v0.len();
    let n_objective = rows - here.constraints.len();
    let mut jacobian = vec![0.0; n_objective * n];
    let mut constraints = vec![0.0; here.constraints.len() * n];
    for (k, column) in columns.iter().enumerate() {
        for (i, d) in column.iter().enumerate() {
            if i < n_objective {
                jacobian[i * n + k] = *d;
            } else {
                constraints[(i - n_objective) * n + k] = *d;
            }
        }
    }
    let gradient = if shape.residuals.is_none() {
        jacobian[..n].to_vec()
    } else {
        Vec::new()
    };
    Ok(Linearisation {
        jacobian,
        gradient,
        constraints,
        evaluations,
    })
}

/// The smooth part of the model: Hessian, gradient, and the one-sided residual rows.
fn smooth_model(
    e: &Evaluation,
    lin: &Linearisation,
    bfgs: &[f64],
    n: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    match &e.objective {
        Objective::Sum(_) => (bfgs.to_vec(), lin.gradient.clone(), Vec::new(), Vec::new()),
        Objective::LeastSquares(residuals) => {
            let mut h = vec![0.0; n * n];
            let mut g = vec![0.0; n];
            let (mut one_r, mut one_j) = (Vec::new(), Vec::new());
            for (i, r) in residuals.iter().enumerate() {
                let row = &lin.jacobian[i * n..(i + 1) * n];
                if r.one_sided {
                    one_r.push(r.value);
                    one_j.extend_from_slice(row);
                } else {
                    for a in 0..n {
                        g[a] += r.value * row[a];
                        for b in 0..n {
                            h[a * n + b] += row[a] * row[b];
                        }
                    }
                }
            }
            (h, g, one_r, one_j)
        }
    }
}

/// `Σ max(0, c + G d)`.
fn linear_violation(c: &[f64], g: &[f64], d: &[f64], n: usize) -> f64 {
    c.iter()
        .enumerate()
        .map(|(i, ci)| {
            let gd: f64 = g[i * n..(i + 1) * n]
                .iter()
                .zip(d)
                .map(|(a, b)| a * b)
                .sum();
            (ci + gd).max(0.0)
        })
        .sum()
}

fn lagrangian_gradient(grad: &[f64], g: &[f64], lambda: &[f64], n: usize) -> Vec<f64> {
    let mut out = grad.to_vec();
    out.resize(n, 0.0);
    for (i, l) in lambda.iter().enumerate() {
        for k in 0..n {
            out[k] += l * g[i * n + k];
        }
    }
    out
}

/// `‖u − P[0,1](u − ∇L)‖∞`: zero exactly at a KKT point of the bound-constrained
/// Lagrangian.
fn kkt_residual(u: &[f64], grad: &[f64], g: &[f64], lambda: &[f64], n: usize) -> f64 {
    let gl = lagrangian_gradient(grad, g, lambda, n);
    u.iter()
        .zip(&gl)
        .map(|(u, gl)| (u - (u - gl).clamp(0.0, 1.0)).abs())
        .fold(0.0, f64::max)
}

/// Powell's damped BFGS update of `b` with step `s` and gradient change `y`, which keeps
/// `b` positive definite on nonconvex problems.
fn damped_bfgs(b: &mut [f64], s: &[f64], y: &[f64], n: usize) {
    let bs: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| b[i * n + j] * s[j]).sum())
        .collect();
    let sbs: f64 = s.iter().zip(&bs).map(|(a, b)| a * b).sum();
    let sy: f64 = s.iter().zip(y).map(|(a, b)| a * b).sum();
    if sbs <= 1e-300 {
        return;
    }
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r: Vec<f64> = (0..n)
        .map(|i| theta * y[i] + (1.0 - theta) * bs[i])
        .collect();
    let sr: f64 = s.iter().zip(&r).map(|(a, b)| a * b).sum();
    if sr <= 1e-300 {
        return;
    }
    for i in 0..n {
        for j in 0..n {
            b[i * n + j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
        }
    }
}
