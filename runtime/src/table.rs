//! Lookup tables: a fuzzy system (or any static map) sampled on a grid over its input box
//! and interpolated multilinearly, so that a controller evaluates a few multiply-adds
//! instead of running inference.
//!
//! # Layout
//!
//! One [`Table`] holds every output of a system over one input box. Values are stored
//! row-major over the grid nodes, input 0 varying slowest and the last input fastest, and
//! output-minor: the `m` outputs of a node are adjacent, so that one interpolation reads
//! each corner's outputs from one cache line. The value of output `o` at node
//! `(i_0, …, i_{n-1})` is `values[(i_0 s_0 + … + i_{n-1} s_{n-1}) m + o]` with strides
//! `s_{n-1} = 1`, `s_k = s_{k+1} · len_{k+1}`.
//!
//! # Numeric inputs
//!
//! - Inputs outside an axis saturate: they are clamped to `[min, max]` of that axis, so the
//!   table answers with its value on the nearest face of the box. (The exact engine instead
//!   evaluates out-of-range inputs as given unless the variable has `LOCK : RANGE`; the
//!   table's error bound holds inside the box only.)
//! - Infinite inputs saturate like any other out-of-range value.
//! - A NaN input makes every output NaN: there is no meaningful cell to read.
//! - Table values may themselves be NaN (an output whose rules did not fire and whose
//!   default is NaN); interpolation then gives NaN, for that output, anywhere in a cell
//!   that has that node as a corner. A point on a cell boundary belongs to the cell above
//!   it (except at the upper end of an axis), so it is NaN only when that cell holds the
//!   node.
//!
//! The binary `.fclt` file layout is described in [`format`](mod@format).

mod axis;
pub mod format;

#[cfg(test)]
mod tests;

use std::fmt;

pub use axis::Axis;

use crate::evaluator::Evaluator;

/// Most inputs a table may have: interpolation visits `2^n` corners, and the per-input
/// scratch lives on the stack so that evaluation does not allocate.
pub const MAX_INPUTS: usize = 8;

/// Longest input or output name, in bytes: the `.fclt` loader's guard against reading a
/// garbage length, so every table that can be built can be saved and loaded.
pub const MAX_NAME: usize = 4096;

/// Why a table could not be built or loaded.
#[derive(Clone, Debug, PartialEq)]
pub enum TableError {
    /// An axis is unusable (too few points, not finite, not increasing).
    Axis(String),
    /// The shape is inconsistent (number of inputs, names, values).
    Shape(String),
    /// A `.fclt` file is malformed: what was wrong, and at which byte offset.
    Format {
        /// Byte offset where the problem was found.
        offset: usize,
        /// What was expected there.
        message: String,
    },
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TableError::Axis(m) => write!(f, "bad table axis: {m}"),
            TableError::Shape(m) => write!(f, "bad table shape: {m}"),
            TableError::Format { offset, message } => {
                write!(f, "bad .fclt table at byte {offset}: {message}")
            }
        }
    }
}

impl std::error::Error for TableError {}

/// A multilinearly interpolated lookup table from `n` inputs to `m` outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    input_names: Vec<String>,
    output_names: Vec<String>,
    axes: Vec<Axis>,
    /// Node strides, in nodes (multiply by the number of outputs for `values`).
    strides: Vec<usize>,
    values: Vec<f64>,
    /// With at most [`LANES`] outputs: each node's outputs padded with zeros to one
    /// `[f64; LANES]`, so that the two-input interpolation works on whole nodes (one vector
    /// operation where it would do one per output); empty otherwise.
    lanes: Vec<[f64; LANES]>,
    /// Two uniform axes: the paper's case, with everything the cell search needs inline.
    uniform_2: Option<Uniform2>,
}

/// Outputs per padded node in [`Table::lanes`]: one 256-bit vector of `f64`.
const LANES: usize = 4;

/// The fast path's constants for two uniform axes, so that evaluation reads no axis data.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Uniform2 {
    min: [f64; 2],
    max: [f64; 2],
    /// Cells per unit input.
    scale: [f64; 2],
    /// Index of the last cell, as a float: the cell search bounds its coordinate with it.
    last_cell: [f64; 2],
}

