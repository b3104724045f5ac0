//! Rule activation: fuzzylite's `Activation::activate` for one rule block — each rule's
//! degree, which rules fire under the block's activation method, and the terms they
//! activate on the outputs.
//!
//! The general method on the fast path visits only the rules that can fire, through the
//! block's [`RuleIndex`]: a rule table's non-zero cells with their firings reduced at
//! build time, or the rules whose propositions all have non-zero memberships, in rule
//! order. Either way the same rules fire with the same degrees in the same order as the
//! reference path, which evaluates every rule. While [`Engine::explain`] runs, every
//! degree and firing is recorded in the trace.

use super::rule_index::RuleIndex;
use super::{Activated, Engine, EvaluationPath, TraceEvent};
use crate::fuzzy::hedge::Hedge;
use crate::fuzzy::op;
use crate::fuzzy::system::{
    Activation, Antecedent, Comparison, FuzzySystem, OutputVariable, Rule, RuleBlock, VariableRef,
};
use crate::fuzzy::term::TermContext;

impl Engine {
    /// Activates the rules of block `b` by its activation method, appending the terms
    /// they activate to `self.activated`.
    pub(super) fn activate_block(&mut self, b: usize, path: EvaluationPath) {
        let fast = path == EvaluationPath::Fast;
        match self.system.rule_blocks[b].activation {
            Activation::General if fast && self.rule_index[b].is_some() => {
                if !self.fire_cells(b) {
                    self.activate_indexed(b);
                }
            }
            Activation::General => self.activate_each(b, path),
            Activation::GeneralExact => self.activate_exact(b, path),
            Activation::Proportional => self.activate_proportional(b, path),
            Activation::Threshold { comparison, value } => {
                self.activate_threshold(b, path, comparison, value)
            }
            Activation::First { n, threshold } => self.activate_first(b, path, n, threshold, false),
            Activation::Last { n, threshold } => self.activate_first(b, path, n, threshold, true),
            Activation::Highest { n, threshold } => {
                self.activate_extreme(b, path, n, threshold, true)
            }
            Activation::Lowest { n, threshold } => {
                self.activate_extreme(b, path, n, threshold, false)
            }
        }
    }

    /// The degree of rule `r` of block `b` (weight × antecedent), recorded in the trace.
    fn rule_degree(&mut self, b: usize, r: usize, path: EvaluationPath) -> f64 {
        let block = &self.system.rule_blocks[b];
        let d = RuleContext {
            system: &self.system,
            inputs: &self.inputs,
            values: &self.values,
            membership: match path {
                EvaluationPath::Fast => Some(&self.membership),
                EvaluationPath::Reference => None,
            },
            input_offset: &self.input_offset,
            activated: &self.activated,
        }
        .rule_degree(block, &block.rules[r]);
        if let Some(trace) = &mut self.trace {
            trace.push(TraceEvent::Degree {
                block: b,
                rule: r,
                degree: d,
            });
        }
        d
    }

    /// Triggers rule `r` of block `b` at degree `d` ([`trigger`]), recording a firing.
    fn trigger_rule(&mut self, b: usize, r: usize, d: f64) {
        let block = &self.system.rule_blocks[b];
        let fired = trigger(
            &self.system.outputs,
            &mut self.activated,
            block,
            &block.rules[r],
            d,
        );
        if fired && let Some(trace) = &mut self.trace {
            trace.push(TraceEvent::Fired {
                block: b,
                rule: r,
                degree: d,
            });
        }
    }

    /// The general method, every enabled rule in order: the reference path, and the fast
    /// path of a block without a rule index.
    fn activate_each(&mut self, b: usize, path: EvaluationPath) {
        for r in 0..self.system.rule_blocks[b].rules.len() {
            if self.system.rule_blocks[b].rules[r].enabled {
                let d = self.rule_degree(b, r, path);
                self.trigger_rule(b, r, d);
            }
        }
    }

