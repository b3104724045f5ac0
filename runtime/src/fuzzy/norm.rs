//! Triangular norms and conorms, with fuzzylite 6.0's exact formulas.
//!
//! T-norms combine degrees under `and` and implication; S-norms under `or` and
//! aggregation. The formulas, including their degenerate cases (drastic norms, the
//! Hamacher `0/0` case), are fuzzylite's, so that our numbers agree with its outputs.

use super::op;

/// A triangular norm: conjunction, implication.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TNorm {
    /// `min(a, b)`.
    Minimum,
    /// `a * b`.
    AlgebraicProduct,
    /// `max(0, a + b - 1)`.
    BoundedDifference,
    /// `min(a, b)` when `max(a, b) == 1`, else 0.
    DrasticProduct,
    /// `a b / (2 - (a + b - a b))`.
    EinsteinProduct,
    /// `a b / (a + b - a b)`, 0 when both are 0.
    HamacherProduct,
    /// `min(a, b)` when `a + b > 1`, else 0.
    NilpotentMinimum,
}

/// A triangular conorm: disjunction, aggregation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SNorm {
    /// `max(a, b)`.
    Maximum,
    /// `a + b - a b`.
    AlgebraicSum,
    /// `min(1, a + b)`.
    BoundedSum,
    /// `max(a, b)` when `min(a, b) == 0`, else 1.
    DrasticSum,
    /// `(a + b) / (1 + a b)`.
    EinsteinSum,
    /// `(a + b - 2 a b) / (1 - a b)`, 1 when `a b == 1`.
    HamacherSum,
    /// `max(a, b)` when `a + b < 1`, else 1.
    NilpotentMaximum,
    /// `(a + b) / max(1, a + b)`.
    NormalizedSum,
    /// `a + b`.
    UnboundedSum,
}

impl TNorm {
    /// Combines two degrees.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => op::min(a, b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => op::max(0.0, a + b - 1.0),
            TNorm::DrasticProduct => {
                if op::is_eq(op::max(a, b), 1.0) {
                    op::min(a, b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if op::is_eq(a + b, 0.0) {
                    0.0
                } else {
                    (a * b) / (a + b - a * b)
                }
            }
            TNorm::NilpotentMinimum => {
                if op::is_gt(a + b, 1.0) {
                    op::min(a, b)
                } else {
                    0.0
                }
            }
        }
    }
}

impl SNorm {
    /// Combines two degrees.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => op::max(a, b),
            SNorm::AlgebraicSum => a + b - (a * b),
            SNorm::BoundedSum => op::min(1.0, a + b),
            SNorm::DrasticSum => {
                if op::is_eq(op::min(a, b), 0.0) {
                    op::max(a, b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if op::is_eq(a * b, 1.0) {
                    1.0
                } else {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                }
            }
            SNorm::NilpotentMaximum => {
                if op::is_lt(a + b, 1.0) {
                    op::max(a, b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / op::max(1.0, a + b),
            SNorm::UnboundedSum => a + b,
        }
    }
}
