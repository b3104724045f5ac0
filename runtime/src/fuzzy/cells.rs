//! The centroid of a two-input rule table, planned per input cell at build time.
//!
//! Each input's line is cut at the ends of its terms' zero intervals
//! ([`super::term::NamedTerm::zero_outside`]) and at the tolerance margins of their
//! vertices ([`piece`]) into cells; in a cell only the terms listed for it can be
//! non-zero (two of seven in a partition), and in most cells each listed membership is
//! one fixed formula ([`Piece`]: a triangle's edge, a constant). For each pair of cells
//! the plan holds, in rule order, the firings of the rules whose two terms are both
//! listed: which memberships to conjoin, the rule's weight and the output slot it
//! clips. At run time one evaluation finds the two cells (a uniform-grid lookup and
//! four comparisons each where the breaks allow, [`grid`], else a binary search),
//! computes the listed memberships (by their pieces where the cell has them, each as one
//! affine formula so that no `match` picks the shape; else by the general formulas), runs
//! the pair's firings into per-slot degrees (fixed-size buffers that the firings' indices
//! cannot overrun, so without bounds checks) and defuzzifies each output: `COG_EXACT` in
//! the closed form of [`super::exact_pairwise`], `COG` (sampled, any resolution) over only
//! the samples where a fired term is non-zero ([`sampled`]). Where every output is
//! `COG_EXACT`, a pair of wide cells (open intervals of at most two listed terms with
//! pieces) takes instead a kernel without data-dependent branches over the pair padded
//! to the system's fixed shape at build time ([`padded`]), so that its cost does not
//! depend on which cells the point is in. It skips the general path's
//! activation lists and their merge, not any arithmetic: every membership, conjunction,
//! weight product, maximum and sum is the same operation on the same operands (an affine
//! membership multiplies by 1, divides by 1 or adds 0 where its piece does not, which
//! changes at most the sign of a zero membership, and a zero fires nothing), so the
//! results are the same bits (tests check it against the general and the reference
//! path).
//!
//! Which systems qualify ([`CellPlan::build`], else the engine takes its general path):
//! - one enabled rule block, `General` activation, conjunction minimum or product (both
//!   map a zero membership to 0), implication minimum;
//! - every enabled rule is `a IS s AND b IS t` over the same two distinct enabled inputs,
//!   without hedges on either side;
//! - every output is enabled and aggregated by maximum, and either `COG_EXACT` with terms
//!   that overlap only as a partition's neighbours (a [`PairwiseTerms`] structure) or
//!   `COG` with a build-time sample table (static terms, a finite range) and at most 64
//!   terms; the other defuzzifiers (bisector, maxima, weighted) take the general path;
//! - the plan fits in [`MAX_PLAN_BYTES`], and no two cells list more than 256 terms
//!   together (the membership buffer's `u8` index).
//!
//! Input terms may be of any shape: a cell lists every term whose zero interval meets
//! it, and a term with no bounded zero interval (a Gaussian) is listed everywhere. A NaN
//! input (whose NaN memberships the minimum ignores, so that every rule reads the other
//! input) takes the general path.

use super::Defuzzifier;
use super::engine::SampleTable;
use super::exact_pairwise::{self, PairwiseTerms};
use super::norm::{SNorm, TNorm};
use super::op;
use super::system::{
    Activation, Antecedent, FuzzySystem, InputVariable, OutputVariable, Rule, RuleBlock,
    VariableRef,
};
use super::term::TermContext;

pub(crate) mod grid;
mod layout;
mod padded;
mod piece;
mod sampled;
use grid::CellGrid;
pub use layout::{FiringLayout, InputLayout, PlanLayout};
use padded::PaddedPairs;
use piece::Affine;
pub use piece::{Piece, branch_breaks};
use sampled::SampledTerms;

