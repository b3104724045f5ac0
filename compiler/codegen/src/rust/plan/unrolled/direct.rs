//! Direct bins: a coarse uniform grid whose bins each name one wide cell and that cell's
//! open interval, so that for nearly every input the unrolled dispatch's key is the pair
//! of bins itself, with no table load between the input and the arm's jump.
//!
//! Why: on inputs that do not repeat a pattern the arm's jump is mispredicted on almost
//! every evaluation, and nothing of the arm runs before the jump resolves, so the chain of
//! operations from the inputs to the jump is paid in full each time. Through the fine
//! [`super::grid`] that chain is a subtraction, a multiplication, the caps, a conversion,
//! a byte load (the bin's wide number), the key's multiply-add and the jump table's load.
//! Through a direct bin it is a multiply-add, `x * inv_h + shift` (the multiplication
//! dropped by the compilers when `inv_h` is 1, as the choice below prefers), whose sum lies
//! in one binade, so that its rounding puts the bin's integer part in the sum's bits above
//! the lowest `fraction`, then a move of the sum's bits, a shift, a mask, the key's
//! shift-or and the jump table's load: no caps (whose compare-and-branch or select sits on
//! the chain), no conversion, no table load, and one floating-point operation. The
//! check that the input lies in its bin's cell (two comparisons per input, against a
//! bin's two edges loaded by the same bin number) feeds a branch that is nearly always
//! taken the same way, so the processor runs the jump without waiting for it.
//!
//! The table has a power-of-two number of entries, so the mask is the only cap: entry
//! `k` holds the inputs whose `floor((x - lo) * inv_h)` is `k` modulo the table's length,
//! the grid's bins first, then bins just above the span (naming the cell above every
//! break) and, wrapping round, just below it (the cell below every break).
//!
//! Why it is exact: a direct bin's edges are the breaks around its cell (`cell_of` finds
//! cell `2j` exactly for `breaks[j - 1] < x < breaks[j]`), so an input strictly between
//! them lies in that cell whichever entry the generated code's rounding (or, far beyond
//! the span, its wrapping, or for an infinite input the sum's bits) put it in; an input
//! that fails the check (or is NaN, which fails every comparison) takes the fine grid's
//! path. The grid's placement only decides how often the check passes, never a result.

use crate::rust::arith::Arith;

/// Most entries an axis's direct table may have (a power of two): 32, so the arms' key
/// space grows by at most 32 × 32 = 1 024 entries of the jump table (4 kB).
pub const MAX_DIRECT_BINS: usize = 32;

/// The share of the grid's extent that the bins' cells should cover for a grid to be
/// good enough: 99.9 %, so about one random input in a thousand takes the fine grid.
const COVERAGE: f64 = 0.999;

/// Below this share of its span covered, an axis gets no direct bins: the check's branch
/// would fail on one random input in ten or more, each time a mispredicted branch on top
/// of the fine grid's path, which costs about what a passing check saves.
const MIN_COVERAGE: f64 = 0.9;

/// One direct bin: the wide cell it names and that cell's open interval.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectBin<T> {
    /// The wide number of the bin's cell, `None` for a bin that names no cell (its edges
    /// are both zero, so no input passes the check).
    pub wide: Option<u8>,
    /// The break below the cell, or the type's lowest finite `f32` value for the cell
    /// below every break: an input passes when `lower < x < upper`.
    pub lower: T,
    /// The break above the cell, or the highest finite `f32` value.
    pub upper: T,
}

