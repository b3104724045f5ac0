//! Prints a plan's per-cell path in the unrolled form ([`crate::rust::plan::unrolled`]) as
//! Rust: the cell breaks and `evaluate_pairs`, one `match` arm of straight-line code per
//! pair of wide cells, which `evaluate` calls for every input that is not NaN; the other
//! pairs return `None` and take the general path.

use std::fmt::Write;

use super::cells::{breaks, piece_exprs, prints_pieces};
use super::sampled;
use super::{Footprint, lit, membership};
use crate::rust::arith::Arith;
use crate::rust::plan::cells::CellPlan;
use crate::rust::plan::unrolled::arm::{self, Syntax, Type, Value};
use crate::rust::plan::unrolled::caps::capped;
use crate::rust::plan::unrolled::direct::DirectBins;
use crate::rust::plan::unrolled::dispatch::Dispatch;
use crate::rust::plan::unrolled::shared::{shared_output, shared_outputs};
use crate::rust::plan::unrolled::{
    UnrolledPair, pair_comment, shared_bodies, unrolled_pairs, unrolled_size,
};
use crate::rust::plan::{Method, Plan};

/// The lines at the top of `evaluate` (after the inputs `x{i}`) that hand the inputs to
/// the unrolled path, which answers for the pairs of wide cells (and for no NaN input).
pub fn dispatch<T>(cells: &CellPlan<T>) -> String {
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    format!(
        "    // The unrolled per-cell path for a pair of wide cells; a NaN input (whose NaN\n    \
         // memberships the minimum ignores) or a cell around a vertex takes the general\n    \
         // path below.\n    \
         if let Some(y) = evaluate_pairs(x{a}, x{b}) {{\n        \
         return y;\n    }}\n"
    )
}

/// `evaluate_pairs` and the breaks; adds the breaks' bytes and the code's size to
/// `footprint`.
pub fn module<A: Arith>(
    plan: &Plan<A::T>,
    cells: &CellPlan<A::T>,
    size: usize,
    footprint: &mut Footprint,
) -> String {
    let m = plan.outputs.len();
    let pairs = unrolled_pairs(cells, m);
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    let mut o = String::new();
    let _ = writeln!(
        o,
        "/// `evaluate` for inputs in a pair of wide cells (`None` elsewhere, and for a NaN input):"
    );
    let _ = writeln!(
        o,
        "/// finds the cell of `{}` and of `{}` and runs the pair's own code, which computes",
        plan.inputs[a].name, plan.inputs[b].name
    );
    let _ = writeln!(
        o,
        "/// the memberships, rule firings and slot sums that can be non-zero there: the general"
    );
    let _ = writeln!(o, "/// path's operations on them, so the same bits.");
    let _ = writeln!(o, "#[inline(always)]");
    let _ = writeln!(
        o,
        "fn evaluate_pairs(x{a}: F, x{b}: F) -> Option<[F; {m}]> {{"
    );
    let dispatch =
        Dispatch::of::<A>(cells).expect("`--unroll` refuses axes with too many wide cells");
    o.push_str(&key::<A>(&dispatch, [a, b]));
    let _ = writeln!(o, "    Some(match p {{");
    let bodies: Vec<String> = pairs.iter().map(|p| arm::<A>(plan, cells, p)).collect();
    for group in shared_bodies(&bodies) {
        for &i in &group {
            let _ = writeln!(o, "        // {}", pair_comment(cells, &pairs[i]));
        }
        let keys: Vec<String> = group
            .iter()
            .flat_map(|&i| dispatch.keys(&pairs[i]))
            .map(|k| k.to_string())
            .collect();
        let _ = writeln!(o, "        {} => {{", keys.join(" | "));
        o.push_str(&bodies[group[0]]);
        let _ = writeln!(o, "        }}");
    }
    let _ = writeln!(o, "        _ => return None,");
    let _ = writeln!(o, "    }})");
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    shared::<A>(&mut o, plan, cells, &pairs);
    breaks::<A>(&mut o, plan, cells);
    tables::<A>(&mut o, plan, cells, &dispatch);
    let _ = writeln!(o);
    o.push_str(&sampled::tables::<A>(plan, size, footprint));
    let bytes: usize = cells
        .axes
        .iter()
        .map(|a| a.breaks.len() * size)
        .sum::<usize>()
        + dispatch.bytes(size);
    footprint.const_bytes += bytes;
    footprint.plan_bytes = bytes;
    footprint.unrolled = Some(unrolled_size(cells, &pairs));
    footprint.stack_bytes = footprint.stack_bytes.max(3 * size);
    o
}

