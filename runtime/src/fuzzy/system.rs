//! The lowered fuzzy system: plain public data that the compiler builds and the engine
//! runs.
//!
//! Everything is referenced by index (variables, terms), so evaluation needs no name
//! lookup and the compiler can check its lowering with [`FuzzySystem::validate`]. Optional
//! operators are `Option`s because fuzzylite allows them to be absent (a Takagi-Sugeno
//! block needs no implication; a single-rule output needs no aggregation); the engine then
//! behaves as fuzzylite does when it meets the gap.

use super::defuzzifier::{Defuzzifier, WeightedKind};
use super::expr::Expr;
use super::hedge::Hedge;
use super::norm::{SNorm, TNorm};
use super::term::{NamedTerm, ParameterSlot, Term};

mod error;
pub use error::SystemError;

/// A whole fuzzy system (one function block).
#[derive(Clone, Debug, PartialEq)]
pub struct FuzzySystem {
    /// The block's name (may be empty).
    pub name: String,
    /// Inputs in declaration order; `Engine::evaluate` reads them in this order.
    pub inputs: Vec<InputVariable>,
    /// Outputs in declaration order; they are defuzzified, and written, in this order.
    pub outputs: Vec<OutputVariable>,
    /// Rule blocks, activated in this order.
    pub rule_blocks: Vec<RuleBlock>,
}

/// An input variable.
///
/// Values beyond `[min, max]` are used as given, as fuzzylite does (it does not clamp
/// inputs), unless `lock_range` is set, in which case they are clamped to the range.
#[derive(Clone, Debug, PartialEq)]
pub struct InputVariable {
    /// The variable's name.
    pub name: String,
    /// Lower end of the range.
    pub min: f64,
    /// Upper end of the range.
    pub max: f64,
    /// A disabled variable makes every proposition about it 0.
    pub enabled: bool,
    /// Clamp values into `[min, max]` (fuzzylite's `lock-range`).
    pub lock_range: bool,
    /// The terms.
    pub terms: Vec<NamedTerm>,
}

/// An output variable.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputVariable {
    /// The variable's name.
    pub name: String,
    /// Lower end of the range; integral defuzzifiers sample `[min, max]`.
    pub min: f64,
    /// Upper end of the range.
    pub max: f64,
    /// A disabled output is neither aggregated nor defuzzified; it keeps its value.
    pub enabled: bool,
    /// Clamp the defuzzified value into `[min, max]` (fuzzylite's `lock-range`).
    pub lock_range: bool,
    /// The terms.
    pub terms: Vec<NamedTerm>,
    /// How activated terms combine; `None` is fuzzylite's "none" (needed by integral
    /// defuzzifiers whenever two or more terms are activated).
    pub aggregation: Option<SNorm>,
    /// How the aggregate becomes a number.
    pub defuzzifier: Defuzzifier,
    /// The value when no rule fired (NaN allowed).
    pub default: f64,
    /// When no rule fired, keep the last valid value instead of `default`
    /// (fuzzylite's `lock-previous`).
    pub lock_previous: bool,
}

/// A rule block: operators, activation method and rules.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleBlock {
    /// The block's name (may be empty).
    pub name: String,
    /// A disabled block is skipped.
    pub enabled: bool,
    /// T-norm for `and`; required if a rule uses `and`.
    pub conjunction: Option<TNorm>,
    /// S-norm for `or`; required if a rule uses `or`.
    pub disjunction: Option<SNorm>,
    /// T-norm applied to a consequent term and its rule's activation degree; required by
    /// integral defuzzifiers, unused by weighted ones.
    pub implication: Option<TNorm>,
    /// Which rules fire, and with which degree.
    pub activation: Activation,
    /// The rules in order.
    pub rules: Vec<Rule>,
}

