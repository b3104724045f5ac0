//! The error bound: how far a table lies from the exact map, measured, not estimated.
//!
//! Three point sets are checked: a grid that splits every table cell into `density` equal
//! parts per axis (so it holds the table's nodes, the cell centres and `density - 1`
//! interior lines per cell and axis); `random` points drawn uniformly from the box with a
//! seeded `Pcg64Mcg`; and a local search from the [`CLIMBS`] worst points of both, which
//! climbs the error surface (compass steps along the axes and the diagonals, halving down
//! to a millionth of a cell) because the largest error of a cell seldom sits on a
//! quarter-cell point. The bound is the largest absolute difference found, over all
//! outputs. It is a measurement, not a proof: an error peak narrower than a check sub-cell
//! that no random point lands near can be missed.

use fcl_runtime::table::{Axis, Table};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// How many of the worst checked points start a local search for a larger error.
pub const CLIMBS: usize = 16;

/// The measured distance between a table and the exact map.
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
    /// Number of points evaluated by the local searches.
    pub climb_points: usize,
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

/// Measures `table` against `exact` (the map it approximates: inputs in, outputs out) on
/// the dense grid, the random points and the local searches.
pub fn measure(
    table: &Table,
    exact: &mut dyn FnMut(&[f64], &mut [f64]),
    density: usize,
    random: usize,
    seed: u64,
) -> ErrorBound {
    let n = table.axes().len();
    let m = table.output_names().len();
    let mut check = Checker {
        table,
        exact,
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
            climb_points: 0,
        },
        starts: Vec::with_capacity(CLIMBS),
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
    let starts = std::mem::take(&mut check.starts);
    for (error, start) in starts {
        check.climb(error, start);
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
    exact: &'a mut dyn FnMut(&[f64], &mut [f64]),
    got: Vec<f64>,
    want: Vec<f64>,
    bound: ErrorBound,
    /// The worst points so far, as `(error, input)`: where the local searches start.
    starts: Vec<(f64, Vec<f64>)>,
}

impl Checker<'_> {
    /// Checks one point, and keeps it as a search start if it is among the worst.
    fn point(&mut self, x: &[f64]) {
        let error = self.evaluate(x);
        if error > 0.0 {
            if self.starts.len() < CLIMBS {
                self.starts.push((error, x.to_vec()));
            } else if let Some(least) = self
                .starts
                .iter_mut()
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .filter(|least| least.0 < error)
            {
                least.0 = error;
                least.1.copy_from_slice(x);
            }
        }
    }

    fn evaluate(&mut self, x: &[f64]) -> f64 {
        self.table.evaluate(x, &mut self.got);
        (self.exact)(x, &mut self.want);
        let mut error: f64 = 0.0;
        for (o, (&g, &w)) in self.got.iter().zip(&self.want).enumerate() {
            let d = distance(g, w);
            error = error.max(d);
            let slot = &mut self.bound.per_output[o];
            *slot = slot.max(d);
            if d > self.bound.max_abs {
                self.bound.max_abs = d;
                self.bound.worst_output = o;
                self.bound.worst_input.copy_from_slice(x);
            }
        }
        error
    }

    /// Compass search for a larger error from `x`: steps of a check sub-cell's half-width
    /// along every axis and (up to 4 inputs) every diagonal, moving on any increase and
    /// halving the step otherwise, inside the box.
    fn climb(&mut self, mut error: f64, mut x: Vec<f64>) {
        let n = x.len();
        let axes = self.table.axes();
        let widths: Vec<f64> = axes
            .iter()
            .map(|a| (a.max() - a.min()) / (a.points().len() - 1) as f64)
            .collect();
        let directions = directions(n);
        let mut step = 0.5 / self.bound.density as f64;
        let mut trial = vec![0.0; n];
        while step > 1e-6 {
            let mut moved = false;
            for d in &directions {
                for (k, t) in trial.iter_mut().enumerate() {
                    *t = (x[k] + d[k] * step * widths[k]).clamp(axes[k].min(), axes[k].max());
                }
                self.bound.climb_points += 1;
                let e = self.evaluate(&trial);
                if e > error {
                    error = e;
                    x.copy_from_slice(&trial);
                    moved = true;
                }
            }
            if !moved {
                step /= 2.0;
            }
        }
    }
}

/// Unit steps of the compass search: `±e_k` for every axis, and every `(±1, …, ±1)`
/// diagonal when there are at most 4 inputs (16 directions).
fn directions(n: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for k in 0..n {
        for s in [-1.0, 1.0] {
            let mut d = vec![0.0; n];
            d[k] = s;
            out.push(d);
        }
    }
    if (2..=4).contains(&n) {
        for signs in 0..1usize << n {
            out.push(
                (0..n)
                    .map(|k| if signs >> k & 1 == 1 { 1.0 } else { -1.0 })
                    .collect(),
            );
        }
    }
    out
}
