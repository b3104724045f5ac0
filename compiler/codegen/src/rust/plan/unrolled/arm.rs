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
//!   clamp of the degree to `>= 0`, which is the identity on these degrees, with the
//!   lens of a run's first slot, whose previous degree is `0`, clipped at the literal `0`
//!   (`min(0, d)` is `+0` for `d >= +0`, and so is its cap), and with the operations on
//!   exact zeros left out where they cannot change a bit ([`horner`], [`accumulate`]:
//!   compilers cannot fold `c * 0` or `s + x`, which differ for an infinite, NaN or
//!   `-0` operand; here the operands are known to be none of those);
//! - the cap of a slot's degree at its term's top left out where no input of any arm can
//!   raise the degree above the top ([`super::caps`]: `min(w, top)` is then `w`);
//! - where the backend has a pair of lanes (Rust's `f64` modules, `rt::Sums`), each
//!   slot's area and moment sums in its two lanes ([`Type::Sums`], [`lane_sums`]), so
//!   that one operation computes both: the two polynomials get one length by operations
//!   that change no bit, so each lane computes the scalar sum's bits. Written as two
//!   numbers, LLVM paired some of those operations itself and moved the rest between
//!   lanes with shuffles (a third of an arm's instructions); C99 without an intrinsics
//!   header has no such pair, and gcc 12 at `-O2` pairs few of those operations (36
//!   packed against 1 302 scalar ones in the paper's module).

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
    /// The value of `v`, to see which constants are zeros, and of which sign.
    fn real(&self, v: T) -> f64;
    /// The pair of lanes holding the literals `area` and `moment` (a slot's two sums in
    /// one value, [`Type::Sums`]), or `None` when the backend sums a slot's area and moment
    /// as two numbers.
    fn lanes(&mut self, area: &str, moment: &str) -> Option<String>;
}

/// The type of a [`Value`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    /// A number of the module's type.
    Number,
    /// A slot's two sums, twice its area and six times its moment, in one pair of lanes
    /// (the Rust prelude's `Sums`), which every operation takes lane by lane.
    Sums,
}

/// One named value of an arm.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    /// Its name, unique in the arm.
    pub name: String,
    /// Its expression.
    pub expr: String,
    /// Its type.
    pub ty: Type,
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

/// An arm's degrees, grouped so that an emitter can print each output's slot degrees
/// right before the output's value (a shared output's call,
/// [`super::shared`]), which keeps few values alive across the calls.
#[derive(Clone, Debug, PartialEq)]
pub struct Degrees {
    /// Per conjunction `d{i}` and its contribution `v{i}`.
    pub conjunctions: Vec<Value>,
    /// Per output, its slot degrees `w{k}_{t}`, in slot order (none when no slot of the
    /// output can fire in the pair).
    pub slots: Vec<Vec<Value>>,
    /// Per output, the largest of its slot degrees, `m{k}` (positive when a rule fired on
    /// the output; `None` when no slot can fire): the maximum of the contributions
    /// `v{i}` its slots take, folded in the order of `i` whatever the slots, so that the
    /// outputs fed by the same contributions compute the same expression, which the
    /// compilers then compute once (the maximum is order-free on these values, see the
    /// module documentation; the slots' own maxima could not be merged, as `max_num(a, b)`
    /// and `max_num(b, a)` differ for a compiler).
    pub largest: Vec<Option<Value>>,
}