/// The direct bins of one axis (see the module documentation): entry `k` holds the
/// inputs whose `direct_bin(x, inv_h, shift, fraction, bins.len() - 1)` is `k`.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectBins<T> {
    /// Bins per unit of the input.
    pub inv_h: T,
    /// What `direct_bin` adds to `x * inv_h`: `1.5 · 2^(p - 1 - fraction) - lo * inv_h -
    /// 2^-(fraction + 1)`, `lo` the lower edge of bin 0 (one bin width below the lowest
    /// break, bin 0 being the bin below the span) and `p` the significand's bits.
    pub shift: T,
    /// The bits of the sum below the bin's integer part ([`fraction_bits`]).
    pub fraction: u32,
    /// The entries, a power of two of them: the grid's bins, then the wrapped ones.
    pub bins: Vec<DirectBin<T>>,
}

/// A candidate grid in `f64`, as the search below measures it.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    /// The width of a bin.
    h: f64,
    /// The number of bins, the outer two included.
    bins: usize,
}

impl Candidate {
    /// The table's entries: the bins and at least two more for inputs beyond the span,
    /// rounded up to a power of two.
    fn entries(self) -> usize {
        (self.bins + 2).next_power_of_two()
    }
}

impl<T: Copy> DirectBins<T> {
    /// The direct bins over `breaks` (ascending) whose cells have the wide numbers
    /// `numbers` (`2 * breaks.len() + 1` of them; `wide` for a cell that is not wide): the
    /// fewest bins (at most [`MAX_DIRECT_BINS`]) whose cells cover [`COVERAGE`] of the
    /// grid, preferring a grid of unit bins (`inv_h` = 1) with at most twice as many, else
    /// the best covering one; `None` when no grid covers [`MIN_COVERAGE`], an end break
    /// is not finite, or the type has no grid (fixed point).
    pub fn build<A: Arith<T = T>>(
        breaks: &[T],
        numbers: &[u8],
        wide: usize,
    ) -> Option<DirectBins<T>> {
        // Fixed point has no grid (and no unrolled path).
        let digits = A::significand_digits()?;
        let edges: Vec<f64> = breaks.iter().map(|&b| A::real(b)).collect();
        let (first, last) = (*edges.first()?, *edges.last()?);
        if !(first.is_finite() && last.is_finite()) || numbers.len() != 2 * breaks.len() + 1 {
            return None;
        }
        let cells = wide_intervals(&edges, numbers, wide);
        let measured: Vec<(Candidate, f64)> = candidates(last - first)
            .into_iter()
            .map(|c| (c, coverage(&cells, first, last, c)))
            .collect();
        let fewest = measured
            .iter()
            .filter(|(_, cover)| *cover >= COVERAGE)
            .map(|(c, _)| c.bins)
            .min();
        let chosen = match fewest {
            Some(n) => measured
                .iter()
                .filter(|(c, cover)| *cover >= COVERAGE && c.h == 1.0 && c.bins <= 2 * n)
                .chain(
                    measured
                        .iter()
                        .filter(|(c, cover)| *cover >= COVERAGE && c.bins == n),
                )
                .map(|(c, _)| *c)
                .next()?,
            None => {
                let (c, cover) = measured
                    .iter()
                    .copied()
                    .max_by(|a, b| a.1.total_cmp(&b.1))?;
                if cover < MIN_COVERAGE {
                    return None;
                }
                c
            }
        };
        Self::of::<A>(breaks, &cells, first, chosen, digits)
    }