impl Table {
    /// A table over `axes` (one per input, in input order) with `values` in the layout of
    /// the module documentation (row-major nodes, outputs adjacent).
    ///
    /// # Errors
    /// If there are no inputs or more than [`MAX_INPUTS`], no outputs, names that do not
    /// match the axes or outputs, or `values.len()` is not nodes × outputs.
    pub fn new(
        input_names: Vec<String>,
        output_names: Vec<String>,
        axes: Vec<Axis>,
        values: Vec<f64>,
    ) -> Result<Table, TableError> {
        if axes.is_empty() || axes.len() > MAX_INPUTS {
            return Err(TableError::Shape(format!(
                "a table has 1 to {MAX_INPUTS} inputs, got {}",
                axes.len()
            )));
        }
        if input_names.len() != axes.len() {
            return Err(TableError::Shape(format!(
                "{} input names for {} axes",
                input_names.len(),
                axes.len()
            )));
        }
        if output_names.is_empty() {
            return Err(TableError::Shape(
                "a table needs at least one output".into(),
            ));
        }
        if let Some(name) = input_names
            .iter()
            .chain(&output_names)
            .find(|n| n.len() > MAX_NAME)
        {
            return Err(TableError::Shape(format!(
                "a name is {} bytes long, more than {MAX_NAME}",
                name.len()
            )));
        }
        let nodes = node_count(&axes)
            .ok_or_else(|| TableError::Shape("the grid has too many nodes".into()))?;
        let expected = nodes
            .checked_mul(output_names.len())
            .ok_or_else(|| TableError::Shape("the grid has too many values".into()))?;
        if values.len() != expected {
            return Err(TableError::Shape(format!(
                "expected {expected} values ({nodes} nodes × {} outputs), got {}",
                output_names.len(),
                values.len()
            )));
        }
        let mut strides = vec![1; axes.len()];
        for k in (0..axes.len() - 1).rev() {
            strides[k] = strides[k + 1] * axes[k + 1].points().len();
        }
        let uniform_2 = match &axes[..] {
            [a, b] if a.is_uniform() && b.is_uniform() => Some(Uniform2 {
                min: [a.min(), b.min()],
                max: [a.max(), b.max()],
                scale: [a.cell_scale(), b.cell_scale()],
                last_cell: [(a.points().len() - 2) as f64, (b.points().len() - 2) as f64],
            }),
            _ => None,
        };
        let m = output_names.len();
        let lanes = if m <= LANES {
            values
                .chunks_exact(m)
                .map(|node| std::array::from_fn(|o| node.get(o).copied().unwrap_or(0.0)))
                .collect()
        } else {
            Vec::new()
        };
        Ok(Table {
            input_names,
            output_names,
            axes,
            strides,
            values,
            lanes,
            uniform_2,
        })
    }

    /// Samples `f` at every node, in layout order: the way a compiler fills a table.
    /// `f(inputs, outputs)` gets the node's coordinates and writes its outputs.
    ///
    /// # Errors
    /// As [`Table::new`].
    pub fn from_fn(
        input_names: Vec<String>,
        output_names: Vec<String>,
        axes: Vec<Axis>,
        mut f: impl FnMut(&[f64], &mut [f64]),
    ) -> Result<Table, TableError> {
        let m = output_names.len();
        let nodes = node_count(&axes)
            .filter(|n| n.checked_mul(m).is_some())
            .ok_or_else(|| TableError::Shape("the grid has too many values".into()))?;
        let mut values = vec![0.0; nodes * m];
        let mut x = vec![0.0; axes.len()];
        for (node, out) in values.chunks_exact_mut(m.max(1)).enumerate() {
            let mut rest = node;
            for k in (0..axes.len()).rev() {
                let len = axes[k].points().len();
                x[k] = axes[k].points()[rest % len];
                rest /= len;
            }
            f(&x, out);
        }
        Table::new(input_names, output_names, axes, values)
    }

