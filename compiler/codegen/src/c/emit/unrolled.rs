//! Prints a plan's per-cell path in the unrolled form ([`crate::rust::plan::unrolled`]) as
//! C, arm for arm the Rust emitter's (`rust/emit/unrolled.rs`): the cell breaks and
//! `evaluate_pairs`, one `switch` case of straight-line code per pair of wide cells, which
//! `<p>_evaluate` calls when no input the rules read is NaN; the other pairs return 0 and
//! take the general path.

use std::fmt::Write;

use super::{CArith, Emitter};
use crate::rust::emit::cells::piece_exprs;
use crate::rust::plan::Method;
use crate::rust::plan::cells::CellPlan;
use crate::rust::plan::unrolled::{UnrolledPair, by_rule, unrolled_pairs, unrolled_size};
use fcl_runtime::fuzzy::TNorm;

/// The lines at the top of `<p>_evaluate` (after the inputs `x{i}`) that hand inputs
/// that are not NaN to the unrolled path, which answers for the pairs of wide cells.
pub fn dispatch<T>(cells: &CellPlan<T>) -> String {
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    format!(
        "    /* The unrolled per-cell path for a pair of wide cells; a NaN input (whose NaN\n       \
         memberships the minimum ignores) or a cell around a vertex takes the general path\n       \
         below. */\n    \
         if (!(x{a} != x{a} || x{b} != x{b}) && evaluate_pairs(x{a}, x{b}, output)) {{\n        \
         return;\n    }}\n"
    )
}

