//! The pairs of wide cells padded to one fixed shape, for a branch-free exact centroid.
//!
//! The general plan's evaluation runs loops whose trip counts depend on the pair of cells
//! (the listed terms, the firings, the slots from the lowest to the highest fired): on
//! random inputs each mispredicts, and consecutive evaluations cannot overlap. Here every
//! pair of *wide* cells (cells whose listed terms each have one affine [`Piece`] there,
//! at most [`TERMS`] of them, and an open interval rather than a break: in a partition,
//! every cell away from the vertices' tolerance bands) is padded at build time to the
//! same shape, so that one kernel with constant trip counts and selects instead of
//! branches evaluates any of them:
//! - per input exactly [`TERMS`] memberships (an absent term is [`Affine::ZERO`],
//!   `0 · x + 0`), so [`CONJUNCTIONS`] conjunctions, one per membership pair, shared by
//!   every rule (consequent) that reads that pair;
//! - per output, per conjunction, the weight of the one rule of that output reading it
//!   (0 where none does: `0 · c` is a zero, below the firing threshold, so it fires
//!   nothing) and which of the output's entries it raises;
//! - per output exactly `E` entries, the distinct slots its rules can fire in the pair in
//!   position order, padded with a slot of zero coefficients (`E`, 1 to 4, is the most
//!   that output needs in any pair of the system, a const parameter of its closed form,
//!   so the branch choosing it goes the same way for that output at every call);
//! - the slots' closed-form coefficients ([`ClipSums`]) as data, one table per plan,
//!   evaluated two lanes (area, moment) at a time (`padded/two.rs`, the same bits), and
//!   the minima, maxima and selects as SSE2 instructions on x86-64 (`padded/select.rs`),
//!   since LLVM compiles a select on an integer condition to a branch there.
//!
//! One record per pair of wide cells and output ([`PairOutput`], 48 bytes), the pair's
//! records contiguous and found from the two cells' wide indices; for the paper's system
//! (8 wide cells per input, 3 outputs) 64 pairs, 9 216 bytes, with 4 kB of memberships
//! and slot sums, 13 381 bytes in all: within L1.
//!
//! **Why the result is the general path's bits.** The general plan sums, for an output
//! that fired, the slots from the lowest fired one `lo` to the highest `hi`: `0.0 +` the
//! term sums of `lo` (its lens skipped: clipped at `min(0, d) = 0`), then per slot the
//! term's sums less its lens's ([`super::super::exact_pairwise::slot_sums`]). The padded
//! kernel sums its entries instead: the candidate slots, fired or not, in position order,
//! skipping the slots no rule of the pair can fire, plus padding entries. It performs the
//! same operations on the same operands for every fired slot (its degree is the maximum
//! of the same firings' values, an order-free maximum as none is NaN or `-0`; a lens's
//! previous degree is the entry before's where that is the slot before, else 0, which is
//! that slot's degree in the general path too), and adds only zeros besides:
//! - a slot that did not fire (degree `+0`), clipped at `min(+0, top) = +0`, has sums
//!   `0 · (a0 + 0 · a1)` and `0 · (m0 + …)`: zeros of either sign as the coefficients are
//!   finite (checked at build time, else no padded pairs), and so has every lens clipped
//!   at a degree `min(previous, +0) = +0`; so has a padding entry (all coefficients 0);
//! - a fired slot whose lens is clipped at 0 (its previous slot did not fire) adds
//!   `t - z` for a zero `z`, which is `t` for `t ≠ 0` and a zero otherwise;
//! - both partial sums start from `0.0 +` and are never `-0` (in round-to-nearest
//!   `x + y` is `-0` only for `-0 + -0`; an exact cancellation gives `+0`), and `s + z`
//!   for a zero `z` is `s` for such an `s`, bit for bit.
//!
//! So the sums, and `moment6 / (3 · area2)`, are the general path's; an output none of
//! whose entries fired (its largest degree is not positive) takes its default or previous
//! value as there. `tests/cells.rs` checks it against the general path on random and edge
//! points, and that each padded contribution is a zero that changes no bit.
//!
//! What the padded form cannot hold keeps the general plan (chosen at build time): a
//! system with a `COG` output (the sampled sums), an output whose clip coefficients are
//! not all finite, a pair in which two rules of one output read the same membership pair
//! (the record holds one weight per conjunction), and per pair every cell that is not
//! wide (the vertices' narrow bands, the breaks, an input that lists more than [`TERMS`]
//! terms in a cell, e.g. Gaussians everywhere) or an infinite input.

