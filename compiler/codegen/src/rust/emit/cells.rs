//! Prints a plan's per-cell path ([`crate::rust::plan::cells`]) as Rust: the cell
//! breaks, per cell the terms that can be non-zero, per pair of cells the rule firings
//! that can be non-zero, and `evaluate_cells`, which `evaluate` calls for every input
//! that is not NaN.

use std::fmt::Write;

use super::{Footprint, lit, membership};
use crate::rust::arith::Arith;
use crate::rust::plan::cells::CellPlan;
use crate::rust::plan::{Method, Plan};
use fcl_runtime::fuzzy::TNorm;
use fcl_runtime::fuzzy::cells::Piece;

/// The lines at the top of `evaluate` (after the inputs `x{i}`) that hand inputs that
/// are not NaN to the per-cell path.
pub fn dispatch<T>(cells: &CellPlan<T>) -> String {
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    format!(
        "    // The per-cell path; a NaN input (whose NaN memberships the minimum ignores)\n    \
         // takes the general path below.\n    \
         if !(x{a}.is_nan() || x{b}.is_nan()) {{\n        \
         return evaluate_cells(x{a}, x{b});\n    }}\n"
    )
}

/// The per-cell path's functions and tables; adds the tables' bytes to `footprint`.
pub fn module<A: Arith>(
    plan: &Plan<A::T>,
    cells: &CellPlan<A::T>,
    size: usize,
    one: A::T,
    footprint: &mut Footprint,
) -> String {
    let mut o = String::new();
    evaluate_cells::<A>(&mut o, plan, cells);
    for (k, axis) in cells.axes.iter().enumerate() {
        let i = axis.input;
        let v = &plan.inputs[i];
        let width = axis.width();
        let _ = writeln!(
            o,
            "/// `{}`'s listed memberships in cell `c` (0 past the listed terms).",
            v.name
        );
        let _ = writeln!(o, "#[inline(always)]");
        let _ = writeln!(o, "fn listed{k}(c: usize, x{i}: F) -> [F; {width}] {{");
        o.push_str(&piece_arms::<A>(&axis.pieces, i, width));
        let _ = writeln!(
            o,
            "    let mut mu: [F; {width}] = [{}; {width}];",
            lit::<A>(A::zero())
        );
        let _ = writeln!(o, "    if let Some(terms) = L{k}.get(c) {{");
        let _ = writeln!(o, "        for (m, &t) in mu.iter_mut().zip(terms) {{");
        let _ = writeln!(o, "            *m = match t {{");
        for (t, term) in v.terms.iter().enumerate() {
            let _ = writeln!(
                o,
                "                {t} => {}, // {}",
                membership::<A>(i, t, term),
                term.name
            );
        }
        let _ = writeln!(o, "                _ => {},", lit::<A>(A::zero()));
        let _ = writeln!(o, "            }};");
        let _ = writeln!(o, "        }}");
        let _ = writeln!(o, "    }}");
        let _ = writeln!(o, "    mu");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }
    tables::<A>(&mut o, plan, cells, one);
    footprint.const_bytes += cells.bytes(size);
    footprint.plan_bytes = cells.bytes(size);
    footprint.stack_bytes = footprint
        .stack_bytes
        .max(cells.scratch_bytes(plan.outputs.len(), size));
    o
}

/// For `f64` code, the `match` that computes the listed memberships of each cell with
/// [`Piece`]s by their one branch, straight-line (the engine's formulas, so its bits);
/// the other cells fall through to the general formulas. Empty for other number types.
fn piece_arms<A: Arith>(pieces: &[Option<Vec<Piece>>], i: usize, width: usize) -> String {
    let mut o = String::new();
    if A::TYPE != "f64" || pieces.iter().all(Option::is_none) {
        return o;
    }
    let num = |v: f64| A::constant(v).ok().map(lit::<A>);
    let _ = writeln!(
        o,
        "    // Cells where each listed term takes one branch of its formula: that branch."
    );
    let _ = writeln!(o, "    match c {{");
    for (c, ps) in pieces.iter().enumerate() {
        let Some(mut exprs) = ps
            .as_ref()
            .and_then(|ps| piece_exprs(ps, &format!("x{i}"), num))
        else {
            continue;
        };
        exprs.resize(width, lit::<A>(A::zero()));
        let _ = writeln!(o, "        {c} => return [{}],", exprs.join(", "));
    }
    let _ = writeln!(o, "        _ => {{}}");
    let _ = writeln!(o, "    }}");
    o
}

