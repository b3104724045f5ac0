//! The in-process model of a generated `evaluate`: the plan run through the number type's
//! prelude helpers in the order the emitted code calls them (see [`super::emit`]).

use super::arith::Arith;
use super::plan::{Cond, Method, Plan, PlanHedge, Shape, TsValue};
use fcl_runtime::fuzzy::{SNorm, TNorm};

/// Buffers of one evaluation, reused from call to call so that measuring the stated
/// bound over many points does not allocate per point.
#[derive(Clone, Debug)]
pub struct Scratch<A: Arith> {
    x: Vec<A::T>,
    m: Vec<Vec<A::T>>,
    w: Vec<Vec<A::T>>,
    sums: Vec<A::Sums>,
    fired: Vec<bool>,
    y: Vec<A::T>,
    vertices: Vec<(A::T, A::T)>,
    spans: Vec<A::Span>,
}

impl<A: Arith> Default for Scratch<A> {
    fn default() -> Self {
        Scratch {
            x: Vec::new(),
            m: Vec::new(),
            w: Vec::new(),
            sums: Vec::new(),
            fired: Vec::new(),
            y: Vec::new(),
            vertices: Vec::new(),
            spans: Vec::new(),
        }
    }
}

/// The memberships of every input term, as the generated code computes them first,
/// into `m` (one row per input).
fn memberships_into<A: Arith>(plan: &Plan<A::T>, x: &[A::T], m: &mut Vec<Vec<A::T>>) {
    m.resize_with(plan.inputs.len(), Vec::new);
    for ((v, &x), row) in plan.inputs.iter().zip(x).zip(m.iter_mut()) {
        row.clear();
        row.extend(v.terms.iter().map(|t| {
            let mu = match &t.shape {
                Shape::Triangle(a, b, c) => A::triangle(x, *a, *b, *c),
                Shape::Trapezoid(a, b, c, d) => A::trapezoid(x, *a, *b, *c, *d),
                Shape::Rectangle(s, e) => A::rectangle(x, *s, *e),
                Shape::Ramp(s, e) => A::ramp(x, *s, *e),
                Shape::Discrete(p) => A::discrete(x, p),
            };
            match t.height {
                Some(h) => A::t_prod(h, mu),
                None => mu,
            }
        }));
    }
}

fn degree<A: Arith>(m: &[Vec<A::T>], c: &Cond) -> A::T {
    match c {
        Cond::Is {
            input,
            term,
            hedges,
        } => hedges
            .iter()
            .rev()
            .fold(m[*input][*term], |acc, h| match h {
                PlanHedge::Not => A::h_not(acc),
                PlanHedge::Very => A::h_very(acc),
            }),
        Cond::And(norm, l, r) => {
            let (a, b) = (degree::<A>(m, l), degree::<A>(m, r));
            match norm {
                TNorm::AlgebraicProduct => A::t_prod(a, b),
                _ => A::t_min(a, b),
            }
        }
        Cond::Or(norm, l, r) => {
            let (a, b) = (degree::<A>(m, l), degree::<A>(m, r));
            match norm {
                SNorm::AlgebraicSum => A::s_asum(a, b),
                _ => A::s_max(a, b),
            }
        }
        Cond::Not(e) => A::h_not(degree::<A>(m, e)),
    }
}

/// A Takagi-Sugeno value at the (clamped) inputs `x`.
fn ts_value<A: Arith>(v: &TsValue<A::T>, x: &[A::T], one: A::T) -> A::T {
    match v {
        TsValue::Constant(c) => *c,
        TsValue::Linear(cs, c) => {
            let acc = cs
                .iter()
                .zip(x)
                .fold(A::zero(), |acc, (&c, &x)| A::linear(acc, c, x));
            match c {
                Some(c) => A::linear(acc, one, *c),
                None => acc,
            }
        }
    }
}