    /// Input names, in input order.
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }

    /// Output names, in output order.
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// One axis per input.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The node values in the layout of the module documentation.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Number of grid nodes (the product of the axis lengths).
    pub fn nodes(&self) -> usize {
        self.values.len() / self.output_names.len()
    }

    /// Interpolates every output at `inputs` (saturated to the box; NaN gives NaN outputs).
    ///
    /// # Panics
    /// If the slice lengths differ from the numbers of inputs and outputs.
    #[inline]
    pub fn evaluate(&self, inputs: &[f64], outputs: &mut [f64]) {
        assert_eq!(inputs.len(), self.axes.len(), "number of inputs");
        assert_eq!(outputs.len(), self.output_names.len(), "number of outputs");
        if let Some(g) = self.uniform_2 {
            self.evaluate_uniform_2(g, inputs[0], inputs[1], outputs);
            return;
        }
        if inputs.iter().any(|x| x.is_nan()) {
            outputs.fill(f64::NAN);
            return;
        }
        if self.axes.len() == 2 {
            self.evaluate_2(inputs[0], inputs[1], outputs);
        } else {
            self.evaluate_n(inputs, outputs);
        }
    }

    /// Interpolates several points: `inputs` holds `n` points back to back and `outputs`
    /// gets their outputs in the same order, the same values as `n` calls of
    /// [`Table::evaluate`], with the length checks and the choice of path made once.
    ///
    /// # Panics
    /// If the slices do not hold the same whole number of points.
    #[inline]
    pub fn evaluate_batch(&self, inputs: &[f64], outputs: &mut [f64]) {
        let (n, m) = (self.axes.len(), self.output_names.len());
        assert!(
            inputs.len().is_multiple_of(n) && inputs.len() / n * m == outputs.len(),
            "batch lengths"
        );
        match (self.uniform_2, m) {
            (Some(g), 1) => self.batch_uniform_2::<1>(g, inputs, outputs),
            (Some(g), 2) => self.batch_uniform_2::<2>(g, inputs, outputs),
            (Some(g), 3) => self.batch_uniform_2::<3>(g, inputs, outputs),
            (Some(g), 4) => self.batch_uniform_2::<4>(g, inputs, outputs),
            _ => {
                for (x, y) in inputs.chunks_exact(n).zip(outputs.chunks_exact_mut(m)) {
                    self.evaluate(x, y);
                }
            }
        }
    }

    /// [`Table::evaluate_batch`] on two uniform axes with `M` outputs: the cell search and
    /// the interpolation of [`Table::evaluate`] with the output count fixed at compile time.
    #[inline(always)]
    fn batch_uniform_2<const M: usize>(&self, g: Uniform2, inputs: &[f64], outputs: &mut [f64]) {
        for (x, y) in inputs.chunks_exact(2).zip(outputs.chunks_exact_mut(M)) {
            let (i, t, j, u) = g.locate(x[0], x[1]);
            self.bilinear_m::<M>(i, t, j, u, y);
        }
    }

    /// Two uniform inputs: the paper's case.
    #[inline(always)]
    fn evaluate_uniform_2(&self, g: Uniform2, x0: f64, x1: f64, outputs: &mut [f64]) {
        let (i, t, j, u) = g.locate(x0, x1);
        self.bilinear(i, t, j, u, outputs);
    }

    /// Two inputs on any axes.
    #[inline(always)]
    fn evaluate_2(&self, x0: f64, x1: f64, outputs: &mut [f64]) {
        let (i, t) = self.axes[0].locate(x0);
        let (j, u) = self.axes[1].locate(x1);
        self.bilinear(i, t, j, u, outputs);
    }

    /// Bilinear interpolation in cell `(i, j)` at fractions `(t, u)`, with the common
    /// output counts unrolled.
    #[inline(always)]
    fn bilinear(&self, i: usize, t: f64, j: usize, u: f64, outputs: &mut [f64]) {
        match outputs.len() {
            1 => self.bilinear_m::<1>(i, t, j, u, outputs),
            2 => self.bilinear_m::<2>(i, t, j, u, outputs),
            3 => self.bilinear_m::<3>(i, t, j, u, outputs),
            4 => self.bilinear_m::<4>(i, t, j, u, outputs),
            _ => self.bilinear_any(outputs.len(), i, t, j, u, outputs),
        }
    }

    /// [`Table::bilinear`] for `M <= LANES` outputs, on the padded nodes: the same
    /// operations per output as [`Table::bilinear_any`], done for the four lanes at once
    /// (separate multiplies and adds, no fusing, so the bits are the same).
    #[inline(always)]
    fn bilinear_m<const M: usize>(&self, i: usize, t: f64, j: usize, u: f64, outputs: &mut [f64]) {
        let row = self.strides[0];
        let base = i * row + j;
        // The cell's two rows of two nodes, from its lowest node to its highest.
        let Some(cell) = self.lanes.get(base..base + row + 2) else {
            unreachable!("cells are located inside the grid");
        };
        let (low, high) = (&cell[..2], &cell[row..]);
        let (u0, t0) = (1.0 - u, 1.0 - t);
        let a: [f64; LANES] = std::array::from_fn(|o| low[0][o] * u0 + low[1][o] * u);
        let b: [f64; LANES] = std::array::from_fn(|o| high[0][o] * u0 + high[1][o] * u);
        let y: [f64; LANES] = std::array::from_fn(|o| a[o] * t0 + b[o] * t);
        for (out, v) in outputs.iter_mut().zip(&y[..M]) {
            *out = *v;
        }
    }

    #[inline(always)]
    fn bilinear_any(&self, m: usize, i: usize, t: f64, j: usize, u: f64, outputs: &mut [f64]) {
        let stride = self.strides[0];
        let base = (i * stride + j) * m;
        let top = base + stride * m;
        let (Some(low), Some(high)) = (
            self.values.get(base..base + 2 * m),
            self.values.get(top..top + 2 * m),
        ) else {
            unreachable!("cells are located inside the grid");
        };
        // `a (1 - t) + b t` rather than `a + (b - a) t`: exact at `t = 0` and `t = 1`, so
        // the table returns its node values bit for bit.
        let (u0, t0) = (1.0 - u, 1.0 - t);
        let (c00, c01) = low.split_at(m);
        let (c10, c11) = high.split_at(m);
        for o in 0..m.min(outputs.len()) {
            let a = c00[o] * u0 + c01[o] * u;
            let b = c10[o] * u0 + c11[o] * u;
            outputs[o] = a * t0 + b * t;
        }
    }

    /// Any number of inputs: sums the `2^n` corners of the cell with their weights.
    fn evaluate_n(&self, inputs: &[f64], outputs: &mut [f64]) {
        let n = self.axes.len();
        let m = outputs.len();
        let mut base = 0;
        let mut frac = [0.0; MAX_INPUTS];
        for (k, (axis, &x)) in self.axes.iter().zip(inputs).enumerate() {
            let (i, t) = axis.locate(x);
            base += i * self.strides[k];
            frac[k] = t;
        }
        outputs.fill(0.0);
        for corner in 0..1usize << n {
            let mut weight = 1.0;
            let mut node = base;
            for (k, (&t, &stride)) in frac.iter().zip(&self.strides).enumerate() {
                if corner >> (n - 1 - k) & 1 == 1 {
                    weight *= t;
                    node += stride;
                } else {
                    weight *= 1.0 - t;
                }
            }
            let values = &self.values[node * m..node * m + m];
            for (out, v) in outputs.iter_mut().zip(values) {
                *out += weight * v;
            }
        }
    }
}

