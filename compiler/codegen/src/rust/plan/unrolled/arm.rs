//! What one unrolled arm computes after its memberships, as a language-neutral list of
//! named values, so that the Rust and the C emitter print the same operations (a change
//! to the arithmetic is made here once). Each value is an expression over earlier names,
//! literals and prelude helpers, in the syntax both languages share (calls, `+ - * /`,
//! parentheses); a [`Syntax`] spells the literals and the helpers' names.
//!
//! The arm's operands are never NaN (its inputs were checked, its memberships are
//! finite pieces or general formulas of a finite or infinite input, which give finite
//! values), and every degree is `>= 0`, so the plain forms of the engine's cell plan
//! (`runtime/src/fuzzy/cells.rs`, `fire`) give the general path's bits:
//! - one conjunction per distinct pair of memberships and weight, however many rules
//!   (consequents) share it (`min_num`, `a < b ? a : b`; under the product `a * b`), and
//!   one firing test (`fired_or_zero`: `d >= MACHEPS ? d : 0`, the `General` test on a
//!   degree `>= 0`);
//! - per fired slot (output, term) the largest of its rules' contributions (`max_num`,
//!   `a > b ? a : b`; the maximum is order-free on numbers that are not NaN, none of
//!   them `-0`), so each slot's degree is `+0` or a fired degree `>= MACHEPS`;
//! - per output, whether some rule fired on it is whether the largest of its slots'
//!   degrees is positive (`if_fired`), which replaces the per-output fired flag: a slot's
//!   degree is positive exactly when one of its rules fired, so the default-output
//!   behaviour is the flag's;
//! - the closed-form slot sums (`rt::pairwise_term`, `rt::clip_sums`) expanded with the
//!   slot's constants as literals: the same operations in the same order, less the
//!   clamp of the degree to `>= 0`, which is the identity on these degrees, and with the
//!   lens of a run's first slot, whose previous degree is `0`, clipped at the literal `0`
//!   (`min(0, d)` is `+0` for `d >= +0`, and so is its cap), which the compilers fold.

use super::UnrolledPair;
use crate::rust::plan::FiringTest;
use crate::rust::plan::cells::{CellPlan, Firing};
use fcl_runtime::fuzzy::TNorm;
use fcl_runtime::fuzzy::exact_pairwise::{ClipSums, Slot};

/// How a backend spells the literals and the helpers an arm's values use.
pub trait Syntax<T> {
    /// The literal of `v` in the module's number type.
    fn lit(&self, v: T) -> String;
    /// The literal of `v` (an exact small constant such as `0` or `3`) in that type.
    fn number(&self, v: f64) -> String;
    /// How the code calls prelude helper `name` (the C emitter also records its use).
    fn call(&mut self, name: &'static str) -> String;
}

/// One named value of an arm.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    /// Its name, unique in the arm.
    pub name: String,
    /// Its expression.
    pub expr: String,
    /// A comment for the line (which rules a conjunction serves), if any.
    pub note: Option<String>,
}

/// The conjunctions of a pair: per distinct pair of memberships and weight, in the order
/// of the first firing that uses it, the firings it serves.
struct Conjunction<'p, T> {
    first: &'p Firing<T>,
    weight: Option<String>,
    firings: Vec<&'p Firing<T>>,
}

/// The pair's firings grouped by conjunction (see [`Conjunction`]).
fn conjunctions<'p, T: Copy>(
    firings: &'p [Firing<T>],
    syntax: &impl Syntax<T>,
) -> Vec<Conjunction<'p, T>> {
    let mut out: Vec<Conjunction<'p, T>> = Vec::new();
    for f in firings {
        let weight = f.weight.map(|w| syntax.lit(w));
        match out
            .iter_mut()
            .find(|c| c.first.a == f.a && c.first.b == f.b && c.weight == weight)
        {
            Some(c) => c.firings.push(f),
            None => out.push(Conjunction {
                first: f,
                weight,
                firings: vec![f],
            }),
        }
    }
    out
}