    /// The general method on a rule table with build-time firings: the non-zero cells in
    /// order, each pushing its firings' `weight * conjunction(mu_0, mu_1)` where positive
    /// (see [`RuleIndex::cell_firings`]); false, doing nothing, for a block without them.
    /// Not traced: [`Engine::explain`] takes the reference path.
    fn fire_cells(&mut self, b: usize) -> bool {
        let block = &self.system.rule_blocks[b];
        let Some(RuleIndex {
            by_cell: Some((i0, i1, _)),
            cell_firings: Some(firings),
            ..
        }) = &self.rule_index[b]
        else {
            return false;
        };
        let conjunction = block
            .conjunction
            .expect("validated: `and` has a conjunction");
        let n1 = self.system.inputs[*i1].terms.len();
        let (base0, base1) = (self.input_offset[*i0], self.input_offset[*i1]);
        let mut mask0 = self.nonzero_terms[*i0];
        while mask0 != 0 {
            let t0 = mask0.trailing_zeros() as usize;
            mask0 &= mask0 - 1;
            let mu0 = self.membership[base0 + t0];
            let mut mask1 = self.nonzero_terms[*i1];
            while mask1 != 0 {
                let t1 = mask1.trailing_zeros() as usize;
                mask1 &= mask1 - 1;
                let mu = conjunction.compute(mu0, self.membership[base1 + t1]);
                for f in &firings[t0 * n1 + t1] {
                    let d = f.weight * mu;
                    if op::is_gt(d, 0.0) {
                        self.activated[f.output].push(Activated {
                            term: f.term,
                            degree: d,
                            implication: block.implication,
                        });
                    }
                }
            }
        }
        true
    }

    /// The general method through the rule index: collects the rules whose propositions
    /// all have non-zero memberships, sorts them into rule order and triggers them; an
    /// unhedged pair's degree is read straight from the membership cache.
    fn activate_indexed(&mut self, b: usize) {
        self.collect_candidates(b);
        for k in 0..self.order.len() {
            let r = self.order[k];
            let pair = match &self.rule_index[b] {
                Some(index) if index.pair[r] => Some([index.props[r][0], index.props[r][1]]),
                _ => None,
            };
            let d = match pair {
                Some([(i0, t0), (i1, t1)]) => {
                    let block = &self.system.rule_blocks[b];
                    let conjunction = block
                        .conjunction
                        .expect("validated: `and` has a conjunction");
                    block.rules[r].weight
                        * conjunction.compute(
                            self.membership[self.input_offset[i0] + t0],
                            self.membership[self.input_offset[i1] + t1],
                        )
                }
                None => self.rule_degree(b, r, EvaluationPath::Fast),
            };
            self.trigger_rule(b, r, d);
        }
    }

    /// Fills `self.order` with the rules of block `b` that can fire, ascending: through
    /// the cell index where there is one, else by each rule's first proposition, keeping
    /// those whose other propositions are non-zero too.
    fn collect_candidates(&mut self, b: usize) {
        self.order.clear();
        let Some(index) = &self.rule_index[b] else {
            return;
        };
        if let Some((i0, i1, cells)) = &index.by_cell {
            let n1 = self.system.inputs[*i1].terms.len();
            let mut mask0 = self.nonzero_terms[*i0];
            while mask0 != 0 {
                let t0 = mask0.trailing_zeros() as usize;
                mask0 &= mask0 - 1;
                let mut mask1 = self.nonzero_terms[*i1];
                while mask1 != 0 {
                    let t1 = mask1.trailing_zeros() as usize;
                    mask1 &= mask1 - 1;
                    self.order.extend_from_slice(&cells[t0 * n1 + t1]);
                }
            }
        } else {
            for (i, by_term) in index.by_first.iter().enumerate() {
                let mut mask = self.nonzero_terms[i];
                while mask != 0 {
                    let t = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    for &r in &by_term[t] {
                        if index.props[r][1..]
                            .iter()
                            .all(|&(vi, vt)| self.nonzero_terms[vi] >> vt & 1 == 1)
                        {
                            self.order.push(r);
                        }
                    }
                }
            }
        }
        if !self.order.is_sorted() {
            self.order.sort_unstable();
        }
    }

