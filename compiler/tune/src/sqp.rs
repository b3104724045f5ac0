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

use super::problem::{
    Evaluation, EvaluationError, NoResult, Objective, Parameter, Problem, Residual,
};
use super::qp::{Model, QpError, Step as QpStep};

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
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// The problem has no parameters.
    #[error("invalid tuning problem: no parameters to vary")]
    NoParameters,
    /// A parameter's bounds are not finite or not increasing.
    #[error("invalid tuning problem: `{name}` needs finite bounds with lower < upper")]
    Bounds {
        /// The parameter.
        name: String,
    },
    /// A parameter starts outside its bounds.
    #[error(
        "invalid tuning problem: `{name}` starts at {start} outside its bounds [{lower}, {upper}]"
    )]
    StartOutsideBounds {
        /// The parameter.
        name: String,
        /// Its start value.
        start: f64,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// Two evaluations returned different numbers of residuals or constraints.
    #[error("invalid tuning problem: evaluations returned different numbers of values")]
    ShapeChanged,
    /// The start point could not be evaluated.
    #[error("evaluation failed: at the start point: {0}")]
    StartPoint(EvaluationError),
    /// Neither side of a parameter's finite difference could be evaluated.
    #[error("evaluation failed: finite difference of `{parameter}`: {cause}")]
    FiniteDifference {
        /// The parameter.
        parameter: String,
        /// Why the last side tried failed.
        cause: EvaluationError,
    },
    /// clarabel failed on a subproblem.
    #[error(transparent)]
    Subproblem(#[from] QpError),
}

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
    fn of(params: &[Parameter]) -> Self {
        Scaling {
            lower: params.iter().map(|p| p.lower).collect(),
            width: params.iter().map(|p| p.upper - p.lower).collect(),
        }
    }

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
    validate(params)?;
    let scaling = Scaling::of(params);
    let u: Vec<f64> = params
        .iter()
        .map(|p| (p.start - p.lower) / (p.upper - p.lower))
        .collect();
    let start = evaluate_at(problem, &scaling.to_x(&u)).map_err(TuneError::StartPoint)?;
    let mut solver = Solver::new(problem, settings, scaling, u, start.clone())?;
    let mut history = vec![solver.start_record()];
    progress(&history[0]);
    let mut stop = Stop::MaxIterations;
    for iteration in 1..=settings.max_iterations {
        let (record, accepted, change) = match solver.iterate(iteration)? {
            Iterated::Stopped(s) => {
                stop = s;
                break;
            }
            Iterated::Stepped {
                record,
                accepted,
                change,
            } => (record, accepted, change),
        };
        progress(&record);
        history.push(record);
        if let Some(s) = solver.converged(accepted, change) {
            stop = s;
            break;
        }
    }
    Ok(solver.outcome(start, history, stop))
}

/// `Err` when there is nothing to vary or a parameter's bounds or start are unusable.
fn validate(params: &[Parameter]) -> Result<(), TuneError> {
    if params.is_empty() {
        return Err(TuneError::NoParameters);
    }
    for p in params {
        if !(p.lower.is_finite() && p.upper.is_finite() && p.lower < p.upper) {
            return Err(TuneError::Bounds {
                name: p.name.clone(),
            });
        }
        if !(p.start >= p.lower && p.start <= p.upper) {
            return Err(TuneError::StartOutsideBounds {
                name: p.name.clone(),
                start: p.start,
                lower: p.lower,
                upper: p.upper,
            });
        }
    }
    Ok(())
}

/// Evaluates one physical point (through `evaluate_many`, which problems parallelise).
fn evaluate_at(problem: &dyn Problem, x: &[f64]) -> Result<Evaluation, EvaluationError> {
    problem
        .evaluate_many(&[x.to_vec()])
        .pop()
        .unwrap_or_else(|| Err(NoResult.into()))
}