impl Uniform2 {
    /// The cell `(i, j)` of `(x0, x1)`, saturated to the box, and the fractions `(t, u)`
    /// within it. A NaN input needs no test: it survives the saturation, casts to cell 0
    /// and makes the fraction, and so every interpolated output, NaN.
    #[inline(always)]
    fn locate(&self, x0: f64, x1: f64) -> (usize, f64, usize, f64) {
        let u0 = (saturate(x0, self.min[0], self.max[0]) - self.min[0]) * self.scale[0];
        let u1 = (saturate(x1, self.min[1], self.max[1]) - self.min[1]) * self.scale[1];
        let i = cell_index(u0, self.last_cell[0]);
        let j = cell_index(u1, self.last_cell[1]);
        (i as usize, u0 - i as f64, j as usize, u1 - j as f64)
    }
}

/// The cell of the cell coordinate `u` (at least 0, or NaN): `trunc(u)`, at most `last`
/// (an integer, so that the upper end stays in the last cell), and 0 for NaN. Both bounds
/// are applied in floating point (`maxsd`, `minsd`), so the truncation needs none of the
/// saturating cast's range and NaN fix-ups and no integer `min` follows.
#[inline(always)]
fn cell_index(u: f64, last: f64) -> i64 {
    // `u >= 0` is false for NaN.
    let at_least_0 = if u >= 0.0 { u } else { 0.0 };
    let in_grid = if at_least_0 < last { at_least_0 } else { last };
    // SAFETY: `in_grid` is in [0, last] and `last < u32::MAX` (the points of an axis are
    // counted in `u32`), far inside the range of `i64`.
    unsafe { in_grid.to_int_unchecked::<i64>() }
}

/// `x` clamped to `[lo, hi]` (`lo <= hi`), NaN kept: `f64::clamp` without its assertion.
#[inline(always)]
fn saturate(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// The product of the axis lengths, or `None` on overflow.
fn node_count(axes: &[Axis]) -> Option<usize> {
    axes.iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.points().len()))
}

impl Evaluator for Table {
    fn n_inputs(&self) -> usize {
        self.axes.len()
    }

    fn n_outputs(&self) -> usize {
        self.output_names.len()
    }

    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        Table::evaluate(self, inputs, outputs);
    }

    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(self.clone())
    }

    fn is_stateless(&self) -> bool {
        true
    }

    fn evaluate_batch(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        Table::evaluate_batch(self, inputs, outputs);
    }
}
