//! A uniform grid over an axis's breaks, so that the unrolled path finds the wide number
//! of an input's cell ([`super::WideNumbers`]) with a subtraction, a multiplication, the
//! caps and one table load (`rt::wide_cell`, C `rt_wide_cell`): the dispatch's chain from
//! the input to the arm's jump is short, which is what a mispredicted jump costs. The
//! grid is fine enough that few bins hold a break; those bins are marked [`NEAR`] and an
//! input in one takes the binary search (`rt::cell_of`) and the cell's number from a
//! table, a branch that random inputs rarely take. Both find exactly the number of the
//! cell `rt::cell_of` finds, for every input that is not NaN.
//!
//! Why it is exact: the bin `grid_bin(x) = min(floor((x - lo) * inv_h), bins - 1)` (at
//! least 0) is computed by the generated code in its own number type with the
//! operations the generator simulates here in that type ([`Arith::grid_bin`]), so each
//! break's bin is known at generation time; and it is non-decreasing in `x` (rounded
//! subtraction of a constant, multiplication by a positive constant, the floor and the
//! caps all are). So for `x` in bin `k` every break whose bin is below `k` is below `x`
//! and every break whose bin is above `k` is above `x`; when no break has bin `k`, `x`
//! lies strictly between the `j` breaks below and the rest, in the open interval `2j`,
//! whatever `x` is in the bin, and the bin's entry is that cell's number.

use crate::rust::arith::Arith;

/// Most bins a grid may have (its table is one byte a bin): 1 024, so that the tables of
/// two inputs stay within 2 kB.
pub const MAX_GRID_BINS: usize = 1024;

/// The fewest bins a grid tries.
const MIN_GRID_BINS: usize = 16;

/// A grid is fine enough when at most one bin in this many holds a break: random inputs
/// then take the binary search about once in 32 evaluations of a pair (two inputs).
const NEAR_SHARE: usize = 64;

/// The entry of a bin that holds a break: the lookup falls back to the binary search.
pub const NEAR: u8 = u8::MAX;

/// A uniform grid over one axis's breaks (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    /// The grid's origin, the lowest break.
    pub lo: T,
    /// Bins per unit of the input.
    pub inv_h: T,
    /// Per bin, the wide number of the cell every input of the bin lies in, or [`NEAR`]
    /// when a break lies in the bin.
    pub bins: Vec<u8>,
}

impl<T: Copy> Grid<T> {
    /// The grid over `breaks` (ascending), whose cells have the wide numbers `numbers`
    /// (`2 * breaks.len() + 1` of them, none [`NEAR`]): the fewest bins, doubling from
    /// 16, of which at most one in [`NEAR_SHARE`] holds a break, else [`MAX_GRID_BINS`];
    /// `None` when there is no break or the number type has no grid (fixed point).
    pub fn build<A: Arith<T = T>>(breaks: &[T], numbers: &[u8]) -> Option<Grid<T>> {
        let n = breaks.len();
        let (first, last) = (A::real(*breaks.first()?), A::real(*breaks.last()?));
        if !(first.is_finite() && last.is_finite()) || numbers.len() != 2 * n + 1 {
            return None;
        }
        let lo = breaks[0];
        let mut bins = MIN_GRID_BINS;
        loop {
            let inv_h = if last > first {
                A::constant(bins as f64 / (last - first)).ok()?
            } else {
                A::constant(1.0).ok()?
            };
            if !(A::real(inv_h) > 0.0 && A::real(inv_h).is_finite()) {
                return None;
            }
            let of: Vec<usize> = breaks
                .iter()
                .map(|&b| A::grid_bin(b, lo, inv_h, bins - 1))
                .collect::<Option<_>>()?;
            let table: Vec<u8> = (0..bins)
                .map(|k| {
                    if of.contains(&k) {
                        NEAR
                    } else {
                        numbers[2 * of.iter().filter(|&&b| b < k).count()]
                    }
                })
                .collect();
            let near = table.iter().filter(|&&q| q == NEAR).count();
            if near * NEAR_SHARE <= bins || bins >= MAX_GRID_BINS {
                return Some(Grid {
                    lo,
                    inv_h,
                    bins: table,
                });
            }
            bins *= 2;
        }
    }

    /// The bytes of the grid's table.
    pub fn bytes(&self) -> usize {
        self.bins.len()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_points::{paper_breaks, points};
    use super::*;
    use crate::rust::arith::{F32, F64, float32, float64};

    /// Numbers for `n` breaks' cells: the open intervals wide (every third one narrow, as
    /// a cell around a vertex is), numbered in order, the rest the narrow number.
    fn numbers(n: usize) -> Vec<u8> {
        let wide: Vec<bool> = (0..=2 * n).map(|c| c % 2 == 0 && c % 6 != 2).collect();
        let count = wide.iter().filter(|&&w| w).count() as u8;
        let mut rank = 0u8;
        wide.iter()
            .map(|&w| {
                if w {
                    rank += 1;
                    rank - 1
                } else {
                    count
                }
            })
            .collect()
    }

    #[test]
    fn f64_wide_cell_is_the_number_of_cell_of_everywhere() {
        let cases = [
            paper_breaks(),
            vec![0.0],
            vec![-1.0, 1.0],
            vec![0.0, 1e-9, 2e-9, 1.0, 1.0 + 1e-12, 7.5],
            (0..40).map(|i| f64::from(i) * 0.25 - 3.0).collect(),
        ];
        for breaks in &cases {
            let w = numbers(breaks.len());
            let g = Grid::build::<F64>(breaks, &w).expect("a grid");
            for x in points(breaks) {
                assert_eq!(
                    float64::wide_cell(x, breaks, g.lo, g.inv_h, &g.bins, &w),
                    usize::from(w[float64::cell_of(x, breaks)]),
                    "x = {x:e}, breaks {breaks:?}"
                );
            }
        }
    }

    #[test]
    fn f32_wide_cell_is_the_number_of_cell_of_everywhere() {
        let breaks: Vec<f32> = paper_breaks().iter().map(|&b| b as f32).collect();
        let w = numbers(breaks.len());
        let g = Grid::build::<F32>(&breaks, &w).expect("a grid");
        let wide: Vec<f64> = breaks.iter().map(|&b| f64::from(b)).collect();
        for x in points(&wide) {
            let x = x as f32;
            for x in [x, x.next_up(), x.next_down()] {
                assert_eq!(
                    float32::wide_cell(x, &breaks, g.lo, g.inv_h, &g.bins, &w),
                    usize::from(w[float32::cell_of(x, &breaks)]),
                    "x = {x:e}"
                );
            }
        }
    }

    #[test]
    fn the_paper_grid_has_few_near_bins() {
        let breaks = paper_breaks();
        let w = numbers(breaks.len());
        let g = Grid::build::<F64>(&breaks, &w).expect("a grid");
        let near = g.bins.iter().filter(|&&q| q == NEAR).count();
        assert!(
            near * NEAR_SHARE <= g.bins.len(),
            "{near} of {}",
            g.bins.len()
        );
    }
}
