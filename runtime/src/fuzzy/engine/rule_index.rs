//! The rule index of a block: which rules can fire given which input terms have non-zero
//! memberships, built once with the engine so that the general activation method's fast
//! path visits only those rules (see the activation module).

use crate::fuzzy::hedge::Hedge;
use crate::fuzzy::norm::TNorm;
use crate::fuzzy::system::{Activation, Antecedent, FuzzySystem, RuleBlock, VariableRef};

/// A rule block whose rules are conjunctions of input propositions under a conjunction
/// that maps 0 to 0, indexed so that only rules whose propositions are all non-zero are
/// visited.
#[derive(Clone, Debug)]
pub(super) struct RuleIndex {
    /// Per rule: `(input, term)` of each proposition.
    pub(super) props: Vec<Vec<(usize, usize)>>,
    /// Per `(input, term)` of a rule's first proposition: the rules, ascending.
    pub(super) by_first: Vec<Vec<Vec<usize>>>,
    /// Per rule: whether its antecedent is exactly `a AND b` of two unhedged input
    /// propositions, whose degree is then `conjunction(mu_a, mu_b)` read straight from
    /// the membership cache: the same operations as the recursive evaluation, without it.
    pub(super) pair: Vec<bool>,
    /// When every enabled rule is such a pair over the same two inputs `(i0, i1)` (a rule
    /// table): `(i0, i1, rules)` with `rules[t0 * n1 + t1]` the rules reading terms `t0`
    /// and `t1`, ascending, so that the non-zero cells are visited without any check.
    pub(super) by_cell: Option<(usize, usize, Vec<Vec<usize>>)>,
    /// For such a rule table whose rules have no consequent hedges and, per output, come
    /// in cell order (as a RULETABLE writes them): per cell, what firing its rules does,
    /// in rule order. Visiting the non-zero cells in order then appends every output's
    /// activations in rule order, as the general path does, without collecting, sorting
    /// or re-reading the rules.
    pub(super) cell_firings: Option<Vec<Vec<CellFiring>>>,
}

/// One consequent of a rule-table rule, reduced to what firing it does: push
/// `weight * conjunction(mu_0, mu_1)` for `term` of `output` when it is positive.
#[derive(Clone, Copy, Debug)]
pub(super) struct CellFiring {
    pub(super) weight: f64,
    pub(super) output: usize,
    pub(super) term: usize,
}

impl RuleIndex {
    /// The index of `block`, or `None` when its method is not the general one, its
    /// conjunction does not map 0 to 0, an input has more than 64 terms, or a rule is not
    /// a conjunction of input propositions (then every rule is visited).
    pub(super) fn build(system: &FuzzySystem, block: &RuleBlock) -> Option<RuleIndex> {
        if block.activation != Activation::General
            || !matches!(
                block.conjunction,
                None | Some(TNorm::Minimum | TNorm::AlgebraicProduct)
            )
            || system.inputs.iter().any(|v| v.terms.len() > 64)
        {
            return None;
        }
        let mut props = Vec::with_capacity(block.rules.len());
        let mut pair = Vec::with_capacity(block.rules.len());
        let mut by_first: Vec<Vec<Vec<usize>>> = system
            .inputs
            .iter()
            .map(|v| vec![Vec::new(); v.terms.len()])
            .collect();
        for (r, rule) in block.rules.iter().enumerate() {
            let mut p = Vec::new();
            if !conjunctive_inputs(&rule.antecedent, &mut p) {
                return None;
            }
            if rule.enabled {
                by_first[p[0].0][p[0].1].push(r);
            }
            props.push(p);
            pair.push(is_unhedged_pair(&rule.antecedent));
        }
        let by_cell = cell_index(system, block, &props, &pair);
        let cell_firings = by_cell
            .as_ref()
            .and_then(|(_, _, cells)| cell_firings(system, block, cells));
        Some(RuleIndex {
            props,
            by_first,
            pair,
            by_cell,
            cell_firings,
        })
    }
}

