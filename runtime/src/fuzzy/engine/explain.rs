//! [`Engine::explain`]: one evaluation with its reasons, for `fcl eval --explain`: every
//! rule's degree and whether it fired, each output's activated terms and aggregate, its
//! value, and why it took its DEFAULT when no rule fired.
//!
//! The explanation runs the reference path ([`Engine::evaluate_reference`]) with a trace
//! switched on, so that its values are the engine's values (the fast path agrees bit for
//! bit) and nothing is recomputed by a second algorithm that could disagree: the trace
//! records each degree the block's activation method computed and each rule it fired;
//! the activated terms are the engine's own list after the evaluation.

use super::Engine;
use super::activation::RuleContext;
use crate::fuzzy::norm::TNorm;
use crate::fuzzy::system::{Antecedent, Proposition, VariableRef};
use crate::fuzzy::term::TermContext;

mod aggregate;
mod default;

pub use aggregate::{AGGREGATE_SAMPLES, Aggregate, AggregateSource, Breakpoint};
pub use default::{Cell, DefaultReason, DefaultTaken};

/// One step of a traced evaluation, recorded by the engine's rule activation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum TraceEvent {
    /// Rule `rule` of block `block` has `degree` (weight × antecedent).
    Degree {
        block: usize,
        rule: usize,
        degree: f64,
    },
    /// Rule `rule` of block `block` fired with `degree` (after the activation method).
    Fired {
        block: usize,
        rule: usize,
        degree: f64,
    },
}

/// Why one evaluation gave its outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    /// The inputs as evaluated (clamped where the variable locks its range).
    pub inputs: Vec<f64>,
    /// Per input, each term's membership at the input's value.
    pub memberships: Vec<Vec<f64>>,
    /// Every rule of every rule block, in order (block by block).
    pub rules: Vec<RuleExplanation>,
    /// Per output, in the system's order.
    pub outputs: Vec<OutputExplanation>,
}

/// One rule at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleExplanation {
    /// Index of the rule block in the system.
    pub block: usize,
    /// Index of the rule in its block.
    pub rule: usize,
    /// `weight × antecedent`, as the block's activation method computed it; `None` when
    /// the engine did not compute it (a disabled rule or block).
    pub degree: Option<f64>,
    /// The degree the rule fired with (normalised under proportional activation), or
    /// `None` when it did not fire.
    pub fired: Option<f64>,
    /// The degree of each proposition of the antecedent, in written order, so that a
    /// rule of degree 0 shows which proposition is 0. A proposition about an output
    /// variable reads that output's activation after the evaluation.
    pub propositions: Vec<PropositionDegree>,
}

/// One `variable IS [hedges] term` of an antecedent and its degree.
#[derive(Clone, Debug, PartialEq)]
pub struct PropositionDegree {
    /// The variable.
    pub variable: VariableRef,
    /// The term (`None` for `any`).
    pub term: Option<usize>,
    /// The membership with the hedges applied.
    pub degree: f64,
}

/// One output at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputExplanation {
    /// The terms the rules activated, in firing order, as the aggregate combines them.
    pub activated: Vec<ActivatedTerm>,
    /// The aggregated fuzzy set over the output's range, for integral defuzzifiers with a
    /// finite range; `None` for weighted (Takagi-Sugeno, Tsukamoto) outputs and disabled
    /// ones.
    pub aggregate: Option<Aggregate>,
    /// The output's value: what [`Engine::evaluate`] gives (a sampled centroid that the
    /// cell plan sums by runs: within [`crate::fuzzy::SAMPLED_SUMS_BOUND`] of it, as this
    /// is the reference path's).
    pub value: f64,
    /// Why the output took its default, when no rule activated it.
    pub default: Option<DefaultReason>,
}

/// One activated consequent term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActivatedTerm {
    /// The output's term.
    pub term: usize,
    /// Its activation degree (after the consequent's hedges).
    pub degree: f64,
    /// How the degree implies the term (clip, scale); `None` for weighted outputs.
    pub implication: Option<TNorm>,
    /// The rule that activated it: an index into [`Explanation::rules`].
    pub rule: usize,
}