/// Whether an unrolled arm of a module in `A`'s numbers computes the memberships of a
/// cell with these `pieces` by the pieces' formulas ([`piece_exprs`]; the Rust and the C
/// emitter alike): in `f64`, when every constant has a literal. Elsewhere the arm uses
/// the general formulas.
pub(crate) fn prints_pieces<A: Arith>(pieces: &[Piece]) -> bool {
    A::TYPE == "f64"
        && piece_exprs(pieces, "x", |v| A::constant(v).ok().map(|_| String::new())).is_some()
}

/// A cell's pieces as expressions in `x` (the same text in Rust and C: operators and
/// literals), each literal printed by `num`; `None` when one cannot be.
pub(crate) fn piece_exprs(
    pieces: &[Piece],
    x: &str,
    num: impl Fn(f64) -> Option<String>,
) -> Option<Vec<String>> {
    pieces
        .iter()
        .map(|p| {
            Some(match *p {
                Piece::Rise { a, span, height } => {
                    format!("{} * (({x} - {}) / {})", num(height)?, num(a)?, num(span)?)
                }
                Piece::Fall { c, span, height } => {
                    format!("{} * (({} - {x}) / {})", num(height)?, num(c)?, num(span)?)
                }
                Piece::Scale {
                    slope,
                    x0,
                    y0,
                    height,
                } => format!(
                    "{} * ({} * ({x} - {}) + {})",
                    num(height)?,
                    num(slope)?,
                    num(x0)?,
                    num(y0)?
                ),
                Piece::Constant(v) => num(v)?,
            })
        })
        .collect()
}

/// `evaluate_cells`: the two cells' searches, their listed memberships, the pair's
/// firings and the outputs.
fn evaluate_cells<A: Arith>(o: &mut String, plan: &Plan<A::T>, cells: &CellPlan<A::T>) {
    let m = plan.outputs.len();
    let t = cells.terms;
    let [a, b] = [cells.axes[0].input, cells.axes[1].input];
    let conjoin = match cells.conjunction {
        TNorm::AlgebraicProduct => "rt::t_prod",
        _ => "rt::t_min",
    };
    let _ = writeln!(
        o,
        "/// `evaluate` for inputs that are not NaN: finds the cell of `{}` and of `{}` (a",
        plan.inputs[a].name, plan.inputs[b].name
    );
    let _ = writeln!(
        o,
        "/// binary search each), computes the memberships listed there and runs only the"
    );
    let _ = writeln!(
        o,
        "/// rule firings listed for the pair of cells: the same operations as the general"
    );
    let _ = writeln!(
        o,
        "/// path on the memberships that can be non-zero, so the same bits."
    );
    let _ = writeln!(o, "#[inline(always)]");
    let _ = writeln!(o, "fn evaluate_cells(x{a}: F, x{b}: F) -> [F; {m}] {{");
    let _ = writeln!(
        o,
        "    let (c0, c1) = (rt::cell_of(x{a}, &B0), rt::cell_of(x{b}, &B1));"
    );
    let _ = writeln!(
        o,
        "    let (mu0, mu1) = (listed0(c0, x{a}), listed1(c1, x{b}));"
    );
    firings::<A>(o, cells, conjoin, m);
    results::<A>(o, plan, t);
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
}

