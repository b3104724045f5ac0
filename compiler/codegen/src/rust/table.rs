//! The `table` strategy: the table backend's grid (`backend::table::build`) as const
//! arrays, and `evaluate` as a cell search per input plus multilinear interpolation
//! through the prelude's `cell` (`cell_uniform`, one multiply, on evenly spaced axes)
//! and `interpolate` (the same helpers the model runs).
//! Inputs outside the table's box saturate to its faces, as the runtime's tables do.

use std::fmt::Write;

use fcl_runtime::table::Table;

use super::arith::{Arith, ConstantError};
use super::emit::{Footprint, Io, q15_shift};
use super::plan::Unsupported;

/// A table with its constants in one number type.
#[derive(Clone, Debug, PartialEq)]
pub struct TablePlan<T> {
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// Per input, its breakpoints.
    pub axes: Vec<Vec<T>>,
    /// Per input, its cells per unit of input when the axis is evenly spaced (the cell
    /// is then found with one multiply), `None` otherwise.
    pub uniform: Vec<Option<T>>,
    /// Node strides per input (in nodes).
    pub strides: Vec<usize>,
    /// The values, row-major nodes, outputs adjacent.
    pub values: Vec<T>,
}

impl TablePlan<f64> {
    /// The plan of a runtime table.
    pub fn of(table: &Table) -> TablePlan<f64> {
        let axes: Vec<Vec<f64>> = table.axes().iter().map(|a| a.points().to_vec()).collect();
        let mut strides = vec![1usize; axes.len()];
        for k in (0..axes.len().saturating_sub(1)).rev() {
            strides[k] = strides[k + 1] * axes[k + 1].len();
        }
        let uniform = table
            .axes()
            .iter()
            .map(|a| a.is_uniform().then(|| a.cell_scale()))
            .collect();
        TablePlan {
            inputs: table.input_names().to_vec(),
            outputs: table.output_names().to_vec(),
            axes,
            uniform,
            strides,
            values: table.values().to_vec(),
        }
    }

    /// The same table quantised by `q`.
    pub fn map<U>(
        &self,
        q: &impl Fn(f64) -> Result<U, ConstantError>,
    ) -> Result<TablePlan<U>, Unsupported> {
        let q = |v: f64| q(v).map_err(|e| Unsupported(format!("table value: {e}")));
        Ok(TablePlan {
            inputs: self.inputs.clone(),
            outputs: self.outputs.clone(),
            axes: self
                .axes
                .iter()
                .map(|a| a.iter().map(|&v| q(v)).collect())
                .collect::<Result<_, _>>()?,
            // A scale the type cannot hold falls back to the linear search.
            uniform: self
                .uniform
                .iter()
                .map(|s| s.and_then(|s| q(s).ok()))
                .collect(),
            strides: self.strides.clone(),
            values: self
                .values
                .iter()
                .map(|&v| q(v))
                .collect::<Result<_, _>>()?,
        })
    }
}

/// Evaluates the table as the generated `evaluate` does, on internal values.
pub fn evaluate<A: Arith>(plan: &TablePlan<A::T>, x: &[A::T]) -> Vec<A::T> {
    let cells: Vec<(usize, A::T)> = plan
        .axes
        .iter()
        .zip(&plan.uniform)
        .zip(x)
        .map(|((a, u), &x)| match u {
            Some(scale) => A::cell_uniform(x, a, *scale),
            None => A::cell(x, a),
        })
        .collect();
    let mut out = vec![A::zero(); plan.outputs.len()];
    A::interpolate(&plan.values, &plan.strides, &cells, &mut out);
    out
}

/// Emits the module body of a table plan.
pub fn module<A: Arith>(plan: &TablePlan<A::T>, io: &Io) -> (String, Footprint) {
    let mut o = String::new();
    interface::<A>(&mut o, plan, io);
    evaluate_code::<A>(&mut o, plan, io);
    let footprint = tables::<A>(&mut o, plan);
    (o, footprint)
}