/// How far a plan's sampled centroid (`COG`) may lie from the general path's, relative
/// to the output's scale: `|plan − general| ≤ SAMPLED_SUMS_BOUND · max(|min|, |max|)`.
/// The plan sums the same samples in another order (four lanes, or by runs: see
/// `cells/sampled.rs`), so only the rounding of `Σ y_i x_i` and `Σ y_i` differs,
/// which grows with the resolution and with the positions' magnitude (both sums are
/// rounded at the scale of `x`): the tests check it on random outputs at resolutions 2 to
/// 1000, where the worst seen is below 1e-13 of the scale.
pub const SAMPLED_SUMS_BOUND: f64 = 1e-12;

/// The first output at which `a` and `b`, two evaluation paths' outputs of `system`,
/// differ beyond what the paths promise each other, or `None`: the same bits, except that
/// a sampled centroid (`COG`) may lie within [`SAMPLED_SUMS_BOUND`] of its scale, as the
/// cell plan sums its samples in another order; slices of different lengths disagree at the
/// shorter one's end. One statement of the contract, for the tests of every path and for
/// whoever compares generated code with the engine.
pub fn first_disagreement(system: &FuzzySystem, a: &[f64], b: &[f64]) -> Option<usize> {
    if a.len() != b.len() {
        return Some(a.len().min(b.len()));
    }
    system.outputs.iter().enumerate().position(|(o, out)| {
        let same = a[o].to_bits() == b[o].to_bits();
        let scale = out.min.abs().max(out.max.abs());
        let near = matches!(out.defuzzifier, Defuzzifier::Centroid { .. })
            && (a[o] - b[o]).abs() <= SAMPLED_SUMS_BOUND * scale;
        !(same || near)
    })
}

/// Largest plan (firings, cell tables, sample tables, scratch) in bytes: 1 MiB. A rule
/// table of 49 rules over two partitions of 7 triangles takes about 20 kB, and 20 kB more
/// for three `COG` outputs of resolution 100.
pub const MAX_PLAN_BYTES: usize = 1 << 20;

/// One input's cells: the sorted distinct finite ends of its terms' zero intervals and
/// their vertices' margins ([`piece::branch_breaks`]) cut the line into
/// `breaks.len() + 1` open intervals and the breaks themselves.
#[derive(Clone, Debug)]
struct InputCells {
    /// Which input of the system.
    input: usize,
    breaks: Vec<f64>,
    /// Cell `c` lists `terms[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    terms: Vec<u32>,
    /// Per term of the input, its zero interval: outside, the membership is 0 without
    /// computing it, as the general path does.
    bounds: Vec<(f64, f64)>,
    /// Per cell whose every listed term has one [`Piece`] there, those pieces (aligned
    /// with `terms`, at `starts[c]`); `None` for a cell that keeps the general formulas.
    pieces: Vec<Option<Vec<Piece>>>,
    /// The same pieces as one formula each ([`Affine`]), `width` per cell (padded with
    /// zeros), for a finite `x`: cell `c`'s at `affine[c * width..]`.
    affine: Vec<Affine>,
    /// Most terms listed in one cell ([`InputCells::widest`]).
    width: usize,
    /// Per cell with pieces, how many terms it lists (its `affine` row's first entries
    /// are then its memberships); `None` for a cell without pieces.
    by_pieces: Vec<Option<u32>>,
    /// The uniform-grid index of `breaks`, when the breaks allow one; else `cell`
    /// searches `breaks` by bisection.
    grid: Option<CellGrid>,
}

