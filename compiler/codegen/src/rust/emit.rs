//! Prints a plan as a self-contained Rust module: consts, one straight-line `evaluate`,
//! one centroid function per integral output, and the number type's prelude.
//!
//! The statements mirror [`super::model::evaluate`] call for call. Rules are unrolled;
//! consecutive rules that share a guard (a proposition whose zero makes them all zero)
//! sit under one `if`, so only rules that can fire are visited, and a centroid samples
//! only the terms that were activated, over their non-zero samples.

pub(crate) mod cells;
pub mod fixed_exact;
mod sampled;
mod unrolled;

use std::fmt::Write;

use super::arith::Arith;
use super::plan::cells::CellForm;
use super::plan::{Cond, InputTerm, Method, Plan, PlanHedge, Shape, TsValue};
use fcl_runtime::fuzzy::exact_pairwise::ClipSums;
use fcl_runtime::fuzzy::{SNorm, TNorm};

/// How the module's inputs and outputs are represented, around the internal type.
#[derive(Clone, Debug)]
pub enum Io {
    /// The internal type itself (`f32`, `f64`, Q16.16 `i32`).
    Direct,
    /// `i16` q15 with a power-of-two scale per variable: `real = q · 2^(e − 15)`.
    Q15 {
        /// Per input, the exponent `e`.
        inputs: Vec<i32>,
        /// Per output, the exponent `e`.
        outputs: Vec<i32>,
    },
}

impl Io {
    /// A range end as the module's interface constant (of type `Num`, as `evaluate` takes
    /// it): the internal literal, or for q15 the code at variable `k`'s exponent, rounded
    /// and saturated.
    pub fn range_literal<A: Arith>(&self, v: A::T, input: bool, k: usize) -> String {
        match self {
            Io::Direct => A::literal(v),
            Io::Q15 { inputs, outputs } => {
                let e = if input { inputs[k] } else { outputs[k] };
                let q = (A::real(v) * 2f64.powi(15 - e)).round();
                format!(
                    "{}",
                    q.clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i32
                )
            }
        }
    }

