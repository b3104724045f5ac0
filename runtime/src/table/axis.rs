//! One axis of a lookup table: strictly increasing breakpoints and the cell search.
//!
//! Uniform axes find their cell with one multiply; non-uniform ones (grids aligned with the
//! breakpoints of the membership functions) with a bucket index built once, so that the
//! search is a table read plus, at most, a short forward walk rather than a binary search.

use super::TableError;

/// Breakpoints of one input, with what the cell search needs precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    points: Vec<f64>,
    /// `1 / (points[i + 1] - points[i])` per cell.
    inv_width: Vec<f64>,
    /// `Some((cells / (max - min)))` when the points are exactly [`Axis::uniform`]'s.
    uniform_scale: Option<f64>,
    /// Per bucket of `(max - min) / buckets.len()`, the cell holding the bucket's start.
    buckets: Vec<u32>,
    bucket_scale: f64,
}

impl Axis {
    /// `count` evenly spaced points from `min` to `max` (both included): the grid of a
    /// uniform table.
    ///
    /// # Errors
    /// If `count < 2`, the ends are not finite or `min >= max`.
    pub fn uniform(min: f64, max: f64, count: usize) -> Result<Axis, TableError> {
        if count < 2 {
            return Err(TableError::Axis(format!(
                "an axis needs at least 2 points, got {count}"
            )));
        }
        Axis::new(uniform_points(min, max, count))
    }

    /// An axis through the given points, which must be finite and strictly increasing (at
    /// least 2). Points that are exactly [`Axis::uniform`]'s get the uniform fast path.
    ///
    /// # Errors
    /// If the points are fewer than 2, not finite or not strictly increasing.
    pub fn new(points: Vec<f64>) -> Result<Axis, TableError> {
        if points.len() < 2 {
            return Err(TableError::Axis(format!(
                "an axis needs at least 2 points, got {}",
                points.len()
            )));
        }
        if points.len() > u32::MAX as usize {
            return Err(TableError::Axis("too many points on an axis".into()));
        }
        if let Some(p) = points.iter().find(|p| !p.is_finite()) {
            return Err(TableError::Axis(format!("breakpoint {p} is not finite")));
        }
        if let Some(w) = points.windows(2).find(|w| w[0] >= w[1]) {
            return Err(TableError::Axis(format!(
                "breakpoints must increase strictly, got {} then {}",
                w[0], w[1]
            )));
        }
        let n = points.len();
        let (min, max) = (points[0], points[n - 1]);
        let inv_width = points.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let uniform_scale =
            (uniform_points(min, max, n) == points).then(|| (n - 1) as f64 / (max - min));
        let cells = n - 1;
        let n_buckets = if uniform_scale.is_some() {
            0
        } else {
            2 * cells
        };
        let bucket_scale = n_buckets as f64 / (max - min);
        let mut buckets = Vec::with_capacity(n_buckets);
        let mut cell = 0;
        for b in 0..n_buckets {
            let start = min + b as f64 / bucket_scale;
            while cell + 1 < cells && points[cell + 1] <= start {
                cell += 1;
            }
            buckets.push(cell as u32);
        }
        Ok(Axis {
            points,
            inv_width,
            uniform_scale,
            buckets,
            bucket_scale,
        })
    }

    /// The breakpoints, increasing.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// The first breakpoint: inputs below it saturate to it.
    pub fn min(&self) -> f64 {
        self.points[0]
    }

    /// The last breakpoint: inputs above it saturate to it.
    pub fn max(&self) -> f64 {
        self.points[self.points.len() - 1]
    }

    /// Cells per unit of input (`(len - 1) / (max - min)`), the uniform cell search's
    /// multiplier; only meaningful when [`Axis::is_uniform`].
    pub fn cell_scale(&self) -> f64 {
        (self.points.len() - 1) as f64 / (self.max() - self.min())
    }

    /// Whether the points are evenly spaced (the one-multiply cell search).
    pub fn is_uniform(&self) -> bool {
        self.uniform_scale.is_some()
    }

    /// The cell `i` (between points `i` and `i + 1`) holding `x`, and the fraction of
    /// the way through it, in `[0, 1]`. `x` saturates to `[min, max]`; it must not be NaN.
    #[inline(always)]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let last = self.points.len() - 2;
        let min = self.points[0];
        let x = super::saturate(x, min, self.points[last + 1]);
        if let Some(scale) = self.uniform_scale {
            let u = (x - min) * scale;
            // `u >= 0`, so the (cheap, signed) cast truncates towards the cell; `min` keeps
            // `max` in range.
            let i = (u as i64 as usize).min(last);
            return (i, (u - i as f64).min(1.0));
        }
        let b = (((x - min) * self.bucket_scale) as i64 as usize).min(self.buckets.len() - 1);
        let mut i = self.buckets[b] as usize;
        while i < last && self.points[i + 1] <= x {
            i += 1;
        }
        (i, ((x - self.points[i]) * self.inv_width[i]).min(1.0))
    }
}

/// `count` evenly spaced points with exact ends, computed as `min + (max - min) i / (n-1)`
/// so that a loaded axis can be recognised as uniform bit for bit.
fn uniform_points(min: f64, max: f64, count: usize) -> Vec<f64> {
    let cells = (count - 1) as f64;
    (0..count)
        .map(|i| {
            if i + 1 == count {
                max
            } else {
                min + (max - min) * (i as f64 / cells)
            }
        })
        .collect()
}