impl InputCells {
    fn build(input: usize, v: &InputVariable) -> InputCells {
        let bounds: Vec<(f64, f64)> = v.terms.iter().map(|t| t.zero_outside()).collect();
        let mut breaks: Vec<f64> = bounds
            .iter()
            .flat_map(|&(lo, hi)| [lo, hi])
            .chain(
                v.terms
                    .iter()
                    .flat_map(piece::branch_breaks)
                    .flat_map(|(lo, hi)| [lo, hi]),
            )
            .filter(|b| b.is_finite())
            .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let (mut starts, mut terms) = (vec![0], Vec::new());
        // Cell 2j is the open interval between breaks j - 1 and j (unbounded at the ends,
        // where it also holds the infinity); cell 2j + 1 is break j itself. A term is
        // listed where its closed zero interval meets the cell.
        let (inf, neg_inf) = (f64::INFINITY, f64::NEG_INFINITY);
        for c in 0..2 * breaks.len() + 1 {
            let j = c / 2;
            let meets = |(a, b): (f64, f64)| {
                if c % 2 == 1 {
                    a <= breaks[j] && b >= breaks[j]
                } else {
                    let lo = j.checked_sub(1).map_or(neg_inf, |k| breaks[k]);
                    let hi = breaks.get(j).copied().unwrap_or(inf);
                    (a < hi || (hi == inf && a <= hi)) && (b > lo || (lo == neg_inf && b >= lo))
                }
            };
            for (t, &bounds) in bounds.iter().enumerate() {
                if meets(bounds) {
                    terms.push(t as u32);
                }
            }
            starts.push(terms.len() as u32);
        }
        let mut cells = InputCells {
            input,
            breaks,
            starts,
            terms,
            bounds,
            pieces: Vec::new(),
            affine: Vec::new(),
            width: 0,
            by_pieces: Vec::new(),
            grid: None,
        };
        cells.pieces = (0..cells.cells())
            .map(|c| {
                let (lo, hi) = cells.extent(c);
                let pieces: Option<Vec<Piece>> = cells
                    .listed(c)
                    .iter()
                    .map(|&t| Piece::of(&v.terms[t as usize], lo, hi))
                    .collect();
                // A NaN constant (an infinite height times 0) is left to the general
                // path, as a NaN membership is.
                pieces.filter(|p| {
                    p.iter()
                        .all(|p| !matches!(p, Piece::Constant(v) if v.is_nan()))
                })
            })
            .collect();
        let widest = cells.widest();
        cells.width = widest;
        for pieces in &cells.pieces {
            let row = pieces.iter().flatten().map(|&p| Affine::of(p));
            cells
                .affine
                .extend(row.chain(std::iter::repeat(Affine::ZERO)).take(widest));
            cells
                .by_pieces
                .push(pieces.as_ref().map(|p| p.len() as u32));
        }
        cells.grid = CellGrid::build(&cells.breaks);
        cells
    }

    /// Cell `c`'s ends: `(lo, hi)` of the open interval (infinite at the line's ends), or
    /// `(b, b)` for a break `b`.
    fn extent(&self, c: usize) -> (f64, f64) {
        let j = c / 2;
        if c % 2 == 1 {
            (self.breaks[j], self.breaks[j])
        } else {
            (
                j.checked_sub(1)
                    .map_or(f64::NEG_INFINITY, |k| self.breaks[k]),
                self.breaks.get(j).copied().unwrap_or(f64::INFINITY),
            )
        }
    }

    fn cells(&self) -> usize {
        2 * self.breaks.len() + 1
    }

    #[inline(always)]
    fn listed(&self, c: usize) -> &[u32] {
        &self.terms[self.starts[c] as usize..self.starts[c + 1] as usize]
    }

    /// Most terms listed in one cell.
    fn widest(&self) -> usize {
        (0..self.cells())
            .map(|c| self.listed(c).len())
            .max()
            .unwrap_or(0)
    }

    /// The cell holding `x` (not NaN): the break it equals, or the open interval
    /// between breaks it lies in (by the grid where there is one, the same cell).
    #[inline(always)]
    fn cell(&self, x: f64) -> usize {
        match &self.grid {
            Some(grid) => grid.cell(x),
            None => grid::search(&self.breaks, x),
        }
    }

    /// Bytes of the cells' run-time tables beyond the lists, for the plan's budget.
    fn table_bytes(&self) -> usize {
        self.affine.len() * size_of::<Affine>()
            + self.by_pieces.len() * size_of::<Option<u32>>()
            + self.grid.as_ref().map_or(0, CellGrid::bytes)
    }

    /// Writes the memberships of cell `c`'s listed terms at `x` to `mu`; whether none is
    /// NaN. A cell's pieces give no NaN for an `x` of the cell that
    /// is not NaN (their formulas are finite there, and a NaN constant keeps the general
    /// formulas).
    #[inline(always)]
    fn memberships(
        &self,
        v: &InputVariable,
        c: usize,
        x: f64,
        ctx: TermContext,
        mu: &mut [f64],
    ) -> bool {
        if let Some(n) = self.by_pieces[c]
            && x.is_finite()
        {
            let row = c * self.width;
            for (m, f) in mu.iter_mut().zip(&self.affine[row..row + n as usize]) {
                *m = f.at(x);
            }
            return true;
        }
        self.memberships_by_formulas(v, c, x, ctx, mu)
    }