/// The arm's degrees: per conjunction `d{i}` and its contribution `v{i}`, per slot
/// `w{k}_{t}`, per output with slots `m{k}` (its largest slot degree, positive when a rule
/// fired on it), over the memberships `a{pos}` and `b{pos}` the emitter has printed.
pub fn degrees<T: Copy>(
    cells: &CellPlan<T>,
    pair: &UnrolledPair,
    syntax: &mut impl Syntax<T>,
) -> Vec<Value> {
    let firings = &cells.pairs[pair.index];
    let groups = conjunctions(firings, syntax);
    let min = syntax.call("min_num");
    let max = syntax.call("max_num");
    let fired = syntax.call(match cells.firing {
        FiringTest::Exact => "fired_or_zero_exact",
        _ => "fired_or_zero",
    });
    let mut out = Vec::new();
    for (i, g) in groups.iter().enumerate() {
        let (a, b) = (g.first.a, g.first.b);
        let conj = match cells.conjunction {
            TNorm::AlgebraicProduct => format!("a{a} * b{b}"),
            _ => format!("{min}(a{a}, b{b})"),
        };
        let expr = match &g.weight {
            Some(w) => format!("{w} * ({conj})"),
            None => conj,
        };
        let mut rules: Vec<String> = g.firings.iter().map(|f| f.rule.to_string()).collect();
        rules.dedup();
        out.push(Value {
            name: format!("d{i}"),
            expr,
            note: Some(format!("rules {}", rules.join(" "))),
        });
        out.push(Value {
            name: format!("v{i}"),
            expr: format!("{fired}(d{i})"),
            note: None,
        });
    }
    for (k, slots) in pair.slots.iter().enumerate() {
        for &t in slots {
            let mut from: Vec<usize> = (0..groups.len())
                .filter(|&i| {
                    groups[i]
                        .firings
                        .iter()
                        .any(|f| f.output == k && f.term == t)
                })
                .collect();
            from.dedup();
            out.push(Value {
                name: format!("w{k}_{t}"),
                expr: fold(&max, from.iter().map(|i| format!("v{i}"))),
                note: None,
            });
        }
        if !slots.is_empty() {
            out.push(Value {
                name: format!("m{k}"),
                expr: fold(&max, slots.iter().map(|t| format!("w{k}_{t}"))),
                note: None,
            });
        }
    }
    out
}

/// `f(f(x0, x1), x2)…` over `xs` (at least one).
fn fold(f: &str, xs: impl Iterator<Item = String>) -> String {
    xs.reduce(|acc, x| format!("{f}({acc}, {x})"))
        .unwrap_or_default()
}

/// The closed-form centroid of output `k` over the pair's slots (`shapes`, the output's
/// exact_pairwise slots): the values `c`, `l`, `area` and `moment` per slot, and the
/// centroid's expression.
pub fn exact_sums<T: Copy>(
    k: usize,
    shapes: &[Slot<T>],
    pair: &UnrolledPair,
    syntax: &mut impl Syntax<T>,
) -> (Vec<Value>, String) {
    let min = syntax.call("min_num");
    let zero = syntax.number(0.0);
    let mut out = Vec::new();
    let (mut area, mut moment) = (zero.clone(), zero.clone());
    for run in pair.runs(k) {
        let mut previous: Option<usize> = None;
        for &t in run {
            let (term, lens) = (&shapes[t].term_sums, &shapes[t].lens_sums);
            let c = format!("c{k}_{t}");
            out.push(Value {
                name: c.clone(),
                expr: format!("{min}(w{k}_{t}, {})", syntax.lit(term.top)),
                note: None,
            });
            let l = match previous {
                Some(p) => {
                    let l = format!("l{k}_{t}");
                    out.push(Value {
                        name: l.clone(),
                        expr: format!("{min}({min}(w{k}_{p}, w{k}_{t}), {})", syntax.lit(lens.top)),
                        note: None,
                    });
                    l
                }
                None => zero.clone(),
            };
            let (ta, tm) = polynomials(&c, term, syntax);
            let (la, lm) = polynomials(&l, lens, syntax);
            let (next_area, next_moment) = (format!("area{k}_{t}"), format!("moment{k}_{t}"));
            out.push(Value {
                name: next_area.clone(),
                expr: format!("{area} + ({ta} - {la})"),
                note: None,
            });
            out.push(Value {
                name: next_moment.clone(),
                expr: format!("{moment} + ({tm} - {lm})"),
                note: None,
            });
            (area, moment) = (next_area, next_moment);
            previous = Some(t);
        }
    }
    let three = syntax.number(3.0);
    (out, format!("{moment} / ({three} * {area})"))
}

/// Twice the area and six times the moment of clip `c` at `w` (already capped):
/// `w (a0 + w a1)` and `w (m0 + w (m1 + w m2))`, as `rt::clip_sums` computes them.
fn polynomials<T: Copy>(w: &str, c: &ClipSums<T>, syntax: &impl Syntax<T>) -> (String, String) {
    let l = |v: T| syntax.lit(v);
    (
        format!("{w} * ({} + {w} * {})", l(c.a0), l(c.a1)),
        format!(
            "{w} * ({} + {w} * ({} + {w} * {}))",
            l(c.m0),
            l(c.m1),
            l(c.m2)
        ),
    )
}
