//! Prints a plan's per-cell path in the unrolled form ([`crate::rust::plan::unrolled`]) as
//! C, arm for arm the Rust emitter's (`rust/emit/unrolled.rs`): the cell breaks and
//! `evaluate_pairs`, one `switch` case of straight-line code per pair of wide cells, which
//! `<p>_evaluate` calls when no input the rules read is NaN; the other pairs return 0 and
//! take the general path.

use std::collections::BTreeSet;
use std::fmt::Write;

use super::{CArith, Emitter};
use crate::rust::emit::cells::{piece_exprs, prints_pieces};
use crate::rust::plan::Method;
use crate::rust::plan::cells::CellPlan;
use crate::rust::plan::unrolled::arm::{self, Syntax, Value};
use crate::rust::plan::unrolled::caps::capped;
use crate::rust::plan::unrolled::direct::DirectBins;
use crate::rust::plan::unrolled::dispatch::Dispatch;
use crate::rust::plan::unrolled::shared::{shared_output, shared_outputs};
use crate::rust::plan::unrolled::{
    UnrolledPair, pair_comment, shared_bodies, unrolled_pairs, unrolled_size,
};

/// The lines at the top of `<p>_evaluate` (after the inputs `x{i}`) that hand the inputs
/// to the unrolled path, which answers for the pairs of wide cells (and for no NaN input).
pub fn dispatch<T>(cells: &CellPlan<T>) -> String {
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    format!(
        "    /* The unrolled per-cell path for a pair of wide cells; a NaN input (whose NaN\n       \
         memberships the minimum ignores) or a cell around a vertex takes the general path,\n       \
         evaluate_general. */\n    \
         if (evaluate_pairs(x{a}, x{b}, output)) {{\n        \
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
        let dispatch =
            Dispatch::of::<A>(cells).expect("`--unroll` refuses axes with too many wide cells");
        self.dispatch_tables(cells, &dispatch);
        let key = self.key(cells, &dispatch, [a, b]);
        let bodies: Vec<String> = pairs.iter().map(|p| self.case(cells, p)).collect();
        let mut body = String::new();
        for group in shared_bodies(&bodies) {
            for &i in &group {
                let _ = writeln!(body, "    /* {} */", pair_comment(cells, &pairs[i]));
            }
            let keys: Vec<String> = group
                .iter()
                .flat_map(|&i| dispatch.keys(&pairs[i]))
                .map(|k| format!("case {k}u:"))
                .collect();
            let _ = writeln!(body, "    {} {{", keys.join(" "));
            body.push_str(&bodies[group[0]]);
            let _ = writeln!(body, "    }}");
        }
        self.shared(cells, &pairs);
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/* `{}_evaluate` for inputs in a pair of wide cells (0 elsewhere, and for a NaN input):",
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
        o.push_str(&key);
        let _ = writeln!(o, "    switch (p) {{");
        o.push_str(&body);
        let _ = writeln!(o, "    default: return 0;");
        let _ = writeln!(o, "    }}");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
        let size = super::size::<A>();
        let bytes: usize = cells
            .axes
            .iter()
            .map(|a| a.breaks.len() * size)
            .sum::<usize>()
            + dispatch.bytes(size);
        self.footprint.const_bytes += bytes;
        self.footprint.plan_bytes = bytes;
        self.footprint.unrolled = Some(unrolled_size(cells, &pairs));
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(3 * size);
    }

    /// The lines of `evaluate_pairs` that compute `p`, the key of the inputs' arm
    /// ([`Dispatch`]), from the inputs `x{a}` and `x{b}` of the two axes.
    fn key(
        &mut self,
        cells: &CellPlan<A::T>,
        dispatch: &Dispatch<A::T>,
        [a, b]: [usize; 2],
    ) -> String {
        let numbers = &dispatch.numbers;
        let mut find = Vec::new();
        for (k, (grid, i)) in dispatch.grids.iter().zip([a, b]).enumerate() {
            let n = cells.axes[k].breaks.len();
            find.push(match grid {
                Some(g) => format!(
                    "{}(x{i}, B{k}, {n}u, {}, {}, G{k}, {}u, W{k})",
                    self.call("wide_cell"),
                    Self::lit(g.lo),
                    Self::lit(g.inv_h),
                    g.bins.len(),
                ),
                None => format!("(unsigned)W{k}[{}(x{i}, B{k}, {n}u)]", self.call("cell_of")),
            });
        }
        let wide = format!("{} * {}u + {}", find[0], numbers.wide[1] + 1, find[1]);
        // A NaN input has no cell (and fails every direct bin's check): the test sits on
        // the path that finds the cells, off the direct bins' path.
        let nan = format!("x{a} != x{a} || x{b} != x{b}");
        let Some([d0, d1]) = &dispatch.direct else {
            return format!(
                "    if ({nan}) {{\n        return 0;\n    }}\n    const unsigned p = {wide};\n"
            );
        };
        let direct_bin = self.call(A::DIRECT_BIN);
        let in_bin = self.call("in_bin");
        let Some(first) = dispatch.direct_key() else {
            unreachable!("a dispatch with direct bins has a direct key")
        };
        let bin = |d: &DirectBins<A::T>, i: usize, fraction: u32, mask: usize| {
            format!(
                "{direct_bin}(x{i}, {}, {}, {fraction}u, {mask}u)",
                Self::lit(d.inv_h),
                Self::lit(d.shift),
            )
        };
        let shift = first.shift;
        let (check0, key) = if first.prescaled {
            (format!("k0 >> {shift}u"), "k0 | k1".to_string())
        } else {
            ("k0".to_string(), format!("k0 << {shift}u | k1"))
        };
        format!(
            "    /* The pair of direct bins when both inputs lie in the cells their bins name\n       \
             (nearly always), else the pair of the cells' wide numbers, past the bins' keys. */\n    \
             const unsigned k0 = {}, k1 = {};\n    \
             unsigned p;\n    \
             if ({in_bin}(x{a}, E0[{check0}]) && {in_bin}(x{b}, E1[k1])) {{\n        \
             p = {key};\n    \
             }} else if ({nan}) {{\n        \
             return 0;\n    \
             }} else {{\n        \
             p = {}u + {wide};\n    \
             }}\n",
            bin(d0, a, first.fraction, first.mask),
            bin(d1, b, d1.fraction, d1.bins.len() - 1),
            dispatch.wide_offset(),
        )
    }

    /// The dispatch's tables, into the consts: per axis its cells' wide numbers, its fine
    /// grid and its direct bins' edges.
    fn dispatch_tables(&mut self, cells: &CellPlan<A::T>, dispatch: &Dispatch<A::T>) {
        let plan = self.plan;
        let numbers = &dispatch.numbers;
        for (k, w) in numbers.cells.iter().enumerate() {
            let name = plan.inputs[cells.axes[k].input].name.replace("*/", "* /");
            let list: Vec<String> = w.iter().map(|q| format!("{q}u")).collect();
            let _ = writeln!(
                self.consts,
                "/* Per cell of `{name}`, its wide number: its rank among the {} wide cells, or {0}. */",
                numbers.wide[k]
            );
            let _ = writeln!(
                self.consts,
                "static const unsigned char W{k}[{}] = {{{}}};",
                list.len(),
                list.join(", ")
            );
            if let Some(g) = &dispatch.grids[k] {
                let bins: Vec<String> = g.bins.iter().map(|q| format!("{q}u")).collect();
                let _ = writeln!(
                    self.consts,
                    "/* Per bin of `{name}`'s uniform grid, the wide number of its inputs' cell, or 255 where a break lies. */"
                );
                let _ = writeln!(
                    self.consts,
                    "static const unsigned char G{k}[{}] = {{{}}};",
                    bins.len(),
                    bins.join(", ")
                );
            }
            if let Some(d) = dispatch.direct.as_ref().map(|d| &d[k]) {
                let edges: Vec<String> = d
                    .bins
                    .iter()
                    .map(|e| format!("{{{}, {}}}", Self::lit(e.lower), Self::lit(e.upper)))
                    .collect();
                let _ = writeln!(
                    self.consts,
                    "/* Per direct bin of `{name}`, the open interval of the cell it names (empty where it names none). */"
                );
                let _ = writeln!(
                    self.consts,
                    "static const F E{k}[{}][2] = {{{}}};",
                    edges.len(),
                    edges.join(", ")
                );
            }
        }
    }

    /// The shared exact-centroid outputs the arms of `pairs` call
    /// ([`crate::rust::plan::unrolled::shared`]), one `static` function each, into the
    /// code before `evaluate_pairs`.
    fn shared(&mut self, cells: &CellPlan<A::T>, pairs: &[UnrolledPair]) {
        let plan = self.plan;
        let capped = capped(plan, cells, pairs, prints_pieces::<A>, A::real);
        let mut syntax = CSyntax::<A>::new(&mut self.used);
        let mut o = String::new();
        for f in shared_outputs(plan, pairs) {
            let body = f.body(plan, &capped[f.output], &mut syntax);
            let terms: Vec<String> = f
                .slots
                .iter()
                .map(|&t| plan.outputs[f.output].terms[t].replace("*/", "* /"))
                .collect();
            let _ = writeln!(
                o,
                "/* `{}` from its largest degree and the degrees of its terms {} (the others +0). */",
                plan.outputs[f.output].name.replace("*/", "* /"),
                terms.join(", ")
            );
            let params: Vec<String> = body.params.iter().map(|p| format!("F {p}")).collect();
            let _ = writeln!(o, "static F {}({}) {{", f.name(), params.join(", "));
            consts(&mut o, "    ", &body.values);
            let _ = writeln!(o, "    return {};", body.result);
            let _ = writeln!(o, "}}");
            let _ = writeln!(o);
        }
        self.out.push_str(&o);
    }

    /// The body of one pair's `case` (the lines inside its braces).
    fn case(&mut self, cells: &CellPlan<A::T>, pair: &UnrolledPair) -> String {
        let plan = self.plan;
        let mut body = String::new();
        let o = &mut body;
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
        let degrees = arm::degrees(cells, pair, &mut CSyntax::<A>::new(&mut self.used));
        consts(o, "        ", &degrees.conjunctions);
        // The outputs that sum in the arm first, each its degrees and largest degree (the
        // order before the shared outputs); a shared output's degrees right before its call.
        for k in (0..plan.outputs.len()).filter(|&k| shared_output(plan, pair, k).is_none()) {
            consts(o, "        ", &degrees.slots[k]);
            consts(o, "        ", degrees.largest[k].as_slice());
        }
        for (k, out) in plan.outputs.iter().enumerate() {
            if let Some(f) = shared_output(plan, pair, k) {
                consts(o, "        ", &degrees.slots[k]);
                consts(o, "        ", degrees.largest[k].as_slice());
                let _ = writeln!(
                    o,
                    "        y[{k}] = {}({});",
                    f.name(),
                    f.arguments().join(", ")
                );
                continue;
            }
            let default = Self::lit(out.default);
            if pair.slots[k].is_empty() {
                let _ = writeln!(o, "        y[{k}] = {default};");
            } else {
                let sums = self.slot_sums(k, &out.method, out.terms.len(), pair, &default);
                let _ = writeln!(o, "        {sums}");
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
        body
    }

    /// The statements that set `y[k]` from the pair's slot degrees (`default` when no rule
    /// fired on the output), for an output that does not call a shared one
    /// ([`shared_output`]): lane-wise sums over the samples the pair's slots cover
    /// ([`Emitter::lane_sums`]), or else the output's own centroid function on its `n`
    /// degrees, the others zero.
    fn slot_sums(
        &mut self,
        k: usize,
        method: &Method<A::T>,
        n: usize,
        pair: &UnrolledPair,
        default: &str,
    ) -> String {
        let zero = Self::lit(A::zero());
        if let Some(s) = self.lane_sums(k, method, pair) {
            return format!("if (m{k} > {zero}) {{ {s} }} else {{ y[{k}] = {default}; }}");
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
            "if (m{k} > {zero}) {{ const F w{k}[{n}] = {{{}}}; y[{k}] = centroid{k}(w{k}); }} else {{ y[{k}] = {default}; }}",
            degrees.join(", ")
        )
    }
}

/// The C spelling of an arm's literals and helpers; records the helpers it names.
struct CSyntax<'u, A> {
    used: &'u mut BTreeSet<&'static str>,
    arith: std::marker::PhantomData<A>,
}