    /// [`InputCells::memberships`] where the affine rows do not apply: an infinite `x`
    /// (by the pieces) or a cell without pieces (by the general formulas).
    #[inline(never)]
    fn memberships_by_formulas(
        &self,
        v: &InputVariable,
        c: usize,
        x: f64,
        ctx: TermContext,
        mu: &mut [f64],
    ) -> bool {
        if let Some(pieces) = &self.pieces[c] {
            for (m, piece) in mu.iter_mut().zip(pieces) {
                *m = piece.at(x);
            }
            return true;
        }
        let listed = self.listed(c);
        for (m, &t) in mu.iter_mut().zip(listed) {
            let (lo, hi) = self.bounds[t as usize];
            *m = if x < lo || x > hi {
                0.0
            } else {
                v.terms[t as usize].membership(x, ctx)
            };
        }
        !mu[..listed.len()].iter().any(|m| m.is_nan())
    }
}

/// One rule consequent in a pair of cells: `weight * conjunction(mu[a], mu[b])` clips
/// `degrees[slot]` of `output` when it is positive.
#[derive(Clone, Copy, Debug)]
struct Firing {
    weight: f64,
    /// Positions in the evaluation's membership buffer: the first input's listed terms
    /// from 0, the second's from [`CellPlan::second`]; in the rule's operand order.
    a: u8,
    b: u8,
    output: u16,
    /// The slot within its output (below 64: a bit of [`CellPlan::fired`]).
    local: u8,
    /// Index into the flat per-slot degrees.
    slot: u32,
}

/// Where a [`Firing`] comes from, for [`CellPlan::layout`] only (kept apart so that the
/// evaluation's firings stay small).
#[derive(Clone, Copy, Debug)]
struct FiringOrigin {
    /// The rule's index in its block.
    rule: u32,
    /// The output term the consequent names.
    term: u32,
}

/// How one output of a plan is defuzzified.
#[derive(Clone, Debug)]
enum OutputPlan {
    /// `COG_EXACT` in closed form; slots in position order.
    Exact(PairwiseTerms),
    /// `COG` over samples; slots are term indices.
    Sampled(SampledTerms),
}

impl OutputPlan {
    fn build(
        out: &OutputVariable,
        pairwise: Option<&PairwiseTerms>,
        table: Option<&SampleTable>,
    ) -> Option<OutputPlan> {
        if !out.enabled || out.aggregation != Some(SNorm::Maximum) {
            return None;
        }
        match out.defuzzifier {
            Defuzzifier::ExactCentroid => pairwise.cloned().map(OutputPlan::Exact),
            _ => SampledTerms::build(out, table).map(OutputPlan::Sampled),
        }
    }

    /// Degree slots (one per term).
    fn slots(&self) -> usize {
        match self {
            OutputPlan::Exact(pw) => pw.len(),
            OutputPlan::Sampled(s) => s.terms(),
        }
    }

    fn slot_of(&self, term: usize) -> usize {
        match self {
            OutputPlan::Exact(pw) => pw.slot_of(term),
            OutputPlan::Sampled(_) => term,
        }
    }

    fn sampled(&self) -> Option<&SampledTerms> {
        match self {
            OutputPlan::Sampled(s) => Some(s),
            OutputPlan::Exact(_) => None,
        }
    }
}

