//! Shape parameters read from input variables at every evaluation: jFuzzyLogic's
//! "on-line" parameters (`TERM good := GAUSS meanGood stdGood;` with `meanGood` and
//! `stdGood` inputs). jFuzzyLogic's `MembershipFunction` holds `Variable` objects as its
//! parameters and reads their current value each time it computes a degree; here a term
//! keeps plain numbers and the engine writes the inputs' current values into them before it
//! fuzzifies (`NamedTerm::read_variable_parameters`), so that every shape's formula, edge
//! cases included, stays the one in `term.rs`.

use super::{NamedTerm, Term};

/// Which number of a term a [`VariableParameter`] sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParameterSlot {
    /// The shape's parameter `i`, numbering the fields of its [`Term`] variant in
    /// declaration order (see [`Term::parameter_mut`]).
    Shape(usize),
    /// fuzzylite's height factor.
    Height,
}

/// One parameter of a term that takes an input variable's current value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VariableParameter {
    /// The number it sets.
    pub slot: ParameterSlot,
    /// The input variable read, by index.
    pub input: usize,
    /// The factor the value is multiplied by: 1, or 2 where the written parameter is half
    /// the shape's (jFuzzyLogic's `COSINE` half-width, which is our `Cosine`'s width / 2).
    pub scale: f64,
}

impl Term {
    /// The shape's parameter `i` (its variant's fields in declaration order: `Triangle`'s
    /// `a, b, c`, `Gaussian`'s `mean, std_dev`), for shapes of a fixed number of numeric
    /// parameters; `None` past them and for point lists, `Linear` and `Function` terms.
    pub fn parameter_mut(&mut self, i: usize) -> Option<&mut f64> {
        let fields: [Option<&mut f64>; 4] = match self {
            Term::Constant { value } => [Some(value), None, None, None],
            Term::Bell {
                center,
                width,
                slope,
            } => [Some(center), Some(width), Some(slope), None],
            Term::Triangle { a, b, c } => [Some(a), Some(b), Some(c), None],
            Term::Binary { start, direction } => [Some(start), Some(direction), None, None],
            Term::Concave { inflection, end } => [Some(inflection), Some(end), None, None],
            Term::Cosine { center, width } | Term::Spike { center, width } => {
                [Some(center), Some(width), None, None]
            }
            Term::Gaussian { mean, std_dev } => [Some(mean), Some(std_dev), None, None],
            Term::Ramp { start, end }
            | Term::Rectangle { start, end }
            | Term::SShape { start, end }
            | Term::ZShape { start, end }
            | Term::Arc { start, end }
            | Term::SemiEllipse { start, end } => [Some(start), Some(end), None, None],
            Term::Sigmoid { inflection, slope } => [Some(inflection), Some(slope), None, None],
            Term::GaussianProduct {
                mean_a,
                std_dev_a,
                mean_b,
                std_dev_b,
            } => [Some(mean_a), Some(std_dev_a), Some(mean_b), Some(std_dev_b)],
            Term::Gauss2 {
                mean1,
                std_dev1,
                mean2,
                std_dev2,
            } => [Some(mean1), Some(std_dev1), Some(mean2), Some(std_dev2)],
            Term::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => [
                Some(bottom_left),
                Some(top_left),
                Some(top_right),
                Some(bottom_right),
            ],
            Term::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | Term::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => [Some(left), Some(rising), Some(falling), Some(right)],
            Term::DifferenceSigmoidal {
                gain1,
                center1,
                gain2,
                center2,
            } => [Some(gain1), Some(center1), Some(gain2), Some(center2)],
            Term::Trapezoid { a, b, c, d } => [Some(a), Some(b), Some(c), Some(d)],
            Term::Discrete { .. }
            | Term::Singletons { .. }
            | Term::Linear { .. }
            | Term::Function { .. } => [None, None, None, None],
        };
        fields.into_iter().nth(i).flatten()
    }
}

impl NamedTerm {
    /// Whether a parameter of the term follows an input variable.
    pub fn has_variable_parameters(&self) -> bool {
        !self.variable_parameters.is_empty()
    }

    /// Writes the current values of the inputs the term's variable parameters read into
    /// its shape and height (no allocation; a slot the shape lacks is left alone, and
    /// validation refuses such a system).
    pub fn read_variable_parameters(&mut self, inputs: &[f64]) {
        for p in &self.variable_parameters {
            let value = p.scale * inputs[p.input];
            match p.slot {
                ParameterSlot::Height => self.height = value,
                ParameterSlot::Shape(i) => {
                    if let Some(slot) = self.term.parameter_mut(i) {
                        *slot = value;
                    }
                }
            }
        }
    }
}