    /// The fixed-point modules' conversions between `f32` and `Num` (`input_from_f32`,
    /// `output_to_f32`), shared by both strategies' emitters; nothing for float modules,
    /// whose `Num` is already a float.
    pub fn write_conversions<A: Arith>(&self, o: &mut String, n: usize, m: usize) {
        if A::TYPE != "i32" {
            return;
        }
        let scales = |e: &[i32]| {
            e.iter()
                .map(|&e| format!("{:?}", 2f32.powi(15 - e)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (ins, outs) = match self {
            Io::Q15 { inputs, outputs } => (scales(inputs), scales(outputs)),
            Io::Direct => (vec!["65536.0"; n].join(", "), vec!["65536.0"; m].join(", ")),
        };
        let _ = writeln!(o, "/// Per input, interface units per real unit.");
        let _ = writeln!(o, "const IN_SCALE: [f32; {n}] = [{ins}];");
        let _ = writeln!(o, "/// Per output, interface units per real unit.");
        let _ = writeln!(o, "const OUT_SCALE: [f32; {m}] = [{outs}];");
        let _ = writeln!(
            o,
            "/// A real value of input `i` as the `Num` that `evaluate` takes: rounded to nearest"
        );
        let _ = writeln!(
            o,
            "/// and saturated; NaN gives 0, and so does an index out of range."
        );
        let _ = writeln!(o, "pub fn input_from_f32(i: usize, v: f32) -> Num {{");
        let _ = writeln!(
            o,
            "    let Some(&scale) = IN_SCALE.get(i) else {{ return 0 }};"
        );
        let _ = writeln!(o, "    let s = v * scale;");
        let _ = writeln!(
            o,
            "    // `as` saturates and maps NaN to 0.\n    (if s >= 0.0 {{ s + 0.5 }} else {{ s - 0.5 }}) as Num"
        );
        let _ = writeln!(o, "}}");
        let _ = writeln!(
            o,
            "/// Output `o`'s value `v` (as `evaluate` returns it) as a real number; 0 for an"
        );
        let _ = writeln!(o, "/// index out of range.");
        let _ = writeln!(o, "pub fn output_to_f32(o: usize, v: Num) -> f32 {{");
        let _ = writeln!(
            o,
            "    let Some(&scale) = OUT_SCALE.get(o) else {{ return 0.0 }};"
        );
        let _ = writeln!(o, "    v as f32 / scale");
        let _ = writeln!(o, "}}");
    }

    /// The q15 modules' `INPUT_EXPONENT` and `OUTPUT_EXPONENT` consts (nothing for the
    /// other types), shared by both strategies' emitters.
    pub fn write_exponents(&self, o: &mut String) {
        if let Io::Q15 { inputs, outputs } = self {
            let join = |v: &[i32]| v.iter().map(i32::to_string).collect::<Vec<_>>().join(", ");
            let doc = "the exponent `e` of its q15 scale: `real = q * 2^(e - 15)`.";
            let (n, m) = (inputs.len(), outputs.len());
            let _ = writeln!(o, "/// Per input, {doc}");
            let _ = writeln!(
                o,
                "pub const INPUT_EXPONENT: [i32; {n}] = [{}];",
                join(inputs)
            );
            let _ = writeln!(o, "/// Per output, {doc}");
            let _ = writeln!(
                o,
                "pub const OUTPUT_EXPONENT: [i32; {m}] = [{}];",
                join(outputs)
            );
        }
    }
}

/// What the emitter measured about the module's size.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Footprint {
    /// Bytes of const tables (sample points, memberships, point lists).
    pub const_bytes: usize,
    /// Largest stack scratch of one centroid, in bytes.
    pub stack_bytes: usize,
    /// Of `const_bytes`, the per-cell plan's tables (0 without one).
    pub plan_bytes: usize,
    /// Of `const_bytes`, the unrolled path's padded sample rows (and positions) of its
    /// lane-wise sampled centroids (0 without them).
    pub lane_bytes: usize,
    /// Of `const_bytes`, the cumulative sums of the unrolled path's closed-form runs and
    /// the numbers of its run and crossing statics (0 without them).
    pub run_bytes: usize,
    /// The unrolled per-cell path's size, when the module has one (`--unroll`).
    pub unrolled: Option<super::plan::unrolled::UnrolledSize>,
}

struct Emitter<'a, A: Arith> {
    plan: &'a Plan<A::T>,
    out: String,
    footprint: Footprint,
}

fn lit<A: Arith>(v: A::T) -> String {
    A::literal(v)
}

/// Emits the module body (everything after the header comment).
pub fn module<A: Arith>(plan: &Plan<A::T>, io: &Io, one: A::T) -> (String, Footprint) {
    let mut e = Emitter::<A> {
        plan,
        out: String::new(),
        footprint: Footprint::default(),
    };
    e.api(io);
    let cells = per_cell::<A>(plan, io);
    e.evaluate(io, one, cells);
    if let Some(c) = cells {
        let size = e.size();
        let code = match c.form {
            CellForm::Tables => cells::module::<A>(plan, c, size, one, &mut e.footprint),
            CellForm::Unrolled => unrolled::module::<A>(plan, c, size, &mut e.footprint),
        };
        e.out.push_str(&code);
    }
    for (o, out) in plan.outputs.iter().enumerate() {
        match out.method {
            Method::Centroid { .. } => e.centroid(o),
            Method::ExactCentroid { .. } => e.exact_centroid(o),
            Method::FixedExact(_) => e.fixed_exact(o),
            Method::Weighted { .. } => {}
        }
    }
    e.consts();
    let prelude = prelude::<A>(io, &e.out);
    e.out.push_str(&prelude);
    (e.out, e.footprint)
}

/// The plan's per-cell path when the module gets one: float number types only (the
/// fixed-point types keep the general path), with the interface type the internal one.
pub(crate) fn per_cell<'p, A: Arith>(
    plan: &'p Plan<A::T>,
    io: &Io,
) -> Option<&'p super::plan::cells::CellPlan<A::T>> {
    let float = matches!(A::TYPE, "f32" | "f64");
    plan.cells
        .as_deref()
        .filter(|_| float && matches!(io, Io::Direct))
}