/// The per-cell plan of a qualifying system (see the module documentation).
#[derive(Clone, Debug)]
pub struct CellPlan {
    conjunction: TNorm,
    inputs: [InputCells; 2],
    /// Firings of cell pair `(c0, c1)`: `firings[starts[p]..starts[p + 1]]` with
    /// `p = c0 * inputs[1].cells() + c1`.
    starts: Vec<u32>,
    firings: Vec<Firing>,
    /// Per firing, its rule and output term.
    origins: Vec<FiringOrigin>,
    /// Offset of the second input's memberships in `mu`.
    second: usize,
    outputs: Vec<OutputPlan>,
    /// Per output, its first entry in `degrees`.
    degree_offset: Vec<usize>,
    /// Per output, the mask of its slots' bits (its slot count's low bits), for taking
    /// them out of the one fired word.
    slot_mask: Vec<u64>,
    /// Whether all outputs' slots together number at most 64, so that one word holds
    /// every fired slot ([`CellPlan::fire_word`]).
    one_word: bool,
    /// Scratch: per output slot, the degree (0: not activated); zero between calls.
    degrees: Vec<f64>,
    /// Scratch: per output, its activated slots (bit `k`: slot `k`); zero between calls;
    /// unused when `one_word`.
    fired: Vec<u64>,
    /// Scratch: the listed memberships of both cells.
    mu: Box<[f64; MU_SLOTS]>,
    /// The pairs of wide cells padded to one shape for a branch-free kernel
    /// (`cells/padded.rs`), when the system allows it: every output `COG_EXACT`.
    padded: Option<PaddedPairs>,
}

/// The one rule block a plan can serve: the only enabled block, with General
/// activation, minimum implication and a minimum or product conjunction.
fn planned_block(system: &FuzzySystem) -> Option<&RuleBlock> {
    let mut enabled = system.rule_blocks.iter().filter(|b| b.enabled);
    let block = enabled.next()?;
    let qualifies = enabled.next().is_none()
        && block.activation == Activation::General
        && block.implication == Some(TNorm::Minimum)
        && matches!(
            block.conjunction,
            Some(TNorm::Minimum | TNorm::AlgebraicProduct)
        );
    qualifies.then_some(block)
}

/// The two inputs every rule pair reads, first and second, when they are distinct and
/// enabled and every pair reads them in that order.
fn table_inputs(system: &FuzzySystem, pairs: &[Option<RulePair>]) -> Option<[usize; 2]> {
    let [(i0, _), (i1, _)] = pairs.iter().flatten().next()?.props;
    let same_inputs = pairs
        .iter()
        .flatten()
        .all(|p| p.props[0].0 == i0 && p.props[1].0 == i1);
    (i0 != i1 && system.inputs[i0].enabled && system.inputs[i1].enabled && same_inputs)
        .then_some([i0, i1])
}

/// The plan's bytes besides its firings: the per-pair starts, the inputs' cell tables,
/// the membership buffer, the listed terms, the `slots` slot degrees and the sampled
/// outputs' `tables_bytes`; what [`MAX_PLAN_BYTES`] leaves is the firings' budget.
fn fixed_bytes(inputs: &[InputCells; 2], slots: usize, tables_bytes: usize) -> usize {
    inputs[0].cells() * inputs[1].cells() * 4
        + inputs[0].table_bytes()
        + inputs[1].table_bytes()
        + MU_SLOTS * 8
        + (inputs[0].terms.len() + inputs[1].terms.len()) * 4
        + slots.max(WORD_SLOTS) * 8
        + tables_bytes
}

/// The membership buffer's length: both cells' listed terms together fit in it (else the
/// system gets no plan), so that a firing's `u8` operands index it without a bounds check.
const MU_SLOTS: usize = 256;

/// The one-word slot degrees' length: with at most 64 slots in all (`one_word`), a
/// firing's slot indexes them masked, without a bounds check.
const WORD_SLOTS: usize = 64;