/// Evaluates the plan on internal values, as the generated `evaluate` does between its
/// input and output conversions; the outputs replace the contents of `out`.
pub fn evaluate_into<A: Arith>(
    plan: &Plan<A::T>,
    input: &[A::T],
    one: A::T,
    s: &mut Scratch<A>,
    out: &mut Vec<A::T>,
) {
    s.x.clear();
    s.x.extend(plan.inputs.iter().zip(input).map(|(v, &x)| {
        if v.clamp {
            A::bound(x, v.min, v.max)
        } else {
            x
        }
    }));
    memberships_into::<A>(plan, &s.x, &mut s.m);
    let (m, x) = (&s.m, &s.x);
    s.w.resize_with(plan.outputs.len(), Vec::new);
    for (o, w) in plan.outputs.iter().zip(s.w.iter_mut()) {
        w.clear();
        match &o.method {
            Method::Centroid { rows, .. } => w.resize(rows.len(), A::zero()),
            Method::ExactCentroid { polylines, .. } => w.resize(polylines.len(), A::zero()),
            Method::Weighted { .. } => {}
        }
    }
    s.sums.clear();
    s.sums.resize(plan.outputs.len(), A::zero_sums());
    s.fired.clear();
    s.fired.resize(plan.outputs.len(), false);
    let (w, sums, fired) = (&mut s.w, &mut s.sums, &mut s.fired);
    for rule in &plan.rules {
        if let Some((i, t)) = rule.guard
            && m[i][t] == A::zero()
        {
            continue;
        }
        let mut d = degree::<A>(m, &rule.cond);
        if let Some(weight) = rule.weight {
            d = A::t_prod(weight, d);
        }
        if !A::fires(d) {
            continue;
        }
        for &(o, t) in &rule.consequents {
            fired[o] = true;
            match &plan.outputs[o].method {
                Method::Centroid { .. } | Method::ExactCentroid { .. } => {
                    w[o][t] = A::s_max(w[o][t], d);
                }
                Method::Weighted { values, .. } => {
                    A::weigh(&mut sums[o], d, ts_value::<A>(&values[t], x, one));
                }
            }
        }
    }
    out.clear();
    for (o, output) in plan.outputs.iter().enumerate() {
        let y = if !fired[o] {
            output.default
        } else {
            match &output.method {
                Method::Centroid {
                    implication,
                    xs,
                    rows,
                } => {
                    let y = &mut s.y;
                    y.clear();
                    y.resize(xs.len(), A::zero());
                    let (mut lo, mut hi) = (xs.len(), 0);
                    for (t, row) in rows.iter().enumerate() {
                        let Some(row) = row else { continue };
                        if !A::positive(w[o][t]) {
                            continue;
                        }
                        let end = row.start + row.values.len();
                        let ys = &mut y[row.start..end];
                        match implication {
                            TNorm::AlgebraicProduct => A::imply_prod(ys, &row.values, w[o][t]),
                            _ => A::imply_min(ys, &row.values, w[o][t]),
                        }
                        lo = lo.min(row.start);
                        hi = hi.max(end);
                    }
                    A::centroid(y, xs, lo, hi, output.default)
                }
                Method::ExactCentroid {
                    implication,
                    polylines,
                    capacity,
                } => {
                    // Fixed-size buffers, as the generated code declares them.
                    let (buf, spans) = (&mut s.vertices, &mut s.spans);
                    buf.clear();
                    buf.resize(*capacity, (A::zero(), A::zero()));
                    spans.clear();
                    spans.resize(polylines.len(), A::EMPTY_SPAN);
                    let (mut len, mut n) = (0, 0);
                    for (t, poly) in polylines.iter().enumerate() {
                        let Some(poly) = poly else { continue };
                        if !A::positive(w[o][t]) {
                            continue;
                        }
                        match implication {
                            TNorm::AlgebraicProduct => {
                                A::imply_prod_exact(poly, w[o][t], buf, &mut len, spans, &mut n);
                            }
                            _ => A::imply_min_exact(poly, w[o][t], buf, &mut len, spans, &mut n),
                        }
                    }
                    A::exact_centroid(buf, spans, n)
                }
                Method::Weighted { average: true, .. } => A::weighted_average(sums[o]),
                Method::Weighted { average: false, .. } => A::weighted_sum(sums[o]),
            }
        };
        out.push(if output.clamp {
            A::bound(y, output.min, output.max)
        } else {
            y
        });
    }
}
