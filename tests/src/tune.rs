//! The tuner: the SQP solver on analytic problems with known optima, PID Kp against the
//! Lyapunov analysis, the paper's fuzzy-PID re-simulated after tuning, and `fcl tune`.

use fcl_compiler::tune::problem::{Evaluation, Objective, Parameter, Problem, Residual};
use fcl_compiler::tune::sqp::{Settings, Stop, solve};

/// `(x − 2)² + (y − 1)²` subject to `x² + y² ≤ 2`, `0 ≤ x ≤ 1.2`, `0 ≤ y ≤ 2`. The
/// unconstrained minimum (2, 1) is outside the disc; the optimum is at the corner of the
/// circle and the bound `x = 1.2`: `(1.2, √0.56)`, with the circle's multiplier
/// 0.504/1.496 > 0 and the bound's 1.6 − 2.4 · 0.337 > 0 (both active).
struct Circle {
    params: Vec<Parameter>,
    least_squares: bool,
}

impl Circle {
    fn new(least_squares: bool) -> Self {
        let p = |name: &str, upper: f64, start: f64| Parameter {
            name: name.into(),
            lower: 0.0,
            upper,
            start,
        };
        Circle {
            params: vec![p("x", 1.2, 0.1), p("y", 2.0, 1.9)],
            least_squares,
        }
    }
}

impl Problem for Circle {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        let (a, b) = (x[0] - 2.0, x[1] - 1.0);
        let objective = if self.least_squares {
            // ½ Σ r² with r = √2 (x − 2), √2 (y − 1): the same function.
            let r = |v: f64| Residual {
                value: std::f64::consts::SQRT_2 * v,
                one_sided: false,
            };
            Objective::LeastSquares(vec![r(a), r(b)])
        } else {
            Objective::Sum(a * a + b * b)
        };
        Ok(Evaluation {
            objective,
            constraints: vec![(x[0] * x[0] + x[1] * x[1]) / 2.0 - 1.0],
        })
    }
}

#[test]
fn sqp_finds_the_constrained_optimum_of_an_analytic_function() {
    let optimum = [1.2, 0.56f64.sqrt()];
    for least_squares in [false, true] {
        let problem = Circle::new(least_squares);
        let mut seen = 0;
        let outcome = solve(&problem, &Settings::default(), &mut |_| seen += 1).unwrap();
        // Tolerance: forward differences with h = 0.01 (scaled) on a quadratic give a
        // gradient error of h/2 times the curvature; the solution is pinned by the two
        // active sets, so it is far more accurate than that.
        for (got, want) in outcome.x.iter().zip(optimum) {
            assert!(
                (got - want).abs() < 1e-3,
                "least squares {least_squares}: {:?} after {:?}",
                outcome.x,
                outcome.stop
            );
        }
        assert!(outcome.evaluation.max_violation() < 1e-4);
        assert!(outcome.feasible(1e-4));
        assert_ne!(outcome.stop, Stop::MaxIterations);
        assert_eq!(seen, outcome.history.len());
        assert!(outcome.multipliers[0] > 0.0, "the circle binds");
    }
}

/// A one-sided target that cannot be met under a constraint: minimise `max(0, x − 0)`²
/// style residual `x ≥ 3` wanted (`3 − x ≤ 0`) while `x ≤ 1` is a constraint.
struct Unreachable {
    params: Vec<Parameter>,
}

impl Problem for Unreachable {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        Ok(Evaluation {
            objective: Objective::LeastSquares(vec![Residual {
                value: 3.0 / x[0].max(1e-9) - 1.0,
                one_sided: true,
            }]),
            constraints: vec![x[0] - 1.0],
        })
    }
}

#[test]
fn sqp_reports_an_unreachable_target_as_infeasible_with_the_best_compromise() {
    let problem = Unreachable {
        params: vec![Parameter {
            name: "x".into(),
            lower: 0.1,
            upper: 5.0,
            start: 0.5,
        }],
    };
    let outcome = solve(&problem, &Settings::default(), &mut |_| {}).unwrap();
    assert!(!outcome.feasible(1e-4));
    // The compromise sits on the constraint x = 1, where the target misses by 3/1 − 1.
    assert!((outcome.x[0] - 1.0).abs() < 1e-3, "{:?}", outcome.x);
}

#[test]
fn sqp_is_deterministic() {
    let a = solve(&Circle::new(false), &Settings::default(), &mut |_| {}).unwrap();
    let b = solve(&Circle::new(false), &Settings::default(), &mut |_| {}).unwrap();
    // Debug output compares NaN (the start's step ratio) as text.
    assert_eq!(format!("{:?}", a.history), format!("{:?}", b.history));
}