impl<A: CArith> Emitter<'_, A> {
    /// The unrolled path's breaks (into the consts) and `evaluate_pairs` (into the code,
    /// before `<p>_evaluate`); adds the breaks' bytes and the code's size to the footprint.
    pub(super) fn unrolled(&mut self, cells: &CellPlan<A::T>) {
        let plan = self.plan;
        let m = plan.outputs.len();
        let pairs = unrolled_pairs(cells, m);
        self.cell_breaks(cells);
        self.lane_tables();
        let [a, b] = [cells.axes[0].input, cells.axes[1].input];
        let (n0, n1) = (cells.axes[0].breaks.len(), cells.axes[1].breaks.len());
        let cells1 = cells.axes[1].listed.len();
        let cell = self.call("cell_of");
        let mut body = String::new();
        for pair in &pairs {
            self.case(&mut body, cells, pair);
        }
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/* `{}_evaluate` for inputs that are not NaN in a pair of wide cells (0 elsewhere):",
            plan.name
        );
        let _ = writeln!(
            o,
            "   finds the cell of `{}` and of `{}` and runs the pair's own code, which computes",
            plan.inputs[a].name, plan.inputs[b].name
        );
        let _ = writeln!(
            o,
            "   the memberships, rule firings and slot sums that can be non-zero there: the"
        );
        let _ = writeln!(
            o,
            "   general path's operations on them, so the same bits; returns 1 when it wrote y. */"
        );
        let _ = writeln!(o, "static int evaluate_pairs(F x{a}, F x{b}, F y[{m}]) {{");
        let _ = writeln!(
            o,
            "    switch ({cell}(x{a}, B0, {n0}u) * {cells1}u + {cell}(x{b}, B1, {n1}u)) {{"
        );
        o.push_str(&body);
        let _ = writeln!(o, "    default: return 0;");
        let _ = writeln!(o, "    }}");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
        let size = super::size::<A>();
        let bytes: usize = cells.axes.iter().map(|a| a.breaks.len() * size).sum();
        self.footprint.const_bytes += bytes;
        self.footprint.plan_bytes = bytes;
        self.footprint.unrolled = Some(unrolled_size(cells, &pairs));
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(3 * size);
    }

    /// One pair's `case`.
    fn case(&mut self, o: &mut String, cells: &CellPlan<A::T>, pair: &UnrolledPair) {
        let plan = self.plan;
        let zero = Self::lit(A::zero());
        let firings = &cells.pairs[pair.index];
        let rules = by_rule(firings);
        let numbers: Vec<String> = rules.iter().map(|r| r.first.rule.to_string()).collect();
        let _ = writeln!(
            o,
            "    /* cells ({}, {}): rules {} */",
            pair.cells[0],
            pair.cells[1],
            if numbers.is_empty() {
                "none".to_string()
            } else {
                numbers.join(" ")
            }
        );
        let _ = writeln!(o, "    case {}u: {{", pair.index);
        for (k, name) in ["a", "b"].into_iter().enumerate() {
            let axis = &cells.axes[k];
            let i = axis.input;
            let v = &plan.inputs[i];
            let c = pair.cells[k];
            let pieces = axis.pieces[c].as_deref().unwrap_or(&[]);
            let num = |x: f64| A::constant(x).ok().map(A::c_literal);
            let exprs = (A::TYPE == "f64")
                .then(|| piece_exprs(pieces, &format!("x{i}"), num))
                .flatten();
            for &pos in &pair.read[k] {
                let t = axis.listed[c][pos];
                let mu = match &exprs {
                    Some(e) => e[pos].clone(),
                    None => self.membership(i, t, &v.terms[t]),
                };
                let _ = writeln!(
                    o,
                    "        const F {name}{pos} = {mu}; /* {} is {} */",
                    v.name.replace("*/", "* /"),
                    v.terms[t].name.replace("*/", "* /")
                );
            }
        }
        for (k, slots) in pair.slots.iter().enumerate() {
            for t in slots {
                let _ = writeln!(o, "        F w{k}_{t} = {zero};");
            }
            if !slots.is_empty() {
                let _ = writeln!(o, "        int f{k} = 0;");
            }
        }
        let conjoin = match cells.conjunction {
            TNorm::AlgebraicProduct => self.call("t_prod"),
            _ => self.call("t_min"),
        };
        let (fires, s_max) = (self.call(A::fires_helper(cells.firing)), self.call("s_max"));
        for r in &rules {
            let f = r.first;
            let d = format!("{conjoin}(a{}, b{})", f.a, f.b);
            let d = match f.weight {
                Some(w) => format!("{}({}, {d})", self.call("t_prod"), Self::lit(w)),
                None => d,
            };
            let _ = writeln!(o, "        {{ /* rule {} */", f.rule);
            let _ = writeln!(o, "            const F d = {d};");
            let _ = writeln!(o, "            const int on = {fires}(d);");
            for g in r.all {
                let (k, t) = (g.output, g.term);
                let _ = writeln!(
                    o,
                    "            w{k}_{t} = {s_max}(w{k}_{t}, on ? d : {zero});"
                );
                let _ = writeln!(o, "            f{k} |= on;");
            }
            let _ = writeln!(o, "        }}");
        }
        for (k, out) in plan.outputs.iter().enumerate() {
            let default = Self::lit(out.default);
            if pair.slots[k].is_empty() {
                let _ = writeln!(o, "        y[{k}] = {default};");
            } else {
                let sums = self.slot_sums(k, &out.method, out.terms.len(), pair);
                let _ = writeln!(
                    o,
                    "        if (f{k}) {{ {sums} }} else {{ y[{k}] = {default}; }}"
                );
            }
            if out.clamp {
                let bound = self.call("bound");
                let _ = writeln!(
                    o,
                    "        y[{k}] = {bound}(y[{k}], {}, {});",
                    Self::lit(out.min),
                    Self::lit(out.max)
                );
            }
        }
        let _ = writeln!(o, "        return 1;");
        let _ = writeln!(o, "    }}");
    }

    /// The statements that set `y[k]` from the pair's slot locals: the closed form over
    /// the pair's slots (run by run, the previous degree restarting at 0 at a gap), or
    /// the output's own centroid function on its `n` degrees, the others zero, unless its
    /// samples can be summed lane-wise over what the pair's slots cover
    /// ([`Emitter::lane_sums`]).
    fn slot_sums(
        &mut self,
        k: usize,
        method: &Method<A::T>,
        n: usize,
        pair: &UnrolledPair,
    ) -> String {
        let zero = Self::lit(A::zero());
        if let Method::ExactCentroid {
            pairwise: Some(_), ..
        } = method
        {
            let term = self.call("pairwise_term");
            let finish = self.call("pairwise_centroid");
            let mut s = format!("F area2 = {zero}, moment6 = {zero}, previous;");
            for run in pair.runs(k) {
                s.push_str(&format!(" previous = {zero};"));
                for t in run {
                    s.push_str(&format!(
                        " {term}(&area2, &moment6, &previous, w{k}_{t}, &S{k}_{t});"
                    ));
                }
            }
            s.push_str(&format!(" y[{k}] = {finish}(area2, moment6);"));
            return s;
        }
        if let Some(s) = self.lane_sums(k, method, pair) {
            return s;
        }
        let degrees: Vec<String> = (0..n)
            .map(|t| {
                if pair.slots[k].contains(&t) {
                    format!("w{k}_{t}")
                } else {
                    zero.clone()
                }
            })
            .collect();
        format!(
            "const F w{k}[{n}] = {{{}}}; y[{k}] = centroid{k}(w{k});",
            degrees.join(", ")
        )
    }
}