/// The arm's degrees: per conjunction `d{i}` and its contribution `v{i}`, per slot
/// `w{k}_{t}` and per output the largest `m{k}`, over the memberships `a{pos}` and `b{pos}`
/// the emitter has printed.
pub fn degrees<T: Copy>(
    cells: &CellPlan<T>,
    pair: &UnrolledPair,
    syntax: &mut impl Syntax<T>,
) -> Degrees {
    let firings = &cells.pairs[pair.index];
    let groups = conjunctions(firings, syntax);
    let min = syntax.call("min_num");
    let max = syntax.call("max_num");
    let fired = syntax.call(match cells.firing {
        FiringTest::Exact => "fired_or_zero_exact",
        _ => "fired_or_zero",
    });
    let mut conjunctions = Vec::new();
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
        conjunctions.push(Value {
            name: format!("d{i}"),
            expr,
            ty: Type::Number,
            note: Some(format!("rules {}", rules.join(" "))),
        });
        conjunctions.push(Value {
            name: format!("v{i}"),
            expr: format!("{fired}(d{i})"),
            ty: Type::Number,
            note: None,
        });
    }
    let mut outputs = Vec::new();
    let mut largest = Vec::new();
    for (k, slots) in pair.slots.iter().enumerate() {
        let mut values = Vec::new();
        let mut sources = std::collections::BTreeSet::new();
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
            sources.extend(from.iter().copied());
            values.push(Value {
                name: format!("w{k}_{t}"),
                expr: fold(&max, from.iter().map(|i| format!("v{i}"))),
                ty: Type::Number,
                note: None,
            });
        }
        outputs.push(values);
        largest.push((!sources.is_empty()).then(|| Value {
            name: format!("m{k}"),
            expr: fold(&max, sources.iter().map(|i| format!("v{i}"))),
            ty: Type::Number,
            note: None,
        }));
    }
    Degrees {
        conjunctions,
        slots: outputs,
        largest,
    }
}

/// `f(f(x0, x1), x2)…` over `xs` (at least one).
fn fold(f: &str, xs: impl Iterator<Item = String>) -> String {
    xs.reduce(|acc, x| format!("{f}({acc}, {x})"))
        .unwrap_or_default()
}

/// The closed-form centroid of output `k` over the slots `slots` that can fire (ascending
/// terms; `shapes`, the output's exact_pairwise slots), over the slot degrees `w{k}_{t}`:
/// the values per slot, and the centroid's expression. A slot's clip degree is its degree
/// capped at the term's top, or, where `capped` (per term) says no degree exceeds the top
/// ([`super::caps`]), the degree itself. In pairs of lanes where the backend has them
/// ([`lane_sums`]), else as two numbers ([`scalar_sums`]).
pub fn exact_sums<T: Copy>(
    k: usize,
    shapes: &[Slot<T>],
    slots: &[usize],
    capped: &[bool],
    syntax: &mut impl Syntax<T>,
) -> (Vec<Value>, String) {
    match lane_sums(k, shapes, slots, capped, syntax) {
        Some(sums) => sums,
        None => scalar_sums(k, shapes, slots, capped, syntax),
    }
}

/// The clip degree of slot `w{k}_{t}` (see [`exact_sums`]).
fn clip_degree<T: Copy>(
    k: usize,
    t: usize,
    top: T,
    capped: &[bool],
    syntax: &mut impl Syntax<T>,
) -> String {
    if capped.get(t).copied().unwrap_or(true) {
        format!("{}(w{k}_{t}, {})", syntax.call("min_num"), syntax.lit(top))
    } else {
        format!("w{k}_{t}")
    }
}

