//! The unrolled form of the per-cell plan (`--unroll`): which pairs of input cells get
//! their own straight-line code, and what that code computes, shared by the Rust and the
//! C emitters (`rust/emit/unrolled.rs`, `c/emit/unrolled.rs`), so that both print the same
//! operations.
//!
//! A pair is unrolled when both of its cells are open intervals whose listed memberships
//! each take one branch of their formula throughout ([`Axis::pieces`]): the wide cells
//! between the terms' vertices, where nearly every input lands. Its code computes the
//! memberships its firings read (in `f64` by their [`fcl_runtime::fuzzy::cells::Piece`],
//! constants folded; in `f32` by the general formulas), the firings in rule order into one
//! local per fired slot (output, term), and per output only the slots that can fire there,
//! in slot order, through the prelude's closed-form slot sums. Every other pair (a cell
//! around a vertex, within its tolerance band, or an input exactly on a break) takes the
//! module's general path, so no firing table is stored.
//!
//! The arm's values after its memberships come from [`arm`] (its conjunctions, slot
//! degrees and slot sums, in the plain forms its operands allow). The dispatch is dense
//! ([`dispatch`]): for nearly every input the key is the pair of coarse [`direct`] bins
//! the inputs fall in, once two comparisons per input confirm that each lies in the
//! cell its bin names; otherwise each input's cell has a *wide number* ([`WideNumbers`]:
//! its rank among the axis's wide cells, or the count of wide cells for any other cell),
//! found by one load from a fine uniform [`grid`] of bins that hold no break (a binary
//! search in the few that do), and the key is `w0 * (wide1 + 1) + w1` past the direct
//! keys. So `match` and `switch` jump through one table, with a short chain of
//! operations from the inputs to the jump.
//!
//! Same bits as the general path: the operations are the tabled per-cell path's
//! ([`super::cells`]) on the same operands; a slot that cannot fire in the pair has degree
//! `+0`, and the closed form's term for a zero degree adds nothing and only resets the
//! previous degree, which the code does explicitly at every gap between the pair's slots.

pub mod arm;
pub mod caps;
pub mod direct;
pub mod dispatch;
pub mod grid;
pub mod shared;
#[cfg(test)]
mod test_points;

use super::cells::{Axis, CellPlan};

/// Most firings plus slot sums the unrolled code may hold, 2 048: a firing is at most a
/// conjunction, a firing test and a maximum (firings that share a conjunction share it),
/// a slot's closed-form sums a dozen floating-point operations with their constants
/// folded; the paper's system (100 pairs, 972 firings and 591 slot sums, 1 563 in all)
/// compiles to 98 kB of x86-64 code (gcc 12 `-O2`, `double`), about 63 bytes per
/// operation, so the limit keeps a module's unrolled path near 130 kB.
/// Above it, `--unroll` is refused (`--cell-plan`'s tables may serve, within their own limit).
pub const MAX_UNROLLED_OPS: usize = 2048;

/// How much unrolled code a module has, known before it is printed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UnrolledSize {
    /// Pairs of cells with their own code.
    pub pairs: usize,
    /// Rule firings over all those pairs.
    pub firings: usize,
    /// Closed-form (or sampled) slot terms over all those pairs and outputs.
    pub slots: usize,
}

impl UnrolledSize {
    /// Firings plus slot sums, the figure [`MAX_UNROLLED_OPS`] limits.
    pub fn ops(&self) -> usize {
        self.firings + self.slots
    }
}

/// One pair of cells with its own straight-line code.
#[derive(Clone, Debug, PartialEq)]
pub struct UnrolledPair {
    /// The pair's index in [`CellPlan::pairs`]: `c0 * cells1 + c1`.
    pub index: usize,
    /// The dispatch's key: `w0 * (wide1 + 1) + w1` over the cells' wide numbers
    /// ([`WideNumbers::key`]).
    pub key: usize,
    /// The two cells.
    pub cells: [usize; 2],
    /// Per input, the positions in its cell's listing that the firings read, ascending.
    pub read: [Vec<usize>; 2],
    /// Per output, the terms that some firing of the pair raises, ascending.
    pub slots: Vec<Vec<usize>>,
}

impl UnrolledPair {
    /// Per output, the slot runs: the slots in order, split wherever a term between two
    /// of them cannot fire in the pair (its degree is `+0`, so the closed form's previous
    /// degree restarts at 0 there).
    pub fn runs(&self, output: usize) -> Vec<&[usize]> {
        runs(&self.slots[output])
    }
}

/// The runs of `slots` (ascending terms of one output): split wherever a term between two
/// of them is missing ([`UnrolledPair::runs`]).
pub fn runs(slots: &[usize]) -> Vec<&[usize]> {
    let mut runs = Vec::new();
    let mut start = 0;
    for i in 1..=slots.len() {
        if i == slots.len() || slots[i] != slots[i - 1] + 1 {
            runs.push(&slots[start..i]);
            start = i;
        }
    }
    runs
}

