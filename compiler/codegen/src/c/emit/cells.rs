//! Prints a plan's per-cell path ([`crate::rust::plan::cells`]) as C, table for table
//! the Rust emitter's (`rust/emit/cells.rs`): the cell breaks, per cell the terms that
//! can be non-zero, per pair of cells the rule firings, and `evaluate_cells`, which
//! `<p>_evaluate` calls when no input the rules read is NaN.

use std::fmt::Write;

use super::{CArith, Emitter};
use crate::rust::emit::cells::piece_exprs;
use crate::rust::plan::cells::CellPlan;
use fcl_runtime::fuzzy::TNorm;
use fcl_runtime::fuzzy::cells::Piece;

/// The lines at the top of `<p>_evaluate` (after the inputs `x{i}`) that hand inputs
/// that are not NaN to the per-cell path.
pub fn dispatch<T>(cells: &CellPlan<T>) -> String {
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    format!(
        "    /* The per-cell path; a NaN input (whose NaN memberships the minimum ignores)\n       \
         takes the general path, evaluate_general. */\n    \
         if (!(x{a} != x{a} || x{b} != x{b})) {{\n        \
         evaluate_cells(x{a}, x{b}, output);\n        return;\n    }}\n"
    )
}

impl<A: CArith> Emitter<'_, A> {
    /// The per-cell path's tables (into the consts) and functions (into the code, before
    /// `<p>_evaluate`); adds the tables' bytes to the footprint.
    pub(super) fn cells(&mut self, cells: &CellPlan<A::T>, one: A::T) {
        self.cell_tables(cells, one);
        for k in 0..2 {
            self.listed(cells, k);
        }
        self.evaluate_cells(cells);
        let bytes = cells.bytes(super::size::<A>());
        self.footprint.const_bytes += bytes;
        self.footprint.plan_bytes = bytes;
        let scratch = cells.scratch_bytes(self.plan.outputs.len(), super::size::<A>());
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(scratch);
    }

    fn listed(&mut self, cells: &CellPlan<A::T>, k: usize) {
        let axis = &cells.axes[k];
        let (i, width) = (axis.input, axis.width());
        let plan = self.plan;
        let v = &plan.inputs[i];
        let mut arms = String::new();
        for (t, term) in v.terms.iter().enumerate() {
            let mu = self.membership(i, t, term);
            let _ = writeln!(
                arms,
                "        case {t}u: mu[j] = {mu}; break; /* {} */",
                term.name.replace("*/", "* /")
            );
        }
        let zero = Self::lit(A::zero());
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/* `{}`'s listed memberships in cell c (0 past the listed terms). */",
            v.name
        );
        let _ = writeln!(
            o,
            "static void listed{k}(unsigned c, F x{i}, F mu[{width}]) {{"
        );
        let _ = writeln!(o, "    unsigned j;");
        o.push_str(&piece_cases::<A>(&axis.pieces, i, width));
        let _ = writeln!(o, "    for (j = 0u; j < {width}u; j++) {{");
        let _ = writeln!(o, "        switch (L{k}[c][j]) {{");
        o.push_str(&arms);
        let _ = writeln!(o, "        default: mu[j] = {zero}; break;");
        let _ = writeln!(o, "        }}");
        let _ = writeln!(o, "    }}");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    fn evaluate_cells(&mut self, cells: &CellPlan<A::T>) {
        let plan = self.plan;
        let (m, t) = (plan.outputs.len(), cells.terms);
        let [a, b] = [cells.axes[0].input, cells.axes[1].input];
        let zero = Self::lit(A::zero());
        let cell = self.call("cell_of");
        let conjoin = match cells.conjunction {
            TNorm::AlgebraicProduct => self.call("t_prod"),
            _ => self.call("t_min"),
        };
        let (fires, s_max) = (self.call(A::fires_helper(cells.firing)), self.call("s_max"));
        let weight = cells.weighted().then(|| self.call("t_prod"));
        let bound = plan
            .outputs
            .iter()
            .any(|o| o.clamp)
            .then(|| self.call("bound"));
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/* `{}_evaluate` for inputs that are not NaN: finds the cell of `{}` and of `{}`,",
            plan.name, plan.inputs[a].name, plan.inputs[b].name
        );
        let _ = writeln!(
            o,
            "   computes the memberships listed there and runs only the rule firings listed"
        );
        let _ = writeln!(
            o,
            "   for the pair of cells: the general path's operations on the memberships that"
        );
        let _ = writeln!(o, "   can be non-zero, so the same bits. */");
        let _ = writeln!(o, "static void evaluate_cells(F x{a}, F x{b}, F y[{m}]) {{");
        let (w0, w1) = (cells.axes[0].width(), cells.axes[1].width());
        let (n0, n1) = (cells.axes[0].breaks.len(), cells.axes[1].breaks.len());
        let cells1 = cells.axes[1].listed.len();
        let _ = writeln!(o, "    const unsigned c0 = {cell}(x{a}, B0, {n0}u);");
        let _ = writeln!(o, "    const unsigned c1 = {cell}(x{b}, B1, {n1}u);");
        let _ = writeln!(o, "    const unsigned p = c0 * {cells1}u + c1;");
        let _ = writeln!(o, "    F mu0[{w0}], mu1[{w1}];");
        let _ = writeln!(o, "    F w[{m}][{t}] = {{{{{zero}}}}};");
        let _ = writeln!(o, "    uint64_t fired[{m}] = {{0u}};");
        let _ = writeln!(o, "    unsigned f;");
        let _ = writeln!(o, "    listed0(c0, x{a}, mu0);");
        let _ = writeln!(o, "    listed1(c1, x{b}, mu1);");
        let _ = writeln!(o, "    for (f = PAIRS[p]; f < PAIRS[p + 1u]; f++) {{");
        let _ = writeln!(o, "        const cell_firing *r = &FIRINGS[f];");
        let d = match &weight {
            Some(prod) => format!("{prod}(r->weight, {conjoin}(mu0[r->a], mu1[r->b]))"),
            None => format!("{conjoin}(mu0[r->a], mu1[r->b])"),
        };
        let _ = writeln!(o, "        const F d = {d};");
        let _ = writeln!(
            o,
            "        /* Branch-free: a degree that does not fire raises nothing. */"
        );
        let _ = writeln!(o, "        const int on = {fires}(d);");
        let _ = writeln!(
            o,
            "        w[r->out][r->term] = {s_max}(w[r->out][r->term], on ? d : {zero});"
        );
        let _ = writeln!(o, "        fired[r->out] |= (uint64_t)on << r->term;");
        let _ = writeln!(o, "    }}");
        for (k, out) in plan.outputs.iter().enumerate() {
            let mut v = format!(
                "(fired[{k}] != 0u ? centroid{k}(w[{k}]) : {})",
                Self::lit(out.default)
            );
            if let (true, Some(bound)) = (out.clamp, &bound) {
                v = format!(
                    "{bound}({v}, {}, {})",
                    Self::lit(out.min),
                    Self::lit(out.max)
                );
            }
            let _ = writeln!(o, "    y[{k}] = {v};");
        }
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    /// The two inputs' cell breaks `B0`, `B1`, which `rt_cell_of` searches.
    pub(super) fn cell_breaks(&mut self, cells: &CellPlan<A::T>) {
        let plan = self.plan;
        let o = &mut self.consts;
        for (k, axis) in cells.axes.iter().enumerate() {
            let v = &plan.inputs[axis.input];
            let breaks: Vec<String> = axis.breaks.iter().map(|&b| A::c_literal(b)).collect();
            let _ = writeln!(
                o,
                "/* `{}`'s cell breaks: ends of its terms' zero intervals, ascending. */",
                v.name
            );
            let _ = writeln!(
                o,
                "static const F B{k}[{}] = {{{}}};",
                breaks.len(),
                breaks.join(", ")
            );
        }
    }

    fn cell_tables(&mut self, cells: &CellPlan<A::T>, one: A::T) {
        let plan = self.plan;
        let weighted = cells.weighted();
        let o = &mut self.consts;
        let _ = writeln!(
            o,
            "/* A rule consequent in a pair of cells: positions a, b in the two listed"
        );
        let _ = writeln!(
            o,
            "   membership buffers, the output and its term (rule numbers as in the comments"
        );
        let _ = writeln!(o, "   of the general path). */");
        let weight = if weighted { " F weight;" } else { "" };
        let _ = writeln!(
            o,
            "typedef struct {{ uint8_t a, b, out, term;{weight} }} cell_firing;"
        );
        self.cell_breaks(cells);
        let o = &mut self.consts;
        for (k, axis) in cells.axes.iter().enumerate() {
            let v = &plan.inputs[axis.input];
            let width = axis.width();
            let _ = writeln!(
                o,
                "/* Per cell of `{}`, the terms that can be non-zero there (255: none). */",
                v.name
            );
            let _ = writeln!(
                o,
                "static const uint8_t L{k}[{}][{width}] = {{",
                axis.listed.len()
            );
            for listed in &axis.listed {
                let row: Vec<String> = (0..width)
                    .map(|j| listed.get(j).map_or("255".to_string(), |t| t.to_string()))
                    .collect();
                let _ = writeln!(o, "    {{{}}},", row.join(", "));
            }
            let _ = writeln!(o, "}};");
        }
        let mut starts = vec![0usize];
        for pair in &cells.pairs {
            starts.push(starts.last().copied().unwrap_or(0) + pair.len());
        }
        let cells1 = cells.axes[1].listed.len();
        let _ = writeln!(
            o,
            "/* Per pair of cells (c0, c1), at c0 * {cells1} + c1, its first firing; the last"
        );
        let _ = writeln!(o, "   entry ends the table. */");
        let _ = writeln!(o, "static const uint16_t PAIRS[{}] = {{", starts.len());
        for chunk in starts.chunks(16) {
            let line: Vec<String> = chunk.iter().map(|s| format!("{s}u")).collect();
            let _ = writeln!(o, "    {},", line.join(", "));
        }
        let _ = writeln!(o, "}};");
        let total = starts.last().copied().unwrap_or(0);
        let _ = writeln!(
            o,
            "/* The firings of every pair of cells, pair after pair. */"
        );
        let _ = writeln!(o, "static const cell_firing FIRINGS[{total}] = {{");
        for (p, pair) in cells.pairs.iter().enumerate() {
            if pair.is_empty() {
                continue;
            }
            let mut rules: Vec<String> = pair.iter().map(|f| f.rule.to_string()).collect();
            rules.dedup();
            let _ = writeln!(
                o,
                "    /* cells ({}, {}): rules {} */",
                p / cells1,
                p % cells1,
                rules.join(" ")
            );
            for f in pair {
                let w = match f.weight {
                    Some(w) if weighted => format!(", {}", A::c_literal(w)),
                    None if weighted => format!(", {}", A::c_literal(one)),
                    _ => String::new(),
                };
                let _ = writeln!(
                    o,
                    "    {{{}u, {}u, {}u, {}u{w}}},",
                    f.a, f.b, f.output, f.term
                );
            }
        }
        let _ = writeln!(o, "}};");
        let _ = writeln!(o);
    }
}