/// fuzzylite's rule activation methods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Activation {
    /// Every rule with a positive activation degree fires (fuzzylite 6: positive beyond
    /// its 1e-6 tolerance).
    General,
    /// pyfuzzylite 8's `General`: every rule whose degree is above 0, compared exactly,
    /// fires; fuzzylite 6's drops degrees within 1e-6 of 0, which under some norms
    /// (Einstein's) move the result by a few millionths.
    GeneralExact,
    /// Degrees are divided by their sum over the block before firing.
    Proportional,
    /// Rules fire whose degree satisfies `degree <comparison> value`.
    Threshold {
        /// The comparison.
        comparison: Comparison,
        /// The threshold.
        value: f64,
    },
    /// The first `n` rules (in order) whose degree is at least `threshold` fire.
    First {
        /// How many rules.
        n: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The last `n` rules (in order) whose degree is at least `threshold` fire.
    Last {
        /// How many rules.
        n: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The `n` rules with the lowest degrees of at least `threshold` fire.
    Lowest {
        /// How many rules.
        n: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The `n` rules with the highest degrees of at least `threshold` fire.
    Highest {
        /// How many rules.
        n: usize,
        /// Minimum degree.
        threshold: f64,
    },
}

/// Comparison operators of [`Activation::Threshold`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Comparison {
    /// `<`.
    LessThan,
    /// `<=`.
    LessThanOrEqual,
    /// `==`.
    Equal,
    /// `!=`.
    NotEqual,
    /// `>=`.
    GreaterThanOrEqual,
    /// `>`.
    GreaterThan,
}

/// One rule: `if antecedent then consequents with weight`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The condition.
    pub antecedent: Antecedent,
    /// What the rule concludes, in order.
    pub consequents: Vec<Consequent>,
    /// Multiplies the antecedent's degree (1 by default).
    pub weight: f64,
    /// A disabled rule never fires.
    pub enabled: bool,
}

/// A rule's condition.
#[derive(Clone, Debug, PartialEq)]
pub enum Antecedent {
    /// `variable is [hedges] term`.
    Proposition(Proposition),
    /// `a and b` under the block's conjunction.
    And(Box<Antecedent>, Box<Antecedent>),
    /// `a or b` under the block's disjunction.
    Or(Box<Antecedent>, Box<Antecedent>),
    /// `not a` as `1 - a` (jFuzzyLogic's negated sub-expression).
    Not(Box<Antecedent>),
}

/// Which variable a proposition is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VariableRef {
    /// Input `i`: its degree is the term's membership of the input's value.
    Input(usize),
    /// Output `i`: its degree is the term's aggregated activation so far (fuzzylite's
    /// `Aggregated::activationDegree`), for chained blocks.
    Output(usize),
}

/// `variable is [hedges] term`.
#[derive(Clone, Debug, PartialEq)]
pub struct Proposition {
    /// The variable.
    pub variable: VariableRef,
    /// Index into the variable's terms; `None` only when the last hedge is `Any`.
    pub term: Option<usize>,
    /// Hedges as written; applied last to first.
    pub hedges: Vec<Hedge>,
}

/// `output is [hedges] term`.
#[derive(Clone, Debug, PartialEq)]
pub struct Consequent {
    /// Index into the system's outputs.
    pub output: usize,
    /// Index into that output's terms.
    pub term: usize,
    /// Hedges as written, applied last to first to the activation degree.
    pub hedges: Vec<Hedge>,
}

/// fuzzylite's classification of an engine by its operators and terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EngineType {
    /// Integral defuzzifiers with a non-product implication.
    Mamdani,
    /// Integral defuzzifiers, algebraic product implication everywhere.
    Larsen,
    /// Weighted defuzzifiers over `Constant`, `Linear` and `Function` terms.
    TakagiSugeno,
    /// Weighted defuzzifiers over monotonic terms.
    Tsukamoto,
    /// Weighted defuzzifiers over other terms, inverted by evaluating them at the degree.
    InverseTsukamoto,
    /// Integral and weighted defuzzifiers mixed.
    Hybrid,
    /// No outputs.
    Unknown,
}

