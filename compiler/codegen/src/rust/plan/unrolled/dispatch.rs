//! How `evaluate_pairs` finds a pair's arm, shared by the Rust and the C emitters so that
//! both print the same keys: the pair of [`direct`](super::direct) bins when both inputs
//! pass their bins' checks (nearly always), else the pair's wide numbers through the fine
//! [`grid`](super::grid) (or the binary search where an axis has no grid), offset past the
//! direct keys. Each arm lists every key that selects it.

use super::direct::DirectBins;
use super::grid::Grid;
use super::{UnrolledPair, WideNumbers};
use crate::rust::arith::Arith;
use crate::rust::plan::cells::CellPlan;

/// The dispatch of one plan's unrolled path (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Dispatch<T> {
    /// Each cell's wide number, per axis.
    pub numbers: WideNumbers,
    /// Per axis, the fine grid of wide numbers, `None` where the axis has none (the
    /// binary search finds the cell).
    pub grids: [Option<Grid<T>>; 2],
    /// Both axes' direct bins, `None` unless both have them.
    pub direct: Option<[DirectBins<T>; 2]>,
}

impl<T: Copy> Dispatch<T> {
    /// The dispatch of `cells`' unrolled path; `None` when an axis has more wide cells
    /// than the wide numbers hold ([`super::MAX_WIDE_CELLS`]).
    pub fn of<A: Arith<T = T>>(cells: &CellPlan<T>) -> Option<Dispatch<T>> {
        let numbers = WideNumbers::of(cells)?;
        let axis = |k: usize| &cells.axes[k];
        let grids = [0, 1].map(|k| Grid::build::<A>(&axis(k).breaks, &numbers.cells[k]));
        let direct = match [0, 1]
            .map(|k| DirectBins::build::<A>(&axis(k).breaks, &numbers.cells[k], numbers.wide[k]))
        {
            [Some(d0), Some(d1)] => Some([d0, d1]),
            _ => None,
        };
        Some(Dispatch {
            numbers,
            grids,
            direct,
        })
    }

    /// The first wide key: the direct keys `k0 * bins1 + k1` come before them.
    pub fn wide_offset(&self) -> usize {
        self.direct
            .as_ref()
            .map_or(0, |[d0, d1]| d0.bins.len() * d1.bins.len())
    }

    /// The keys that select `pair`'s arm, ascending: every pair of direct bins that names
    /// its two cells, then its wide key past [`Dispatch::wide_offset`].
    pub fn keys(&self, pair: &UnrolledPair) -> Vec<usize> {
        let wide = [0, 1].map(|k| self.numbers.cells[k][pair.cells[k]]);
        let mut keys = Vec::new();
        if let Some([d0, d1]) = &self.direct {
            for (k0, b0) in d0.bins.iter().enumerate() {
                for (k1, b1) in d1.bins.iter().enumerate() {
                    if b0.wide == Some(wide[0]) && b1.wide == Some(wide[1]) {
                        keys.push(k0 * d1.bins.len() + k1);
                    }
                }
            }
        }
        keys.push(self.wide_offset() + pair.key);
        keys
    }

    /// How the key reads the two direct bins ([`DirectKey`]), `None` without direct bins.
    pub fn direct_key(&self) -> Option<DirectKey> {
        let [d0, d1] = self.direct.as_ref()?;
        let shift = d1.bins.len().trailing_zeros();
        let mask = d0.bins.len() - 1;
        Some(match d0.fraction.checked_sub(shift) {
            Some(fraction) => DirectKey {
                fraction,
                mask: mask << shift,
                shift,
                prescaled: true,
            },
            None => DirectKey {
                fraction: d0.fraction,
                mask,
                shift,
                prescaled: false,
            },
        })
    }

    /// The bytes of the dispatch's tables in a number type of `size` bytes: the wide
    /// numbers, the fine grids and the direct bins' edges (the breaks are counted apart).
    pub fn bytes(&self, size: usize) -> usize {
        self.numbers.cells.iter().map(Vec::len).sum::<usize>()
            + self.grids.iter().flatten().map(Grid::bytes).sum::<usize>()
            + self
                .direct
                .iter()
                .flatten()
                .map(|d| d.bytes(size))
                .sum::<usize>()
    }
}

/// How the dispatch reads the first axis's direct bin for the key `k0 << shift | k1`:
/// with `prescaled`, `direct_bin` reads it already in the key's high bits (`fraction`
/// lowered and `mask` raised by `shift`), so that the key is `k0 | k1` and the bin for
/// the check is `k0 >> shift`, one shift fewer on the chain from the input to the arm's
/// jump; without (a fraction narrower than `shift`), the bin itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DirectKey {
    /// The fraction `direct_bin` reads the first bin above.
    pub fraction: u32,
    /// Its mask.
    pub mask: usize,
    /// The bits of the second axis's bins, by which the first bin shifts.
    pub shift: u32,
    /// Whether the first bin comes already shifted.
    pub prescaled: bool,
}