/// For `double` code, the `switch` that sets the listed memberships of each cell with
/// [`Piece`]s by their one branch (the Rust emitter's expressions, so the engine's bits)
/// and returns; the other cells fall through to the general formulas.
fn piece_cases<A: CArith>(pieces: &[Option<Vec<Piece>>], i: usize, width: usize) -> String {
    let mut o = String::new();
    if A::TYPE != "f64" || pieces.iter().all(Option::is_none) {
        return o;
    }
    let num = |v: f64| A::constant(v).ok().map(A::c_literal);
    let _ = writeln!(
        o,
        "    /* Cells where each listed term takes one branch of its formula: that branch. */"
    );
    let _ = writeln!(o, "    switch (c) {{");
    for (c, ps) in pieces.iter().enumerate() {
        let Some(mut exprs) = ps
            .as_ref()
            .and_then(|ps| piece_exprs(ps, &format!("x{i}"), num))
        else {
            continue;
        };
        exprs.resize(width, A::c_literal(A::zero()));
        let sets: Vec<String> = exprs
            .iter()
            .enumerate()
            .map(|(j, e)| format!("mu[{j}] = {e};"))
            .collect();
        let _ = writeln!(o, "    case {c}u: {} return;", sets.join(" "));
    }
    let _ = writeln!(o, "    default: break;");
    let _ = writeln!(o, "    }}");
    o
}