    /// The entries of `chosen` over `breaks`, each naming its dominant cell of `cells`:
    /// entry `k` is bin `k` of the grid, or, past the grid's bins, the bin `k` wraps to
    /// (the first half of the rest above the span, the second half below it).
    fn of<A: Arith<T = T>>(
        breaks: &[T],
        cells: &[WideInterval],
        first: f64,
        chosen: Candidate,
        digits: u32,
    ) -> Option<DirectBins<T>> {
        let entries = chosen.entries();
        let lo_bins = (first - chosen.h) / chosen.h;
        let fraction = fraction_bits(digits, lo_bins, entries)?;
        let round = 1.5 * 2f64.powi((digits - 1 - fraction) as i32);
        let shift = A::constant(round - lo_bins - 2f64.powi(-(fraction as i32) - 1)).ok()?;
        let inv_h = A::constant(1.0 / chosen.h).ok()?;
        let lowest = A::constant(-f64::from(f32::MAX)).ok()?;
        let highest = A::constant(f64::from(f32::MAX)).ok()?;
        let above = chosen.bins + (entries - chosen.bins).div_ceil(2);
        let bins = (0..entries)
            .map(|k| {
                let r = if k < above {
                    k as f64
                } else {
                    k as f64 - entries as f64
                };
                let (a, b) = bin_extent(first - chosen.h, chosen, r);
                match dominant(cells, a, b) {
                    Some(cell) => DirectBin {
                        wide: Some(cell.wide),
                        lower: cell.below.map_or(lowest, |j| breaks[j]),
                        upper: cell.above.map_or(highest, |j| breaks[j]),
                    },
                    None => DirectBin {
                        wide: None,
                        lower: A::zero(),
                        upper: A::zero(),
                    },
                }
            })
            .collect();
        Some(DirectBins {
            inv_h,
            shift,
            fraction,
            bins,
        })
    }

    /// The bytes of the bins' edges in a number type of `size` bytes.
    pub fn bytes(&self, size: usize) -> usize {
        2 * size * self.bins.len()
    }
}

/// Most bits [`fraction_bits`] gives a direct bin's fraction: 25, which places the bins'
/// edges within `2^-26` of a bin.
const MAX_FRACTION: u32 = 25;

/// The least room [`fraction_bits`] leaves above the fraction, in bits: `2^8` bins, so
/// that an input up to eight times the largest table's extent (32 bins) from the grid
/// still gets its bin (beyond, the check sends it to the fine grid).
const MIN_WHOLE: f64 = 8.0;

/// The bits `direct_bin` keeps below the bin's integer part, for a significand of
/// `digits` bits, a grid whose bin 0 starts at `lo_bins` bins from 0 and a table of
/// `entries`. The sum `x * inv_h + shift` must stay in one binade, so that it is rounded
/// to a multiple of `2^-fraction`, which places the bins' edges within that of a bin, and
/// the bits above the fraction must hold its whole part: `lo_bins` and the table, and at
/// least [`MIN_WHOLE`] bits, as inputs up to `2^(digits - 2 - fraction)` bins from the
/// grid get their bin (beyond, the check sends them to the fine grid). At most
/// [`MAX_FRACTION`]: 25 for `f64`, 14 for `f32` on an axis near 0. `None` when the whole
/// part leaves no room (an axis millions of bins from 0 in `f32`) or `lo_bins` is not
/// finite.
fn fraction_bits(digits: u32, lo_bins: f64, entries: usize) -> Option<u32> {
    if !lo_bins.is_finite() {
        return None;
    }
    let whole = (lo_bins.abs() + entries as f64 + 1.0)
        .log2()
        .ceil()
        .max(MIN_WHOLE);
    let room = f64::from(digits) - 2.0 - whole;
    (room.is_finite() && room >= 0.0).then(|| (room as u32).min(MAX_FRACTION))
}

/// A wide cell's open interval, with the indices of the breaks around it.
#[derive(Clone, Copy, Debug)]
struct WideInterval {
    /// Its wide number.
    wide: u8,
    /// The break below it, `None` for the cell below every break.
    below: Option<usize>,
    /// The break above it, `None` for the cell above every break.
    above: Option<usize>,
    /// Its ends in `f64` (infinite for the outer cells).
    lower: f64,
    /// See `lower`.
    upper: f64,
}

/// The wide cells among `numbers` (cell `2j` is the open interval between breaks
/// `j - 1` and `j`), with their intervals over `edges`.
fn wide_intervals(edges: &[f64], numbers: &[u8], wide: usize) -> Vec<WideInterval> {
    (0..=edges.len())
        .filter(|&j| usize::from(numbers[2 * j]) < wide)
        .map(|j| {
            let below = j.checked_sub(1);
            let above = (j < edges.len()).then_some(j);
            WideInterval {
                wide: numbers[2 * j],
                below,
                above,
                lower: below.map_or(f64::NEG_INFINITY, |i| edges[i]),
                upper: above.map_or(f64::INFINITY, |i| edges[i]),
            }
        })
        .collect()
}