/// [`exact_sums`] as two numbers per slot: the values `c`, `l`, `area` and `moment`, with
/// the operations on exact zeros left out ([`horner`], [`accumulate`]).
fn scalar_sums<T: Copy>(
    k: usize,
    shapes: &[Slot<T>],
    slots: &[usize],
    capped: &[bool],
    syntax: &mut impl Syntax<T>,
) -> (Vec<Value>, String) {
    let min = syntax.call("min_num");
    let zero = syntax.number(0.0);
    let mut out = Vec::new();
    // The partial sums' names, `None` while a sum is still the literal `+0`.
    let (mut area, mut moment): (Option<String>, Option<String>) = (None, None);
    for run in super::runs(slots) {
        let mut previous: Option<usize> = None;
        for &t in run {
            let (term, lens) = (&shapes[t].term_sums, &shapes[t].lens_sums);
            let c = format!("c{k}_{t}");
            out.push(Value {
                name: c.clone(),
                expr: clip_degree(k, t, term.top, capped, syntax),
                ty: Type::Number,
                note: None,
            });
            let l = match previous {
                Some(p) => {
                    let l = format!("l{k}_{t}");
                    out.push(Value {
                        name: l.clone(),
                        expr: format!("{min}({min}(w{k}_{p}, w{k}_{t}), {})", syntax.lit(lens.top)),
                        ty: Type::Number,
                        note: None,
                    });
                    Some(l)
                }
                None => None,
            };
            // The folds below need the clip degrees finite and not `-0`: a degree is `+0`
            // or a fired one, capped at the top; a top with its sign bit set (none is)
            // would let a clip be `-0`, so its slot keeps every operation.
            let fold = [term.top, lens.top]
                .iter()
                .all(|&v| !syntax.real(v).is_sign_negative());
            let (ta, tm) = polynomials(Some(&c), term, fold, syntax);
            let (la, lm) = polynomials(l.as_deref(), lens, fold, syntax);
            let top = syntax.real(term.top);
            let real: Vec<f64> = [term.a0, term.a1, term.m0, term.m1, term.m2]
                .iter()
                .map(|&v| syntax.real(v))
                .collect();
            let signed = |k: &[f64]| fold && never_negative_zero(top, k);
            for (sum, clip, lens, signed, name) in [
                (
                    &mut area,
                    ta,
                    la,
                    signed(&real[..2]),
                    format!("area{k}_{t}"),
                ),
                (
                    &mut moment,
                    tm,
                    lm,
                    signed(&real[2..]),
                    format!("moment{k}_{t}"),
                ),
            ] {
                let partial = sum.as_deref().unwrap_or(&zero);
                let first = sum.is_none() && signed;
                if let Some(expr) = accumulate(partial, first, &clip, &lens, fold) {
                    out.push(Value {
                        name: name.clone(),
                        expr,
                        ty: Type::Number,
                        note: None,
                    });
                    *sum = Some(name);
                }
            }
            previous = Some(t);
        }
    }
    let three = syntax.number(3.0);
    let [area, moment] = [area, moment].map(|sum| sum.unwrap_or_else(|| zero.clone()));
    (out, format!("{moment} / ({three} * {area})"))
}

/// [`exact_sums`] in pairs of lanes, the backend's [`Type::Sums`]: per slot its clip
/// degree `c` and lens degree `l` in both lanes, then one partial sum `s{k}_{t}` whose
/// lanes are twice the area and six times the moment. Both lanes take the same
/// operations, so each slot's two polynomials are given one length ([`lane_coefficients`]),
/// and a lens is left out only where it is zero in both lanes; each lane then computes
/// what [`scalar_sums`] computes or an operation more that keeps its bits. `None` where
/// the backend has no lanes, or where a top with its sign bit set (none is) lets a clip
/// degree be `-0`, which the scalar form handles.
fn lane_sums<T: Copy>(
    k: usize,
    shapes: &[Slot<T>],
    slots: &[usize],
    capped: &[bool],
    syntax: &mut impl Syntax<T>,
) -> Option<(Vec<Value>, String)> {
    let foldable = slots.iter().all(|&t| {
        [shapes[t].term_sums.top, shapes[t].lens_sums.top]
            .iter()
            .all(|&v| !syntax.real(v).is_sign_negative())
    });
    let zero = syntax.number(0.0);
    let zeros = syntax.lanes(&zero, &zero)?;
    if !foldable {
        return None;
    }
    let mut out = Vec::new();
    let mut sum: Option<String> = None;
    for run in super::runs(slots) {
        let mut previous: Option<usize> = None;
        for &t in run {
            let shape = &shapes[t];
            let change = lane_change(k, t, previous, shape, capped, syntax, &mut out)?;
            let expr = match &sum {
                Some(s) => format!("{s} + {change}"),
                None if lanes_never_negative_zero(&shape.term_sums, syntax) => change,
                None => format!("{zeros} + {change}"),
            };
            let name = format!("s{k}_{t}");
            out.push(Value {
                name: name.clone(),
                expr,
                ty: Type::Sums,
                note: None,
            });
            sum = Some(name);
            previous = Some(t);
        }
    }
    let sum = sum?;
    let (area, moment) = (syntax.call("area"), syntax.call("moment"));
    let three = syntax.number(3.0);
    Some((out, format!("{moment}({sum}) / ({three} * {area}({sum}))")))
}