    /// `GeneralExact`: every enabled rule with a degree above 0, compared exactly (not
    /// fuzzylite 6's tolerant comparison).
    fn activate_exact(&mut self, b: usize, path: EvaluationPath) {
        for r in 0..self.system.rule_blocks[b].rules.len() {
            if !self.system.rule_blocks[b].rules[r].enabled {
                continue;
            }
            let d = self.rule_degree(b, r, path);
            if d > 0.0 {
                let block = &self.system.rule_blocks[b];
                fire(
                    &self.system.outputs,
                    &mut self.activated,
                    block,
                    &block.rules[r],
                    d,
                );
                if let Some(trace) = &mut self.trace {
                    trace.push(TraceEvent::Fired {
                        block: b,
                        rule: r,
                        degree: d,
                    });
                }
            }
        }
    }

    /// `Proportional`: each rule's degree divided by the sum of all degrees.
    fn activate_proportional(&mut self, b: usize, path: EvaluationPath) {
        let n = self.system.rule_blocks[b].rules.len();
        let mut sum = 0.0;
        for r in 0..n {
            let d = self.rule_degree(b, r, path);
            self.degrees[r] = d;
            sum += d;
        }
        for r in 0..n {
            let d = self.degrees[r] / sum;
            self.trigger_rule(b, r, d);
        }
    }

    /// `Threshold`: the rules whose degree compares to `value` as `comparison` says.
    fn activate_threshold(
        &mut self,
        b: usize,
        path: EvaluationPath,
        comparison: Comparison,
        value: f64,
    ) {
        for r in 0..self.system.rule_blocks[b].rules.len() {
            let d = self.rule_degree(b, r, path);
            if compare(comparison, d, value) {
                self.trigger_rule(b, r, d);
            }
        }
    }

    /// `First` (or `Last`, from the end): the first `n` rules with a positive degree of
    /// at least `threshold`. Every rule's degree is computed (and traced), as in fuzzylite.
    fn activate_first(
        &mut self,
        b: usize,
        path: EvaluationPath,
        n: usize,
        threshold: f64,
        last: bool,
    ) {
        let count = self.system.rule_blocks[b].rules.len();
        let mut fired = 0;
        for k in 0..count {
            let r = if last { count - 1 - k } else { k };
            let d = self.rule_degree(b, r, path);
            if fired < n && op::is_gt(d, 0.0) && op::is_ge(d, threshold) {
                self.trigger_rule(b, r, d);
                fired += 1;
            }
        }
    }

    /// `Highest` (or `Lowest`): the `n` rules of highest (lowest) positive degree of at
    /// least `threshold`, in order of degree; ties keep rule order.
    fn activate_extreme(
        &mut self,
        b: usize,
        path: EvaluationPath,
        n: usize,
        threshold: f64,
        highest: bool,
    ) {
        self.order.clear();
        for r in 0..self.system.rule_blocks[b].rules.len() {
            let d = self.rule_degree(b, r, path);
            self.degrees[r] = d;
            if op::is_gt(d, 0.0) && op::is_ge(d, threshold) {
                self.order.push(r);
            }
        }
        let degrees = &self.degrees;
        // Unstable sorting with the index as tie-break does not allocate.
        self.order.sort_unstable_by(|&a, &b| {
            let (da, db) = (degrees[a], degrees[b]);
            let by_degree = if highest {
                db.total_cmp(&da)
            } else {
                da.total_cmp(&db)
            };
            by_degree.then(a.cmp(&b))
        });
        for k in 0..self.order.len().min(n) {
            let r = self.order[k];
            self.trigger_rule(b, r, self.degrees[r]);
        }
    }
}

/// What a rule's antecedent reads while a block is activated.
pub(super) struct RuleContext<'a> {
    pub(super) system: &'a FuzzySystem,
    pub(super) inputs: &'a [f64],
    pub(super) values: &'a [f64],
    /// The per-evaluation membership cache (fast path), or `None` to compute live.
    pub(super) membership: Option<&'a [f64]>,
    pub(super) input_offset: &'a [usize],
    pub(super) activated: &'a [Vec<Activated>],
}