/// The candidate grids over a span of `span`: `n` equal bins across it for every `n`
/// the bin limit allows, and bins of every power-of-two width that fits; each with one
/// more bin at either end for the cells beyond the outer breaks.
fn candidates(span: f64) -> Vec<Candidate> {
    let span = if span > 0.0 { span } else { 1.0 };
    let most = MAX_DIRECT_BINS - 4;
    let mut out: Vec<Candidate> = (1..=most)
        .map(|n| Candidate {
            h: span / n as f64,
            bins: n + 2,
        })
        .collect();
    for e in -60..=60 {
        let h = 2f64.powi(e);
        let n = (span / h).ceil();
        if n >= 1.0 && n <= most as f64 {
            out.push(Candidate {
                h,
                bins: n as usize + 2,
            });
        }
    }
    out
}

/// The extent of bin `k` (negative below the grid) of grid `c` from `lo`.
fn bin_extent(lo: f64, c: Candidate, k: f64) -> (f64, f64) {
    (lo + k * c.h, lo + (k + 1.0) * c.h)
}

/// The length of `[a, b]` within the open interval of `cell`.
fn overlap(cell: &WideInterval, a: f64, b: f64) -> f64 {
    (b.min(cell.upper) - a.max(cell.lower)).max(0.0)
}

/// The cell of `cells` that covers most of `[a, b]`, if any covers some of it.
fn dominant(cells: &[WideInterval], a: f64, b: f64) -> Option<&WideInterval> {
    cells
        .iter()
        .filter(|cell| overlap(cell, a, b) > 0.0)
        .max_by(|p, q| overlap(p, a, b).total_cmp(&overlap(q, a, b)))
}

/// The share of the breaks' span `[first, last]` that grid `c` (from `first - c.h`)
/// covers by its bins' dominant cells (1 for a span of one point). The outer bins' own
/// cells, beyond the span, are the outer cells whatever the grid, so the span alone
/// tells the grids apart.
fn coverage(cells: &[WideInterval], first: f64, last: f64, c: Candidate) -> f64 {
    if last <= first {
        return 1.0;
    }
    let covered: f64 = (0..c.bins)
        .map(|k| {
            let (a, b) = bin_extent(first - c.h, c, k as f64);
            let (a, b) = (a.max(first), b.min(last));
            if a >= b {
                return 0.0;
            }
            dominant(cells, a, b).map_or(0.0, |cell| overlap(cell, a, b))
        })
        .sum();
    covered / (last - first)
}

#[cfg(test)]
mod tests {
    use super::super::test_points::{paper_breaks, points};
    use super::*;
    use crate::rust::arith::{F32, F64, float32, float64};

    /// Numbers for the cells of `breaks`: the open intervals longer than a thousandth
    /// (and the two outer ones) wide, numbered in order, the rest (the tolerance bands
    /// around the vertices, the breaks themselves) narrow, as the plan numbers them.
    fn numbers(breaks: &[f64]) -> (Vec<u8>, usize) {
        let n = breaks.len();
        let wide: Vec<bool> = (0..=2 * n)
            .map(|c| {
                let j = c / 2;
                c % 2 == 0 && (j == 0 || j == n || breaks[j] - breaks[j - 1] > 1e-3)
            })
            .collect();
        let count = wide.iter().filter(|&&w| w).count();
        let mut rank = 0u8;
        let list = wide
            .iter()
            .map(|&w| {
                if w {
                    rank += 1;
                    rank - 1
                } else {
                    count as u8
                }
            })
            .collect();
        (list, count)
    }