/// Slot `t`'s values in lanes ([`lane_sums`]), pushed to `out`: its clip degree `c{k}_{t}`
/// and, when it follows slot `previous` in its run and its lens is not zero in both lanes,
/// its lens degree `l{k}_{t}`; returns the slot's change to the partial sum, `clip` or
/// `(clip - lens)`. A lens that is zero in both lanes leaves `sum + clip` (see
/// [`accumulate`]); the first slot of a run has none (its previous degree is `+0`).
fn lane_change<T: Copy>(
    k: usize,
    t: usize,
    previous: Option<usize>,
    shape: &Slot<T>,
    capped: &[bool],
    syntax: &mut impl Syntax<T>,
    out: &mut Vec<Value>,
) -> Option<String> {
    let (term, lens) = (&shape.term_sums, &shape.lens_sums);
    let splat = syntax.call("splat");
    let c = format!("c{k}_{t}");
    out.push(Value {
        name: c.clone(),
        expr: format!("{splat}({})", clip_degree(k, t, term.top, capped, syntax)),
        ty: Type::Sums,
        note: None,
    });
    let clip = lane_horner(&c, term, syntax)?;
    let lens_is_zero = [lens.a0, lens.a1, lens.m0, lens.m1, lens.m2]
        .iter()
        .all(|&v| syntax.real(v) == 0.0);
    let Some(p) = previous.filter(|_| !lens_is_zero) else {
        return Some(clip);
    };
    let min = syntax.call("min_num");
    let l = format!("l{k}_{t}");
    out.push(Value {
        name: l.clone(),
        expr: format!(
            "{splat}({min}({min}(w{k}_{p}, w{k}_{t}), {}))",
            syntax.lit(lens.top)
        ),
        ty: Type::Sums,
        note: None,
    });
    Some(format!("({clip} - {})", lane_horner(&l, lens, syntax)?))
}

/// Whether a sum's first clip `term` is never `-0` in either lane
/// ([`never_negative_zero`] of the area's and of the moment's polynomial), so that the
/// pair of sums may start at the clip instead of `+0 +` it.
fn lanes_never_negative_zero<T: Copy>(term: &ClipSums<T>, syntax: &impl Syntax<T>) -> bool {
    let real = |v: &[T]| v.iter().map(|&x| syntax.real(x)).collect::<Vec<_>>();
    let top = syntax.real(term.top);
    never_negative_zero(top, &real(&[term.a0, term.a1]))
        && never_negative_zero(top, &real(&[term.m0, term.m1, term.m2]))
}

/// `w (k0 + w (k1 + …))` over pairs of lanes, `(area, moment)` coefficients of the clip
/// `c` ([`lane_coefficients`]), at the pair of lanes `w`.
fn lane_horner<T: Copy>(w: &str, c: &ClipSums<T>, syntax: &mut impl Syntax<T>) -> Option<String> {
    let (area, moment) = lane_coefficients(c, syntax);
    let mut pairs = Vec::new();
    for (a, m) in area.iter().zip(&moment) {
        pairs.push(syntax.lanes(a, m)?);
    }
    let (last, rest) = pairs.split_last()?;
    // The innermost operand is a pair's literal; every level above it is a sum.
    let mut acc = last.clone();
    for (i, k) in rest.iter().rev().enumerate() {
        acc = if i == 0 {
            format!("{k} + {w} * {acc}")
        } else {
            format!("{k} + {w} * ({acc})")
        };
    }
    Some(if rest.is_empty() {
        format!("{w} * {acc}")
    } else {
        format!("{w} * ({acc})")
    })
}

/// The literals of the area's and the moment's coefficients of `c`, lowest first, of one
/// length: each without its top coefficients that are zeros over a non-zero one (`w z` is
/// a zero for the degrees `w` here, finite and not `-0`, and `k + z` is `k` for `k != 0`),
/// then the shorter padded with `-0`, which changes no bit (`w · -0` is `-0`, and `k + -0`
/// is `k` for every `k`).
fn lane_coefficients<T: Copy>(
    c: &ClipSums<T>,
    syntax: &impl Syntax<T>,
) -> (Vec<String>, Vec<String>) {
    let trimmed = |k: &[T]| -> Vec<T> {
        let mut n = k.len();
        while n >= 2 && syntax.real(k[n - 1]) == 0.0 && syntax.real(k[n - 2]) != 0.0 {
            n -= 1;
        }
        k[..n].to_vec()
    };
    let (area, moment) = (trimmed(&[c.a0, c.a1]), trimmed(&[c.m0, c.m1, c.m2]));
    let len = area.len().max(moment.len());
    let spell = |k: &[T]| -> Vec<String> {
        let mut out: Vec<String> = k.iter().map(|&v| syntax.lit(v)).collect();
        out.resize(len, syntax.number(-0.0));
        out
    };
    (spell(&area), spell(&moment))
}