/// What one iteration did: stopped before trying a step, or tried one.
enum Iterated {
    /// The current point is stationary (KKT, or no model descent).
    Stopped(Stop),
    /// A trial was evaluated and accepted or rejected.
    Stepped {
        /// The iteration's record.
        record: Iteration,
        /// Whether the trial was accepted.
        accepted: bool,
        /// The merit change of an accepted step (infinite otherwise).
        change: f64,
    },
}

/// The trust-region box on the step `d`: `[0, 1] ∩ [u − Δ, u + Δ]` shifted to `u`.
struct TrustBox {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl TrustBox {
    fn around(u: &[f64], radius: f64) -> Self {
        TrustBox {
            lower: u.iter().map(|u| (-radius).max(-u)).collect(),
            upper: u.iter().map(|u| radius.min(1.0 - u)).collect(),
        }
    }
}

/// A trial point: where, its evaluation when it could be evaluated (and has the right
/// shape), the merit ratio, and why it could not be evaluated.
struct Trial {
    u: Vec<f64>,
    evaluation: Option<Evaluation>,
    ratio: f64,
    failure: Option<String>,
}

/// The solver's state between iterations.
struct Solver<'a> {
    problem: &'a dyn Problem,
    settings: &'a Settings,
    scaling: Scaling,
    shape: Shape,
    least_squares: bool,
    /// The current point (scaled) and its evaluation and linearisation.
    u: Vec<f64>,
    current: Evaluation,
    lin: Linearisation,
    /// The damped-BFGS Hessian of the Lagrangian (weighted sums only).
    hessian: Vec<f64>,
    penalty: f64,
    radius: f64,
    multipliers: Vec<f64>,
    evaluations: usize,
}

impl<'a> Solver<'a> {
    /// The state at the evaluated start point: its linearisation, an identity Hessian
    /// scaled to the gradient, penalty 10 and the settings' trust radius.
    fn new(
        problem: &'a dyn Problem,
        settings: &'a Settings,
        scaling: Scaling,
        u: Vec<f64>,
        start: Evaluation,
    ) -> Result<Self, TuneError> {
        let n = u.len();
        let least_squares = matches!(start.objective, Objective::LeastSquares(_));
        let shape = Shape::of(&start);
        let lin = linearise(problem, &scaling, &u, &start, settings, &shape)?;
        let mut hessian = identity(n, 1.0);
        if !least_squares {
            let g = lin.gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            hessian = identity(n, g.max(1e-6));
        }
        Ok(Solver {
            problem,
            settings,
            scaling,
            shape,
            least_squares,
            multipliers: vec![0.0; start.constraints.len()],
            evaluations: 1 + lin.evaluations,
            u,
            current: start,
            lin,
            hessian,
            penalty: 10.0,
            radius: settings.trust_radius.clamp(1e-6, 1.0),
        })
    }

    fn n(&self) -> usize {
        self.u.len()
    }

    /// Iteration 0: the start point.
    fn start_record(&self) -> Iteration {
        self.record(0, 0.0, f64::NAN, true, f64::NAN, None)
    }

    /// The record of an iteration at the current point.
    fn record(
        &self,
        iteration: usize,
        step: f64,
        ratio: f64,
        accepted: bool,
        kkt: f64,
        failure: Option<String>,
    ) -> Iteration {
        Iteration {
            iteration,
            x: self.scaling.to_x(&self.u),
            objective: self.current.objective.value(),
            max_violation: self.current.max_violation(),
            radius: self.radius,
            step,
            ratio,
            accepted,
            kkt,
            evaluations: self.evaluations,
            failure,
        }
    }