/// The lines of `evaluate_pairs` that compute `p`, the key of the inputs' arm
/// ([`Dispatch`]), from the inputs `x{a}` and `x{b}` of the two axes.
fn key<A: Arith>(dispatch: &Dispatch<A::T>, [a, b]: [usize; 2]) -> String {
    let numbers = &dispatch.numbers;
    let find: Vec<String> = dispatch
        .grids
        .iter()
        .zip([a, b])
        .enumerate()
        .map(|(k, (grid, i))| match grid {
            Some(g) => format!(
                "rt::wide_cell(x{i}, &B{k}, {}, {}, &G{k}, &W{k})",
                lit::<A>(g.lo),
                lit::<A>(g.inv_h),
            ),
            None => format!("usize::from(W{k}[rt::cell_of(x{i}, &B{k})])"),
        })
        .collect();
    let wide = format!("{} * {} + {}", find[0], numbers.wide[1] + 1, find[1]);
    // A NaN input has no cell (and fails every direct bin's check): the test sits on the
    // path that finds the cells, off the direct bins' path.
    let nan = format!("x{a}.is_nan() || x{b}.is_nan()");
    let Some([d0, d1]) = &dispatch.direct else {
        return format!("    if {nan} {{\n        return None;\n    }}\n    let p = {wide};\n");
    };
    let Some(first) = dispatch.direct_key() else {
        unreachable!("a dispatch with direct bins has a direct key")
    };
    let bin = |d: &DirectBins<A::T>, i: usize, fraction: u32, mask: usize| {
        format!(
            "rt::direct_bin(x{i}, {}, {}, {fraction}, {mask})",
            lit::<A>(d.inv_h),
            lit::<A>(d.shift),
        )
    };
    let shift = first.shift;
    let (check0, key) = if first.prescaled {
        (format!("k0 >> {shift}"), "k0 | k1".to_string())
    } else {
        ("k0".to_string(), format!("k0 << {shift} | k1"))
    };
    format!(
        "    // The pair of direct bins when both inputs lie in the cells their bins name\n    \
         // (nearly always), else the pair of the cells' wide numbers, past the bins' keys.\n    \
         let (k0, k1) = ({}, {});\n    \
         let p = if rt::in_bin(x{a}, &E0, {check0}) && rt::in_bin(x{b}, &E1, k1) {{\n        \
         {key}\n    \
         }} else if {nan} {{\n        \
         return None;\n    \
         }} else {{\n        \
         {} + {wide}\n    \
         }};\n",
        bin(d0, a, first.fraction, first.mask),
        bin(d1, b, d1.fraction, d1.bins.len() - 1),
        dispatch.wide_offset(),
    )
}