/// A clip's polynomial as the code computes it: an expression, or an exact zero whose
/// sign the generator knows (the code then computes nothing).
#[derive(Clone, Debug, PartialEq)]
enum Term {
    /// An expression.
    Expr(String),
    /// A constant: its literal and value.
    Const(String, f64),
}

/// `sum + (clip - lens)`, the next partial sum's expression, or `None` when it is `sum`
/// itself. `sum` is the literal `+0` or a partial sum, which is never `-0` (in
/// round-to-nearest `x + y` is `-0` only for `-0 + -0`, and the sums start at `+0`), so
/// with `fold`: a lens that is a zero of either sign leaves `sum + clip` (`clip - z` is
/// `clip` or, for `clip = -0` and `z = -0`, `+0`, and `sum + ±0` is `sum`), and that is
/// `clip` itself when `sum` is the literal `+0` and `first` says the clip is never `-0`
/// ([`never_negative_zero`]: `+0 + x` is `x` for every other `x`); a clip and lens that
/// are both zeros leave `sum`.
fn accumulate(sum: &str, first: bool, clip: &Term, lens: &Term, fold: bool) -> Option<String> {
    match (clip, lens) {
        (Term::Const(..), Term::Const(..)) if fold => None,
        (Term::Expr(c), Term::Const(..)) if fold && first => Some(c.clone()),
        (Term::Expr(c), Term::Const(..)) if fold => Some(format!("{sum} + {c}")),
        (c, l) => Some(format!("{sum} + ({} - {})", spell(c), spell(l))),
    }
}

/// The coefficients' bounds under which [`never_negative_zero`] holds (powers of two, so
/// that the argument below holds in `f32` as well as in `f64`).
const SMALLEST_LEAD: f64 = 1.0 / 1_048_576.0;

/// See [`SMALLEST_LEAD`].
const LARGEST_COEFFICIENT: f64 = 1_048_576.0;

/// See [`SMALLEST_LEAD`].
const LARGEST_TOP: f64 = 1024.0;

/// Whether a clip's polynomial `w (k0 + w (k1 + …))` ([`horner`]) is never `-0` for a
/// clip degree `w` that is `+0` or in `(0, top]`: so when `k0 >= 2^-20`, every `|k_i| <=
/// 2^20` and `top <= 2^10`. At `w = +0` the inner sum is `k0` (`k0 + ±0`, `k0 != 0`) and
/// the product `+0`. For `w > 0` the inner sum `P` is never `-0` (`k0` is positive), so
/// the product is `-0` only if `P < 0` and `w P` underflows; but `P < 0` needs `w |k1 + …|
/// > k0`, so `w > 2^-20 / (3 · 2^20 · 2^20) > 2^-62`, and a non-zero sum of `k0` and a
/// number of at least its size is at least `2^-20 · 2^-24`, so `|w P| > 2^-106`, a normal
/// number in `f32` and in `f64`.
fn never_negative_zero(top: f64, k: &[f64]) -> bool {
    let Some((&k0, _)) = k.split_first() else {
        return false;
    };
    k0 >= SMALLEST_LEAD
        && k.iter().all(|v| v.abs() <= LARGEST_COEFFICIENT)
        && (0.0..=LARGEST_TOP).contains(&top)
}

/// The code of a [`Term`].
fn spell(t: &Term) -> String {
    match t {
        Term::Expr(e) => e.clone(),
        Term::Const(lit, _) => lit.clone(),
    }
}

/// Twice the area and six times the moment of the clip at `w` (already capped; `None`
/// for the literal `+0`): `w (a0 + w a1)` and `w (m0 + w (m1 + w m2))`, as
/// `rt::clip_sums` computes them, each through [`horner`].
fn polynomials<T: Copy>(
    w: Option<&str>,
    c: &ClipSums<T>,
    fold: bool,
    syntax: &impl Syntax<T>,
) -> (Term, Term) {
    (
        horner(w, &[c.a0, c.a1], fold, syntax),
        horner(w, &[c.m0, c.m1, c.m2], fold, syntax),
    )
}