    /// The QP model at the current point with `penalty`.
    fn model<'m>(&'m self, smooth: &'m Smooth, region: &'m TrustBox, penalty: f64) -> Model<'m> {
        Model {
            n: self.n(),
            hessian: &smooth.hessian,
            gradient: &smooth.gradient,
            one_sided: (&smooth.one_sided, &smooth.one_sided_rows),
            constraints: (&self.current.constraints, &self.lin.constraints),
            penalty,
            lower: &region.lower,
            upper: &region.upper,
        }
    }

    /// One iteration: the steered QP step, the stationarity tests, the trial (with a
    /// second-order correction when rejected), the radius update and, on acceptance, the
    /// move.
    fn iterate(&mut self, iteration: usize) -> Result<Iterated, TuneError> {
        let n = self.n();
        let smooth = smooth_model(&self.current, &self.lin, &self.hessian, n);
        let region = TrustBox::around(&self.u, self.radius);
        let step = self.steered_step(&smooth, &region)?;
        self.multipliers.clone_from(&step.multipliers);
        let kkt = self.kkt(&smooth, &step);
        let merit_here = merit(&self.current, self.penalty);
        let model = self.model(&smooth, &region, self.penalty);
        let predicted = model.value(&vec![0.0; n]) - model.value(&step.d);
        let step_norm = step.d.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let feasible_here = self.current.max_violation() <= self.settings.constraint_tolerance;
        if feasible_here && kkt <= self.settings.kkt_tolerance {
            return Ok(Iterated::Stopped(Stop::Kkt));
        }
        if predicted <= 1e-14 * merit_here.abs().max(1.0) {
            // The model sees no descent inside the trust region: first-order stationary
            // for the merit (possibly an infeasible compromise).
            return Ok(Iterated::Stopped(Stop::Kkt));
        }
        let mut trial = self.trial(&step.d, merit_here, predicted);
        if trial.ratio < 0.1 {
            self.second_order_correction(
                &mut trial, &smooth, &region, &step, merit_here, predicted,
            )?;
        }
        let accepted = trial.ratio >= 0.1;
        self.update_radius(trial.ratio, step_norm);
        let ratio = trial.ratio;
        let failure = trial.failure.take();
        let mut change = f64::INFINITY;
        if let (true, Some(t)) = (accepted, trial.evaluation) {
            change = (merit_here - merit(&t, self.penalty)).abs();
            self.accept(trial.u, t, &step.multipliers)?;
        }
        Ok(Iterated::Stepped {
            record: self.record(iteration, step_norm, ratio, accepted, kkt, failure),
            accepted,
            change,
        })
    }

    /// The QP step with the penalty raised by the steering rule: ×10 until the step
    /// achieves at least 90 % of the reduction in linearised violation that any step in
    /// the trust region could achieve (found with a very large penalty). Raising it only
    /// when needed keeps the merit from being dominated by curvature of the constraints.
    fn steered_step(&mut self, smooth: &Smooth, region: &TrustBox) -> Result<QpStep, TuneError> {
        let n = self.n();
        let (c, g) = (&self.current.constraints, &self.lin.constraints);
        let mut step = self.model(smooth, region, self.penalty).solve()?;
        let v0 = linear_violation(c, g, &vec![0.0; n], n);
        let mut v = linear_violation(c, g, &step.d, n);
        if v > self.settings.constraint_tolerance && self.penalty < MAX_PENALTY {
            let best = self.model(smooth, region, MAX_PENALTY).solve()?;
            let v_min = linear_violation(c, g, &best.d, n);
            let mut penalty = self.penalty;
            while v > v_min + 0.1 * (v0 - v_min) + 1e-12 && penalty < MAX_PENALTY {
                penalty *= 10.0;
                step = self.model(smooth, region, penalty).solve()?;
                v = linear_violation(c, g, &step.d, n);
            }
            self.penalty = penalty;
        }
        Ok(step)
    }

    /// The projected Lagrangian gradient at the current point, one-sided residuals that
    /// are active included.
    fn kkt(&self, smooth: &Smooth, step: &QpStep) -> f64 {
        let n = self.n();
        let mut full_gradient = smooth.gradient.clone();
        let rows = smooth.one_sided_rows.chunks(n);
        for (r, row) in smooth.one_sided.iter().zip(rows) {
            for (g, j) in full_gradient.iter_mut().zip(row) {
                *g += r.max(0.0) * j;
            }
        }
        kkt_residual(
            &self.u,
            &full_gradient,
            &self.lin.constraints,
            &step.multipliers,
            n,
        )
    }

    /// Evaluates `u + d` (snapped onto the bounds) and its ratio of actual to
    /// `predicted` merit decrease; a point that cannot be evaluated has ratio −∞.
    fn trial(&mut self, d: &[f64], merit_here: f64, predicted: f64) -> Trial {
        let u: Vec<f64> = self.u.iter().zip(d).map(|(u, d)| snap(u + d)).collect();
        let result = evaluate_at(self.problem, &self.scaling.to_x(&u));
        self.evaluations += 1;
        let failure = result.as_ref().err().map(ToString::to_string);
        let evaluation = result.ok().filter(|t| self.shape.matches(t));
        let ratio = match &evaluation {
            Some(t) => (merit_here - merit(t, self.penalty)) / predicted,
            None => f64::NEG_INFINITY,
        };
        Trial {
            u,
            evaluation,
            ratio,
            failure,
        }
    }

    /// Second-order correction (the Maratos effect): when a step is rejected, re-solve
    /// with the constraints linearised through their values at the trial point,
    /// `c(u + d) + G (d' − d) ≤ 0`, and try `u + d'` once; it replaces the trial when
    /// it would be accepted.
    fn second_order_correction(
        &mut self,
        trial: &mut Trial,
        smooth: &Smooth,
        region: &TrustBox,
        step: &QpStep,
        merit_here: f64,
        predicted: f64,
    ) -> Result<(), TuneError> {
        let Some(t) = trial
            .evaluation
            .as_ref()
            .filter(|t| !t.constraints.is_empty())
        else {
            return Ok(());
        };
        let n = self.n();
        let shifted: Vec<f64> = t
            .constraints
            .iter()
            .enumerate()
            .map(|(i, c)| {
                c - self.lin.constraints[i * n..(i + 1) * n]
                    .iter()
                    .zip(&step.d)
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
            })
            .collect();
        let corrected = Model {
            constraints: (&shifted, &self.lin.constraints),
            ..self.model(smooth, region, self.penalty)
        }
        .solve()?;
        let soc_u: Vec<f64> = (self.u.iter())
            .zip(&corrected.d)
            .map(|(u, d)| snap(u + d))
            .collect();
        let soc = evaluate_at(self.problem, &self.scaling.to_x(&soc_u));
        self.evaluations += 1;
        if let Ok(e) = soc
            && self.shape.matches(&e)
        {
            let soc_ratio = (merit_here - merit(&e, self.penalty)) / predicted;
            if soc_ratio >= 0.1 {
                trial.ratio = soc_ratio;
                trial.evaluation = Some(e);
                trial.u = soc_u;
            }
        }
        Ok(())
    }

    /// Shrinks the radius after a poor step, grows it after a good one at the boundary.
    fn update_radius(&mut self, ratio: f64, step_norm: f64) {
        if ratio < 0.25 {
            self.radius = 0.25 * step_norm.max(1e-12).min(self.radius);
        } else if ratio > 0.75 && step_norm >= 0.99 * self.radius {
            self.radius = (2.0 * self.radius).min(1.0);
        }
    }

    /// Moves to the accepted trial `u`: linearises there and, for a weighted sum,
    /// updates the BFGS Hessian with the Lagrangian gradients at `multipliers`.
    fn accept(
        &mut self,
        u: Vec<f64>,
        evaluation: Evaluation,
        multipliers: &[f64],
    ) -> Result<(), TuneError> {
        let n = self.n();
        let new_lin = linearise(
            self.problem,
            &self.scaling,
            &u,
            &evaluation,
            self.settings,
            &self.shape,
        )?;
        self.evaluations += new_lin.evaluations;
        if !self.least_squares {
            let grad_l = |lin: &Linearisation| {
                lagrangian_gradient(&lin.gradient, &lin.constraints, multipliers, n)
            };
            let s: Vec<f64> = u.iter().zip(&self.u).map(|(a, b)| a - b).collect();
            let y: Vec<f64> = grad_l(&new_lin)
                .iter()
                .zip(grad_l(&self.lin))
                .map(|(a, b)| a - b)
                .collect();
            damped_bfgs(&mut self.hessian, &s, &y, n);
        }
        self.u = u;
        self.current = evaluation;
        self.lin = new_lin;
        Ok(())
    }

    /// The stopping tests after an iteration: targets met, objective change, step.
    fn converged(&self, accepted: bool, change: f64) -> Option<Stop> {
        let settings = self.settings;
        let feasible = self.current.max_violation() <= settings.constraint_tolerance;
        if self.least_squares && feasible && self.current.objective.value() == 0.0 {
            return Some(Stop::TargetsMet);
        }
        if accepted
            && change
                <= settings.objective_tolerance * merit(&self.current, self.penalty).abs().max(1.0)
        {
            return Some(Stop::ObjectiveChange);
        }
        (self.radius < settings.step_tolerance).then_some(Stop::Step)
    }

    /// The result at the current point.
    fn outcome(self, start: Evaluation, history: Vec<Iteration>, stop: Stop) -> Outcome {
        Outcome {
            x: self.scaling.to_x(&self.u),
            objective: self.current.objective.value(),
            evaluation: self.current,
            start,
            history,
            stop,
            evaluations: self.evaluations,
            multipliers: self.multipliers,
        }
    }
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
    let differences = Differences {
        problem,
        scaling,
        u,
        shape,
    };
    let offsets = differences.offsets(settings);
    let points: Vec<Vec<f64>> = offsets
        .iter()
        .enumerate()
        .flat_map(|(k, o)| o.iter().map(move |&off| differences.point(k, off)))
        .collect();
    let mut results = problem.evaluate_many(&points).into_iter();
    let v0 = values(here);
    let mut evaluations = points.len();
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(n);
    for (k, o) in offsets.iter().enumerate() {
        let sides = differences.sides(k, o, &mut results, &mut evaluations)?;
        let column = match sides.as_slice() {
            [(a, va), (b, vb)] => va.iter().zip(vb).map(|(x, y)| (x - y) / (a - b)).collect(),
            [(a, va), ..] => va.iter().zip(&v0).map(|(x, y)| (x - y) / a).collect(),
            [] => unreachable!("at least one side was evaluated"),
        };
        columns.push(column);
    }
    let n_objective = v0.len() - here.constraints.len();
    let (jacobian, constraints) = split_rows(&columns, n_objective, here.constraints.len(), n);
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

