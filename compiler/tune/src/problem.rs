//! What the optimiser sees: bounded parameters in, objective and constraint values out.
//!
//! The SQP solver ([`super::sqp`]) knows nothing about cars. Any [`Problem`] can be tuned:
//! the experiment tuner ([`super::experiment`]) is one, an analytic test function is
//! another, which is how the solver itself is tested against known optima.

use rayon::prelude::*;

/// One tuned parameter, in its physical (SI) units.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The name reports use (`fuzzy_pid.ALPHA.P`).
    pub name: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound (greater than `lower`).
    pub upper: f64,
    /// Where the search starts, within the bounds.
    pub start: f64,
}

/// One residual of a least-squares objective, already multiplied by the square root of its
/// weight, so that the objective is `½ Σ r²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// `√w (value / target − 1)` for a normalised RMS target.
    pub value: f64,
    /// A one-sided target (`≤`): only `max(0, value)` counts, so a met target costs nothing.
    pub one_sided: bool,
}

impl Residual {
    /// The part of the residual that counts.
    pub fn effective(&self) -> f64 {
        if self.one_sided {
            self.value.max(0.0)
        } else {
            self.value
        }
    }
}

/// The objective at one point: least-squares residuals or a plain value to minimise.
#[derive(Clone, Debug, PartialEq)]
pub enum Objective {
    /// `½ Σ r²` over the residuals; modelled by Gauss-Newton.
    LeastSquares(Vec<Residual>),
    /// A smooth value to minimise; modelled by damped BFGS.
    Sum(f64),
}

impl Objective {
    /// The objective's value.
    pub fn value(&self) -> f64 {
        match self {
            Objective::LeastSquares(r) => {
                0.5 * r.iter().map(|r| r.effective().powi(2)).sum::<f64>()
            }
            Objective::Sum(v) => *v,
        }
    }
}

/// Everything one evaluation returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The objective.
    pub objective: Objective,
    /// Normalised constraints `c(x) ≤ 0` (e.g. `RMS / limit − 1`), in a fixed order.
    pub constraints: Vec<f64>,
}

impl Evaluation {
    /// The largest constraint violation, `max(0, max c)`.
    pub fn max_violation(&self) -> f64 {
        self.constraints.iter().fold(0.0, |m, c| m.max(*c))
    }
}

/// Why a point could not be evaluated (a diverged run, numbers out of order): the
/// problem's own typed error, boxed because each [`Problem`] has its own and the solver
/// only records the message and rejects the point.
pub type EvaluationError = Box<dyn std::error::Error + Send + Sync>;

/// A batch evaluation that came back without one of its points: a bug of the
/// [`Problem`], reported as that point's failure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("no result")]
pub struct NoResult;

/// A problem the tuner can solve. `evaluate` must be deterministic (common random
/// numbers: the same seeds at every point), or finite differences see noise.
pub trait Problem: Sync {
    /// The parameters, with bounds and start values. Their order is the order of `x`.
    fn parameters(&self) -> &[Parameter];

    /// Evaluates at the physical point `x`; an `Err` (a diverged run) rejects the point.
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvaluationError>;

    /// Evaluates several points, in parallel. Results come back in the order of `points`,
    /// so nothing downstream depends on thread scheduling. Override this to parallelise
    /// at a finer grain (the experiment tuner spreads points × scenarios over the pool).
    fn evaluate_many(&self, points: &[Vec<f64>]) -> Vec<Result<Evaluation, EvaluationError>> {
        points.par_iter().map(|x| self.evaluate(x)).collect()
    }
}