    /// How many of `breaks`' probe points pass their direct bin's check in `f64`, each
    /// that does asserted to lie in the bin's cell.
    fn passing_f64(d: &DirectBins<f64>, breaks: &[f64], w: &[u8]) -> usize {
        let mask = d.bins.len() - 1;
        let mut passed = 0;
        for x in points(breaks) {
            let bin = &d.bins[float64::direct_bin(x, d.inv_h, d.shift, d.fraction, mask)];
            if bin.lower < x && x < bin.upper {
                passed += 1;
                let cell = w[float64::cell_of(x, breaks)];
                assert_eq!(bin.wide, Some(cell), "x = {x:e}, breaks {breaks:?}");
            }
        }
        passed
    }

    /// [`passing_f64`] in `f32`, over the probe points and their `f32` neighbours.
    fn check_f32(d: &DirectBins<f32>, breaks: &[f32], w: &[u8]) {
        let mask = d.bins.len() - 1;
        let wide: Vec<f64> = breaks.iter().map(|&b| f64::from(b)).collect();
        for x in points(&wide) {
            let x = x as f32;
            for x in [x, x.next_up(), x.next_down()] {
                let bin = &d.bins[float32::direct_bin(x, d.inv_h, d.shift, d.fraction, mask)];
                if bin.lower < x && x < bin.upper {
                    assert_eq!(bin.wide, Some(w[float32::cell_of(x, breaks)]), "x = {x:e}");
                }
            }
        }
    }

    #[test]
    fn an_input_that_passes_its_bins_check_is_in_the_bins_cell() {
        let cases = [
            paper_breaks(),
            vec![0.0],
            vec![-1.0, 1.0],
            vec![0.0, 1e-9, 2e-9, 1.0, 1.0 + 1e-12, 7.5],
            (0..40).map(|i| f64::from(i) * 0.3 - 3.0).collect(),
        ];
        for breaks in &cases {
            let (w, count) = numbers(breaks);
            let Some(d) = DirectBins::build::<F64>(breaks, &w, count) else {
                continue;
            };
            let passed = passing_f64(&d, breaks, &w);
            assert!(passed > 0, "no input passed, breaks {breaks:?}");
        }
    }

    #[test]
    fn f32_inputs_that_pass_are_in_the_bins_cell() {
        let (w, count) = numbers(&paper_breaks());
        let breaks: Vec<f32> = paper_breaks().iter().map(|&b| b as f32).collect();
        let d = DirectBins::build::<F32>(&breaks, &w, count).expect("bins");
        check_f32(&d, &breaks, &w);
    }

