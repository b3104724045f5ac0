//! A uniform-grid index over an input's sorted breaks: the cell of `x` from one bucket
//! lookup and a fixed number of comparisons, instead of a binary search.
//!
//! The breaks' span `[breaks[0], breaks[last]]` is cut into `buckets` equal buckets and
//! `x` goes to bucket `min(trunc((x - lo) * inv_width), buckets - 1)` (0 below `lo`, the
//! last one above the span and at `+inf`). Whatever that formula's rounding, it is
//! monotone in `x`, and every break goes through the same formula at build time, so a
//! break in an earlier bucket than `x`'s is below `x` and one in a later bucket is above
//! it: only the breaks of `x`'s own bucket need comparing, at most [`SCAN`] of them. The
//! grid is built only when some bucket count up to [`MAX_BUCKETS`] gives every bucket at
//! most [`SCAN`] breaks; the comparisons then run over exactly [`SCAN`] entries from the
//! bucket's first break (the breaks padded with NaN, which is below nothing and equal to
//! nothing), so the search has no data-dependent branch. The result is the binary search's
//! for every `x` that is not NaN (tests/cells.rs's grid test checks it on breaks, margins,
//! their neighbours, the infinities and random points).

/// The cell holding `x` (not NaN) by bisection of `breaks`: the definition the grid
/// keeps, and the search of inputs whose breaks have no grid.
pub fn search(breaks: &[f64], x: f64) -> usize {
    let j = breaks.partition_point(|&b| b < x);
    2 * j + usize::from(breaks.get(j) == Some(&x))
}

/// How many breaks one bucket may hold: the comparisons per search.
pub const SCAN: usize = 4;

/// Most buckets a grid may have (4 bytes each).
pub const MAX_BUCKETS: usize = 4096;

/// The grid of one input's breaks (see the module documentation).
#[derive(Clone, Debug)]
pub struct CellGrid {
    /// The first break.
    lo: f64,
    /// Buckets per unit of `x`.
    inv_width: f64,
    /// Per bucket, how many breaks lie in earlier buckets.
    first: Vec<u32>,
    /// The breaks followed by [`SCAN`] NaNs.
    padded: Vec<f64>,
}

impl CellGrid {
    /// The grid of `breaks` (sorted, distinct, finite), or `None` when no bucket count up
    /// to [`MAX_BUCKETS`] leaves at most [`SCAN`] breaks in every bucket.
    pub fn build(breaks: &[f64]) -> Option<CellGrid> {
        let (&lo, &hi) = (breaks.first()?, breaks.last()?);
        let mut buckets = 1;
        while buckets <= MAX_BUCKETS {
            let inv_width = if buckets == 1 {
                0.0
            } else {
                buckets as f64 / (hi - lo)
            };
            if inv_width.is_finite() {
                let mut grid = CellGrid {
                    lo,
                    inv_width,
                    first: vec![0; buckets],
                    padded: breaks.iter().copied().chain([f64::NAN; SCAN]).collect(),
                };
                let mut counts = vec![0u32; buckets];
                for &b in breaks {
                    counts[grid.bucket(b)] += 1;
                }
                if counts.iter().all(|&n| n as usize <= SCAN) {
                    let mut before = 0;
                    for (first, n) in grid.first.iter_mut().zip(counts) {
                        *first = before;
                        before += n;
                    }
                    return Some(grid);
                }
            }
            buckets *= 2;
        }
        None
    }

    /// The bucket of `x` (not NaN): a monotone function of `x`.
    #[inline(always)]
    fn bucket(&self, x: f64) -> usize {
        // `as i64` saturates (-inf to `i64::MIN`, +inf to `i64::MAX`, the NaN of
        // `inf * 0` in a one-bucket grid to 0) in fewer instructions than `as usize`; the
        // clamp to the buckets keeps it monotone.
        let last = self.first.len() - 1;
        (((x - self.lo) * self.inv_width) as i64).clamp(0, last as i64) as usize
    }

    /// The cell holding `x` (not NaN), numbered as `InputCells` numbers them: `2j` the
    /// open interval below break `j`, `2j + 1` break `j` itself.
    #[inline(always)]
    pub fn cell(&self, x: f64) -> usize {
        let start = self.first[self.bucket(x)] as usize;
        let scan = &self.padded[start..start + SCAN];
        let below: usize = scan.iter().map(|&b| usize::from(b < x)).sum();
        let j = start + below;
        2 * j + usize::from(self.padded[j] == x)
    }

    /// The grid's size in bytes, for the plan's budget.
    pub fn bytes(&self) -> usize {
        self.first.len() * 4 + self.padded.len() * 8
    }
}