/// `w (k0 + w (k1 + … w kn))` for a clip degree `w` (`None` for the literal `+0`) that is
/// finite and not `-0`. With `fold`, the operations on zeros are worked out here, in the
/// order the code would do them: `w · z` for a zero `z` is a zero of `z`'s sign (`w` is
/// `+0` or positive and finite), `k + z` is `k` for `k != 0` and for zeros the sum's
/// zero (`-0` only for `-0 + -0`), and `-0 + x` is `x` for every `x`; a degree `+0` makes
/// every product of constants a zero too. Without `fold`, the expression as written.
fn horner<T: Copy>(w: Option<&str>, coeffs: &[T], fold: bool, syntax: &impl Syntax<T>) -> Term {
    let zero_lit = syntax.number(0.0);
    let degree = w.unwrap_or(&zero_lit);
    let constant = |v: T| Term::Const(syntax.lit(v), syntax.real(v));
    let zero = |negative: bool| {
        let v = if negative { -0.0 } else { 0.0 };
        Term::Const(syntax.number(v), v)
    };
    let times = |acc: Term| -> Term {
        match acc {
            Term::Const(_, v) if fold && v == 0.0 => zero(v.is_sign_negative()),
            Term::Const(_, v) if fold && w.is_none() => zero(v.is_sign_negative()),
            Term::Const(lit, _) => Term::Expr(format!("{degree} * {lit}")),
            Term::Expr(e) => Term::Expr(format!("{degree} * ({e})")),
        }
    };
    let Some((&last, rest)) = coeffs.split_last() else {
        return zero(false);
    };
    let mut acc = constant(last);
    for &k in rest.iter().rev() {
        let product = times(acc);
        let k_val = syntax.real(k);
        acc = match product {
            Term::Const(..) if fold && k_val != 0.0 => constant(k),
            Term::Const(_, z) if fold => zero(k_val.is_sign_negative() && z.is_sign_negative()),
            Term::Expr(e) if fold && k_val == 0.0 && k_val.is_sign_negative() => Term::Expr(e),
            p => Term::Expr(format!("{} + {}", syntax.lit(k), spell(&p))),
        };
    }
    times(acc)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clip polynomials `w (k0 + w k1)` and `w (k0 + w (k1 + w k2))` at `w`.
    fn clip(k: &[f64], w: f64) -> f64 {
        let inner = k.iter().skip(1).rev().fold(None, |acc: Option<f64>, &c| {
            Some(match acc {
                None => c,
                Some(a) => c + w * a,
            })
        });
        w * inner.map_or(k[0], |i| k[0] + w * i)
    }

    /// Where [`never_negative_zero`] holds, `+0 + clip` has the bits of `clip` for clip
    /// degrees `+0`, tiny, the firing tolerance and across `(0, top]`, and where the
    /// first coefficient is negative the sum's first `+0 +` is kept, since the clip at
    /// `w = +0` is `-0`.
    #[test]
    fn a_first_clip_with_a_positive_lead_is_never_negative_zero() {
        let sets: [&[f64]; 5] = [
            &[0.6666666666666665, -0.33333333333333326],
            &[1.3333333333333333, -0.6666666666666666],
            &[1.3333333333333328, -0.6666666666666664, 1e-17],
            &[SMALLEST_LEAD, -LARGEST_COEFFICIENT, LARGEST_COEFFICIENT],
            &[3.0, -7.0, 2.5],
        ];
        let mut state: u64 = 7;
        for k in sets {
            assert!(never_negative_zero(1.0, k), "{k:?}");
            let mut degrees = vec![0.0, 5e-324, 1e-300, 1e-6, 1.0];
            degrees.extend((0..2000).map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                (state >> 11) as f64 / (1u64 << 53) as f64
            }));
            for w in degrees {
                let c = clip(k, w);
                assert_eq!((0.0 + c).to_bits(), c.to_bits(), "{k:?} at {w:e}");
            }
        }
        let negative = [-1.6666666666666663, 0.6666666666666666, 0.11111111111111106];
        assert!(!never_negative_zero(1.0, &negative));
        assert!(clip(&negative, 0.0).is_sign_negative());
        assert!(!never_negative_zero(1.0, &[0.0, 1.0]));
        assert!(!never_negative_zero(1.0, &[1e-9, 1.0]));
        assert!(!never_negative_zero(1.0, &[1.0, 1e9]));
        assert!(!never_negative_zero(2048.0, &[1.0, 1.0]));
        assert!(!never_negative_zero(1.0, &[]));
    }

    /// Literals as Rust's `{:?}`, pairs as `(area, moment)`.
    struct Plain;

    impl Syntax<f64> for Plain {
        fn lit(&self, v: f64) -> String {
            format!("{v:?}")
        }
        fn number(&self, v: f64) -> String {
            format!("{v:?}")
        }
        fn call(&mut self, name: &'static str) -> String {
            name.to_string()
        }
        fn real(&self, v: f64) -> f64 {
            v
        }
        fn lanes(&mut self, area: &str, moment: &str) -> Option<String> {
            Some(format!("({area}, {moment})"))
        }
    }

    /// The lanes' coefficients have one length, and Horner's rule over them gives each
    /// lane the engine's bits (`w (a0 + w a1)`, `w (m0 + w (m1 + w m2))`) at clip degrees
    /// `+0`, tiny, the firing tolerance and across `(0, 1]`, with top coefficients that are
    /// zeros of either sign, over zeros or not.
    #[test]
    fn lane_coefficients_keep_the_engines_bits() {
        let z = [0.0, -0.0];
        let mut sets = vec![
            (
                [0.6666666666666665, -0.33333333333333326],
                [-1.6666666666666663, 0.6666666666666666, 0.11111111111111106],
            ),
            (
                [1.3333333333333335, -0.6666666666666667],
                [-1.3333333333333335, 0.6666666666666667, 0.0],
            ),
        ];
        for a1 in z {
            for m1 in [z[0], z[1], 0.5] {
                for m2 in z {
                    sets.push(([1.5, a1], [0.25, m1, m2]));
                    sets.push(([0.0, a1], [-0.0, m1, m2]));
                }
            }
        }
        let parse = |v: &[String]| -> Vec<f64> { v.iter().map(|s| s.parse().unwrap()).collect() };
        let horner = |k: &[f64], w: f64| {
            w * k
                .iter()
                .rev()
                .copied()
                .reduce(|acc, c| c + w * acc)
                .unwrap()
        };
        let mut state: u64 = 11;
        let mut degrees = vec![0.0, 5e-324, 1e-300, 1e-6, 1.0];
        degrees.extend((0..500).map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }));
        for (a, m) in sets {
            let c = ClipSums {
                top: 1.0,
                a0: a[0],
                a1: a[1],
                m0: m[0],
                m1: m[1],
                m2: m[2],
            };
            let (la, lm) = lane_coefficients(&c, &Plain);
            assert_eq!(la.len(), lm.len(), "{a:?} {m:?}");
            let (la, lm) = (parse(&la), parse(&lm));
            for &w in &degrees {
                let want = (w * (a[0] + w * a[1]), w * (m[0] + w * (m[1] + w * m[2])));
                assert_eq!(
                    horner(&la, w).to_bits(),
                    want.0.to_bits(),
                    "area {a:?} as {la:?} at {w:e}"
                );
                assert_eq!(
                    horner(&lm, w).to_bits(),
                    want.1.to_bits(),
                    "moment {m:?} as {lm:?} at {w:e}"
                );
            }
        }
        // A zero top coefficient over a non-zero one goes; the shorter lane gets `-0`.
        let c = ClipSums {
            top: 1.0,
            a0: 1.0,
            a1: 2.0,
            m0: 3.0,
            m1: 4.0,
            m2: 0.0,
        };
        assert_eq!(
            lane_coefficients(&c, &Plain),
            (
                vec!["1.0".into(), "2.0".into()],
                vec!["3.0".into(), "4.0".into()]
            )
        );
        let c = ClipSums { m2: 5.0, ..c };
        assert_eq!(lane_coefficients(&c, &Plain).0, vec!["1.0", "2.0", "-0.0"]);
    }
}
