//! Q15 table values for cores without an FPU: each output's range `[min, max]` maps onto
//! the signed 16-bit fractions `[-1, 1)`, and the error of the quantised table is measured
//! against the exact engine like the float table's.
//!
//! `value = offset + scale · code / 32768` with `offset = (min + max) / 2` and
//! `scale = (max - min) / 2`. Codes are rounded to nearest and saturate at -32768 and
//! 32767, so a value at `max` is off by `scale / 32768` at most from the rounding and
//! saturation. The measured bound is that of the dequantised values interpolated in
//! `f64`; fixed-point interpolation arithmetic in generated code adds its own rounding,
//! which the code generator measures.

use fcl_runtime::fuzzy::FuzzySystem;
use fcl_runtime::table::Table;

use super::measure::{self, ErrorBound};
use super::{CompiledTable, TableBuildError};

/// Q15 codes of a table, with the scaling that decodes them.
#[derive(Clone, Debug)]
pub struct Q15Table {
    /// Codes in the table's layout (row-major nodes, outputs adjacent).
    pub codes: Vec<i16>,
    /// Per output, the value of code 0: the middle of the output's range.
    pub offset: Vec<f64>,
    /// Per output, the value of one full unit: half the output's range.
    pub scale: Vec<f64>,
    /// The decoded values on the same axes, for evaluation and measurement.
    pub table: Table,
    /// The decoded table's measured distance from the exact engine (same check points as
    /// the float table's).
    pub bound: ErrorBound,
}

/// Quantises `compiled`'s values, built from `system`, and measures the result.
///
/// # Errors
/// If an output's range is not finite with min < max, or a node value is NaN (Q15 has no
/// NaN: give such outputs a finite `DEFAULT`).
pub fn quantise(
    system: &FuzzySystem,
    compiled: &CompiledTable,
) -> Result<Q15Table, TableBuildError> {
    let table = &compiled.table;
    let m = table.output_names().len();
    let mut offset = Vec::with_capacity(m);
    let mut scale = Vec::with_capacity(m);
    for out in &system.outputs {
        if !(out.min.is_finite() && out.max.is_finite() && out.min < out.max) {
            return Err(TableBuildError::Grid(format!(
                "output `{}` has range [{}, {}]; q15 needs a finite range with min < max",
                out.name, out.min, out.max
            )));
        }
        offset.push((out.min + out.max) / 2.0);
        scale.push((out.max - out.min) / 2.0);
    }
    let mut codes = Vec::with_capacity(table.values().len());
    let mut decoded = Vec::with_capacity(table.values().len());
    for (i, &v) in table.values().iter().enumerate() {
        let o = i % m;
        if v.is_nan() {
            return Err(TableBuildError::Grid(format!(
                "output `{}` is NaN at a table node (no rule fired and its DEFAULT is NaN); q15 cannot represent it",
                table.output_names()[o]
            )));
        }
        let code = ((v - offset[o]) / scale[o] * 32768.0)
            .round()
            .clamp(-32768.0, 32767.0) as i16;
        codes.push(code);
        decoded.push(offset[o] + scale[o] * f64::from(code) / 32768.0);
    }
    let table = Table::new(
        table.input_names().to_vec(),
        table.output_names().to_vec(),
        table.axes().to_vec(),
        decoded,
    )
    .map_err(|e| TableBuildError::Grid(e.to_string()))?;
    let mut exact = super::exact_map(system)?;
    let o = &compiled.options;
    let bound = measure::measure(&table, &mut exact, o.density, o.random_points, o.seed);
    Ok(Q15Table {
        codes,
        offset,
        scale,
        table,
        bound,
    })
}

impl Q15Table {
    /// Bytes of the codes alone (2 per value): the static memory a Q15 table needs.
    pub fn value_bytes(&self) -> usize {
        2 * self.codes.len()
    }
}