/// The module's number types, names, input ranges and (q15) exponents and conversions.
fn interface<A: Arith>(o: &mut String, plan: &TablePlan<A::T>, io: &Io) {
    let (n, m) = (plan.inputs.len(), plan.outputs.len());
    let num = match io {
        Io::Direct => A::TYPE,
        Io::Q15 { .. } => "i16",
    };
    let names = |v: &[String]| {
        v.iter()
            .map(|s| format!("{s:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let ends = |f: fn(&Vec<A::T>) -> Option<&A::T>| {
        plan.axes
            .iter()
            .enumerate()
            .map(|(k, a)| {
                f(a).map_or_else(|| "0".to_string(), |&v| io.range_literal::<A>(v, true, k))
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(o, "/// The number type of inputs and outputs.");
    let _ = writeln!(o, "pub type Num = {num};");
    let _ = writeln!(o, "/// The internal number type.");
    let _ = writeln!(o, "type F = {};", A::TYPE);
    let _ = writeln!(o);
    let _ = writeln!(o, "/// Input names, in the order `evaluate` reads them.");
    let _ = writeln!(
        o,
        "pub const INPUTS: [&str; {n}] = [{}];",
        names(&plan.inputs)
    );
    let _ = writeln!(o, "/// Output names, in the order `evaluate` writes them.");
    let _ = writeln!(
        o,
        "pub const OUTPUTS: [&str; {m}] = [{}];",
        names(&plan.outputs)
    );
    let _ = writeln!(
        o,
        "/// Lower ends of the input ranges (inputs below saturate)."
    );
    let _ = writeln!(
        o,
        "pub const INPUT_MIN: [Num; {n}] = [{}];",
        ends(|a| a.first())
    );
    let _ = writeln!(
        o,
        "/// Upper ends of the input ranges (inputs above saturate)."
    );
    let _ = writeln!(
        o,
        "pub const INPUT_MAX: [Num; {n}] = [{}];",
        ends(|a| a.last())
    );
    io.write_exponents(o);
    io.write_conversions::<A>(o, n, m);
    let _ = writeln!(o);
}

/// The printed `evaluate`: each input's cell on its axis, then the interpolation of every
/// output.
fn evaluate_code<A: Arith>(o: &mut String, plan: &TablePlan<A::T>, io: &Io) {
    let (n, m) = (plan.inputs.len(), plan.outputs.len());
    let _ = writeln!(
        o,
        "/// Evaluates the table: one value per input in `INPUTS` order, one per output in"
    );
    let _ = writeln!(o, "/// `OUTPUTS` order. Never panics, never allocates.");
    let _ = writeln!(o, "pub fn evaluate(input: &[Num; {n}]) -> [Num; {m}] {{");
    let raw: Vec<String> = (0..n).map(|i| format!("i{i}")).collect();
    let _ = writeln!(o, "    let [{}] = *input;", raw.join(", "));
    let mut cells = Vec::new();
    for i in 0..n {
        let x = match io {
            Io::Direct => format!("i{i}"),
            Io::Q15 { inputs, .. } => format!("(i{i} as i32) << {}", q15_shift(inputs[i])),
        };
        match plan.uniform[i] {
            Some(scale) => {
                let _ = writeln!(
                    o,
                    "    let c{i} = rt::cell_uniform({x}, &AXIS{i}, {});",
                    A::literal(scale)
                );
            }
            None => {
                let _ = writeln!(o, "    let c{i} = rt::cell({x}, &AXIS{i});");
            }
        }
        cells.push(format!("c{i}"));
    }
    let _ = writeln!(
        o,
        "    let mut y: [F; {m}] = [{}; {m}];",
        A::literal(A::zero())
    );
    let _ = writeln!(
        o,
        "    rt::interpolate(&VALUES, &STRIDES, &[{}], &mut y);",
        cells.join(", ")
    );
    let results: Vec<String> = (0..m)
        .map(|k| match io {
            Io::Direct => format!("y[{k}]"),
            Io::Q15 { outputs, .. } => format!("to_q15(y[{k}], {})", q15_shift(outputs[k])),
        })
        .collect();
    let _ = writeln!(o, "    [{}]", results.join(", "));
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
}

/// The axes, strides and values; their bytes are the module's constant footprint.
fn tables<A: Arith>(o: &mut String, plan: &TablePlan<A::T>) -> Footprint {
    let n = plan.inputs.len();
    let size = if A::TYPE == "f64" { 8 } else { 4 };
    let mut footprint = Footprint::default();
    for (i, a) in plan.axes.iter().enumerate() {
        footprint.const_bytes += size * a.len();
        let _ = writeln!(o, "/// `{}`: the breakpoints.", plan.inputs[i]);
        let _ = writeln!(o, "const AXIS{i}: [F; {}] = [", a.len());
        body::<A>(o, a);
        let _ = writeln!(o, "];");
    }
    footprint.const_bytes += size * plan.values.len();
    let strides: Vec<String> = plan.strides.iter().map(usize::to_string).collect();
    let _ = writeln!(o, "/// Node strides per input.");
    let _ = writeln!(o, "const STRIDES: [usize; {n}] = [{}];", strides.join(", "));
    let _ = writeln!(
        o,
        "/// The values: nodes row-major (input 0 slowest), outputs adjacent."
    );
    let _ = writeln!(o, "const VALUES: [F; {}] = [", plan.values.len());
    body::<A>(o, &plan.values);
    let _ = writeln!(o, "];");
    let _ = writeln!(o);
    footprint
}

fn body<A: Arith>(o: &mut String, values: &[A::T]) {
    for chunk in values.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|&v| A::literal(v)).collect();
        let _ = writeln!(o, "    {},", line.join(", "));
    }
}
