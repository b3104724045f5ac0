//! The exact fuzzy inference engine: fuzzylite 6.0's semantics, without its allocations.
//!
//! [`FuzzySystem`] is the lowered system (plain data the compiler builds); [`Engine`]
//! evaluates it. Terms, norms, hedges and defuzzifiers reproduce fuzzylite's formulas,
//! including its 1e-6 comparison tolerance, so that our outputs agree with the `.fld`
//! datasets fuzzylite 6.0 wrote.

pub mod cells;
pub mod defuzzifier;
pub mod engine;
pub mod exact;
pub mod exact_pairwise;
pub mod expr;
pub mod hedge;
pub mod norm;
pub mod op;
pub mod system;
pub mod term;

pub use cells::{SAMPLED_SUMS_BOUND, first_disagreement};
pub use defuzzifier::{Defuzzifier, DefuzzifierError, WeightedKind};
pub use engine::{Engine, EvaluationPath};
pub use hedge::Hedge;
pub use norm::{SNorm, TNorm};
pub use system::{
    Activation, Antecedent, Comparison, Consequent, EngineType, FuzzySystem, InputVariable,
    OutputVariable, Proposition, Rule, RuleBlock, SystemError, VariableRef,
};
pub use term::{NamedTerm, ParameterSlot, Term, TermContext, VariableParameter};

#[cfg(test)]
mod tests;