/// The arm's comment for `pair` (of `plan`): its cells and the rules that fire there,
/// in rule order.
pub fn pair_comment<T>(plan: &CellPlan<T>, pair: &UnrolledPair) -> String {
    let mut rules: Vec<String> = plan.pairs[pair.index]
        .iter()
        .map(|f| f.rule.to_string())
        .collect();
    rules.dedup();
    let rules = if rules.is_empty() {
        "none".to_string()
    } else {
        rules.join(" ")
    };
    format!(
        "cells ({}, {}): rules {rules}",
        pair.cells[0], pair.cells[1]
    )
}

/// The pairs whose printed arm bodies (`bodies`, one per pair in dispatch order) are the
/// same text, grouped in the order of each group's first pair: one arm serves them all
/// (`8 | 10 =>`, `case 8u: case 10u:`), which shrinks the code (the paper's system: 100
/// pairs, 64 distinct bodies) without changing an operation. Two pairs have the same
/// body when their cells list the same pieces (the cells on both sides of a narrow
/// cell around a vertex that no listed membership changes branch at, e.g.) and the same
/// rules fire.
pub fn shared_bodies(bodies: &[String]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut first: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (i, body) in bodies.iter().enumerate() {
        match first.get(body.as_str()) {
            Some(&g) => groups[g].push(i),
            None => {
                first.insert(body, groups.len());
                groups.push(vec![i]);
            }
        }
    }
    groups
}

/// Whether cell `c` of `axis` is a wide cell: an open interval (even index) whose listed
/// memberships all have a [`fcl_runtime::fuzzy::cells::Piece`].
fn wide<T>(axis: &Axis<T>, c: usize) -> bool {
    c.is_multiple_of(2) && axis.pieces.get(c).is_some_and(Option::is_some)
}

/// Most wide cells an axis may have: the wide numbers are bytes, 255 marks a grid bin
/// that holds a break ([`grid::NEAR`]), and the count of wide cells numbers the others.
pub const MAX_WIDE_CELLS: usize = 254;

/// Per input of the plan, each cell's wide number: its rank among the axis's wide cells,
/// or the count of wide cells (`narrow`) for a cell that is not wide, so that the
/// dispatch's key of a pair with a narrow cell lies beyond every arm's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WideNumbers {
    /// Per axis, per cell, its wide number.
    pub cells: [Vec<u8>; 2],
    /// Per axis, the count of wide cells (the narrow cells' number).
    pub wide: [usize; 2],
}

impl WideNumbers {
    /// The wide numbers of `plan`'s axes; `None` when an axis has more than
    /// [`MAX_WIDE_CELLS`] wide cells.
    pub fn of<T>(plan: &CellPlan<T>) -> Option<WideNumbers> {
        let mut cells = [Vec::new(), Vec::new()];
        let mut wide_count = [0; 2];
        for (k, axis) in plan.axes.iter().enumerate().take(2) {
            let n = axis.listed.len();
            let count = (0..n).filter(|&c| wide(axis, c)).count();
            if count > MAX_WIDE_CELLS {
                return None;
            }
            let mut rank = 0u8;
            cells[k] = (0..n)
                .map(|c| {
                    if wide(axis, c) {
                        rank += 1;
                        rank - 1
                    } else {
                        count as u8
                    }
                })
                .collect();
            wide_count[k] = count;
        }
        Some(WideNumbers {
            cells,
            wide: wide_count,
        })
    }

    /// The dispatch's key of the pair of wide numbers `w0`, `w1`: `w0 * (wide1 + 1) + w1`,
    /// below `wide0 * (wide1 + 1)` exactly when both cells are wide.
    pub fn key(&self, w0: usize, w1: usize) -> usize {
        w0 * (self.wide[1] + 1) + w1
    }
}

/// The pairs of `plan` that get their own code (see the module documentation), in
/// dispatch order, with `outputs` outputs.
pub fn unrolled_pairs<T>(plan: &CellPlan<T>, outputs: usize) -> Vec<UnrolledPair> {
    let cells1 = plan.axes[1].listed.len();
    let numbers = WideNumbers::of(plan);
    let mut pairs = Vec::new();
    for (index, firings) in plan.pairs.iter().enumerate() {
        let cells = [index / cells1, index % cells1];
        if !(wide(&plan.axes[0], cells[0]) && wide(&plan.axes[1], cells[1])) {
            continue;
        }
        let mut read = [Vec::new(), Vec::new()];
        let mut slots = vec![Vec::new(); outputs];
        for f in firings {
            read[0].push(f.a);
            read[1].push(f.b);
            if let Some(s) = slots.get_mut(f.output) {
                s.push(f.term);
            }
        }
        for list in read.iter_mut().chain(slots.iter_mut()) {
            list.sort_unstable();
            list.dedup();
        }
        let key = numbers.as_ref().map_or(index, |n| {
            n.key(
                usize::from(n.cells[0][cells[0]]),
                usize::from(n.cells[1][cells[1]]),
            )
        });
        pairs.push(UnrolledPair {
            index,
            key,
            cells,
            read,
            slots,
        });
    }
    pairs
}

/// The size of the unrolled code of `pairs` (of `plan`).
pub fn unrolled_size<T>(plan: &CellPlan<T>, pairs: &[UnrolledPair]) -> UnrolledSize {
    UnrolledSize {
        pairs: pairs.len(),
        firings: pairs.iter().map(|p| plan.pairs[p.index].len()).sum(),
        slots: pairs.iter().flat_map(|p| &p.slots).map(Vec::len).sum(),
    }
}