use super::super::exact_pairwise::ClipSums;
use super::super::norm::TNorm;
use super::super::op;
use super::super::system::OutputVariable;
use super::piece::Affine;
use super::{CellPlan, OutputPlan, bound, fallback};

mod select;
mod two;
use select::{at_least_or_zero, if_positive, max, min};
use two::{ClipPoly, Two};

/// Most terms a cell may list for its pairs to be padded: the two neighbours of a
/// partition.
pub const TERMS: usize = 2;

/// Conjunctions per padded pair: one per pair of the two cells' memberships.
pub const CONJUNCTIONS: usize = TERMS * TERMS;

/// Most entries (distinct slots) one output may fire in a padded pair: each conjunction
/// raises one slot per output.
const ENTRIES: usize = CONJUNCTIONS;

// The masks of `PairOutput` are rows of the 4-wide `ONE_HOT`; the kernel spells out the
// two memberships per input.
const _: () = assert!(CONJUNCTIONS == 4 && ENTRIES == 4);

/// A cell's wide index when it is not wide.
const NOT_WIDE: u8 = u8::MAX;

/// Largest padded tables in bytes (records, memberships, slot sums), beyond which the
/// plan keeps its general form.
const MAX_PADDED_BYTES: usize = 256 << 10;

/// The padded pairs of a plan (see the module documentation).
#[derive(Clone, Debug)]
pub(super) struct PaddedPairs {
    /// Per plan input, per cell, its wide index (`NOT_WIDE`: not wide).
    wide: [Vec<u8>; 2],
    /// Per plan input, per wide cell, its listed terms' memberships, padded with
    /// [`Affine::ZERO`].
    memberships: [Vec<[Affine; TERMS]>; 2],
    /// Wide cells of the second input: the stride of wide pairs.
    wide_second: usize,
    /// Outputs of the system: records per pair.
    outputs: usize,
    /// Per wide pair `w0 * wide_second + w1`, per output, its record.
    records: Vec<PairOutput>,
    /// The slots' term and lens sums (`[term, lens]`): entry 0 is the padding slot (all
    /// zero), then each output's slots in position order.
    sums: Vec<[ClipPoly; 2]>,
    /// Per output, its entries per pair: the most distinct slots its rules fire in one
    /// pair (1 to 4), the closed form's `E`.
    entries: Vec<u8>,
    /// The rule block's conjunction (minimum or algebraic product).
    conjunction: TNorm,
}

/// What one output does in one padded pair.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
struct PairOutput {
    /// Per conjunction (first input's term `i`, second's `j`: `i * TERMS + j`), the
    /// weight of the output's rule reading it, 0 for none.
    weight: [f64; CONJUNCTIONS],
    /// Per conjunction, the entry its firing raises (0 where it has none: its weight is
    /// then 0).
    entry: [u8; CONJUNCTIONS],
    /// Per entry, its slot's index in [`PaddedPairs::sums`] (0: padding).
    sums: [u16; ENTRIES],
    /// Bit `e`: the entry before entry `e` is the slot before it (whose degree clips
    /// this slot's lens); clear for the first entry and padding. A row of [`ONE_HOT`].
    linked: u8,
}

