//! The in-process model of a generated `evaluate`: the plan run through the number type's
//! prelude helpers in the order the emitted code calls them (see [`super::emit`]).
//!
//! The bound measurement evaluates the model on about 120 000 points, so the plan is
//! specialised once into flat arrays ([`Specialised`]): memberships in one row, rules in
//! the emitter's guard groups with flat membership and activation indices, the common
//! conditions (one proposition, or a conjunction of two, without hedges) as their own
//! cases. Evaluating walks those arrays with reused buffers and allocates nothing.

use super::arith::Arith;
use super::plan::cells::CellForm;
use super::plan::sampled::runs::{Piece, RunTables, pieces, run_tables};
use super::plan::sampled::sampled_output;
use super::plan::unrolled::unrolled_pairs;
use super::plan::{Cond, FiringTest, Method, Plan, PlanHedge, Shape, TsValue};
use fcl_runtime::fuzzy::{SNorm, TNorm};

/// A rule's condition over the flat membership row.
#[derive(Clone, Debug)]
enum Condition {
    /// One proposition without hedges: the membership itself.
    Is(usize),
    /// `t_min` of two propositions without hedges.
    Min(usize, usize),
    /// `t_prod` of two propositions without hedges.
    Prod(usize, usize),
    /// Anything else, walked as the plan's tree.
    Tree(Cond),
}

/// One rule, flat.
#[derive(Clone, Debug)]
struct Rule<T> {
    condition: Condition,
    /// The plan rule's firing test.
    firing: FiringTest,
    weight: Option<T>,
    /// Range of [`Specialised::consequents`].
    consequents: std::ops::Range<usize>,
}

/// Consecutive rules under one guard, as the emitter prints them under one `if`.
#[derive(Clone, Debug)]
struct Group {
    /// The flat membership whose zero skips the group.
    guard: Option<usize>,
    /// Range of [`Specialised::rules`].
    rules: std::ops::Range<usize>,
}

/// One consequent: the output, the term, and the flat index of its activation.
#[derive(Clone, Copy, Debug)]
struct Consequent {
    output: usize,
    term: usize,
    activation: usize,
}

/// A plan specialised for repeated evaluation in-process.
#[derive(Clone, Debug)]
pub struct Specialised<T> {
    plan: Plan<T>,
    /// Per input, the start of its memberships in the flat row.
    offsets: Vec<usize>,
    groups: Vec<Group>,
    rules: Vec<Rule<T>>,
    consequents: Vec<Consequent>,
    /// Per output, the start of its term activations in the flat activation row.
    activation_offsets: Vec<usize>,
    activations: usize,
    /// The unrolled per-cell path's pairs, when the plan has one (`--unroll`).
    unrolled: Option<Box<UnrolledPairs<T>>>,
}

/// Where the unrolled code answers (the pairs of wide cells) and what its sampled
/// centroids read: the model sums a point's samples lane-wise there
/// ([`super::plan::sampled`]), as the unrolled code does.
#[derive(Clone, Debug)]
struct UnrolledPairs<T> {
    /// The two inputs, in the plan's axis order.
    inputs: [usize; 2],
    /// Their cell breaks.
    breaks: [Vec<T>; 2],
    /// Cells of the second input.
    cells1: usize,
    /// By pair index, whether the pair has its own code.
    own_code: Vec<bool>,
    /// Per output, the sample positions padded to whole groups of four (`None` for an
    /// output that the unrolled code does not sum lane-wise).
    positions: Vec<Option<Vec<T>>>,
    /// Per output, the closed-form runs' tables (beside `positions`).
    runs: Vec<Option<RunTables<T>>>,
    /// By pair index, then output, the pieces the pair's code sums (empty for a pair
    /// without its own code or an output without lane-wise sums).
    pieces: Vec<Vec<Vec<Piece<T>>>>,
}

