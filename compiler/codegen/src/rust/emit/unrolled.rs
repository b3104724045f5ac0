//! Prints a plan's per-cell path in the unrolled form ([`crate::rust::plan::unrolled`]) as
//! Rust: the cell breaks and `evaluate_pairs`, one `match` arm of straight-line code per
//! pair of wide cells, which `evaluate` calls for every input that is not NaN; the other
//! pairs return `None` and take the general path.

use std::fmt::Write;

use super::cells::{breaks, piece_exprs};
use super::sampled;
use super::{Footprint, lit, membership};
use crate::rust::arith::Arith;
use crate::rust::plan::cells::CellPlan;
use crate::rust::plan::unrolled::{UnrolledPair, by_rule, unrolled_pairs, unrolled_size};
use crate::rust::plan::{Method, Plan};
use fcl_runtime::fuzzy::TNorm;

/// The lines at the top of `evaluate` (after the inputs `x{i}`) that hand inputs that
/// are not NaN to the unrolled path, which answers for the pairs of wide cells.
pub fn dispatch<T>(cells: &CellPlan<T>) -> String {
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    format!(
        "    // The unrolled per-cell path for a pair of wide cells; a NaN input (whose NaN\n    \
         // memberships the minimum ignores) or a cell around a vertex takes the general\n    \
         // path below.\n    \
         if !(x{a}.is_nan() || x{b}.is_nan()) {{\n        \
         if let Some(y) = evaluate_pairs(x{a}, x{b}) {{\n            \
         return y;\n        }}\n    }}\n"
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
    let cells1 = cells.axes[1].listed.len();
    let mut o = String::new();
    let _ = writeln!(
        o,
        "/// `evaluate` for inputs that are not NaN in a pair of wide cells (`None` elsewhere):"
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
    let _ = writeln!(
        o,
        "    let p = rt::cell_of(x{a}, &B0) * {cells1} + rt::cell_of(x{b}, &B1);"
    );
    let _ = writeln!(o, "    Some(match p {{");
    for pair in &pairs {
        arm::<A>(&mut o, plan, cells, pair);
    }
    let _ = writeln!(o, "        _ => return None,");
    let _ = writeln!(o, "    }})");
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    breaks::<A>(&mut o, plan, cells);
    let _ = writeln!(o);
    o.push_str(&sampled::tables::<A>(plan, size, footprint));
    let bytes: usize = cells.axes.iter().map(|a| a.breaks.len() * size).sum();
    footprint.const_bytes += bytes;
    footprint.plan_bytes = bytes;
    footprint.unrolled = Some(unrolled_size(cells, &pairs));
    footprint.stack_bytes = footprint.stack_bytes.max(3 * size);
    o
}

/// One pair's `match` arm.
fn arm<A: Arith>(o: &mut String, plan: &Plan<A::T>, cells: &CellPlan<A::T>, pair: &UnrolledPair) {
    let zero = lit::<A>(A::zero());
    let firings = &cells.pairs[pair.index];
    let rules = by_rule(firings);
    let numbers: Vec<String> = rules.iter().map(|r| r.first.rule.to_string()).collect();
    let _ = writeln!(
        o,
        "        // cells ({}, {}): rules {}",
        pair.cells[0],
        pair.cells[1],
        if numbers.is_empty() {
            "none".to_string()
        } else {
            numbers.join(" ")
        }
    );
    let _ = writeln!(o, "        {} => {{", pair.index);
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
    for (k, slots) in pair.slots.iter().enumerate() {
        for t in slots {
            let _ = writeln!(o, "            let mut w{k}_{t}: F = {zero};");
        }
        if !slots.is_empty() {
            let _ = writeln!(o, "            let mut f{k} = false;");
        }
    }
    let conjoin = match cells.conjunction {
        TNorm::AlgebraicProduct => "rt::t_prod",
        _ => "rt::t_min",
    };
    for r in &rules {
        let f = r.first;
        let d = format!("{conjoin}(a{}, b{})", f.a, f.b);
        let d = match f.weight {
            Some(w) => format!("rt::t_prod({}, {d})", lit::<A>(w)),
            None => d,
        };
        let _ = writeln!(o, "            // rule {}", f.rule);
        let _ = writeln!(
            o,
            "            let (d, on) = {{ let d = {d}; (d, rt::{}(d)) }};",
            A::fires_helper(cells.firing)
        );
        for g in r.all {
            let (k, t) = (g.output, g.term);
            let _ = writeln!(
                o,
                "            w{k}_{t} = rt::s_max(w{k}_{t}, if on {{ d }} else {{ {zero} }});"
            );
            let _ = writeln!(o, "            f{k} |= on;");
        }
    }
    let mut results = Vec::new();
    for (k, out) in plan.outputs.iter().enumerate() {
        let default = lit::<A>(out.default);
        let value = if pair.slots[k].is_empty() {
            default
        } else {
            let sums = slot_sums::<A>(k, &out.method, out.terms.len(), pair);
            format!("if f{k} {{ {sums} }} else {{ {default} }}")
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
    let _ = writeln!(o, "        }}");
}

/// Output `k`'s value from the pair's slot locals: the closed form over the pair's slots
/// (run by run, the previous degree restarting at 0 at a gap), or the output's own
/// centroid function on its `n` degrees, the others zero, unless its samples can be summed
/// lane-wise over what the pair's slots cover ([`sampled::slot_sums`]).
fn slot_sums<A: Arith>(k: usize, method: &Method<A::T>, n: usize, pair: &UnrolledPair) -> String {
    let zero = lit::<A>(A::zero());
    if let Method::ExactCentroid {
        pairwise: Some(_), ..
    } = method
    {
        let mut s = format!("let mut s: (F, F) = ({zero}, {zero}); let mut q: F;");
        for run in pair.runs(k) {
            s.push_str(&format!(" q = {zero};"));
            for t in run {
                s.push_str(&format!(
                    " rt::pairwise_term(&mut s, &mut q, w{k}_{t}, &S{k}_{t});"
                ));
            }
        }
        s.push_str(" rt::pairwise_centroid(s)");
        return s;
    }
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
