//! A read-only description of a [`CellPlan`]: what generated code (fcl-codegen) needs to
//! emit the same per-cell evaluation, without access to the plan's private tables.
//!
//! The numbering is the plan's own: input `k` of the plan (0 or 1) is system input
//! [`InputLayout::input`]; its `breaks.len()` sorted breaks cut the line into
//! `2 * breaks.len() + 1` cells, cell `2j` the open interval between breaks `j - 1` and
//! `j` (unbounded at the ends) and cell `2j + 1` break `j` itself. The firings of cell
//! pair `(c0, c1)` are [`PlanLayout::pairs`]`[c0 * inputs[1].cells.len() + c1]`, in rule
//! order (a rule's consequents in their order), which is the order the general path
//! activates them in.

use super::super::norm::TNorm;
use super::{CellPlan, Piece};

/// The plan of a system, as [`CellPlan::layout`] describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanLayout {
    /// The rule block's conjunction (minimum or algebraic product).
    pub conjunction: TNorm,
    /// The plan's two inputs, in plan order (the order the first enabled rule names them).
    pub inputs: [InputLayout; 2],
    /// Per cell pair `c0 * inputs[1].cells.len() + c1`, its firings in rule order.
    pub pairs: Vec<Vec<FiringLayout>>,
}

/// One input's cells.
#[derive(Clone, Debug, PartialEq)]
pub struct InputLayout {
    /// Which input of the system.
    pub input: usize,
    /// The sorted distinct finite ends of the input's terms' zero intervals and of their
    /// vertices' tolerance margins (where a [`Piece`] may change).
    pub breaks: Vec<f64>,
    /// Per cell (see the module documentation), the terms (indices into the input's
    /// terms, ascending) that can be non-zero in it; the others are exactly 0 there.
    pub cells: Vec<Vec<usize>>,
    /// Per cell, when every listed term takes one branch of its formula throughout the
    /// cell, that branch per listed term (aligned with `cells[c]`): generated code that
    /// computes it gets the plan's bits. `None` where the general formulas stay.
    pub pieces: Vec<Option<Vec<Piece>>>,
}

/// One rule consequent fired in a cell pair: the output term's degree is raised to
/// `weight * conjunction(first operand, second operand)` when that is at least
/// fuzzylite's threshold (`op::MACHEPS`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FiringLayout {
    /// The rule's index in its block.
    pub rule: usize,
    /// The rule's weight.
    pub weight: f64,
    /// The term of plan input 0 and of plan input 1 that the rule reads.
    pub terms: [usize; 2],
    /// Whether the rule names plan input 1 first: the conjunction then takes its
    /// operands in that order (which matters for NaN-free bit equality only through
    /// the operation order, kept as the general path has it).
    pub swapped: bool,
    /// The output the consequent clips.
    pub output: usize,
    /// The output's term.
    pub term: usize,
    /// The term's degree slot within its output: for a `COG_EXACT` output its position
    /// order (the closed form's slot), for a sampled output the term index.
    pub slot: usize,
}

impl CellPlan {
    /// The plan's cells and firings, for code generators that emit the same evaluation.
    pub fn layout(&self) -> PlanLayout {
        let inputs = self.inputs.each_ref().map(|c| InputLayout {
            input: c.input,
            breaks: c.breaks.clone(),
            cells: (0..c.cells())
                .map(|k| c.listed(k).iter().map(|&t| t as usize).collect())
                .collect(),
            pieces: c.pieces.clone(),
        });
        let n1 = inputs[1].cells.len();
        let pairs = (0..self.starts.len() - 1)
            .map(|p| {
                let (c0, c1) = (p / n1, p % n1);
                let span = self.starts[p] as usize..self.starts[p + 1] as usize;
                self.firings[span.clone()]
                    .iter()
                    .zip(&self.origins[span])
                    .map(|(f, origin)| {
                        let (mut a, mut b) = (usize::from(f.a), usize::from(f.b));
                        let swapped = a >= self.second;
                        if swapped {
                            (a, b) = (b, a);
                        }
                        FiringLayout {
                            rule: origin.rule as usize,
                            weight: f.weight,
                            terms: [inputs[0].cells[c0][a], inputs[1].cells[c1][b - self.second]],
                            swapped,
                            output: usize::from(f.output),
                            term: origin.term as usize,
                            slot: usize::from(f.local),
                        }
                    })
                    .collect()
            })
            .collect();
        PlanLayout {
            conjunction: self.conjunction,
            inputs,
            pairs,
        }
    }
}
