//! Why a [`super::FuzzySystem`] is invalid: each variant is one rule of
//! [`super::FuzzySystem::validate`], so that callers can match on the problem; the
//! message names the place (`at`, e.g. ``input 0 `x` `` or ``rule block 0 `b`, rule 3``).

use super::super::defuzzifier::DefuzzifierError;

/// A gap or inconsistency in a lowered fuzzy system that the engine cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// A variable's range has a NaN bound.
    #[error("{at}: range bound is NaN")]
    RangeNan {
        /// The variable.
        at: String,
    },
    /// A variable's range ends below its start.
    #[error("{at}: range ({min} .. {max}) is reversed")]
    RangeReversed {
        /// The variable.
        at: String,
        /// The range's start.
        min: f64,
        /// The range's end.
        max: f64,
    },
    /// An output's defuzzifier is invalid.
    #[error("output `{output}`: {problem}")]
    Defuzzifier {
        /// The output's name.
        output: String,
        /// What is wrong with the defuzzifier.
        problem: DefuzzifierError,
    },
    /// An integral defuzzifier without the aggregation that builds its aggregate.
    #[error("output `{output}`: an integral defuzzifier needs an aggregation operator")]
    NoAggregation {
        /// The output's name.
        output: String,
    },
    /// An exact-centroid output whose range is not a finite, non-empty interval.
    #[error("output `{output}` (exact centroid): needs a finite, non-empty range")]
    ExactRange {
        /// The output's name.
        output: String,
    },
    /// An exact-centroid output under an aggregation other than maximum.
    #[error("output `{output}` (exact centroid): needs Maximum aggregation")]
    ExactAggregation {
        /// The output's name.
        output: String,
    },
    /// An exact-centroid output with a term the polyline integration cannot represent.
    #[error(
        "output `{output}` (exact centroid): term `{term}` ({kind}) is not piecewise linear \
         with finite vertices"
    )]
    ExactTerm {
        /// The output's name.
        output: String,
        /// The term's name.
        term: String,
        /// The term's kind ([`super::super::Term::kind_name`]).
        kind: &'static str,
    },
    /// A rule block concluding on an exact-centroid output with an implication the
    /// polyline integration does not support.
    #[error(
        "output `{output}` (exact centroid): rule block `{block}` needs Minimum or \
         AlgebraicProduct implication"
    )]
    ExactImplication {
        /// The output's name.
        output: String,
        /// The rule block's name.
        block: String,
    },
    /// A rule block's activation threshold is NaN.
    #[error("rule block {block}: activation threshold is NaN")]
    ThresholdNan {
        /// The rule block's index.
        block: usize,
    },
    /// A rule's weight is infinite or NaN.
    #[error("{at}: weight {weight} is not finite")]
    WeightNotFinite {
        /// The rule.
        at: String,
        /// The weight.
        weight: f64,
    },
    /// A rule concludes nothing.
    #[error("{at}: no consequent")]
    NoConsequent {
        /// The rule.
        at: String,
    },
    /// A rule refers to an input that does not exist.
    #[error("{at}: input index {index} out of range")]
    InputIndex {
        /// The rule.
        at: String,
        /// The input index.
        index: usize,
    },
    /// A rule refers to an output that does not exist.
    #[error("{at}: output index {index} out of range")]
    OutputIndex {
        /// The rule.
        at: String,
        /// The output index.
        index: usize,
    },
    /// A consequent names a term its output does not have.
    #[error("{at}: term index {index} out of range for output `{output}`")]
    ConsequentTerm {
        /// The rule.
        at: String,
        /// The term index.
        index: usize,
        /// The output's name.
        output: String,
    },
    /// A rule concludes on an integrally defuzzified output in a block without
    /// implication.
    #[error(
        "{at}: output `{output}` is defuzzified by integration and needs an implication \
         operator"
    )]
    NoImplication {
        /// The rule.
        at: String,
        /// The output's name.
        output: String,
    },
    /// A proposition names a term its variable does not have.
    #[error("{at}: {kind} term index {index} out of range")]
    PropositionTerm {
        /// The rule.
        at: String,
        /// `input` or `output`.
        kind: &'static str,
        /// The term index.
        index: usize,
    },
    /// A proposition without a term whose hedges do not end with `any`.
    #[error("{at}: a proposition without a term must end with the `any` hedge")]
    MissingTerm {
        /// The rule.
        at: String,
    },
    /// An `and` in a block without a conjunction.
    #[error("{at}: `and` needs a conjunction operator")]
    NoConjunction {
        /// The rule.
        at: String,
    },
    /// An `or` in a block without a disjunction.
    #[error("{at}: `or` needs a disjunction operator")]
    NoDisjunction {
        /// The rule.
        at: String,
    },
    /// A discrete or singletons term without points.
    #[error("{at}: no points")]
    NoPoints {
        /// The term.
        at: String,
    },
    /// A discrete or singletons term with a NaN coordinate.
    #[error("{at}: a point is NaN")]
    PointNan {
        /// The term.
        at: String,
    },
    /// A discrete term whose points are not sorted by `x`.
    #[error("{at}: points are not sorted by x")]
    PointsUnsorted {
        /// The term.
        at: String,
    },
    /// A term parameter read from a variable ([`crate::fuzzy::VariableParameter`]) that
    /// names no parameter of the shape, no input, or sits on an output term.
    #[error("{at}: {why}")]
    VariableParameter {
        /// The term.
        at: String,
        /// What is wrong with it.
        why: String,
    },
    /// A function term reading a variable that does not exist.
    #[error("{at}: reference to {kind} {index} out of range")]
    Reference {
        /// The term.
        at: String,
        /// `input` or `output`.
        kind: &'static str,
        /// The variable's index.
        index: usize,
    },
}