/// `evaluate_cells`' loop over the pair's listed firings: each raises its slot by its
/// degree when it fires and marks the slot fired.
fn firings<A: Arith>(o: &mut String, cells: &CellPlan<A::T>, conjoin: &str, m: usize) {
    let t = cells.terms;
    let zero = lit::<A>(A::zero());
    let _ = writeln!(o, "    let mut w: [[F; {t}]; {m}] = [[{zero}; {t}]; {m}];");
    let _ = writeln!(o, "    let mut fired: [u64; {m}] = [0; {m}];");
    let _ = writeln!(o, "    let p = c0 * {} + c1;", cells.axes[1].listed.len());
    let _ = writeln!(
        o,
        "    let start = PAIRS.get(p).map_or(0, |&s| usize::from(s));"
    );
    let _ = writeln!(
        o,
        "    let end = PAIRS.get(p + 1).map_or(start, |&e| usize::from(e));"
    );
    let _ = writeln!(o, "    for f in FIRINGS.get(start..end).unwrap_or(&[]) {{");
    let _ = writeln!(
        o,
        "        let u = mu0.get(usize::from(f.a)).copied().unwrap_or({zero});"
    );
    let _ = writeln!(
        o,
        "        let v = mu1.get(usize::from(f.b)).copied().unwrap_or({zero});"
    );
    if cells.weighted() {
        let _ = writeln!(o, "        let d = rt::t_prod(f.weight, {conjoin}(u, v));");
    } else {
        let _ = writeln!(o, "        let d = {conjoin}(u, v);");
    }
    let _ = writeln!(
        o,
        "        // Branch-free: a degree that does not fire raises nothing."
    );
    let _ = writeln!(
        o,
        "        let on = rt::{}(d);",
        A::fires_helper(cells.firing)
    );
    let _ = writeln!(
        o,
        "        let (k, t) = (usize::from(f.out), usize::from(f.term));"
    );
    let _ = writeln!(
        o,
        "        if let Some(slot) = w.get_mut(k).and_then(|r| r.get_mut(t)) {{"
    );
    let _ = writeln!(
        o,
        "            *slot = rt::s_max(*slot, if on {{ d }} else {{ {zero} }});"
    );
    let _ = writeln!(o, "        }}");
    let _ = writeln!(o, "        if let Some(bits) = fired.get_mut(k) {{");
    let _ = writeln!(o, "            *bits |= u64::from(on) << (t & 63);");
    let _ = writeln!(o, "        }}");
    let _ = writeln!(o, "    }}");
}

/// `evaluate_cells`' outputs: each fired output's centroid (else its default), capped
/// where the output clamps, as `[y0, y1, …]`.
fn results<A: Arith>(o: &mut String, plan: &Plan<A::T>, t: usize) {
    let mut results = Vec::new();
    for (k, out) in plan.outputs.iter().enumerate() {
        let n = out.terms.len();
        let value = match &out.method {
            Method::ExactCentroid {
                pairwise: Some(_), ..
            } => format!("rt::pairwise_fired(&w[{k}], fired[{k}], &SA{k})"),
            _ if n == t => format!("centroid{k}(&w[{k}])"),
            _ => {
                let list: Vec<String> = (0..n).map(|j| format!("w[{k}][{j}]")).collect();
                format!("centroid{k}(&[{}])", list.join(", "))
            }
        };
        let _ = writeln!(
            o,
            "    let y{k}: F = if fired[{k}] != 0 {{ {value} }} else {{ {} }};",
            lit::<A>(out.default)
        );
        if out.clamp {
            let _ = writeln!(
                o,
                "    let y{k}: F = rt::bound(y{k}, {}, {});",
                lit::<A>(out.min),
                lit::<A>(out.max)
            );
        }
        results.push(format!("y{k}"));
    }
    let _ = writeln!(o, "    [{}]", results.join(", "));
}

/// The two inputs' cell breaks `B0`, `B1`, which `rt::cell_of` searches.
pub(crate) fn breaks<A: Arith>(o: &mut String, plan: &Plan<A::T>, cells: &CellPlan<A::T>) {
    for (k, axis) in cells.axes.iter().enumerate() {
        let v = &plan.inputs[axis.input];
        let _ = writeln!(
            o,
            "/// `{}`'s cell breaks: ends of its terms' zero intervals, ascending.",
            v.name
        );
        let breaks: Vec<String> = axis.breaks.iter().map(|&b| lit::<A>(b)).collect();
        let _ = writeln!(
            o,
            "const B{k}: [F; {}] = [{}];",
            breaks.len(),
            breaks.join(", ")
        );
    }
}