impl PairOutput {
    const EMPTY: PairOutput = PairOutput {
        weight: [0.0; CONJUNCTIONS],
        entry: [0; CONJUNCTIONS],
        sums: [0; ENTRIES],
        linked: 0,
    };
}

/// Per 4-bit mask `m`, `ONE_HOT[m][k]` is 1 where bit `k` of `m` is set, else 0: the
/// kernel selects a lens's previous degree by multiplying (`v · 1 = v`, `v · 0 = +0` for
/// a degree `v >= +0`), as a select on an integer condition would compile to a branch on
/// baseline x86-64 (no `blendv`).
const ONE_HOT: [[f64; 4]; 16] = {
    let mut table = [[0.0; 4]; 16];
    let mut m = 0;
    while m < 16 {
        let mut k = 0;
        while k < 4 {
            table[m][k] = ((m >> k) & 1) as f64;
            k += 1;
        }
        m += 1;
    }
    table
};

impl PaddedPairs {
    /// The padded pairs of `plan`, or `None` when its system does not qualify (see the
    /// module documentation).
    pub(super) fn build(plan: &CellPlan) -> Option<PaddedPairs> {
        let mut sums = vec![[ClipPoly::of(&ClipSums::NONE); 2]];
        let mut sums_base = Vec::with_capacity(plan.outputs.len());
        for out in &plan.outputs {
            let OutputPlan::Exact(pw) = out else {
                return None;
            };
            sums_base.push(sums.len());
            let slots = pw.finite_clip_sums()?;
            sums.extend(
                slots
                    .iter()
                    .map(|[t, l]| [ClipPoly::of(t), ClipPoly::of(l)]),
            );
        }
        if sums.len() > usize::from(u16::MAX) {
            return None;
        }
        let mut wide = [Vec::new(), Vec::new()];
        let mut memberships = [Vec::new(), Vec::new()];
        for (k, cells) in plan.inputs.iter().enumerate() {
            for c in 0..cells.cells() {
                // Open intervals only (even cells): a break is one point, which random
                // inputs do not meet, so it keeps the general plan and its table space.
                let n = cells.by_pieces[c].map(|n| n as usize);
                let Some(n) = n.filter(|&n| n <= TERMS && c % 2 == 0) else {
                    wide[k].push(NOT_WIDE);
                    continue;
                };
                let index = u8::try_from(memberships[k].len())
                    .ok()
                    .filter(|&i| i != NOT_WIDE)?;
                wide[k].push(index);
                let row = &cells.affine[c * cells.width..c * cells.width + n];
                let mut padded = [Affine::ZERO; TERMS];
                padded[..n].copy_from_slice(row);
                memberships[k].push(padded);
            }
        }
        let outputs = plan.outputs.len();
        let wide_pairs = memberships[0].len() * memberships[1].len();
        let bytes = wide_pairs * outputs * size_of::<PairOutput>()
            + (memberships[0].len() + memberships[1].len()) * size_of::<[Affine; TERMS]>()
            + sums.len() * size_of::<[ClipPoly; 2]>();
        if wide_pairs == 0 || bytes > MAX_PADDED_BYTES {
            return None;
        }
        let mut padded = PaddedPairs {
            wide_second: memberships[1].len(),
            wide,
            memberships,
            outputs,
            records: vec![PairOutput::EMPTY; wide_pairs * outputs],
            sums,
            entries: vec![1; outputs],
            conjunction: plan.conjunction,
        };
        let cells_second = plan.inputs[1].cells();
        for c0 in 0..plan.inputs[0].cells() {
            for c1 in 0..cells_second {
                if let Some(pair) = padded.pair(c0, c1) {
                    let pair = pair.index(padded.wide_second);
                    padded.fill(plan, c0 * cells_second + c1, pair, &sums_base)?;
                }
            }
        }
        Some(padded)
    }