impl<A: Arith> Emitter<'_, A> {
    fn size(&self) -> usize {
        match A::TYPE {
            "f64" => 8,
            _ => 4,
        }
    }

    fn api(&mut self, io: &Io) {
        let p = self.plan;
        let (n, m) = (p.inputs.len(), p.outputs.len());
        let num = match io {
            Io::Direct => A::TYPE,
            Io::Q15 { .. } => "i16",
        };
        let names = |v: Vec<&str>| {
            v.iter()
                .map(|s| format!("{s:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let o = &mut self.out;
        let _ = writeln!(o, "/// The number type of inputs and outputs.");
        let _ = writeln!(o, "pub type Num = {num};");
        let _ = writeln!(o, "/// The internal number type.");
        let _ = writeln!(o, "type F = {};", A::TYPE);
        let _ = writeln!(o);
        let _ = writeln!(o, "/// Input names, in the order `evaluate` reads them.");
        let _ = writeln!(
            o,
            "pub const INPUTS: [&str; {n}] = [{}];",
            names(p.inputs.iter().map(|v| v.name.as_str()).collect())
        );
        let _ = writeln!(o, "/// Output names, in the order `evaluate` writes them.");
        let _ = writeln!(
            o,
            "pub const OUTPUTS: [&str; {m}] = [{}];",
            names(p.outputs.iter().map(|v| v.name.as_str()).collect())
        );
        let ranges = |v: Vec<A::T>, input: bool| {
            v.into_iter()
                .enumerate()
                .map(|(k, v)| io.range_literal::<A>(v, input, k))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (lo, hi) = (
            ranges(p.inputs.iter().map(|v| v.min).collect(), true),
            ranges(p.inputs.iter().map(|v| v.max).collect(), true),
        );
        let (olo, ohi) = (
            ranges(p.outputs.iter().map(|v| v.min).collect(), false),
            ranges(p.outputs.iter().map(|v| v.max).collect(), false),
        );
        let _ = writeln!(
            o,
            "/// Lower ends of the input ranges, as `evaluate` takes them."
        );
        let _ = writeln!(o, "pub const INPUT_MIN: [Num; {n}] = [{lo}];");
        let _ = writeln!(
            o,
            "/// Upper ends of the input ranges, as `evaluate` takes them."
        );
        let _ = writeln!(o, "pub const INPUT_MAX: [Num; {n}] = [{hi}];");
        let _ = writeln!(
            o,
            "/// Lower ends of the output ranges, as `evaluate` returns them."
        );
        let _ = writeln!(o, "pub const OUTPUT_MIN: [Num; {m}] = [{olo}];");
        let _ = writeln!(
            o,
            "/// Upper ends of the output ranges, as `evaluate` returns them."
        );
        let _ = writeln!(o, "pub const OUTPUT_MAX: [Num; {m}] = [{ohi}];");
        io.write_exponents(o);
        io.write_conversions::<A>(o, n, m);
        let _ = writeln!(o);
    }

    fn evaluate(&mut self, io: &Io, one: A::T, cells: Option<&super::plan::cells::CellPlan<A::T>>) {
        let p = self.plan;
        let n = p.inputs.len();
        let mut o = String::new();
        Self::evaluate_doc(&mut o);
        let _ = writeln!(
            o,
            "pub fn evaluate(input: &[Num; {n}]) -> [Num; {}] {{",
            p.outputs.len()
        );
        self.evaluate_inputs(&mut o, io);
        if let Some(c) = cells {
            o.push_str(&match c.form {
                CellForm::Tables => cells::dispatch(c),
                CellForm::Unrolled => unrolled::dispatch(c),
            });
        }
        self.evaluate_memberships(&mut o);
        self.evaluate_accumulators(&mut o);
        self.evaluate_rules(&mut o, one);
        self.evaluate_results(&mut o, io);
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
        self.out.push_str(&o);
    }

    /// `evaluate`'s doc comment: the order of its values, and (in floating point) what
    /// out-of-range and NaN inputs give.
    fn evaluate_doc(o: &mut String) {
        let _ = writeln!(
            o,
            "/// Evaluates the fuzzy system: one value per input in `INPUTS` order, one per"
        );
        let _ = writeln!(
            o,
            "/// output in `OUTPUTS` order. Never panics, never allocates."
        );
        if matches!(A::TYPE, "f32" | "f64") {
            let _ = writeln!(
                o,
                "///\n/// As the engine (docs/numbers.md): an input beyond its range is used as given\n\
                 /// (clamped to it when its range is locked); a NaN input gives NaN memberships,\n\
                 /// which the minimum and maximum ignore, so the rules read the other inputs; an\n\
                 /// output no rule fires on is its `DEFAULT`."
            );
        }
    }

    /// The inputs unpacked into `x0, x1, …` (from Q15 words, clamped where a range is
    /// locked).
    fn evaluate_inputs(&self, o: &mut String, io: &Io) {
        let p = self.plan;
        let n = p.inputs.len();
        let raw: Vec<String> = (0..n).map(|i| format!("i{i}")).collect();
        let _ = writeln!(o, "    let [{}] = *input;", raw.join(", "));
        for (i, v) in p.inputs.iter().enumerate() {
            let x = match io {
                Io::Direct => format!("i{i}"),
                Io::Q15 { inputs, .. } => {
                    format!("(i{i} as i32) << {}", q15_shift(inputs[i]))
                }
            };
            let x = if v.clamp {
                format!("rt::bound({x}, {}, {})", lit::<A>(v.min), lit::<A>(v.max))
            } else {
                x
            };
            let _ = writeln!(o, "    let x{i}: F = {x};");
        }
    }

    /// Every input term's membership at its input, `m{i}[t]`, named in a comment.
    fn evaluate_memberships(&self, o: &mut String) {
        let p = self.plan;
        for (i, v) in p.inputs.iter().enumerate() {
            let _ = writeln!(
                o,
                "    // {}: {}",
                v.name,
                v.terms
                    .iter()
                    .map(|t| t.name.as_str())
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            let terms: Vec<String> = v
                .terms
                .iter()
                .enumerate()
                .map(|(t, term)| membership::<A>(i, t, term))
                .collect();
            let _ = writeln!(o, "    let m{i}: [F; {}] = [", terms.len());
            for t in terms {
                let _ = writeln!(o, "        {t},");
            }
            let _ = writeln!(o, "    ];");
        }
    }

    /// Per output, its accumulator (term degrees or weighted sums) and its `fired` flag.
    fn evaluate_accumulators(&self, o: &mut String) {
        let p = self.plan;
        for (k, out) in p.outputs.iter().enumerate() {
            match &out.method {
                Method::Centroid { rows, .. } => {
                    let _ = writeln!(
                        o,
                        "    let mut w{k}: [F; {}] = [{}; {}];",
                        rows.len(),
                        lit::<A>(A::zero()),
                        rows.len()
                    );
                }
                Method::ExactCentroid { polylines, .. } => {
                    let _ = writeln!(
                        o,
                        "    let mut w{k}: [F; {}] = [{}; {}];",
                        polylines.len(),
                        lit::<A>(A::zero()),
                        polylines.len()
                    );
                }
                Method::FixedExact(c) => {
                    let n = c.terms.len();
                    let _ = writeln!(
                        o,
                        "    let mut w{k}: [F; {n}] = [{}; {n}];",
                        lit::<A>(A::zero())
                    );
                }
                Method::Weighted { .. } => {
                    let _ = writeln!(o, "    let mut s{k} = {};", A::ZERO_SUMS);
                }
            }
            let _ = writeln!(o, "    let mut fired{k} = false;");
        }
    }

    /// The rules in order, each as a comment beside its code; runs of rules that read
    /// the same term share the guard that skips them when that membership is zero.
    fn evaluate_rules(&self, o: &mut String, one: A::T) {
        let p = self.plan;
        let n = p.inputs.len();
        let mut k = 0;
        while k < p.rules.len() {
            let guard = p.rules[k].guard;
            let end = p.rules[k..]
                .iter()
                .position(|r| r.guard != guard || guard.is_none())
                .map_or(p.rules.len(), |e| k + e.max(1));
            let indent = if let Some((i, t)) = guard {
                let _ = writeln!(o, "    if m{i}[{t}] != {} {{", lit::<A>(A::zero()));
                "        "
            } else {
                "    "
            };
            for (r, rule) in p.rules.iter().enumerate().take(end).skip(k) {
                let _ = writeln!(o, "{indent}// {} (rule {r})", p.rule_text(rule));
                let mut d = cond(&rule.cond);
                if let Some(w) = rule.weight {
                    d = format!("rt::t_prod({}, {d})", lit::<A>(w));
                }
                let _ = writeln!(o, "{indent}let d = {d};");
                let fires = A::fires_helper(rule.firing);
                let _ = writeln!(o, "{indent}if rt::{fires}(d) {{");
                for &(out, t) in &rule.consequents {
                    let _ = writeln!(o, "{indent}    fired{out} = true;");
                    match &p.outputs[out].method {
                        Method::Centroid { .. }
                        | Method::ExactCentroid { .. }
                        | Method::FixedExact(_) => {
                            let _ =
                                writeln!(o, "{indent}    w{out}[{t}] = rt::s_max(w{out}[{t}], d);");
                        }
                        Method::Weighted { values, .. } => {
                            let z = ts_value::<A>(&values[t], n, one);
                            let _ = writeln!(o, "{indent}    rt::weigh(&mut s{out}, d, {z});");
                        }
                    }
                }
                let _ = writeln!(o, "{indent}}}");
            }
            if guard.is_some() {
                let _ = writeln!(o, "    }}");
            }
            k = end;
        }
    }

    /// Each output's value (its `DEFAULT` when no rule fired, clamped where its range is
    /// locked) and the returned array.
    fn evaluate_results(&self, o: &mut String, io: &Io) {
        let p = self.plan;
        let mut results = Vec::new();
        for (k, out) in p.outputs.iter().enumerate() {
            let value = match &out.method {
                Method::Centroid { .. } | Method::ExactCentroid { .. } | Method::FixedExact(_) => {
                    format!("centroid{k}(&w{k})")
                }
                Method::Weighted { average: true, .. } => format!("rt::weighted_average(s{k})"),
                Method::Weighted { average: false, .. } => format!("rt::weighted_sum(s{k})"),
            };
            let _ = writeln!(
                o,
                "    let y{k}: F = if fired{k} {{ {value} }} else {{ {} }};",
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
            results.push(match io {
                Io::Direct => format!("y{k}"),
                Io::Q15 { outputs, .. } => format!("to_q15(y{k}, {})", q15_shift(outputs[k])),
            });
        }
        let _ = writeln!(o, "    [{}]", results.join(", "));
    }

    fn centroid(&mut self, k: usize) {
        let out = &self.plan.outputs[k];
        let Method::Centroid {
            implication,
            xs,
            rows,
        } = &out.method
        else {
            return;
        };
        let res = xs.len();
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(res * self.size());
        let imply = match implication {
            TNorm::AlgebraicProduct => "rt::imply_prod",
            _ => "rt::imply_min",
        };
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/// `{}`: the centre of gravity of the activated terms over {res} samples.",
            out.name
        );
        let _ = writeln!(o, "fn centroid{k}(w: &[F; {}]) -> F {{", rows.len());
        let _ = writeln!(
            o,
            "    let mut y: [F; {res}] = [{}; {res}];",
            lit::<A>(A::zero())
        );
        let _ = writeln!(o, "    let (mut lo, mut hi) = ({res}usize, 0usize);");
        for (t, row) in rows.iter().enumerate() {
            let Some(row) = row else { continue };
            let end = row.start + row.values.len();
            let _ = writeln!(o, "    if w[{t}] > {} {{", lit::<A>(A::zero()));
            let _ = writeln!(
                o,
                "        if let Some(ys) = y.get_mut({}..{end}) {{",
                row.start
            );
            let _ = writeln!(o, "            {imply}(ys, &T{k}_{t}, w[{t}]);");
            let _ = writeln!(o, "        }}");
            let _ = writeln!(o, "        lo = core::cmp::min(lo, {});", row.start);
            let _ = writeln!(o, "        hi = core::cmp::max(hi, {end});");
            let _ = writeln!(o, "    }}");
        }
        let fallback = if A::CENTROID_FALLBACK {
            format!(", {}", lit::<A>(out.default))
        } else {
            String::new()
        };
        let _ = writeln!(o, "    rt::centroid(&y, &X{k}, lo, hi{fallback})");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    /// The closed-form analytic centroid of output `k`, whose `terms` are trapezoids
    /// overlapping only their neighbours (`S{k}_{t}` consts).
    fn pairwise_centroid(&mut self, k: usize, terms: usize) {
        let out = &self.plan.outputs[k];
        // The two sums and the previous degree.
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(3 * self.size());
        let zero = lit::<A>(A::zero());
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/// `{}`: the exact centre of gravity of the activated terms' piecewise-linear",
            out.name
        );
        let _ = writeln!(
            o,
            "/// aggregate in closed form: its terms are trapezoids that overlap only their"
        );
        let _ = writeln!(
            o,
            "/// neighbours, so max(A, B) = A + B - min(A, B): each clipped term less the clipped"
        );
        let _ = writeln!(o, "/// lens it shares with the previous one.");
        let _ = writeln!(o, "fn centroid{k}(w: &[F; {terms}]) -> F {{");
        let _ = writeln!(
            o,
            "    let (mut sums, mut previous): ((F, F), F) = (({zero}, {zero}), {zero});"
        );
        for t in 0..terms {
            let _ = writeln!(
                o,
                "    rt::pairwise_term(&mut sums, &mut previous, w[{t}], &S{k}_{t});"
            );
        }
        let _ = writeln!(o, "    rt::pairwise_centroid(sums)");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    /// The fixed-point analytic centroid of output `k` ([`fixed_exact`]).
    fn fixed_exact(&mut self, k: usize) {
        let out = &self.plan.outputs[k];
        let Method::FixedExact(c) = &out.method else {
            return;
        };
        // The two i64 sums, the previous degree and a lens's two sums.
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(4 * 8 + 4);
        let default = lit::<A>(out.default);
        self.out
            .push_str(&fixed_exact::centroid(k, &out.name, c, &default));
    }

    fn exact_centroid(&mut self, k: usize) {
        let out = &self.plan.outputs[k];
        let Method::ExactCentroid {
            implication,
            polylines,
            capacity,
            chain,
            pairwise,
        } = &out.method
        else {
            return;
        };
        if let Some(shapes) = pairwise {
            self.pairwise_centroid(k, shapes.len());
            return;
        }
        let terms = polylines.len();
        // The vertex buffer, and one span per term (its size on this host: five `usize`
        // and three `F`, padded).
        let stack = 2 * self.size() * capacity + terms * std::mem::size_of::<A::Span>();
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(stack);
        let imply = match implication {
            TNorm::AlgebraicProduct => "rt::imply_prod_exact",
            _ => "rt::imply_min_exact",
        };
        let zero = lit::<A>(A::zero());
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/// `{}`: the exact centre of gravity of the activated terms' piecewise-linear",
            out.name
        );
        let _ = writeln!(
            o,
            "/// aggregate, integrated analytically (at most {capacity} implied vertices)."
        );
        if *chain {
            let _ = writeln!(
                o,
                "/// Its terms overlap only their neighbours, so it is integrated pair by pair."
            );
        }
        let _ = writeln!(o, "fn centroid{k}(w: &[F; {terms}]) -> F {{");
        let _ = writeln!(
            o,
            "    let mut vertices: [(F, F); {capacity}] = [({zero}, {zero}); {capacity}];"
        );
        let _ = writeln!(
            o,
            "    let mut spans: [rt::Span; {terms}] = [rt::Span::EMPTY; {terms}];"
        );
        let _ = writeln!(o, "    let (mut len, mut n) = (0usize, 0usize);");
        for (t, poly) in polylines.iter().enumerate() {
            if poly.is_none() {
                continue;
            }
            let _ = writeln!(o, "    if w[{t}] > {zero} {{");
            let _ = writeln!(
                o,
                "        {imply}(&V{k}_{t}, w[{t}], &mut vertices, &mut len, &mut spans, &mut n);"
            );
            let _ = writeln!(o, "    }}");
        }
        if *chain {
            // Generation proved that the terms overlap only their neighbours.
            let _ = writeln!(o, "    rt::exact_centroid_chain(&vertices, &spans, n)");
        } else {
            let _ = writeln!(o, "    rt::exact_centroid(&vertices, &mut spans, n)");
        }
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    fn consts(&mut self) {
        let size = self.size();
        let p = self.plan;
        let o = &mut self.out;
        for (i, v) in p.inputs.iter().enumerate() {
            for (t, term) in v.terms.iter().enumerate() {
                if let Shape::Discrete(points) = &term.shape {
                    self.footprint.const_bytes += 2 * size * points.len();
                    let pts: Vec<String> = points
                        .iter()
                        .map(|(x, y)| format!("({}, {})", lit::<A>(*x), lit::<A>(*y)))
                        .collect();
                    let _ = writeln!(o, "/// `{}` is `{}`: its points.", v.name, term.name);
                    let _ = writeln!(
                        o,
                        "const P{i}_{t}: [(F, F); {}] = [{}];",
                        points.len(),
                        pts.join(", ")
                    );
                }
            }
        }
        for (k, out) in p.outputs.iter().enumerate() {
            if let Method::ExactCentroid {
                pairwise: Some(shapes),
                ..
            } = &out.method
            {
                for (t, slot) in shapes.iter().enumerate() {
                    // Twelve numbers: the term's and the lens's six coefficients.
                    self.footprint.const_bytes += 12 * size;
                    let slot = slot.map(|v| lit::<A>(v));
                    let clip = |c: &ClipSums<String>| {
                        format!(
                            "rt::Clip {{ top: {}, a0: {}, a1: {}, m0: {}, m1: {}, m2: {} }}",
                            c.top, c.a0, c.a1, c.m0, c.m1, c.m2
                        )
                    };
                    let _ = writeln!(
                        o,
                        "/// `{}` term {t}: its clipped sums, and its lens's with the previous term (zero if they do not overlap).",
                        out.name
                    );
                    let _ = writeln!(
                        o,
                        "const S{k}_{t}: rt::Shape = rt::Shape {{ term: {}, lens: {} }};",
                        clip(&slot.term_sums),
                        clip(&slot.lens_sums)
                    );
                }
            } else if let Method::FixedExact(c) = &out.method {
                let (text, bytes) = fixed_exact::consts(k, &out.name, &out.terms, c);
                self.footprint.const_bytes += bytes;
                o.push_str(&text);
            } else if let Method::ExactCentroid { polylines, .. } = &out.method {
                for (t, poly) in polylines.iter().enumerate() {
                    let Some(poly) = poly else { continue };
                    self.footprint.const_bytes += 2 * size * poly.len();
                    let pts: Vec<String> = poly
                        .iter()
                        .map(|(x, y)| format!("({}, {})", lit::<A>(*x), lit::<A>(*y)))
                        .collect();
                    let _ = writeln!(o, "/// `{}` term {t}: its polyline's vertices.", out.name);
                    let _ = writeln!(
                        o,
                        "const V{k}_{t}: [(F, F); {}] = [{}];",
                        poly.len(),
                        pts.join(", ")
                    );
                }
            }
            let Method::Centroid { xs, rows, .. } = &out.method else {
                continue;
            };
            self.footprint.const_bytes += size * xs.len();
            let _ = writeln!(o, "/// `{}`: the sample points.", out.name);
            let _ = writeln!(o, "const X{k}: [F; {}] = [", xs.len());
            array_body::<A>(o, xs);
            let _ = writeln!(o, "];");
            for (t, row) in rows.iter().enumerate() {
                let Some(row) = row else { continue };
                self.footprint.const_bytes += size * row.values.len();
                let _ = writeln!(
                    o,
                    "/// `{}` term {t}: memberships at samples {}..{}.",
                    out.name,
                    row.start,
                    row.start + row.values.len()
                );
                let _ = writeln!(o, "const T{k}_{t}: [F; {}] = [", row.values.len());
                array_body::<A>(o, &row.values);
                let _ = writeln!(o, "];");
            }
        }
        let _ = writeln!(o);
    }
}

/// The q15 conversion (for q15 modules) and the prelude, as a private `rt` module, with
/// only the helpers that `code` (the module so far) calls ([`super::prune`]).
pub fn prelude<A: Arith>(io: &Io, code: &str) -> String {
    let mut out = String::new();
    let o = &mut out;
    if let Io::Q15 { .. } = io {
        let _ = writeln!(
            o,
            "/// A Q16.16 value as q15 `i16` at scale `2^shift` Q16.16 units per q15 unit, \
             rounded and saturated."
        );
        let _ = writeln!(o, "fn to_q15(v: F, shift: u32) -> i16 {{");
        let _ = writeln!(o, "    let r = rt::div_round(v as i64, 1i64 << shift);");
        let _ = writeln!(
            o,
            "    if r > i16::MAX as i32 {{ i16::MAX }} else if r < i16::MIN as i32 {{ i16::MIN }} else {{ r as i16 }}"
        );
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }
    let _ = writeln!(
        o,
        "/// The run-time helpers (the same source the compiler's model runs)."
    );
    let mut calling = code.to_string();
    calling.push_str(o);
    let mut prelude = A::PRELUDE.to_string();
    if let Some(lanes) = A::LANES {
        prelude.push('\n');
        prelude.push_str(lanes);
    }
    let kept = super::prune::prune(&prelude, &calling);
    // The pair of lanes of `f64` modules calls SSE2 intrinsics in `unsafe` blocks
    // (`prelude_lanes.rs`); allowed here, so that a crate that denies unsafe code (though
    // not one that forbids it) still compiles the module.
    let unsafe_code = if kept.contains("unsafe {") {
        ", unsafe_code"
    } else {
        ""
    };
    let _ = writeln!(o, "#[allow(dead_code{unsafe_code}, clippy::all)]");
    let _ = writeln!(o, "mod rt {{");
    if A::TYPE != "i32" {
        let _ = writeln!(o, "    use super::F;");
    }
    for line in kept.lines() {
        if line.is_empty() {
            let _ = writeln!(o);
        } else {
            let _ = writeln!(o, "    {line}");
        }
    }
    let _ = writeln!(o, "}}");
    out
}

/// The left shift from q15 at exponent `e` to Q16.16: `real = q · 2^(e − 15)` and
/// Q16.16 is `real · 2^16`, so `q · 2^(e + 1)`.
pub fn q15_shift(e: i32) -> u32 {
    (e + 1).max(0) as u32
}

fn array_body<A: Arith>(o: &mut String, values: &[A::T]) {
    for chunk in values.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|&v| lit::<A>(v)).collect();
        let _ = writeln!(o, "    {},", line.join(", "));
    }
}

/// Term `t` of input `i` at `x{i}`, as the rt call that computes its membership.
pub(crate) fn membership<A: Arith>(i: usize, t: usize, term: &InputTerm<A::T>) -> String {
    let mu = match &term.shape {
        Shape::Triangle(a, b, c) => format!(
            "rt::triangle(x{i}, {}, {}, {})",
            lit::<A>(*a),
            lit::<A>(*b),
            lit::<A>(*c)
        ),
        Shape::Trapezoid(a, b, c, d) => format!(
            "rt::trapezoid(x{i}, {}, {}, {}, {})",
            lit::<A>(*a),
            lit::<A>(*b),
            lit::<A>(*c),
            lit::<A>(*d)
        ),
        Shape::Rectangle(s, e) => {
            format!("rt::rectangle(x{i}, {}, {})", lit::<A>(*s), lit::<A>(*e))
        }
        Shape::Ramp(s, e) => format!("rt::ramp(x{i}, {}, {})", lit::<A>(*s), lit::<A>(*e)),
        Shape::Discrete(_) => format!("rt::discrete(x{i}, &P{i}_{t})"),
    };
    match term.height {
        Some(h) => format!("rt::t_prod({}, {mu})", lit::<A>(h)),
        None => mu,
    }
}

fn cond(c: &Cond) -> String {
    match c {
        Cond::Is {
            input,
            term,
            hedges,
        } => hedges
            .iter()
            .rev()
            .fold(format!("m{input}[{term}]"), |acc, h| match h {
                PlanHedge::Not => format!("rt::h_not({acc})"),
                PlanHedge::Very => format!("rt::h_very({acc})"),
            }),
        Cond::And(norm, l, r) => {
            let f = match norm {
                TNorm::AlgebraicProduct => "rt::t_prod",
                _ => "rt::t_min",
            };
            format!("{f}({}, {})", cond(l), cond(r))
        }
        Cond::Or(norm, l, r) => {
            let f = match norm {
                SNorm::AlgebraicSum => "rt::s_asum",
                _ => "rt::s_max",
            };
            format!("{f}({}, {})", cond(l), cond(r))
        }
        Cond::Not(e) => format!("rt::h_not({})", cond(e)),
    }
}

fn ts_value<A: Arith>(v: &TsValue<A::T>, n: usize, one: A::T) -> String {
    match v {
        TsValue::Constant(c) => lit::<A>(*c),
        TsValue::Linear(cs, c) => {
            let acc = cs
                .iter()
                .enumerate()
                .take(n)
                .fold(lit::<A>(A::zero()), |acc, (i, &c)| {
                    format!("rt::linear({acc}, {}, x{i})", lit::<A>(c))
                });
            match c {
                Some(c) => format!("rt::linear({acc}, {}, {})", lit::<A>(one), lit::<A>(*c)),
                None => acc,
            }
        }
    }
}