impl FuzzySystem {
    /// Checks every index and every operator the rules need, so that the compiler can
    /// assert it lowered correctly and the engine never meets a gap at run time.
    pub fn validate(&self) -> Result<(), SystemError> {
        for (i, v) in self.inputs.iter().enumerate() {
            check_range(&format!("input {i} `{}`", v.name), v.min, v.max)?;
            for t in &v.terms {
                self.check_term(&format!("input `{}` term `{}`", v.name, t.name), &t.term)?;
                self.check_variable_parameters(v, t)?;
            }
        }
        for (i, v) in self.outputs.iter().enumerate() {
            check_range(&format!("output {i} `{}`", v.name), v.min, v.max)?;
            for t in &v.terms {
                self.check_term(&format!("output `{}` term `{}`", v.name, t.name), &t.term)?;
                if !t.variable_parameters.is_empty() {
                    return Err(SystemError::VariableParameter {
                        at: format!("output `{}` term `{}`", v.name, t.name),
                        why: "output terms take constant parameters (their samples are \
                              tabulated once)"
                            .to_string(),
                    });
                }
            }
            v.defuzzifier
                .validate()
                .map_err(|problem| SystemError::Defuzzifier {
                    output: v.name.clone(),
                    problem,
                })?;
            if v.defuzzifier.is_integral() && v.aggregation.is_none() {
                return Err(SystemError::NoAggregation {
                    output: v.name.clone(),
                });
            }
            if v.defuzzifier == Defuzzifier::ExactCentroid {
                self.check_exact(i, v)?;
            }
        }
        for (b, block) in self.rule_blocks.iter().enumerate() {
            if let Activation::Threshold { value, .. }
            | Activation::First {
                threshold: value, ..
            }
            | Activation::Last {
                threshold: value, ..
            }
            | Activation::Lowest {
                threshold: value, ..
            }
            | Activation::Highest {
                threshold: value, ..
            } = block.activation
                && value.is_nan()
            {
                return Err(SystemError::ThresholdNan { block: b });
            }
            for (r, rule) in block.rules.iter().enumerate() {
                let at = format!("rule block {b} `{}`, rule {r}", block.name);
                if !rule.weight.is_finite() {
                    return Err(SystemError::WeightNotFinite {
                        at,
                        weight: rule.weight,
                    });
                }
                self.check_antecedent(&at, block, &rule.antecedent)?;
                if rule.consequents.is_empty() {
                    return Err(SystemError::NoConsequent { at });
                }
                for c in &rule.consequents {
                    let out =
                        self.outputs
                            .get(c.output)
                            .ok_or_else(|| SystemError::OutputIndex {
                                at: at.clone(),
                                index: c.output,
                            })?;
                    if c.term >= out.terms.len() {
                        return Err(SystemError::ConsequentTerm {
                            at,
                            index: c.term,
                            output: out.name.clone(),
                        });
                    }
                    if out.defuzzifier.is_integral() && block.implication.is_none() {
                        return Err(SystemError::NoImplication {
                            at,
                            output: out.name.clone(),
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// The exact centroid integrates polylines: it needs piecewise-linear terms, a finite
    /// range, maximum aggregation and min or product implication.
    fn check_exact(&self, o: usize, v: &OutputVariable) -> Result<(), SystemError> {
        let output = || v.name.clone();
        if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max) {
            return Err(SystemError::ExactRange { output: output() });
        }
        if v.aggregation != Some(SNorm::Maximum) {
            return Err(SystemError::ExactAggregation { output: output() });
        }
        for t in &v.terms {
            let infinite_vertex = match t.term {
                Term::Triangle { a, b, c } => !b.is_finite() || a.is_nan() || c.is_nan(),
                Term::Trapezoid { a, b, c, d } => {
                    !(b.is_finite() && c.is_finite()) || a.is_nan() || d.is_nan()
                }
                Term::Rectangle { start, end } | Term::Ramp { start, end } => {
                    !(start.is_finite() && end.is_finite())
                }
                _ => false,
            };
            if !t.term.is_piecewise_linear() || infinite_vertex || !t.height.is_finite() {
                return Err(SystemError::ExactTerm {
                    output: output(),
                    term: t.name.clone(),
                    kind: t.term.kind_name(),
                });
            }
        }
        for block in &self.rule_blocks {
            let concludes_here = block
                .rules
                .iter()
                .any(|r| r.consequents.iter().any(|c| c.output == o));
            if concludes_here
                && !block
                    .implication
                    .is_some_and(super::exact::supports_implication)
            {
                return Err(SystemError::ExactImplication {
                    output: output(),
                    block: block.name.clone(),
                });
            }
        }
        Ok(())
    }

    /// Every variable parameter of input term `t` of `v` reads an existing input into a
    /// parameter the shape has.
    fn check_variable_parameters(
        &self,
        v: &InputVariable,
        t: &NamedTerm,
    ) -> Result<(), SystemError> {
        let bad = |why: String| SystemError::VariableParameter {
            at: format!("input `{}` term `{}`", v.name, t.name),
            why,
        };
        let mut shape = t.term.clone();
        for p in &t.variable_parameters {
            if p.input >= self.inputs.len() {
                return Err(bad(format!(
                    "reads input {} of {}",
                    p.input,
                    self.inputs.len()
                )));
            }
            if let ParameterSlot::Shape(i) = p.slot
                && shape.parameter_mut(i).is_none()
            {
                return Err(bad(format!(
                    "a {} has no parameter {i} to read",
                    t.term.kind_name()
                )));
            }
        }
        Ok(())
    }

    fn check_term(&self, at: &str, term: &Term) -> Result<(), SystemError> {
        let here = || at.to_string();
        match term {
            Term::Discrete { points } | Term::Singletons { points } => {
                if points.is_empty() {
                    return Err(SystemError::NoPoints { at: here() });
                }
                if points.iter().any(|p| p.0.is_nan() || p.1.is_nan()) {
                    return Err(SystemError::PointNan { at: here() });
                }
                if matches!(term, Term::Discrete { .. })
                    && points.windows(2).any(|w| w[0].0 > w[1].0)
                {
                    return Err(SystemError::PointsUnsorted { at: here() });
                }
            }
            Term::Function { expr } => {
                let mut bad = None;
                expr.for_each_reference(&mut |e| match *e {
                    Expr::Input(i) if i >= self.inputs.len() => bad = Some(("input", i)),
                    Expr::Output(i) if i >= self.outputs.len() => bad = Some(("output", i)),
                    _ => {}
                });
                if let Some((kind, index)) = bad {
                    return Err(SystemError::Reference {
                        at: here(),
                        kind,
                        index,
                    });
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn check_antecedent(
        &self,
        at: &str,
        block: &RuleBlock,
        a: &Antecedent,
    ) -> Result<(), SystemError> {
        let here = || at.to_string();
        match a {
            Antecedent::Proposition(p) => {
                let (kind, terms) = match p.variable {
                    VariableRef::Input(i) => (
                        "input",
                        self.inputs.get(i).map(|v| v.terms.len()).ok_or_else(|| {
                            SystemError::InputIndex {
                                at: here(),
                                index: i,
                            }
                        })?,
                    ),
                    VariableRef::Output(i) => (
                        "output",
                        self.outputs.get(i).map(|v| v.terms.len()).ok_or_else(|| {
                            SystemError::OutputIndex {
                                at: here(),
                                index: i,
                            }
                        })?,
                    ),
                };
                match p.term {
                    Some(t) if t >= terms => Err(SystemError::PropositionTerm {
                        at: here(),
                        kind,
                        index: t,
                    }),
                    None if p.hedges.last() != Some(&Hedge::Any) => {
                        Err(SystemError::MissingTerm { at: here() })
                    }
                    _ => Ok(()),
                }
            }
            Antecedent::And(l, r) => {
                if block.conjunction.is_none() {
                    return Err(SystemError::NoConjunction { at: here() });
                }
                self.check_antecedent(at, block, l)?;
                self.check_antecedent(at, block, r)
            }
            Antecedent::Or(l, r) => {
                if block.disjunction.is_none() {
                    return Err(SystemError::NoDisjunction { at: here() });
                }
                self.check_antecedent(at, block, l)?;
                self.check_antecedent(at, block, r)
            }
            Antecedent::Not(e) => self.check_antecedent(at, block, e),
        }
    }

    /// fuzzylite's classification of the system (Mamdani, Larsen, Takagi-Sugeno, ...).
    pub fn engine_type(&self) -> EngineType {
        if self.outputs.is_empty() {
            return EngineType::Unknown;
        }
        let integral = self.outputs.iter().all(|o| o.defuzzifier.is_integral());
        if integral {
            let larsen = !self.rule_blocks.is_empty()
                && self
                    .rule_blocks
                    .iter()
                    .all(|b| b.implication == Some(TNorm::AlgebraicProduct));
            return if larsen {
                EngineType::Larsen
            } else {
                EngineType::Mamdani
            };
        }
        let weighted = self.outputs.iter().all(|o| !o.defuzzifier.is_integral());
        if !weighted {
            return EngineType::Hybrid;
        }
        let all_terms = || self.outputs.iter().flat_map(|o| o.terms.iter());
        let sugeno = self.outputs.iter().all(|o| {
            matches!(
                o.defuzzifier.weighted_kind(),
                Some(WeightedKind::Automatic | WeightedKind::TakagiSugeno)
            )
        }) && all_terms().all(|t| {
            matches!(
                t.term,
                Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. }
            )
        });
        if sugeno {
            return EngineType::TakagiSugeno;
        }
        if all_terms().all(|t| t.term.is_monotonic()) {
            return EngineType::Tsukamoto;
        }
        EngineType::InverseTsukamoto
    }
}

fn check_range(at: &str, min: f64, max: f64) -> Result<(), SystemError> {
    if min.is_nan() || max.is_nan() {
        return Err(SystemError::RangeNan { at: at.to_string() });
    }
    if min > max {
        return Err(SystemError::RangeReversed {
            at: at.to_string(),
            min,
            max,
        });
    }
    Ok(())
}