impl CellPlan {
    /// The plan of `system` (valid), with `pairwise` and `tables` its outputs' closed-form
    /// structures and sample tables as the engine built them, or `None` when the system
    /// does not qualify.
    pub(super) fn build(
        system: &FuzzySystem,
        pairwise: &[Option<PairwiseTerms>],
        tables: &[Option<SampleTable>],
    ) -> Option<CellPlan> {
        let block = planned_block(system)?;
        let conjunction = block.conjunction?;
        let outputs: Vec<OutputPlan> = system
            .outputs
            .iter()
            .enumerate()
            .map(|(o, out)| {
                OutputPlan::build(out, pairwise.get(o)?.as_ref(), tables.get(o)?.as_ref())
            })
            .collect::<Option<_>>()?;
        let pairs = rule_pairs(block)?;
        let [i0, i1] = table_inputs(system, &pairs)?;
        let inputs = [
            InputCells::build(i0, &system.inputs[i0]),
            InputCells::build(i1, &system.inputs[i1]),
        ];
        let second = inputs[0].widest();
        let mut degree_offset = Vec::with_capacity(outputs.len());
        let (mut slots, mut tables_bytes) = (0, 0);
        for out in &outputs {
            degree_offset.push(slots);
            slots += out.slots();
            if let Some(s) = out.sampled() {
                tables_bytes += s.bytes();
            }
        }
        let pairs_of_cells = inputs[0].cells() * inputs[1].cells();
        let budget = MAX_PLAN_BYTES.checked_sub(fixed_bytes(&inputs, slots, tables_bytes))?
            / size_of::<Firing>();
        if second + inputs[1].widest() > MU_SLOTS
            || system.outputs.len() > 1 << 16
            || outputs.iter().any(|o| o.slots() > 64)
        {
            return None;
        }
        let slot_mask = outputs
            .iter()
            .map(|o| u64::MAX >> (64 - o.slots().max(1)))
            .collect();
        let mut plan = CellPlan {
            conjunction,
            slot_mask,
            starts: Vec::with_capacity(pairs_of_cells + 1),
            firings: Vec::new(),
            origins: Vec::new(),
            second,
            degrees: vec![0.0; slots.max(WORD_SLOTS)],
            fired: vec![0; outputs.len()],
            mu: Box::new([0.0; MU_SLOTS]),
            inputs,
            outputs,
            degree_offset,
            one_word: slots <= 64,
            padded: None,
        };
        plan.starts.push(0);
        for c0 in 0..plan.inputs[0].cells() {
            for c1 in 0..plan.inputs[1].cells() {
                plan.add_firings(block, &pairs, c0, c1, budget)?;
                plan.starts.push(plan.firings.len() as u32);
            }
        }
        plan.firings.shrink_to_fit();
        plan.origins.shrink_to_fit();
        plan.padded = PaddedPairs::build(&plan);
        Some(plan)
    }

    /// Whether the plan evaluates its pairs of wide cells by the padded, branch-free
    /// kernel (`cells/padded.rs`), and the padded tables' size in bytes: for tests and
    /// the docs' figures.
    pub fn padded_bytes(&self) -> Option<usize> {
        self.padded.as_ref().map(PaddedPairs::bytes)
    }

    /// Appends the firings of cell pair `(c0, c1)` in rule order; `None` beyond `budget`
    /// firings in all.
    fn add_firings(
        &mut self,
        block: &RuleBlock,
        pairs: &[Option<RulePair>],
        c0: usize,
        c1: usize,
        budget: usize,
    ) -> Option<()> {
        let position = |k: usize, c: usize, t: usize| {
            self.inputs[k]
                .listed(c)
                .iter()
                .position(|&u| u as usize == t)
        };
        let (mut new, mut origins) = (Vec::new(), Vec::new());
        for (r, (rule, pair)) in block.rules.iter().zip(pairs).enumerate() {
            let Some(RulePair {
                props: [(_, t0), (_, t1)],
                swapped,
            }) = *pair
            else {
                continue;
            };
            let (Some(p0), Some(p1)) = (position(0, c0, t0), position(1, c1, t1)) else {
                continue;
            };
            let (mut a, mut b) = (p0 as u8, (self.second + p1) as u8);
            if swapped {
                (a, b) = (b, a);
            }
            for c in &rule.consequents {
                origins.push(FiringOrigin {
                    rule: r as u32,
                    term: c.term as u32,
                });
                new.push(Firing {
                    weight: rule.weight,
                    a,
                    b,
                    output: c.output as u16,
                    local: self.outputs[c.output].slot_of(c.term) as u8,
                    slot: (self.degree_offset[c.output] + self.outputs[c.output].slot_of(c.term))
                        as u32,
                });
            }
        }
        if self.firings.len() + new.len() > budget {
            return None;
        }
        self.firings.extend(new);
        self.origins.extend(origins);
        Some(())
    }

