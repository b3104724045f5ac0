//! Why an output took its DEFAULT: no rule activated it at this point.
//!
//! The reason names the rules that conclude the output (their degrees, and the degrees
//! of their propositions, are in the explanation's rule list) and the uncovered cells:
//! the combinations of one non-zero term per input (over the inputs those rules read)
//! that no rule's antecedent matches. A rule matches a cell when its antecedent, read
//! crisply (the cell's terms true, every other term false, hedges applied, a proposition
//! about an output taken as true), holds. A complete rule table leaves no cell
//! uncovered; a `-` cell of a RULETABLE is one.

use super::RuleExplanation;
use crate::fuzzy::hedge::Hedge;
use crate::fuzzy::system::{Antecedent, FuzzySystem, VariableRef};

/// Most cells a reason lists; beyond, [`DefaultReason::truncated`] is set.
pub const MAX_CELLS: usize = 256;

/// Why an output has its default value.
#[derive(Clone, Debug, PartialEq)]
pub struct DefaultReason {
    /// What the output took.
    pub taken: DefaultTaken,
    /// The enabled rules (in enabled blocks) that conclude the output: indices into
    /// [`super::Explanation::rules`]. Empty when no rule concludes it at all.
    pub rules: Vec<usize>,
    /// The inputs the cells range over (those the concluding rules read), ascending.
    pub dimensions: Vec<usize>,
    /// The dimensions whose value lies in none of their terms (no cell can fire).
    pub outside: Vec<usize>,
    /// The cells at this point that no concluding rule matches.
    pub uncovered: Vec<Cell>,
    /// Whether more than [`MAX_CELLS`] cells exist at this point (only the first are
    /// examined).
    pub truncated: bool,
}

/// What an output without activated terms took.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DefaultTaken {
    /// Its `DEFAULT` value.
    Default,
    /// Its previous value (lock-previous, `DEFAULT := NC`).
    Previous,
}

/// One combination of non-zero input terms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cell {
    /// One term per dimension of the reason, in the same order.
    pub terms: Vec<usize>,
}

/// The reason for output `o`, given each input term's membership and the rule list.
pub(super) fn reason(
    system: &FuzzySystem,
    o: usize,
    taken: DefaultTaken,
    memberships: &[Vec<f64>],
    rules: &[RuleExplanation],
) -> DefaultReason {
    let concluding: Vec<usize> = rules
        .iter()
        .enumerate()
        .filter(|(_, e)| {
            let block = &system.rule_blocks[e.block];
            let rule = &block.rules[e.rule];
            block.enabled && rule.enabled && rule.consequents.iter().any(|c| c.output == o)
        })
        .map(|(k, _)| k)
        .collect();
    let antecedent = |k: usize| &system.rule_blocks[rules[k].block].rules[rules[k].rule].antecedent;
    let mut dimensions = Vec::new();
    for &k in &concluding {
        inputs_of(antecedent(k), &mut dimensions);
    }
    dimensions.sort_unstable();
    dimensions.dedup();
    let live: Vec<Vec<usize>> = dimensions
        .iter()
        .map(|&i| {
            (0..memberships[i].len())
                .filter(|&t| memberships[i][t] > 0.0)
                .collect()
        })
        .collect();
    let outside = dimensions
        .iter()
        .zip(&live)
        .filter(|(_, terms)| terms.is_empty())
        .map(|(&i, _)| i)
        .collect();
    let mut uncovered = Vec::new();
    let count = live
        .iter()
        .map(Vec::len)
        .try_fold(1usize, usize::checked_mul);
    let truncated = count.is_none_or(|n| n > MAX_CELLS);
    for n in 0..count.unwrap_or(usize::MAX).min(MAX_CELLS) {
        // The n-th cell, the last dimension varying fastest.
        let mut rest = n;
        let mut terms = vec![0; live.len()];
        for (slot, options) in terms.iter_mut().zip(&live).rev() {
            *slot = options[rest % options.len()];
            rest /= options.len();
        }
        let cell = Cell { terms };
        if !concluding
            .iter()
            .any(|&k| matches(antecedent(k), &dimensions, &cell))
        {
            uncovered.push(cell);
        }
    }
    DefaultReason {
        taken,
        rules: concluding,
        dimensions,
        outside,
        uncovered,
        truncated,
    }
}

/// Appends the inputs that `a`'s propositions read.
fn inputs_of(a: &Antecedent, out: &mut Vec<usize>) {
    match a {
        Antecedent::Proposition(p) => {
            if let VariableRef::Input(i) = p.variable {
                out.push(i);
            }
        }
        Antecedent::And(l, r) | Antecedent::Or(l, r) => {
            inputs_of(l, out);
            inputs_of(r, out);
        }
        Antecedent::Not(e) => inputs_of(e, out),
    }
}

/// Whether `a` holds crisply at `cell` (see the module's documentation).
fn matches(a: &Antecedent, dimensions: &[usize], cell: &Cell) -> bool {
    match a {
        Antecedent::Proposition(p) => match (p.variable, p.term) {
            (VariableRef::Input(i), Some(t)) => {
                let k = dimensions
                    .binary_search(&i)
                    .expect("the dimensions hold every input the rules read");
                let truth = if cell.terms[k] == t { 1.0 } else { 0.0 };
                Hedge::apply_all(&p.hedges, truth) > 0.0
            }
            _ => true,
        },
        Antecedent::And(l, r) => matches(l, dimensions, cell) && matches(r, dimensions, cell),
        Antecedent::Or(l, r) => matches(l, dimensions, cell) || matches(r, dimensions, cell),
        Antecedent::Not(e) => !matches(e, dimensions, cell),
    }
}