impl RuleContext<'_> {
    /// `weight * antecedent`, fuzzylite's `Rule::activateWith`.
    fn rule_degree(&self, block: &RuleBlock, rule: &Rule) -> f64 {
        rule.weight * self.degree(block, &rule.antecedent)
    }

    /// fuzzylite's `Antecedent::activationDegree`.
    pub(super) fn degree(&self, block: &RuleBlock, a: &Antecedent) -> f64 {
        match a {
            Antecedent::Proposition(p) => {
                let enabled = match p.variable {
                    VariableRef::Input(i) => self.system.inputs[i].enabled,
                    VariableRef::Output(o) => self.system.outputs[o].enabled,
                };
                if !enabled {
                    return 0.0;
                }
                if p.hedges.last() == Some(&Hedge::Any) {
                    return Hedge::apply_all(&p.hedges, f64::NAN);
                }
                let t = p
                    .term
                    .expect("validated: a term unless the last hedge is any");
                let mu = match (p.variable, self.membership) {
                    (VariableRef::Input(i), Some(cache)) => cache[self.input_offset[i] + t],
                    (VariableRef::Input(i), None) => self.system.inputs[i].terms[t].membership(
                        self.inputs[i],
                        TermContext {
                            inputs: self.inputs,
                            outputs: self.values,
                        },
                    ),
                    (VariableRef::Output(o), _) => {
                        let aggregation = self.system.outputs[o].aggregation;
                        let mut result = 0.0;
                        for act in self.activated[o].iter().filter(|act| act.term == t) {
                            result = match aggregation {
                                Some(s) => s.compute(result, act.degree),
                                None => result + act.degree,
                            };
                        }
                        result
                    }
                };
                Hedge::apply_all(&p.hedges, mu)
            }
            Antecedent::And(l, r) => block
                .conjunction
                .expect("validated: `and` has a conjunction")
                .compute(self.degree(block, l), self.degree(block, r)),
            Antecedent::Or(l, r) => block
                .disjunction
                .expect("validated: `or` has a disjunction")
                .compute(self.degree(block, l), self.degree(block, r)),
            Antecedent::Not(e) => 1.0 - self.degree(block, e),
        }
    }
}

/// fuzzylite's `Rule::trigger` and `Consequent::modify`: hedges accumulate along the
/// consequents, as in fuzzylite. Returns whether the rule fired.
fn trigger(
    outputs: &[OutputVariable],
    activated: &mut [Vec<Activated>],
    block: &RuleBlock,
    rule: &Rule,
    degree: f64,
) -> bool {
    if !(rule.enabled && op::is_gt(degree, 0.0)) {
        return false;
    }
    fire(outputs, activated, block, rule, degree);
    true
}

/// Fires `rule` at `degree` whatever the degree: its consequents' activated terms, with
/// the hedges accumulating along them as in fuzzylite.
fn fire(
    outputs: &[OutputVariable],
    activated: &mut [Vec<Activated>],
    block: &RuleBlock,
    rule: &Rule,
    degree: f64,
) {
    let mut d = degree;
    for c in &rule.consequents {
        if outputs[c.output].enabled {
            d = Hedge::apply_all(&c.hedges, d);
            activated[c.output].push(Activated {
                term: c.term,
                degree: d,
                implication: block.implication,
            });
        }
    }
}

/// Whether degree `d` compares to `v` as `c` says, with fuzzylite's tolerant comparisons.
fn compare(c: Comparison, d: f64, v: f64) -> bool {
    match c {
        Comparison::LessThan => op::is_lt(d, v),
        Comparison::LessThanOrEqual => op::is_le(d, v),
        Comparison::Equal => op::is_eq(d, v),
        Comparison::NotEqual => !op::is_eq(d, v),
        Comparison::GreaterThanOrEqual => op::is_ge(d, v),
        Comparison::GreaterThan => op::is_gt(d, v),
    }
}