impl<'u, A> CSyntax<'u, A> {
    fn new(used: &'u mut BTreeSet<&'static str>) -> Self {
        CSyntax {
            used,
            arith: std::marker::PhantomData,
        }
    }
}

impl<A: CArith> Syntax<A::T> for CSyntax<'_, A> {
    fn lit(&self, v: A::T) -> String {
        A::c_literal(v)
    }
    fn number(&self, v: f64) -> String {
        match A::constant(v) {
            Ok(c) => A::c_literal(c),
            Err(_) => format!("((F){v:?})"),
        }
    }
    fn call(&mut self, name: &'static str) -> String {
        self.used.insert(name);
        format!("rt_{name}")
    }
    fn real(&self, v: A::T) -> f64 {
        A::real(v)
    }
    /// C99 has no pair of lanes without a vector extension or an intrinsics header (which
    /// the module may not include), so the slot sums are two numbers.
    fn lanes(&mut self, _: &str, _: &str) -> Option<String> {
        None
    }
}

/// Prints `values` (numbers: C computes no [`arm::Type::Sums`]) as `const F` lines, indented by `indent`.
fn consts(o: &mut String, indent: &str, values: &[Value]) {
    for v in values {
        let note = v
            .note
            .as_ref()
            .map(|n| format!(" /* {n} */"))
            .unwrap_or_default();
        let _ = writeln!(o, "{indent}const F {} = {};{note}", v.name, v.expr);
    }
}