impl<T: Copy + Default> UnrolledPairs<T> {
    /// The unrolled pairs of `plan`, if its per-cell plan is in that form (positions padded
    /// with `T::default()`, the number types' zero).
    fn of<A: Arith<T = T>>(plan: &Plan<T>) -> Option<UnrolledPairs<T>> {
        let zero = T::default();
        let cells = plan.cells.as_deref()?;
        if cells.form != CellForm::Unrolled {
            return None;
        }
        let runs: Vec<Option<RunTables<T>>> = plan
            .outputs
            .iter()
            .map(|o| {
                let s = sampled_output(&o.method, zero)?;
                let Method::Centroid { xs, .. } = &o.method else {
                    return None;
                };
                Some(run_tables::<A>(&s, xs))
            })
            .collect();
        let mut own_code = vec![false; cells.pairs.len()];
        let mut pair_pieces = vec![Vec::new(); cells.pairs.len()];
        for p in unrolled_pairs(cells, plan.outputs.len()) {
            own_code[p.index] = true;
            pair_pieces[p.index] = plan
                .outputs
                .iter()
                .zip(&runs)
                .enumerate()
                .map(|(k, (o, r))| match (sampled_output(&o.method, zero), r) {
                    (Some(s), Some(r)) => pieces::<A>(&s, r, &p.slots[k]),
                    _ => Vec::new(),
                })
                .collect();
        }
        let positions = plan
            .outputs
            .iter()
            .map(|o| {
                let s = sampled_output(&o.method, zero)?;
                let Method::Centroid { xs, .. } = &o.method else {
                    return None;
                };
                Some(s.padded_positions.unwrap_or_else(|| xs.clone()))
            })
            .collect();
        Some(UnrolledPairs {
            inputs: [cells.axes[0].input, cells.axes[1].input],
            breaks: [cells.axes[0].breaks.clone(), cells.axes[1].breaks.clone()],
            cells1: cells.axes[1].listed.len(),
            own_code,
            positions,
            runs,
            pieces: pair_pieces,
        })
    }
}

fn proposition(c: &Cond, offsets: &[usize]) -> Option<usize> {
    match c {
        Cond::Is {
            input,
            term,
            hedges,
        } if hedges.is_empty() => Some(offsets[*input] + term),
        _ => None,
    }
}

impl<T: Copy + Default> Specialised<T> {
    /// Specialises a (quantised) plan, for the arithmetic `A`.
    pub fn new<A: Arith<T = T>>(plan: Plan<T>) -> Specialised<T> {
        let mut offsets = Vec::with_capacity(plan.inputs.len());
        let mut memberships = 0;
        for v in &plan.inputs {
            offsets.push(memberships);
            memberships += v.terms.len();
        }
        let mut activation_offsets = Vec::with_capacity(plan.outputs.len());
        let mut activations = 0;
        for o in &plan.outputs {
            activation_offsets.push(activations);
            activations += match &o.method {
                Method::Centroid { rows, .. } => rows.len(),
                Method::ExactCentroid { polylines, .. } => polylines.len(),
                Method::FixedExact(c) => c.terms.len(),
                Method::Weighted { .. } => 0,
            };
        }
        let (mut groups, mut rules, mut consequents) =
            (Vec::<Group>::new(), Vec::new(), Vec::new());
        for r in &plan.rules {
            let condition = match (&r.cond, proposition(&r.cond, &offsets)) {
                (_, Some(a)) => Condition::Is(a),
                (Cond::And(norm, l, rr), None) => {
                    match (proposition(l, &offsets), proposition(rr, &offsets)) {
                        (Some(a), Some(b)) if *norm == TNorm::AlgebraicProduct => {
                            Condition::Prod(a, b)
                        }
                        (Some(a), Some(b)) => Condition::Min(a, b),
                        _ => Condition::Tree(r.cond.clone()),
                    }
                }
                (c, None) => Condition::Tree(c.clone()),
            };
            let start = consequents.len();
            consequents.extend(r.consequents.iter().map(|&(output, term)| Consequent {
                output,
                term,
                activation: activation_offsets[output] + term,
            }));
            let guard = r.guard.map(|(i, t)| offsets[i] + t);
            let k = rules.len();
            rules.push(Rule {
                condition,
                firing: r.firing,
                weight: r.weight,
                consequents: start..consequents.len(),
            });
            match groups.last_mut() {
                Some(g) if guard.is_some() && g.guard == guard => g.rules.end = k + 1,
                _ => groups.push(Group {
                    guard,
                    rules: k..k + 1,
                }),
            }
        }
        Specialised {
            offsets,
            groups,
            rules,
            consequents,
            activation_offsets,
            activations,
            unrolled: UnrolledPairs::of::<A>(&plan).map(Box::new),
            plan,
        }
    }

    /// The plan it was specialised from.
    pub fn plan(&self) -> &Plan<T> {
        &self.plan
    }
}