    /// Evaluates every output into `values` (keeping `previous` as the general path
    /// does) from `inputs` (already clamped where locked), or returns `false`, touching
    /// nothing, when an input the rules read is NaN.
    #[inline]
    pub fn evaluate(
        &mut self,
        system: &FuzzySystem,
        inputs: &[f64],
        values: &mut [f64],
        previous: &mut [f64],
    ) -> bool {
        let [ref first, ref second] = self.inputs;
        let (x0, x1) = (inputs[first.input], inputs[second.input]);
        if x0.is_nan() || x1.is_nan() {
            return false;
        }
        let (c0, c1) = (first.cell(x0), second.cell(x1));
        if let Some(padded) = &self.padded
            && let Some(pair) = padded.pair(c0, c1)
            && x0.is_finite()
            && x1.is_finite()
        {
            padded.evaluate(&system.outputs, pair, [x0, x1], values, previous);
            return true;
        }
        let ctx = TermContext {
            inputs,
            outputs: values,
        };
        let (mu0, mu1) = self.mu.split_at_mut(self.second);
        let mu1 = &mut mu1[..second.width];
        // NaN memberships (a term's own formula) are left to the general path, whose
        // NaN-ignoring operators then apply; without them the plain forms below compute
        // the same values as `op::min`, `op::max` and `op::is_gt(d, 0.0)`.
        let clean0 = first.memberships(&system.inputs[first.input], c0, x0, ctx, mu0);
        let clean1 = second.memberships(&system.inputs[second.input], c1, x1, ctx, mu1);
        if !(clean0 && clean1) {
            return false;
        }
        let p = c0 * second.cells() + c1;
        let span = self.starts[p] as usize..self.starts[p + 1] as usize;
        let product = |a: f64, b: f64| a * b;
        let minimum = |a: f64, b: f64| if a < b { a } else { b };
        let word = match (self.conjunction, self.one_word) {
            (TNorm::AlgebraicProduct, true) => self.fire::<true>(span, product),
            (_, true) => self.fire::<true>(span, minimum),
            (TNorm::AlgebraicProduct, false) => self.fire::<false>(span, product),
            _ => self.fire::<false>(span, minimum),
        };
        self.defuzzify(system, self.one_word.then_some(word), values, previous);
        true
    }

    /// Defuzzifies every output from the fired slots (leaving the scratch zeroed): a
    /// `COG_EXACT` output in closed form, a `COG` output over its samples; an output
    /// without a firing takes its default or previous value, as the general path's.
    #[inline]
    fn defuzzify(
        &mut self,
        system: &FuzzySystem,
        word: Option<u64>,
        values: &mut [f64],
        previous: &mut [f64],
    ) {
        let per_output = (system.outputs.iter().zip(&self.outputs))
            .zip(self.degree_offset.iter().zip(&self.slot_mask))
            .zip(values.iter_mut().zip(previous.iter_mut()));
        for (o, (((out, plan), (&first, &mask)), (value, previous))) in per_output.enumerate() {
            if value.is_finite() {
                *previous = *value;
            }
            let fired = match word {
                Some(w) => (w >> first) & mask,
                None => std::mem::take(&mut self.fired[o]),
            };
            let result = if fired == 0 {
                fallback(out, *previous)
            } else {
                match plan {
                    OutputPlan::Exact(pw) => {
                        let (lo, hi) = (
                            fired.trailing_zeros() as usize,
                            63 - fired.leading_zeros() as usize,
                        );
                        exact_pairwise::slot_sums(
                            pw,
                            &mut self.degrees[first + lo..=first + hi],
                            lo,
                        )
                    }
                    OutputPlan::Sampled(terms) => terms
                        .sums(&mut self.degrees[first..first + terms.terms()], fired)
                        .centroid(),
                }
            };
            *value = bound(out, result);
        }
    }

