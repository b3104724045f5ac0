//! The error bound: how far a table lies from the exact engine, measured, not estimated.
//!
//! Two point sets are checked: a grid that splits every table cell into `density` equal
//! parts per axis (so it holds the table's nodes, the cell centres and `density - 1`
//! interior lines per cell and axis), and `random` points drawn uniformly from the box with
//! a seeded `Pcg64Mcg`. The bound is the largest absolute difference over both sets and
//! all outputs. It is a measurement: between the checked points the error may be larger,
//! by at most what the exact map varies within a sub-cell.

use fcl_runtime::fuzzy::Engine;
use fcl_runtime::table::{Axis, Table};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The measured distance between a table and the exact engine.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorBound {
    /// Largest absolute difference over all checked points and outputs (infinite when one
    /// side is NaN and the other is not).
    pub max_abs: f64,
    /// The same, per output.
    pub per_output: Vec<f64>,
    /// The input at which `max_abs` was found.
    pub worst_input: Vec<f64>,
    /// The output at which `max_abs` was found.
    pub worst_output: usize,
    /// Sub-cells per table cell and axis on the dense check grid.
    pub density: usize,
    /// Number of points of the dense check grid.
    pub dense_points: usize,
    /// Number of seeded random points.
    pub random_points: usize,
    /// The seed of the random points.
    pub seed: u64,
}

impl ErrorBound {
    /// Whether the measured error is at most `bound` (false for a NaN or infinite error).
    pub fn meets(&self, bound: f64) -> bool {
        self.max_abs <= bound
    }
}

/// The distance used for the bound: both NaN agree; one NaN is an infinite error.
pub fn distance(a: f64, b: f64) -> f64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0.0,
        (false, false) => (a - b).abs(),
        _ => f64::INFINITY,
    }
}

/// Measures `table` against `engine` on the dense grid and the random points. The engine
/// is reset before every point, so that `lock_previous` outputs do not depend on the order
/// of the points (a table has no memory).
pub fn measure(
    table: &Table,
    engine: &mut Engine,
    density: usize,
    random: usize,
    seed: u64,
) -> ErrorBound {
    let n = table.axes().len();
    let m = table.output_names().len();
    let mut check = Checker {
        table,
        engine,
        got: vec![0.0; m],
        want: vec![0.0; m],
        bound: ErrorBound {
            max_abs: 0.0,
            per_output: vec![0.0; m],
            worst_input: vec![f64::NAN; n],
            worst_output: 0,
            density,
            dense_points: 0,
            random_points: random,
            seed,
        },
    };
    let dense: Vec<Vec<f64>> = table.axes().iter().map(|a| subdivide(a, density)).collect();
    let total = dense.iter().map(Vec::len).product::<usize>();
    check.bound.dense_points = total;
    let mut x = vec![0.0; n];
    for point in 0..total {
        let mut rest = point;
        for k in (0..n).rev() {
            x[k] = dense[k][rest % dense[k].len()];
            rest /= dense[k].len();
        }
        check.point(&x);
    }
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    for _ in 0..random {
        for (xk, axis) in x.iter_mut().zip(table.axes()) {
            *xk = rng.random_range(axis.min()..=axis.max());
        }
        check.point(&x);
    }
    check.bound
}

/// Every cell of `axis` split into `density` equal parts: the dense check coordinates.
fn subdivide(axis: &Axis, density: usize) -> Vec<f64> {
    let p = axis.points();
    let mut xs = Vec::with_capacity((p.len() - 1) * density + 1);
    for w in p.windows(2) {
        for j in 0..density {
            xs.push(w[0] + (w[1] - w[0]) * (j as f64 / density as f64));
        }
    }
    xs.push(p[p.len() - 1]);
    xs
}

struct Checker<'a> {
    table: &'a Table,
    engine: &'a mut Engine,
    got: Vec<f64>,
    want: Vec<f64>,
    bound: ErrorBound,
}

impl Checker<'_> {
    fn point(&mut self, x: &[f64]) {
        self.table.evaluate(x, &mut self.got);
        self.engine.reset();
        self.engine.evaluate(x, &mut self.want);
        for (o, (&g, &w)) in self.got.iter().zip(&self.want).enumerate() {
            let d = distance(g, w);
            let slot = &mut self.bound.per_output[o];
            *slot = slot.max(d);
            if d > self.bound.max_abs {
                self.bound.max_abs = d;
                self.bound.worst_output = o;
                self.bound.worst_input.copy_from_slice(x);
            }
        }
    }
}