/// The dispatch's tables: per axis its cells' wide numbers, its fine grid and its direct
/// bins' edges.
fn tables<A: Arith>(
    o: &mut String,
    plan: &Plan<A::T>,
    cells: &CellPlan<A::T>,
    dispatch: &Dispatch<A::T>,
) {
    let numbers = &dispatch.numbers;
    for (k, w) in numbers.cells.iter().enumerate() {
        let name = &plan.inputs[cells.axes[k].input].name;
        let list: Vec<String> = w.iter().map(u8::to_string).collect();
        let _ = writeln!(
            o,
            "/// Per cell of `{name}`, its wide number: its rank among the {} wide cells, or {0}.",
            numbers.wide[k]
        );
        let _ = writeln!(
            o,
            "const W{k}: [u8; {}] = [{}];",
            list.len(),
            list.join(", ")
        );
        if let Some(g) = &dispatch.grids[k] {
            let bins: Vec<String> = g.bins.iter().map(u8::to_string).collect();
            let _ = writeln!(
                o,
                "/// Per bin of `{name}`'s uniform grid, the wide number of its inputs' cell, or 255 where a break lies."
            );
            let _ = writeln!(
                o,
                "const G{k}: [u8; {}] = [{}];",
                bins.len(),
                bins.join(", ")
            );
        }
        if let Some(d) = dispatch.direct.as_ref().map(|d| &d[k]) {
            let edges: Vec<String> = d
                .bins
                .iter()
                .map(|e| format!("[{}, {}]", lit::<A>(e.lower), lit::<A>(e.upper)))
                .collect();
            let _ = writeln!(
                o,
                "/// Per direct bin of `{name}`, the open interval of the cell it names (empty where it names none)."
            );
            let _ = writeln!(
                o,
                "const E{k}: [[F; 2]; {}] = [{}];",
                edges.len(),
                edges.join(", ")
            );
        }
    }
}

/// The Rust spelling of an arm's literals and helpers.
struct RustSyntax<A>(std::marker::PhantomData<A>);

impl<A: Arith> Syntax<A::T> for RustSyntax<A> {
    fn lit(&self, v: A::T) -> String {
        lit::<A>(v)
    }
    fn number(&self, v: f64) -> String {
        match A::constant(v) {
            Ok(c) => lit::<A>(c),
            Err(_) => format!("({v:?} as F)"),
        }
    }
    fn call(&mut self, name: &'static str) -> String {
        format!("rt::{name}")
    }
    fn real(&self, v: A::T) -> f64 {
        A::real(v)
    }
    /// `rt::sums(area, moment)` in `f64` modules, whose prelude has the pair of lanes
    /// (`prelude_lanes.rs`: two lanes of an SSE2 register on x86-64, two numbers
    /// elsewhere); `f32` modules sum two numbers.
    fn lanes(&mut self, area: &str, moment: &str) -> Option<String> {
        A::LANES
            .is_some()
            .then(|| format!("rt::sums({area}, {moment})"))
    }
}

/// The Rust type of a value of an arm.
fn type_of(ty: Type) -> &'static str {
    match ty {
        Type::Number => "F",
        Type::Sums => "rt::Sums",
    }
}

/// The shared exact-centroid outputs the arms of `pairs` call
/// ([`crate::rust::plan::unrolled::shared`]), one function each, inlined into every arm:
/// rustc's arms are already compact (in `f64` the slot sums are in the pair of lanes
/// `rt::Sums`, one `mulpd` or `addpd` for both sums, the minima and maxima are `minsd`
/// and `maxsd`), and out of line the calls cost more than the smaller code saves (every
/// `xmm` register is the caller's to save, so an arm spills its other outputs' degrees
/// around each call; BENCHMARKS.md, h-gx4, and again with the lanes, 27.6 against 28.8
/// ns). The C emitter prints the same functions out of line, where they pay.
fn shared<A: Arith>(
    o: &mut String,
    plan: &Plan<A::T>,
    cells: &CellPlan<A::T>,
    pairs: &[UnrolledPair],
) {
    let mut syntax = RustSyntax::<A>(std::marker::PhantomData);
    let capped = capped(plan, cells, pairs, prints_pieces::<A>, A::real);
    for f in shared_outputs(plan, pairs) {
        let body = f.body(plan, &capped[f.output], &mut syntax);
        let terms: Vec<&str> = f
            .slots
            .iter()
            .map(|&t| plan.outputs[f.output].terms[t].as_str())
            .collect();
        let _ = writeln!(
            o,
            "/// `{}` from its largest degree and the degrees of its terms {} (the others `+0`).",
            plan.outputs[f.output].name,
            terms.join(", ")
        );
        let params: Vec<String> = body.params.iter().map(|p| format!("{p}: F")).collect();
        let _ = writeln!(o, "#[inline(always)]");
        let _ = writeln!(o, "fn {}({}) -> F {{", f.name(), params.join(", "));
        for v in &body.values {
            let _ = writeln!(o, "    let {}: {} = {};", v.name, type_of(v.ty), v.expr);
        }
        let _ = writeln!(o, "    {}", body.result);
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }
}