    /// Runs the firings `span` into the slot degrees and the fired slots, branch-free: a
    /// firing below fuzzylite's threshold (`d >= 1e-6` is `op::is_gt(d, 0.0)`, and false
    /// for NaN) raises its slot by `max(degree, 0)`, which leaves it as it is. With
    /// `ONE_WORD` (all outputs' slots fit in 64 bits, `one_word`) the fired slots are
    /// returned as bits of the flat slot index, accumulated in a register, and the slots
    /// are indexed within a fixed 64; otherwise they go to the per-output masks `fired`
    /// (and 0 is returned).
    #[inline(always)]
    fn fire<const ONE_WORD: bool>(
        &mut self,
        span: std::ops::Range<usize>,
        conjunction: impl Fn(f64, f64) -> f64,
    ) -> u64 {
        let mu = &*self.mu;
        // The degree a firing raises its slot to, and whether it fired.
        let degree = |f: &Firing| {
            let d = f.weight * conjunction(mu[usize::from(f.a)], mu[usize::from(f.b)]);
            let on = d >= op::MACHEPS;
            (if on { d } else { 0.0 }, on)
        };
        let raise = |slot: &mut f64, v: f64| *slot = if *slot > v { *slot } else { v };
        let firings = &self.firings[span];
        let mut word = 0;
        if ONE_WORD {
            let slots: &mut [f64; WORD_SLOTS] = (&mut self.degrees[..WORD_SLOTS])
                .try_into()
                .expect("a one-word plan has 64 degree slots");
            for f in firings {
                let (v, on) = degree(f);
                raise(&mut slots[f.slot as usize % WORD_SLOTS], v);
                word |= u64::from(on) << f.slot;
            }
        } else {
            for f in firings {
                let (v, on) = degree(f);
                raise(&mut self.degrees[f.slot as usize], v);
                self.fired[usize::from(f.output)] |= u64::from(on) << f.local;
            }
        }
        word
    }
}

/// The value of an output none of whose rules fired: its previous value where it locks
/// it and has one, else its default.
#[inline(always)]
fn fallback(out: &OutputVariable, previous: f64) -> f64 {
    if out.lock_previous && !previous.is_nan() {
        previous
    } else {
        out.default
    }
}

/// `result` within the output's range when it has `lock_range`.
fn bound(out: &OutputVariable, result: f64) -> f64 {
    if out.lock_range {
        op::bound(result, out.min, out.max)
    } else {
        result
    }
}

/// An enabled rule of a qualifying block: its propositions as `(input, term)` in the
/// order of the plan's inputs, and whether the rule names them the other way round (its
/// firing then conjoins in the rule's own operand order, as the general path does).
#[derive(Clone, Copy, Debug)]
struct RulePair {
    props: [(usize, usize); 2],
    swapped: bool,
}

/// Per rule its [`RulePair`] (`None` for a disabled rule), with the inputs in the order
/// the first enabled rule names them, or `None` when an enabled rule is not an unhedged
/// `a AND b` of input propositions or has consequent hedges.
fn rule_pairs(block: &RuleBlock) -> Option<Vec<Option<RulePair>>> {
    let mut order = None;
    block
        .rules
        .iter()
        .map(|rule| {
            if !rule.enabled {
                return Some(None);
            }
            let [l, r] = operands(rule)?;
            if rule.consequents.iter().any(|c| !c.hedges.is_empty()) {
                return None;
            }
            let swapped = l.0 != *order.get_or_insert(l.0);
            let props = if swapped { [r, l] } else { [l, r] };
            Some(Some(RulePair { props, swapped }))
        })
        .collect()
}

/// `[(input, term); 2]` of an unhedged `a AND b` of input propositions, in operand order.
fn operands(rule: &Rule) -> Option<[(usize, usize); 2]> {
    let plain = |p: &Antecedent| match p {
        Antecedent::Proposition(p) if p.hedges.is_empty() => match (p.variable, p.term) {
            (VariableRef::Input(i), Some(t)) => Some((i, t)),
            _ => None,
        },
        _ => None,
    };
    match &rule.antecedent {
        Antecedent::And(l, r) => Some([plain(l)?, plain(r)?]),
        _ => None,
    }
}