impl Engine {
    /// Evaluates `inputs` as [`Engine::evaluate`] does (the same values but for a sampled
    /// centroid summed by runs, see [`OutputExplanation::value`]; the same state kept for
    /// `lock_previous`) and says why: see [`Explanation`].
    ///
    /// # Panics
    /// If `inputs` has not one value per input.
    pub fn explain(&mut self, inputs: &[f64]) -> Explanation {
        // What `defuzzify` will fall back on under lock-previous.
        let previous: Vec<f64> = self
            .values
            .iter()
            .zip(&self.previous)
            .map(|(&v, &p)| if v.is_finite() { v } else { p })
            .collect();
        let mut values = vec![f64::NAN; self.system.outputs.len()];
        self.trace = Some(Vec::new());
        self.evaluate_reference(inputs, &mut values);
        let trace = self.trace.take().unwrap_or_default();
        let memberships = self.memberships();
        let rules = self.rule_explanations(&trace);
        let mut activated = self.attribute(&trace, &rules);
        let outputs = (0..self.system.outputs.len())
            .map(|o| {
                let out = &self.system.outputs[o];
                let default = (out.enabled && self.activated[o].is_empty()).then(|| {
                    let taken = if out.lock_previous && !previous[o].is_nan() {
                        DefaultTaken::Previous
                    } else {
                        DefaultTaken::Default
                    };
                    default::reason(&self.system, o, taken, &memberships, &rules)
                });
                OutputExplanation {
                    aggregate: if out.enabled {
                        aggregate::aggregate(self, o)
                    } else {
                        None
                    },
                    activated: std::mem::take(&mut activated[o]),
                    value: values[o],
                    default,
                }
            })
            .collect();
        Explanation {
            inputs: self.inputs.clone(),
            memberships,
            rules,
            outputs,
        }
    }

    /// Every input term's membership at the evaluated input.
    fn memberships(&self) -> Vec<Vec<f64>> {
        let ctx = TermContext {
            inputs: &self.inputs,
            outputs: &self.values,
        };
        self.system
            .inputs
            .iter()
            .zip(&self.inputs)
            .map(|(v, &x)| v.terms.iter().map(|t| t.membership(x, ctx)).collect())
            .collect()
    }

    /// One entry per rule, from the trace, with the degrees of its propositions.
    fn rule_explanations(&self, trace: &[TraceEvent]) -> Vec<RuleExplanation> {
        let mut rules = Vec::new();
        let mut first = Vec::with_capacity(self.system.rule_blocks.len());
        for (b, block) in self.system.rule_blocks.iter().enumerate() {
            first.push(rules.len());
            for (r, rule) in block.rules.iter().enumerate() {
                let mut propositions = Vec::new();
                self.proposition_degrees(b, &rule.antecedent, &mut propositions);
                rules.push(RuleExplanation {
                    block: b,
                    rule: r,
                    degree: None,
                    fired: None,
                    propositions,
                });
            }
        }
        for event in trace {
            match *event {
                TraceEvent::Degree {
                    block,
                    rule,
                    degree,
                } => rules[first[block] + rule].degree = Some(degree),
                TraceEvent::Fired {
                    block,
                    rule,
                    degree,
                } => rules[first[block] + rule].fired = Some(degree),
            }
        }
        rules
    }

    /// Appends the degree of every proposition of `a` (a rule of block `b`).
    fn proposition_degrees(&self, b: usize, a: &Antecedent, out: &mut Vec<PropositionDegree>) {
        match a {
            Antecedent::Proposition(p) => out.push(PropositionDegree {
                variable: p.variable,
                term: p.term,
                degree: self.proposition_degree(b, p),
            }),
            Antecedent::And(l, r) | Antecedent::Or(l, r) => {
                self.proposition_degrees(b, l, out);
                self.proposition_degrees(b, r, out);
            }
            Antecedent::Not(e) => self.proposition_degrees(b, e, out),
        }
    }

    /// One proposition's degree, by the engine's own antecedent evaluation.
    fn proposition_degree(&self, b: usize, p: &Proposition) -> f64 {
        RuleContext {
            system: &self.system,
            inputs: &self.inputs,
            values: &self.values,
            membership: None,
            input_offset: &self.input_offset,
            activated: &self.activated,
        }
        .degree(
            &self.system.rule_blocks[b],
            &Antecedent::Proposition(p.clone()),
        )
    }

    /// Per output, the activated terms with the rule that activated each: the firings in
    /// the trace are in the order `trigger` pushed the terms.
    fn attribute(
        &self,
        trace: &[TraceEvent],
        rules: &[RuleExplanation],
    ) -> Vec<Vec<ActivatedTerm>> {
        let flat = |block: usize, rule: usize| {
            rules
                .iter()
                .position(|e| e.block == block && e.rule == rule)
                .expect("every traced rule is listed")
        };
        let mut next = vec![0; self.system.outputs.len()];
        let mut out: Vec<Vec<ActivatedTerm>> = vec![Vec::new(); self.system.outputs.len()];
        for event in trace {
            let TraceEvent::Fired { block, rule, .. } = *event else {
                continue;
            };
            let index = flat(block, rule);
            for c in &self.system.rule_blocks[block].rules[rule].consequents {
                if !self.system.outputs[c.output].enabled {
                    continue;
                }
                let a = self.activated[c.output][next[c.output]];
                next[c.output] += 1;
                out[c.output].push(ActivatedTerm {
                    term: a.term,
                    degree: a.degree,
                    implication: a.implication,
                    rule: index,
                });
            }
        }
        debug_assert!(
            next.iter().zip(&self.activated).all(|(&n, a)| n == a.len()),
            "every activated term comes from a traced firing"
        );
        out
    }
}