    /// Fills wide pair `pair`'s records from the plan's firings of cell pair `p`; `None`
    /// when two firings of one output read the same conjunction.
    fn fill(&mut self, plan: &CellPlan, p: usize, pair: usize, sums_base: &[usize]) -> Option<()> {
        let records = &mut self.records[pair * self.outputs..(pair + 1) * self.outputs];
        let mut used = vec![[false; CONJUNCTIONS]; self.outputs];
        // Per output, per conjunction, the slot its firing raises.
        let mut slot = vec![[0usize; CONJUNCTIONS]; self.outputs];
        let span = plan.starts[p] as usize..plan.starts[p + 1] as usize;
        for f in &plan.firings[span] {
            let (a, b) = (usize::from(f.a), usize::from(f.b));
            // The rule's operands in the plan's input order (a swapped rule names the
            // second input first; the conjunctions are commutative on these operands but
            // for the sign of a zero, which fires nothing).
            let (i, j) = if a < plan.second {
                (a, b - plan.second)
            } else {
                (b, a - plan.second)
            };
            let (o, c) = (usize::from(f.output), i * TERMS + j);
            if used[o][c] {
                return None;
            }
            used[o][c] = true;
            records[o].weight[c] = f.weight;
            slot[o][c] = usize::from(f.local);
        }
        for (o, record) in records.iter_mut().enumerate() {
            let mut fired: Vec<usize> = (0..CONJUNCTIONS)
                .filter(|&c| used[o][c])
                .map(|c| slot[o][c])
                .collect();
            fired.sort_unstable();
            fired.dedup();
            self.entries[o] = self.entries[o].max(fired.len() as u8);
            for c in (0..CONJUNCTIONS).filter(|&c| used[o][c]) {
                let entry = fired.iter().position(|&k| k == slot[o][c]);
                record.entry[c] = entry.expect("a fired slot is an entry") as u8;
            }
            for (e, &k) in fired.iter().enumerate() {
                record.sums[e] = (sums_base[o] + k) as u16;
                if e > 0 && fired[e - 1] + 1 == k {
                    record.linked |= 1 << e;
                }
            }
        }
        Some(())
    }

    /// The wide pair of cells `c0` and `c1`, when both are wide.
    #[inline(always)]
    pub(super) fn pair(&self, c0: usize, c1: usize) -> Option<WidePair> {
        let (w0, w1) = (self.wide[0][c0], self.wide[1][c1]);
        (w0 != NOT_WIDE && w1 != NOT_WIDE).then(|| WidePair {
            wide: [usize::from(w0), usize::from(w1)],
        })
    }

    /// Bytes of the padded tables, for [`CellPlan::padded_bytes`].
    pub(super) fn bytes(&self) -> usize {
        self.records.len() * size_of::<PairOutput>()
            + (self.memberships[0].len() + self.memberships[1].len()) * size_of::<[Affine; TERMS]>()
            + self.sums.len() * size_of::<[ClipPoly; 2]>()
            + self.wide[0].len()
            + self.wide[1].len()
            + self.entries.len()
    }

    /// Evaluates every output at `x` (both finite) in wide pair `pair` into `values`
    /// (keeping `previous` as the general path does).
    #[inline(always)]
    pub(super) fn evaluate(
        &self,
        outputs: &[OutputVariable],
        pair: WidePair,
        x: [f64; 2],
        values: &mut [f64],
        previous: &mut [f64],
    ) {
        let product = |a: f64, b: f64| a * b;
        let out = (values, previous);
        match self.conjunction {
            TNorm::AlgebraicProduct => self.kernel(outputs, pair, x, out, product),
            _ => self.kernel(outputs, pair, x, out, min),
        }
    }

