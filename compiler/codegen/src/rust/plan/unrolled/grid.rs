//! A uniform grid over an axis's breaks, so that the unrolled path finds an input's cell
//! with a subtraction, a multiplication, one table load and a fixed number of compares
//! instead of a binary search (`rt::grid_cell`, C `rt_grid_cell`), and finds exactly the
//! cell `rt::cell_of` finds for every input that is not NaN.
//!
//! Why it is exact: the bin `grid_bin(x) = min(floor((x - lo) * inv_h), bins - 1)` (at
//! least 0) is computed by the generated code in its own number type with the
//! operations the generator simulates here in that type ([`Arith::grid_bin`]), so each
//! break's bin is known at generation time; and it is non-decreasing in `x` (rounded
//! subtraction of a constant, multiplication by a positive constant, the floor and the
//! caps all are). So for `x` in bin `k` every break whose bin is below `k` is below `x`
//! and every break whose bin is above `k` is above `x`; only the breaks of bin `k` itself
//! need a compare. The table holds per bin the index `s` of the first break to compare,
//! `width` compares `breaks[s + i] < x` count the rest (breaks before bin `k`'s own that
//! are compared are below `x` and count too, those after are above it and do not); the
//! cell, `cell_of`'s `2j + (breaks[j] == x)`, is that count plus the same count for
//! `breaks[s + i] <= x` (a break equal to `x` has `x`'s bin, so it is in the window), with
//! no branch and no further load.

use crate::rust::arith::Arith;

/// Most bins a grid may have (its table is one byte a bin).
pub const MAX_GRID_BINS: usize = 256;

/// Most compares a grid's lookup may take; an axis whose breaks need more (breaks
/// clustered tighter than 256 bins can part) keeps the binary search.
pub const MAX_GRID_WIDTH: usize = 4;

/// A uniform grid over one axis's breaks (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    /// The grid's origin, the lowest break.
    pub lo: T,
    /// Bins per unit of the input.
    pub inv_h: T,
    /// Per bin, the index of the first break the lookup compares with `x`.
    pub start: Vec<u8>,
    /// How many breaks the lookup compares, from `start`.
    pub width: usize,
}

impl<T: Copy> Grid<T> {
    /// The grid over `breaks` (ascending) whose lookup takes the fewest compares, with the
    /// fewest bins among those; `None` when none takes at most [`MAX_GRID_WIDTH`], or the
    /// number type has no grid (fixed point).
    pub fn build<A: Arith<T = T>>(breaks: &[T]) -> Option<Grid<T>> {
        let n = breaks.len();
        let (first, last) = (A::real(*breaks.first()?), A::real(*breaks.last()?));
        if n > usize::from(u8::MAX) || !(first.is_finite() && last.is_finite()) {
            return None;
        }
        let lo = breaks[0];
        let mut best: Option<Grid<T>> = None;
        for bins in 1..=MAX_GRID_BINS {
            let inv_h = if last > first {
                A::constant(bins as f64 / (last - first)).ok()?
            } else {
                A::constant(1.0).ok()?
            };
            if !(A::real(inv_h) > 0.0 && A::real(inv_h).is_finite()) {
                continue;
            }
            let of: Vec<usize> = breaks
                .iter()
                .map(|&b| A::grid_bin(b, lo, inv_h, bins - 1))
                .collect::<Option<_>>()?;
            let mut count = vec![0usize; bins];
            for &k in &of {
                count[k] += 1;
            }
            let width = count.iter().copied().max().unwrap_or(0).max(1);
            if width > MAX_GRID_WIDTH || width > n {
                continue;
            }
            if best.as_ref().is_some_and(|g| g.width <= width) {
                continue;
            }
            let start = (0..bins)
                .map(|k| {
                    let below = of.iter().filter(|&&b| b < k).count();
                    below.min(n - width) as u8
                })
                .collect();
            best = Some(Grid {
                lo,
                inv_h,
                start,
                width,
            });
            if width == 1 {
                break;
            }
        }
        best
    }

    /// The bytes of the grid's table.
    pub fn bytes(&self) -> usize {
        self.start.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rust::arith::{F32, F64, float32, float64};

    /// Every break, the tolerance margins' breaks of the paper's axes, their neighbours,
    /// the range ends, ±inf and seeded random points: `grid_cell` is `cell_of`.
    fn points(breaks: &[f64]) -> Vec<f64> {
        let mut xs = vec![
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            f64::MAX,
            f64::MIN,
        ];
        for &b in breaks {
            let mut x = b;
            let mut y = b;
            for _ in 0..4 {
                xs.extend([x, y]);
                x = x.next_up();
                y = y.next_down();
            }
            xs.extend([b + 1e-7, b - 1e-7, b * 0.5, b * 2.0]);
        }
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            xs.push(-8.0 + 16.0 * u);
        }
        xs
    }

    fn paper_breaks() -> Vec<f64> {
        // The paper's axes: 7 triangles on [-3, 3], vertices at the integers, each cut at
        // its tolerance margins and the zero intervals' ends moved out by a millionth.
        let mut b = Vec::new();
        for v in -3i32..=3 {
            let v = f64::from(v);
            b.extend([v - 1.2e-5 - v.abs() * 1e-6, v + 1.2e-5 + v.abs() * 1e-6]);
            if v != 0.0 && v.abs() != 3.0 {
                b.push(v + 2e-6 * v.signum());
            }
        }
        b.sort_by(f64::total_cmp);
        b
    }

    #[test]
    fn f64_grid_cell_is_cell_of_everywhere() {
        let cases = [
            paper_breaks(),
            vec![0.0],
            vec![-1.0, 1.0],
            vec![0.0, 1e-9, 2e-9, 1.0, 1.0 + 1e-12, 7.5],
            (0..40).map(|i| f64::from(i) * 0.25 - 3.0).collect(),
        ];
        for breaks in &cases {
            let g = Grid::build::<F64>(breaks).expect("a grid");
            for x in points(breaks) {
                assert_eq!(
                    float64::grid_cell(x, breaks, g.lo, g.inv_h, &g.start, g.width),
                    float64::cell_of(x, breaks),
                    "x = {x:e}, breaks {breaks:?}"
                );
            }
        }
    }

    #[test]
    fn f32_grid_cell_is_cell_of_everywhere() {
        let breaks: Vec<f32> = paper_breaks().iter().map(|&b| b as f32).collect();
        let g = Grid::build::<F32>(&breaks).expect("a grid");
        let wide: Vec<f64> = breaks.iter().map(|&b| f64::from(b)).collect();
        for x in points(&wide) {
            let x = x as f32;
            for x in [x, x.next_up(), x.next_down()] {
                assert_eq!(
                    float32::grid_cell(x, &breaks, g.lo, g.inv_h, &g.start, g.width),
                    float32::cell_of(x, &breaks),
                    "x = {x:e}"
                );
            }
        }
    }

    #[test]
    fn breaks_too_close_for_any_grid_keep_the_binary_search() {
        let breaks: Vec<f64> = (0..5)
            .map(|i| 1.0 + f64::from(i) * 1e-15)
            .chain([100.0])
            .collect();
        assert_eq!(Grid::build::<F64>(&breaks), None);
    }
}