fn tables<A: Arith>(o: &mut String, plan: &Plan<A::T>, cells: &CellPlan<A::T>, one: A::T) {
    let weighted = cells.weighted();
    let _ = writeln!(
        o,
        "/// A rule consequent in a pair of cells: positions `a`, `b` in the two listed"
    );
    let _ = writeln!(
        o,
        "/// membership buffers, the output and its term (the rule numbers are the general"
    );
    let _ = writeln!(o, "/// path's, in `evaluate`).");
    let _ = writeln!(o, "struct Firing {{");
    let _ = writeln!(o, "    a: u8,");
    let _ = writeln!(o, "    b: u8,");
    let _ = writeln!(o, "    out: u8,");
    let _ = writeln!(o, "    term: u8,");
    if weighted {
        let _ = writeln!(o, "    weight: F,");
    }
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    breaks::<A>(o, plan, cells);
    for (k, axis) in cells.axes.iter().enumerate() {
        let v = &plan.inputs[axis.input];
        let width = axis.width();
        let _ = writeln!(
            o,
            "/// Per cell of `{}`, the terms that can be non-zero there (255: none).",
            v.name
        );
        let _ = writeln!(o, "const L{k}: [[u8; {width}]; {}] = [", axis.listed.len());
        for listed in &axis.listed {
            let row: Vec<String> = (0..width)
                .map(|j| listed.get(j).map_or("255".to_string(), |t| t.to_string()))
                .collect();
            let _ = writeln!(o, "    [{}],", row.join(", "));
        }
        let _ = writeln!(o, "];");
    }
    let mut starts = vec![0usize];
    for pair in &cells.pairs {
        starts.push(starts.last().copied().unwrap_or(0) + pair.len());
    }
    let _ = writeln!(
        o,
        "/// Per pair of cells `(c0, c1)`, at `c0 * {} + c1`, its first firing; the last entry ends",
        cells.axes[1].listed.len()
    );
    let _ = writeln!(o, "/// the table.");
    let _ = writeln!(o, "const PAIRS: [u16; {}] = [", starts.len());
    for chunk in starts.chunks(16) {
        let line: Vec<String> = chunk.iter().map(usize::to_string).collect();
        let _ = writeln!(o, "    {},", line.join(", "));
    }
    let _ = writeln!(o, "];");
    let total = starts.last().copied().unwrap_or(0);
    let _ = writeln!(
        o,
        "/// The firings of every pair of cells, pair after pair."
    );
    let _ = writeln!(o, "const FIRINGS: [Firing; {total}] = [");
    let cells1 = cells.axes[1].listed.len();
    for (p, pair) in cells.pairs.iter().enumerate() {
        if pair.is_empty() {
            continue;
        }
        let mut rules: Vec<usize> = pair.iter().map(|f| f.rule).collect();
        rules.dedup();
        let rules: Vec<String> = rules.iter().map(usize::to_string).collect();
        let _ = writeln!(
            o,
            "    // cells ({}, {}): rules {}",
            p / cells1,
            p % cells1,
            rules.join(" ")
        );
        for f in pair {
            let weight = match f.weight {
                Some(w) if weighted => format!(", weight: {}", lit::<A>(w)),
                None if weighted => format!(", weight: {}", lit::<A>(one)),
                _ => String::new(),
            };
            let _ = writeln!(
                o,
                "    Firing {{ a: {}, b: {}, out: {}, term: {}{weight} }},",
                f.a, f.b, f.output, f.term
            );
        }
    }
    let _ = writeln!(o, "];");
    for (k, out) in plan.outputs.iter().enumerate() {
        if let Method::ExactCentroid {
            pairwise: Some(shapes),
            ..
        } = &out.method
        {
            let names: Vec<String> = (0..shapes.len()).map(|t| format!("S{k}_{t}")).collect();
            let _ = writeln!(o, "/// `{}`'s terms' shapes, in order.", out.name);
            let _ = writeln!(
                o,
                "const SA{k}: [rt::Shape; {}] = [{}];",
                shapes.len(),
                names.join(", ")
            );
        }
    }
    let _ = writeln!(o);
}