/// Buffers of one evaluation, reused from call to call so that measuring the stated
/// bound over many points does not allocate per point.
#[derive(Clone, Debug)]
pub struct Scratch<A: Arith> {
    x: Vec<A::T>,
    m: Vec<A::T>,
    w: Vec<A::T>,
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
/// into the flat row `m`.
fn memberships_into<A: Arith>(s: &Specialised<A::T>, x: &[A::T], m: &mut Vec<A::T>) {
    m.clear();
    for (v, &x) in s.plan.inputs.iter().zip(x) {
        m.extend(v.terms.iter().map(|t| {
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

fn degree<A: Arith>(m: &[A::T], offsets: &[usize], c: &Cond) -> A::T {
    match c {
        Cond::Is {
            input,
            term,
            hedges,
        } => hedges
            .iter()
            .rev()
            .fold(m[offsets[*input] + term], |acc, h| match h {
                PlanHedge::Not => A::h_not(acc),
                PlanHedge::Very => A::h_very(acc),
            }),
        Cond::And(norm, l, r) => {
            let (a, b) = (degree::<A>(m, offsets, l), degree::<A>(m, offsets, r));
            match norm {
                TNorm::AlgebraicProduct => A::t_prod(a, b),
                _ => A::t_min(a, b),
            }
        }
        Cond::Or(norm, l, r) => {
            let (a, b) = (degree::<A>(m, offsets, l), degree::<A>(m, offsets, r));
            match norm {
                SNorm::AlgebraicSum => A::s_asum(a, b),
                _ => A::s_max(a, b),
            }
        }
        Cond::Not(e) => A::h_not(degree::<A>(m, offsets, e)),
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

/// Evaluates the specialised plan on internal values, as the generated `evaluate` does
/// between its input and output conversions; the outputs replace the contents of `out`.
pub fn evaluate_into<A: Arith>(
    sp: &Specialised<A::T>,
    input: &[A::T],
    one: A::T,
    s: &mut Scratch<A>,
    out: &mut Vec<A::T>,
) {
    let plan = &sp.plan;
    s.x.clear();
    s.x.extend(plan.inputs.iter().zip(input).map(|(v, &x)| {
        if v.clamp {
            A::bound(x, v.min, v.max)
        } else {
            x
        }
    }));
    memberships_into::<A>(sp, &s.x, &mut s.m);
    let unrolled = unrolled_pair::<A>(sp, &s.x);
    fire::<A>(sp, one, s);
    out.clear();
    for (o, output) in plan.outputs.iter().enumerate() {
        let y = if s.fired[o] {
            defuzzify::<A>(sp, o, unrolled, s)
        } else {
            output.default
        };
        out.push(if output.clamp {
            A::bound(y, output.min, output.max)
        } else {
            y
        });
    }
}

/// The unrolled code's pair for inputs `x` (and its pair index), when it answers for
/// them: both of its inputs not NaN, in a pair of wide cells.
fn unrolled_pair<'a, A: Arith>(
    sp: &'a Specialised<A::T>,
    x: &[A::T],
) -> Option<(&'a UnrolledPairs<A::T>, usize)> {
    sp.unrolled.as_deref().and_then(|u| {
        let [a, b] = u.inputs.map(|i| x[i]);
        #[allow(clippy::eq_op, reason = "NaN is the one value unequal to itself")]
        let numbers = a == a && b == b;
        let pair = A::cell_of(a, &u.breaks[0]) * u.cells1 + A::cell_of(b, &u.breaks[1]);
        (numbers && u.own_code.get(pair).copied().unwrap_or(false)).then_some((u, pair))
    })
}

/// Fires the rules on the memberships `s.m` of the inputs `s.x`: each output's term
/// activations (`s.w`, maxima) or weighted sums (`s.sums`), and whether any rule fired
/// on it (`s.fired`).
fn fire<A: Arith>(sp: &Specialised<A::T>, one: A::T, s: &mut Scratch<A>) {
    let plan = &sp.plan;
    s.w.clear();
    s.w.resize(sp.activations, A::zero());
    s.sums.clear();
    s.sums.resize(plan.outputs.len(), A::zero_sums());
    s.fired.clear();
    s.fired.resize(plan.outputs.len(), false);
    let (m, x) = (&s.m, &s.x);
    let (w, sums, fired) = (&mut s.w, &mut s.sums, &mut s.fired);
    for g in &sp.groups {
        if let Some(k) = g.guard
            && m[k] == A::zero()
        {
            continue;
        }
        for rule in &sp.rules[g.rules.clone()] {
            let mut d = match &rule.condition {
                Condition::Is(a) => m[*a],
                Condition::Min(a, b) => A::t_min(m[*a], m[*b]),
                Condition::Prod(a, b) => A::t_prod(m[*a], m[*b]),
                Condition::Tree(c) => degree::<A>(m, &sp.offsets, c),
            };
            if let Some(weight) = rule.weight {
                d = A::t_prod(weight, d);
            }
            if !A::fires(rule.firing, d) {
                continue;
            }
            for c in &sp.consequents[rule.consequents.clone()] {
                fired[c.output] = true;
                match &plan.outputs[c.output].method {
                    Method::Centroid { .. }
                    | Method::ExactCentroid { .. }
                    | Method::FixedExact(_) => {
                        w[c.activation] = A::s_max(w[c.activation], d);
                    }
                    Method::Weighted { values, .. } => {
                        A::weigh(
                            &mut sums[c.output],
                            d,
                            ts_value::<A>(&values[c.term], x, one),
                        );
                    }
                }
            }
        }
    }
}

/// Output `o`'s value from its activations or sums in `s`, by its defuzzifier (some rule
/// fired on it); `unrolled` is the unrolled code's pair, whose sampled centroids are
/// summed lane-wise as that code sums them.
fn defuzzify<A: Arith>(
    sp: &Specialised<A::T>,
    o: usize,
    unrolled: Option<(&UnrolledPairs<A::T>, usize)>,
    s: &mut Scratch<A>,
) -> A::T {
    let output = &sp.plan.outputs[o];
    let w = &s.w[sp.activation_offsets[o]..];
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
                if !A::positive(w[t]) {
                    continue;
                }
                let end = row.start + row.values.len();
                let ys = &mut y[row.start..end];
                match implication {
                    TNorm::AlgebraicProduct => A::imply_prod(ys, &row.values, w[t]),
                    _ => A::imply_min(ys, &row.values, w[t]),
                }
                lo = lo.min(row.start);
                hi = hi.max(end);
            }
            let lanes = unrolled.and_then(|(u, pair)| {
                Some((
                    u.positions[o].as_deref()?,
                    u.runs[o].as_ref()?,
                    &u.pieces[pair][o],
                ))
            });
            match lanes {
                Some((positions, runs, pieces)) => {
                    y.resize(positions.len(), A::zero());
                    A::pieces_centroid(y, positions, w, pieces, runs)
                }
                None => A::centroid(y, xs, lo, hi, output.default),
            }
        }
        Method::ExactCentroid {
            pairwise: Some(shapes),
            ..
        } => {
            // The closed form: every term in order (inactive ones have degree 0).
            let (mut sums, mut previous) = ((A::zero(), A::zero()), A::zero());
            for (t, slot) in shapes.iter().enumerate() {
                A::pairwise_term(&mut sums, &mut previous, w[t], slot);
            }
            A::pairwise_centroid(sums)
        }
        Method::ExactCentroid {
            implication,
            polylines,
            capacity,
            chain,
            pairwise: None,
        } => {
            let exact = ExactSweep {
                implication: *implication,
                polylines,
                capacity: *capacity,
                chain: *chain,
            };
            exact.centroid::<A>(w, &mut s.vertices, &mut s.spans)
        }
        Method::FixedExact(c) => A::fixed_exact(c, &w[..c.terms.len()], output.default),
        Method::Weighted { average: true, .. } => A::weighted_average(s.sums[o]),
        Method::Weighted { average: false, .. } => A::weighted_sum(s.sums[o]),
    }
}

/// An analytic centroid by its polylines (not the pairwise closed form), as the generated
/// code runs it: the activated terms' polylines implied into fixed-size buffers, then
/// integrated over their breakpoints.
struct ExactSweep<'a, T> {
    /// Minimum clips, product scales.
    implication: TNorm,
    /// Per term, its polyline over the output range, `None` when the term is zero
    /// throughout.
    polylines: &'a [Option<Vec<(T, T)>>],
    /// The size of the vertex buffer (the most vertices the implied polylines can have).
    capacity: usize,
    /// Whether the terms overlap only their neighbours, so the integration runs over the
    /// chain of consecutive pairs instead of sweeping all activated terms at once.
    chain: bool,
}

impl<T: Copy> ExactSweep<'_, T> {
    /// The centroid for activations `w`, in the scratch buffers `buf` and `spans`.
    fn centroid<A: Arith<T = T>>(
        &self,
        w: &[T],
        buf: &mut Vec<(T, T)>,
        spans: &mut Vec<A::Span>,
    ) -> T {
        // Fixed-size buffers, as the generated code declares them.
        buf.clear();
        buf.resize(self.capacity, (A::zero(), A::zero()));
        spans.clear();
        spans.resize(self.polylines.len(), A::EMPTY_SPAN);
        let (mut len, mut n) = (0, 0);
        for (t, poly) in self.polylines.iter().enumerate() {
            let Some(poly) = poly else { continue };
            if !A::positive(w[t]) {
                continue;
            }
            match self.implication {
                TNorm::AlgebraicProduct => {
                    A::imply_prod_exact(poly, w[t], buf, &mut len, spans, &mut n);
                }
                _ => A::imply_min_exact(poly, w[t], buf, &mut len, spans, &mut n),
            }
        }
        if self.chain {
            A::exact_centroid_chain(buf, spans, n)
        } else {
            A::exact_centroid(buf, spans, n)
        }
    }
}