    /// The kernel (see the module documentation): constant trip counts per output,
    /// selects instead of branches; writes `(values, previous)`.
    #[inline(always)]
    fn kernel(
        &self,
        outputs: &[OutputVariable],
        pair: WidePair,
        [x0, x1]: [f64; 2],
        (values, previous): (&mut [f64], &mut [f64]),
        conjunction: impl Fn(f64, f64) -> f64,
    ) {
        let (m0, m1) = (
            &self.memberships[0][pair.wide[0]],
            &self.memberships[1][pair.wide[1]],
        );
        let pair = pair.index(self.wide_second);
        let mu0 = [m0[0].at(x0), m0[1].at(x0)];
        let mu1 = [m1[0].at(x1), m1[1].at(x1)];
        let conjunctions = [
            conjunction(mu0[0], mu1[0]),
            conjunction(mu0[0], mu1[1]),
            conjunction(mu0[1], mu1[0]),
            conjunction(mu0[1], mu1[1]),
        ];
        let records = &self.records[pair * self.outputs..(pair + 1) * self.outputs];
        let per_output =
            (records.iter().zip(&self.entries).zip(outputs)).zip(values.iter_mut().zip(previous));
        for (((record, &entries), out), (value, previous)) in per_output {
            // The same entry count for this output at every call: a predicted branch.
            let (largest, centroid) = match entries {
                1 => self.centroid::<1>(record, &conjunctions),
                2 => self.centroid::<2>(record, &conjunctions),
                3 => self.centroid::<3>(record, &conjunctions),
                _ => self.centroid::<4>(record, &conjunctions),
            };
            if value.is_finite() {
                *previous = *value;
            }
            let result = if_positive(largest, centroid, fallback(out, *previous));
            *value = bound(out, result);
        }
    }

    /// One output's largest slot degree and closed-form centroid (NaN for zero area)
    /// from the pair's `conjunctions`, over `E` entries.
    #[inline(always)]
    fn centroid<const E: usize>(
        &self,
        record: &PairOutput,
        conjunctions: &[f64; CONJUNCTIONS],
    ) -> (f64, f64) {
        // Degrees are not NaN here, so the plain forms (`select.rs`) are `op::min` and
        // `op::max`; each entry's degree is the largest of its firings' (an order-free
        // maximum: none is NaN or `-0`).
        let mut degrees = [0.0; ENTRIES];
        for (c, &conjoined) in conjunctions.iter().enumerate() {
            // The `General` firing test (`op::is_gt(d, 0.0)` on a degree that is not
            // NaN): below it a firing raises nothing.
            let raise = at_least_or_zero(record.weight[c] * conjoined, op::MACHEPS);
            let degree = &mut degrees[usize::from(record.entry[c]) % ENTRIES];
            *degree = max(*degree, raise);
        }
        let linked = &ONE_HOT[usize::from(record.linked & 15)];
        let mut sums = Two::splat(0.0);
        let mut largest = 0.0;
        for e in 0..E {
            let d = degrees[e];
            let [term, lens] = &self.sums[usize::from(record.sums[e])];
            let term_sums = term.at(min(d, term.top));
            if e == 0 {
                // The lowest candidate slot: the slot before it fires nothing here, so
                // its lens is clipped at 0 and sums to zeros (the general path skips it
                // too).
                sums = sums.add(term_sums);
            } else {
                let before = degrees[e - 1] * linked[e];
                let lens_sums = lens.at(min(min(before, d), lens.top));
                sums = sums.add(term_sums.sub(lens_sums));
            }
            largest = max(largest, d);
        }
        let [area2, moment6] = sums.lanes();
        // moment / area = (moment6 / 6) / (area2 / 2).
        (largest, moment6 / (3.0 * area2))
    }
}

/// A pair of wide cells, by the cells' wide indices.
#[derive(Clone, Copy, Debug)]
pub(super) struct WidePair {
    /// Per plan input, the cell's wide index.
    wide: [usize; 2],
}

impl WidePair {
    /// The pair's index among the wide pairs, whose second input has `wide_second` wide
    /// cells.
    #[inline(always)]
    fn index(self, wide_second: usize) -> usize {
        self.wide[0] * wide_second + self.wide[1]
    }
}

#[cfg(test)]
mod tests;