/// Prints `values` as `let` lines.
fn lets(o: &mut String, values: &[Value]) {
    for v in values {
        let note = v
            .note
            .as_ref()
            .map(|n| format!(" // {n}"))
            .unwrap_or_default();
        let _ = writeln!(
            o,
            "            let {}: {} = {};{note}",
            v.name,
            type_of(v.ty),
            v.expr
        );
    }
}

/// The body of one pair's `match` arm (the lines inside its braces).
fn arm<A: Arith>(plan: &Plan<A::T>, cells: &CellPlan<A::T>, pair: &UnrolledPair) -> String {
    let mut body = String::new();
    let o = &mut body;
    let mut syntax = RustSyntax::<A>(std::marker::PhantomData);
    for (k, name) in ["a", "b"].into_iter().enumerate() {
        let axis = &cells.axes[k];
        let i = axis.input;
        let v = &plan.inputs[i];
        let c = pair.cells[k];
        let pieces = axis.pieces[c].as_deref().unwrap_or(&[]);
        let num = |x: f64| A::constant(x).ok().map(lit::<A>);
        let exprs = (A::TYPE == "f64")
            .then(|| piece_exprs(pieces, &format!("x{i}"), num))
            .flatten();
        for &pos in &pair.read[k] {
            let t = axis.listed[c][pos];
            let mu = match &exprs {
                Some(e) => e[pos].clone(),
                None => membership::<A>(i, t, &v.terms[t]),
            };
            let _ = writeln!(
                o,
                "            let {name}{pos}: F = {mu}; // {} is {}",
                v.name, v.terms[t].name
            );
        }
    }
    let degrees = arm::degrees(cells, pair, &mut syntax);
    lets(o, &degrees.conjunctions);
    // The outputs that sum in the arm first, each its degrees and largest degree (the
    // order before the shared outputs); a shared output's degrees right before its call.
    for k in (0..plan.outputs.len()).filter(|&k| shared_output(plan, pair, k).is_none()) {
        lets(o, &degrees.slots[k]);
        lets(o, degrees.largest[k].as_slice());
    }
    let mut results = Vec::new();
    for (k, out) in plan.outputs.iter().enumerate() {
        if let Some(f) = shared_output(plan, pair, k) {
            lets(o, &degrees.slots[k]);
            lets(o, degrees.largest[k].as_slice());
            let _ = writeln!(
                o,
                "            let y{k}: F = {}({});",
                f.name(),
                f.arguments().join(", ")
            );
            results.push(format!("y{k}"));
            continue;
        }
        let default = lit::<A>(out.default);
        let value = if pair.slots[k].is_empty() {
            default
        } else {
            let sums = slot_sums::<A>(k, &out.method, out.terms.len(), pair);
            format!("rt::if_fired(m{k}, {sums}, {default})")
        };
        let value = if out.clamp {
            format!(
                "rt::bound({value}, {}, {})",
                lit::<A>(out.min),
                lit::<A>(out.max)
            )
        } else {
            value
        };
        let _ = writeln!(o, "            let y{k}: F = {value};");
        results.push(format!("y{k}"));
    }
    let _ = writeln!(o, "            [{}]", results.join(", "));
    body
}

/// Output `k`'s value from the pair's slot degrees, as one expression, for an output
/// that does not call a shared one ([`shared_output`]): lane-wise sums over the samples
/// the pair's slots cover ([`sampled::slot_sums`]: one call, or a block), or else the output's own
/// centroid function on its `n` degrees, the others zero.
fn slot_sums<A: Arith>(k: usize, method: &Method<A::T>, n: usize, pair: &UnrolledPair) -> String {
    let zero = lit::<A>(A::zero());
    if let Some(s) = sampled::slot_sums::<A>(k, method, pair) {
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
    format!("centroid{k}(&[{}])", degrees.join(", "))
}
