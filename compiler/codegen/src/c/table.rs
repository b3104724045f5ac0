//! The `table` strategy in C: the grid as const arrays and `<p>_evaluate` as a cell
//! search per input plus multilinear interpolation (`rt_cell` / `rt_cell_uniform` and
//! `rt_interpolate`, the Rust table module's helpers). Inputs outside the table's box
//! saturate to its faces.

use std::collections::BTreeSet;
use std::fmt::Write;

use super::emit::{Api, array_body};
use super::{CArith, Parts, interface_type, prelude};
use crate::rust::emit::{Footprint, Io, q15_shift};
use crate::rust::table::TablePlan;

/// Emits the `.h` and `.c` bodies of a table plan.
pub fn module<A: CArith>(plan: &TablePlan<A::T>, io: &Io, api: &Api) -> Parts {
    let (n, m) = (plan.inputs.len(), plan.outputs.len());
    let size = if A::C_TYPE == "double" { 8 } else { 4 };
    let upper = api.prefix.to_uppercase();
    let num = interface_type::<A>(io);
    let mut used: BTreeSet<&'static str> = ["interpolate"].into_iter().collect();
    let mut footprint = Footprint::default();
    let mut c = String::new();
    for (i, a) in plan.axes.iter().enumerate() {
        footprint.const_bytes += size * a.len();
        let _ = writeln!(c, "/* `{}`: the breakpoints. */", plan.inputs[i]);
        let _ = writeln!(c, "static const F AXIS{i}[{}] = {{", a.len());
        array_body::<A>(&mut c, a);
        let _ = writeln!(c, "}};");
    }
    footprint.const_bytes += size * plan.values.len() + 4 * n;
    let strides: Vec<String> = plan.strides.iter().map(|s| format!("{s}u")).collect();
    let _ = writeln!(c, "/* Node strides per input. */");
    let _ = writeln!(
        c,
        "static const uint32_t STRIDES[{n}] = {{{}}};",
        strides.join(", ")
    );
    let _ = writeln!(
        c,
        "/* The values: nodes row-major (input 0 slowest), outputs adjacent. */"
    );
    let _ = writeln!(c, "static const F VALUES[{}] = {{", plan.values.len());
    array_body::<A>(&mut c, &plan.values);
    let _ = writeln!(c, "}};");
    let _ = writeln!(c);
    let _ = writeln!(
        c,
        "void {}_evaluate(const {num} input[{upper}_N_INPUTS], {num} output[{upper}_N_OUTPUTS]) {{",
        api.prefix
    );
    let zero = A::c_literal(A::zero());
    let _ = writeln!(c, "    uint32_t cells[{n}];");
    let _ = writeln!(c, "    F fracs[{n}];");
    let _ = writeln!(c, "    F y[{m}] = {{{}}};", vec![zero; m].join(", "));
    for i in 0..n {
        let x = match io {
            Io::Direct => format!("input[{i}]"),
            Io::Q15 { inputs, .. } => {
                format!("(int32_t)input[{i}] * {}", 1i64 << q15_shift(inputs[i]))
            }
        };
        let len = plan.axes[i].len();
        match plan.uniform[i] {
            Some(scale) => {
                used.insert("cell_uniform");
                let _ = writeln!(
                    c,
                    "    cells[{i}] = rt_cell_uniform({x}, AXIS{i}, {len}u, {}, &fracs[{i}]);",
                    A::c_literal(scale)
                );
            }
            None => {
                used.insert("cell");
                let _ = writeln!(
                    c,
                    "    cells[{i}] = rt_cell({x}, AXIS{i}, {len}u, &fracs[{i}]);"
                );
            }
        }
    }
    let _ = writeln!(
        c,
        "    rt_interpolate(VALUES, {}u, STRIDES, cells, fracs, {n}u, y, {m}u);",
        plan.values.len()
    );
    for k in 0..m {
        let y = match io {
            Io::Direct => format!("y[{k}]"),
            Io::Q15 { outputs, .. } => {
                used.insert("to_q15");
                format!("rt_to_q15(y[{k}], {})", q15_shift(outputs[k]))
            }
        };
        let _ = writeln!(c, "    output[{k}] = {y};");
    }
    let _ = writeln!(c, "}}");
    let mut source = api.preamble.clone();
    source.push_str(&prelude::source(A::HELPERS, &used, A::SUFFIX));
    source.push_str(&api.definitions);
    source.push('\n');
    source.push_str(&c);
    Parts {
        header: api.header.clone(),
        source,
        footprint,
    }
}