    /// The paper's axes get unit bins, one per cell between vertices plus the two outer
    /// cells (9, in a table of 16), and random inputs nearly always pass the check.
    #[test]
    fn the_paper_axes_get_unit_bins_that_nearly_every_input_passes() {
        let breaks = paper_breaks();
        let (w, count) = numbers(&breaks);
        let d = DirectBins::build::<F64>(&breaks, &w, count).expect("bins");
        assert_eq!((d.inv_h, d.bins.len()), (1.0, 16));
        let mut state: u64 = 2018;
        let inside: Vec<f64> = (0..20_000)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                -3.0 + 6.0 * ((state >> 11) as f64 / (1u64 << 53) as f64)
            })
            .collect();
        let passed = inside
            .iter()
            .filter(|&&x| {
                let bin =
                    &d.bins[float64::direct_bin(x, d.inv_h, d.shift, d.fraction, d.bins.len() - 1)];
                bin.lower < x && x < bin.upper
            })
            .count();
        assert!(
            passed * 1000 >= inside.len() * 998,
            "{passed} of {}",
            inside.len()
        );
    }

    /// The fraction keeps the bins' edges within `2^-26` of a bin in `f64` and `2^-15` in
    /// `f32` near 0, gives up bits as the grid moves away from 0 so that the sum stays in
    /// its binade, and gives none when the whole part fills the significand.
    #[test]
    fn the_fraction_leaves_room_for_the_grid_and_its_offset() {
        assert_eq!(fraction_bits(53, -4.0, 16), Some(25));
        assert_eq!(fraction_bits(24, -4.0, 16), Some(14));
        assert_eq!(fraction_bits(24, 3000.0, 16), Some(10));
        assert_eq!(fraction_bits(53, -1e12, 32), Some(11));
        assert_eq!(fraction_bits(24, 1e7, 16), None);
        assert_eq!(fraction_bits(53, f64::NAN, 16), None);
        assert_eq!(fraction_bits(53, f64::INFINITY, 16), None);
    }

    /// Axes far from 0 get bins whose checked inputs are in their cells (the sum's
    /// binade holds the grid's offset), in `f64` and `f32`.
    #[test]
    fn axes_far_from_zero_keep_exact_bins() {
        for offset in [1e3, -2.5e4, 1e6] {
            let breaks: Vec<f64> = paper_breaks().iter().map(|b| b + offset).collect();
            let (w, count) = numbers(&breaks);
            let d = DirectBins::build::<F64>(&breaks, &w, count).expect("f64 bins");
            assert!(passing_f64(&d, &breaks, &w) > 0, "offset {offset:e}");
        }
        let breaks: Vec<f32> = paper_breaks()
            .iter()
            .map(|&b| (b + 1000.0) as f32)
            .collect();
        let wide: Vec<f64> = breaks.iter().map(|&b| f64::from(b)).collect();
        let (w, count) = numbers(&wide);
        let d = DirectBins::build::<F32>(&breaks, &w, count).expect("f32 bins");
        check_f32(&d, &breaks, &w);
    }

    /// Read with the fraction lowered and the mask raised by `s`, as the dispatch reads its
    /// first axis (`Dispatch::direct_key`), a bin comes shifted left by `s`: the key's high
    /// bits, for every input, in `f64` and `f32`.
    #[test]
    fn a_prescaled_bin_is_the_bin_shifted() {
        let breaks = paper_breaks();
        let (w, count) = numbers(&breaks);
        let d = DirectBins::build::<F64>(&breaks, &w, count).expect("f64 bins");
        let breaks32: Vec<f32> = breaks.iter().map(|&b| b as f32).collect();
        let d32 = DirectBins::build::<F32>(&breaks32, &w, count).expect("f32 bins");
        let mask = d.bins.len() - 1;
        for x in points(&breaks)
            .into_iter()
            .chain([f64::INFINITY, -1e300, f64::NAN])
        {
            for s in [1, 4, 5] {
                let bin = float64::direct_bin(x, d.inv_h, d.shift, d.fraction, mask);
                let high = float64::direct_bin(x, d.inv_h, d.shift, d.fraction - s, mask << s);
                assert_eq!(high, bin << s, "x = {x:e}, s = {s}");
                let x = x as f32;
                let bin = float32::direct_bin(x, d32.inv_h, d32.shift, d32.fraction, mask);
                let high =
                    float32::direct_bin(x, d32.inv_h, d32.shift, d32.fraction - s, mask << s);
                assert_eq!(high, bin << s, "x = {x:e}, s = {s}");
            }
        }
    }

    /// Cells too narrow for any grid within the limit leave the axis without bins.
    #[test]
    fn an_axis_of_cells_too_narrow_for_the_limit_has_no_bins() {
        let breaks: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
        let numbers: Vec<u8> = (0..=2 * breaks.len()).map(|_| 0).collect();
        // Only the cell below every break is wide: a sliver of each grid's extent.
        let mut numbers = numbers;
        for (c, n) in numbers.iter_mut().enumerate() {
            *n = if c == 0 { 0 } else { 1 };
        }
        assert_eq!(DirectBins::build::<F64>(&breaks, &numbers, 1), None);
    }
}