/// The cell index of a block whose enabled rules are all unhedged pairs over the same two
/// distinct inputs, or `None`.
fn cell_index(
    system: &FuzzySystem,
    block: &RuleBlock,
    props: &[Vec<(usize, usize)>],
    pair: &[bool],
) -> Option<(usize, usize, Vec<Vec<usize>>)> {
    let first = (0..block.rules.len()).find(|&r| block.rules[r].enabled)?;
    if !pair[first] {
        return None;
    }
    let (i0, i1) = (props[first][0].0, props[first][1].0);
    if i0 == i1 {
        return None;
    }
    let n1 = system.inputs[i1].terms.len();
    let mut cells = vec![Vec::new(); system.inputs[i0].terms.len() * n1];
    for (r, rule) in block.rules.iter().enumerate() {
        if !rule.enabled {
            continue;
        }
        let p = &props[r];
        if !pair[r] || p[0].0 != i0 || p[1].0 != i1 {
            return None;
        }
        cells[p[0].1 * n1 + p[1].1].push(r);
    }
    Some((i0, i1, cells))
}

/// The firings of a cell-indexed block (see [`RuleIndex::cell_firings`]), or `None` when
/// a consequent has hedges or some output's rules are not in cell order, so that
/// visiting cells in order would not trigger each output's rules in rule order.
fn cell_firings(
    system: &FuzzySystem,
    block: &RuleBlock,
    cells: &[Vec<usize>],
) -> Option<Vec<Vec<CellFiring>>> {
    // The cell of each rule; per output, the cell of its last rule so far.
    let mut cell_of = vec![usize::MAX; block.rules.len()];
    for (c, rules) in cells.iter().enumerate() {
        for &r in rules {
            cell_of[r] = c;
        }
    }
    let mut last = vec![0; system.outputs.len()];
    for (r, rule) in block.rules.iter().enumerate() {
        if !rule.enabled {
            continue;
        }
        for c in &rule.consequents {
            if !c.hedges.is_empty() || cell_of[r] < last[c.output] {
                return None;
            }
            last[c.output] = cell_of[r];
        }
    }
    Some(
        cells
            .iter()
            .map(|rules| {
                rules
                    .iter()
                    .flat_map(|&r| {
                        let rule = &block.rules[r];
                        rule.consequents
                            .iter()
                            .filter(|c| system.outputs[c.output].enabled)
                            .map(|c| CellFiring {
                                weight: rule.weight,
                                output: c.output,
                                term: c.term,
                            })
                    })
                    .collect()
            })
            .collect(),
    )
}

/// Whether an antecedent is `a AND b` of two input propositions without hedges.
fn is_unhedged_pair(a: &Antecedent) -> bool {
    let plain = |p: &Antecedent| {
        matches!(p, Antecedent::Proposition(p)
            if matches!(p.variable, VariableRef::Input(_)) && p.term.is_some() && p.hedges.is_empty())
    };
    matches!(a, Antecedent::And(l, r) if plain(l) && plain(r))
}

/// Collects the `(input, term)` propositions of an `and`-only antecedent whose hedges all
/// map 0 to 0; false for anything else.
fn conjunctive_inputs(a: &Antecedent, out: &mut Vec<(usize, usize)>) -> bool {
    match a {
        Antecedent::Proposition(p) => match (p.variable, p.term) {
            (VariableRef::Input(i), Some(t))
                if p.hedges.iter().all(|h| {
                    matches!(
                        h,
                        Hedge::Very | Hedge::Extremely | Hedge::Somewhat | Hedge::Seldom
                    )
                }) =>
            {
                out.push((i, t));
                true
            }
            _ => false,
        },
        Antecedent::And(l, r) => conjunctive_inputs(l, out) && conjunctive_inputs(r, out),
        _ => false,
    }
}