/// The differenced values of an evaluation: residuals (or the sum), then constraints.
fn values(e: &Evaluation) -> Vec<f64> {
    let mut v: Vec<f64> = match &e.objective {
        Objective::LeastSquares(r) => r.iter().map(|r: &Residual| r.value).collect(),
        Objective::Sum(v) => vec![*v],
    };
    v.extend_from_slice(&e.constraints);
    v
}

/// The columns of derivatives (one per parameter) as two row-major Jacobians `× n`:
/// the first `n_objective` rows (objective) and the `n_constraints` after them.
fn split_rows(
    columns: &[Vec<f64>],
    n_objective: usize,
    n_constraints: usize,
    n: usize,
) -> (Vec<f64>, Vec<f64>) {
    let mut jacobian = vec![0.0; n_objective * n];
    let mut constraints = vec![0.0; n_constraints * n];
    for (k, column) in columns.iter().enumerate() {
        for (i, d) in column.iter().enumerate() {
            if i < n_objective {
                jacobian[i * n + k] = *d;
            } else {
                constraints[(i - n_objective) * n + k] = *d;
            }
        }
    }
    (jacobian, constraints)
}

/// The finite-difference points around `u`.
#[derive(Clone, Copy)]
struct Differences<'a> {
    problem: &'a dyn Problem,
    scaling: &'a Scaling,
    u: &'a [f64],
    shape: &'a Shape,
}

impl Differences<'_> {
    /// Per parameter: the offsets tried, one or two of +h, −h.
    fn offsets(&self, settings: &Settings) -> Vec<Vec<f64>> {
        let h = settings.fd_step;
        (0..self.u.len())
            .map(|k| {
                let up = self.u[k] + h <= 1.0;
                let down = self.u[k] - h >= 0.0;
                match (settings.central, up, down) {
                    (true, true, true) => vec![h, -h],
                    (_, true, _) => vec![h],
                    _ => vec![-h],
                }
            })
            .collect()
    }

    /// The physical point `u` with parameter `k` moved by `offset`.
    fn point(&self, k: usize, offset: f64) -> Vec<f64> {
        let mut v = self.u.to_vec();
        v[k] += offset;
        self.scaling.to_x(&v)
    }

    /// The evaluated sides `(offset, values)` of parameter `k`, read from the batch
    /// `results` at `offsets`; when every side failed, the other side is tried once
    /// (counted in `evaluations`).
    fn sides(
        &self,
        k: usize,
        offsets: &[f64],
        results: &mut impl Iterator<Item = Result<Evaluation, EvaluationError>>,
        evaluations: &mut usize,
    ) -> Result<Vec<(f64, Vec<f64>)>, TuneError> {
        let mut sides: Vec<(f64, Vec<f64>)> = Vec::new();
        let mut failure: Option<EvaluationError> = None;
        for &off in offsets {
            match results.next() {
                Some(Ok(e)) if self.shape.matches(&e) => sides.push((off, values(&e))),
                Some(Ok(_)) => return Err(TuneError::ShapeChanged),
                Some(Err(e)) => failure = Some(e),
                None => failure = Some(NoResult.into()),
            }
        }
        if sides.is_empty() {
            // Try the other side once.
            let off = -offsets[0];
            *evaluations += 1;
            match self.problem.evaluate_many(&[self.point(k, off)]).pop() {
                Some(Ok(e)) if self.shape.matches(&e) => sides.push((off, values(&e))),
                _ => {
                    return Err(TuneError::FiniteDifference {
                        parameter: self.problem.parameters()[k].name.clone(),
                        cause: failure.unwrap_or_else(|| NoResult.into()),
                    });
                }
            }
        }
        Ok(sides)
    }
}

/// The smooth part of the model.
struct Smooth {
    /// Its Hessian (row-major `n × n`): Gauss-Newton `JᵀJ` of the two-sided residuals,
    /// or the BFGS Hessian of a sum.
    hessian: Vec<f64>,
    /// Its gradient.
    gradient: Vec<f64>,
    /// The one-sided residuals, modelled apart as `max(0, r + J d)`.
    one_sided: Vec<f64>,
    /// Their Jacobian rows (row-major).
    one_sided_rows: Vec<f64>,
}

/// The smooth part of the model: Hessian, gradient, and the one-sided residual rows.
fn smooth_model(e: &Evaluation, lin: &Linearisation, bfgs: &[f64], n: usize) -> Smooth {
    match &e.objective {
        Objective::Sum(_) => Smooth {
            hessian: bfgs.to_vec(),
            gradient: lin.gradient.clone(),
            one_sided: Vec::new(),
            one_sided_rows: Vec::new(),
        },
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
            Smooth {
                hessian: h,
                gradient: g,
                one_sided: one_r,
                one_sided_rows: one_j,
            }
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
