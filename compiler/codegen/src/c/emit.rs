//! Prints an `exact`-strategy plan as C: the API shared with the table strategy
//! ([`Api`]), the const tables, one centroid function per integral output and one
//! straight-line `<p>_evaluate`, statement for statement the Rust emitter's
//! (`rust/emit.rs`), each rule under a comment that quotes it.

mod cells;
mod fixed_exact;
mod sampled;
mod unrolled;

use std::collections::BTreeSet;
use std::fmt::Write;

use fcl_runtime::fuzzy::exact_pairwise::ClipSums;
use fcl_runtime::fuzzy::{FuzzySystem, SNorm, TNorm};

use super::{CArith, Parts, interface_type, prelude};
use crate::rust::Prepared;
use crate::rust::emit::{Footprint, Io, q15_shift};
use crate::rust::plan::cells::CellForm;
use crate::rust::plan::{Cond, InputTerm, Method, Plan, PlanHedge, Shape, TsValue};

/// The interface of a module, the same for both strategies: the header's declarations
/// and the source's definitions of names, ranges and (fixed point) conversions.
pub struct Api {
    /// The identifier prefix.
    pub prefix: String,
    /// The `.h` body.
    pub header: String,
    /// The definitions that open the `.c` (after the includes and helpers).
    pub definitions: String,
    /// The includes and the internal type.
    pub preamble: String,
}

impl Api {
    /// The API of `system` in number type `A` under `p`'s interface representation.
    pub(crate) fn of<A: CArith>(system: &FuzzySystem, p: &Prepared, prefix: &str) -> Api {
        let upper = prefix.to_uppercase();
        let num = interface_type::<A>(&p.io);
        let (n, m) = (system.inputs.len(), system.outputs.len());
        let mut h = header_open(&upper, &p.io, num, n, m);
        declare_tables(&mut h, prefix, &upper, num);
        let mut d = define_tables::<A>(system, p, prefix, &upper, num);
        if let Io::Q15 { inputs, outputs } = &p.io {
            exponents(&mut h, &mut d, prefix, &upper, inputs, outputs);
        }
        if !A::MATH_H {
            conversions(&mut h, &mut d, prefix, &upper, num, &p.io, n, m);
        }
        header_close(&mut h, prefix, &upper, num);
        Api {
            prefix: prefix.to_string(),
            header: h,
            definitions: d,
            preamble: preamble::<A>(prefix),
        }
    }
}

/// The header's guard, include and variable counts.
fn header_open(upper: &str, io: &Io, num: &str, n: usize, m: usize) -> String {
    let mut h = String::new();
    let _ = writeln!(h, "#ifndef {upper}_H");
    let _ = writeln!(h, "#define {upper}_H");
    let _ = writeln!(h);
    let _ = writeln!(h, "#include <stdint.h>");
    let _ = writeln!(h);
    let _ = writeln!(h, "#ifdef __cplusplus");
    let _ = writeln!(h, "extern \"C\" {{");
    let _ = writeln!(h, "#endif");
    let _ = writeln!(h);
    let _ = writeln!(h, "/* {} */", number_doc(io, num));
    let _ = writeln!(h, "#define {upper}_N_INPUTS {n}");
    let _ = writeln!(h, "#define {upper}_N_OUTPUTS {m}");
    let _ = writeln!(h);
    h
}

/// The header's declarations of the name and range tables.
fn declare_tables(h: &mut String, prefix: &str, upper: &str, num: &str) {
    let _ = writeln!(h, "/* Input names, in the order evaluate reads them. */");
    let _ = writeln!(
        h,
        "extern const char *const {prefix}_input_names[{upper}_N_INPUTS];"
    );
    let _ = writeln!(h, "/* Output names, in the order evaluate writes them. */");
    let _ = writeln!(
        h,
        "extern const char *const {prefix}_output_names[{upper}_N_OUTPUTS];"
    );
    let _ = writeln!(h, "/* The ranges, in the interface type. */");
    for (what, count) in [("input", "INPUTS"), ("output", "OUTPUTS")] {
        for end in ["min", "max"] {
            let _ = writeln!(
                h,
                "extern const {num} {prefix}_{what}_{end}[{upper}_N_{count}];"
            );
        }
    }
}

/// The definitions of the name and range tables (the ranges in the interface type).
fn define_tables<A: CArith>(
    system: &FuzzySystem,
    p: &Prepared,
    prefix: &str,
    upper: &str,
    num: &str,
) -> String {
    let mut d = String::new();
    let names = |v: Vec<&str>| {
        v.iter()
            .map(|s| format!("{s:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        d,
        "const char *const {prefix}_input_names[{upper}_N_INPUTS] = {{{}}};",
        names(system.inputs.iter().map(|v| v.name.as_str()).collect())
    );
    let _ = writeln!(
        d,
        "const char *const {prefix}_output_names[{upper}_N_OUTPUTS] = {{{}}};",
        names(system.outputs.iter().map(|v| v.name.as_str()).collect())
    );
    let inputs: Vec<[f64; 2]> = system.inputs.iter().map(|v| [v.min, v.max]).collect();
    let outputs: Vec<[f64; 2]> = system.outputs.iter().map(|v| [v.min, v.max]).collect();
    for (what, count, ranges, input) in [
        ("input", "INPUTS", &inputs, true),
        ("output", "OUTPUTS", &outputs, false),
    ] {
        for (end, pick) in [("min", 0), ("max", 1)] {
            let values: Vec<String> = ranges
                .iter()
                .enumerate()
                .map(|(i, r)| interface_literal::<A>(&p.io, i, r[pick], input))
                .collect();
            let _ = writeln!(
                d,
                "const {num} {prefix}_{what}_{end}[{upper}_N_{count}] = {{{}}};",
                values.join(", ")
            );
        }
    }
    d
}

/// A q15 module's per-variable scale exponents, declared and defined.
fn exponents(
    h: &mut String,
    d: &mut String,
    prefix: &str,
    upper: &str,
    inputs: &[i32],
    outputs: &[i32],
) {
    let join = |v: &[i32]| v.iter().map(i32::to_string).collect::<Vec<_>>().join(", ");
    let _ = writeln!(
        h,
        "/* Per variable, the exponent e of its q15 scale: real = q * 2^(e - 15). */"
    );
    let _ = writeln!(
        h,
        "extern const int {prefix}_input_exponent[{upper}_N_INPUTS];"
    );
    let _ = writeln!(
        h,
        "extern const int {prefix}_output_exponent[{upper}_N_OUTPUTS];"
    );
    let _ = writeln!(
        d,
        "const int {prefix}_input_exponent[{upper}_N_INPUTS] = {{{}}};",
        join(inputs)
    );
    let _ = writeln!(
        d,
        "const int {prefix}_output_exponent[{upper}_N_OUTPUTS] = {{{}}};",
        join(outputs)
    );
}

/// The header's `evaluate` declaration and closing lines.
fn header_close(h: &mut String, prefix: &str, upper: &str, num: &str) {
    let _ = writeln!(h);
    let _ = writeln!(
        h,
        "/* Evaluates the fuzzy system: one value per input in input_names order, one per"
    );
    let _ = writeln!(
        h,
        "   output in output_names order. No allocation, no state, no recursion. */"
    );
    let _ = writeln!(
        h,
        "void {prefix}_evaluate(const {num} input[{upper}_N_INPUTS], {num} output[{upper}_N_OUTPUTS]);"
    );
    let _ = writeln!(h);
    let _ = writeln!(h, "#ifdef __cplusplus");
    let _ = writeln!(h, "}}");
    let _ = writeln!(h, "#endif");
    let _ = writeln!(h);
    let _ = writeln!(h, "#endif /* {upper}_H */");
}

/// The `.c`'s include of its header, `<math.h>` where the type needs it, and `F`.
fn preamble<A: CArith>(prefix: &str) -> String {
    let mut pre = String::new();
    let _ = writeln!(pre, "#include \"{prefix}.h\"");
    if A::MATH_H {
        let _ = writeln!(
            pre,
            "#include <math.h> /* NAN and INFINITY only, no libm call */"
        );
    }
    let _ = writeln!(pre);
    let _ = writeln!(pre, "/* The internal number type. */");
    let _ = writeln!(pre, "typedef {} F;", A::C_TYPE);
    let _ = writeln!(pre);
    pre
}

fn number_doc(io: &Io, num: &str) -> String {
    match (io, num) {
        (Io::Q15 { .. }, _) => "Inputs and outputs are q15 int16_t with a power-of-two scale per \
                                variable (see the exponents); Q16.16 inside."
            .to_string(),
        (_, "int32_t") => "Inputs and outputs are Q16.16 int32_t: real = q / 65536.".to_string(),
        (_, t) => format!("Inputs and outputs are {t}."),
    }
}

/// The fixed-point modules' conversions from and to `float`.
#[allow(clippy::too_many_arguments)]
fn conversions(
    h: &mut String,
    d: &mut String,
    prefix: &str,
    upper: &str,
    num: &str,
    io: &Io,
    n: usize,
    m: usize,
) {
    let (lo, hi) = if num == "int16_t" {
        ("-32768.0f", "32767.0f")
    } else {
        ("-2147483648.0f", "2147483647.0f")
    };
    let scales = |e: Vec<i32>| {
        e.iter()
            .map(|&e| format!("{:e}f", 2f32.powi(15 - e)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (ins, outs) = match io {
        Io::Q15 { inputs, outputs } => (scales(inputs.clone()), scales(outputs.clone())),
        Io::Direct => (
            vec!["65536.0f"; n].join(", "),
            vec!["65536.0f"; m].join(", "),
        ),
    };
    let _ = writeln!(
        h,
        "/* Conversions from and to float: rounded to nearest and saturated; NaN gives 0. An
   index out of range gives 0. */"
    );
    let _ = writeln!(h, "{num} {prefix}_input_from_float(uint32_t i, float v);");
    let _ = writeln!(h, "float {prefix}_output_to_float(uint32_t o, {num} v);");
    let _ = writeln!(
        d,
        "static const float IN_SCALE[{upper}_N_INPUTS] = {{{ins}}};"
    );
    let _ = writeln!(
        d,
        "static const float OUT_SCALE[{upper}_N_OUTPUTS] = {{{outs}}};"
    );
    let _ = writeln!(d, "{num} {prefix}_input_from_float(uint32_t i, float v) {{");
    let _ = writeln!(d, "    float s;");
    let _ = writeln!(
        d,
        "    if (i >= {upper}_N_INPUTS || v != v) {{ return 0; }}"
    );
    let _ = writeln!(d, "    s = v * IN_SCALE[i];");
    let _ = writeln!(d, "    if (s <= {lo}) {{ return ({num}){lo}; }}");
    let _ = writeln!(d, "    if (s >= {hi}) {{ return ({num}){hi}; }}");
    let _ = writeln!(d, "    return ({num})(s >= 0.0f ? s + 0.5f : s - 0.5f);");
    let _ = writeln!(d, "}}");
    let _ = writeln!(d, "float {prefix}_output_to_float(uint32_t o, {num} v) {{");
    let _ = writeln!(d, "    if (o >= {upper}_N_OUTPUTS) {{ return 0.0f; }}");
    let _ = writeln!(d, "    return (float)v / OUT_SCALE[o];");
    let _ = writeln!(d, "}}");
}

/// An interface value as a C literal: a real range end rounded (q15: at the variable's
/// scale, saturated) to the interface type.
fn interface_literal<A: CArith>(io: &Io, i: usize, real: f64, input: bool) -> String {
    match io {
        Io::Q15 { inputs, outputs } => {
            let e = if input { inputs[i] } else { outputs[i] };
            let q = (real * 2f64.powi(15 - e)).round();
            format!("{}", q.clamp(i16::MIN as f64, i16::MAX as f64) as i32)
        }
        Io::Direct => {
            // Q16.16 holds the ranges of every plan that was quantised; a table's output
            // range, which no plan constant carries, saturates.
            let v = A::constant(real)
                .or_else(|_| A::constant(real.clamp(-32767.0, 32767.0)))
                .unwrap_or(A::zero());
            A::c_literal(v)
        }
    }
}

struct Emitter<'a, A: CArith> {
    plan: &'a Plan<A::T>,
    out: String,
    consts: String,
    used: BTreeSet<&'static str>,
    footprint: Footprint,
}

/// Emits the `.h` and `.c` bodies of an exact-strategy plan.
pub fn module<A: CArith>(plan: &Plan<A::T>, io: &Io, api: &Api, one: A::T) -> Parts {
    let mut e = Emitter::<A> {
        plan,
        out: String::new(),
        consts: String::new(),
        used: BTreeSet::new(),
        footprint: Footprint::default(),
    };
    e.consts();
    for (k, out) in plan.outputs.iter().enumerate() {
        match out.method {
            Method::Centroid { .. } => e.centroid(k),
            Method::ExactCentroid { .. } => e.pairwise_centroid(k),
            Method::FixedExact(_) => e.fixed_exact(k),
            Method::Weighted { .. } => {}
        }
    }
    if let Some(c) = crate::rust::emit::per_cell::<A>(plan, io) {
        match c.form {
            CellForm::Tables => e.cells(c, one),
            CellForm::Unrolled => e.unrolled(c),
        }
    }
    e.evaluate(io, api, one);
    if let Io::Q15 { .. } = io {
        e.used.insert("to_q15");
    }
    let mut source = api.preamble.clone();
    source.push_str(&prelude::source(A::HELPERS, &e.used, A::SUFFIX));
    source.push_str(&api.definitions);
    source.push('\n');
    source.push_str(&e.consts);
    source.push_str(&e.out);
    Parts {
        header: api.header.clone(),
        source,
        footprint: e.footprint,
    }
}

fn size<A: CArith>() -> usize {
    if A::C_TYPE == "double" { 8 } else { 4 }
}

impl<A: CArith> Emitter<'_, A> {
    fn lit(v: A::T) -> String {
        A::c_literal(v)
    }

    /// Term `t` of input `i` at `x{i}`, as the helper call that computes its membership.
    fn membership(&mut self, i: usize, t: usize, term: &InputTerm<A::T>) -> String {
        let l = Self::lit;
        let mu = match &term.shape {
            Shape::Triangle(a, b, c) => {
                let f = self.call("triangle");
                format!("{f}(x{i}, {}, {}, {})", l(*a), l(*b), l(*c))
            }
            Shape::Trapezoid(a, b, c, d) => {
                let f = self.call("trapezoid");
                format!("{f}(x{i}, {}, {}, {}, {})", l(*a), l(*b), l(*c), l(*d))
            }
            Shape::Rectangle(s, e) => {
                let f = self.call("rectangle");
                format!("{f}(x{i}, {}, {})", l(*s), l(*e))
            }
            Shape::Ramp(s, e) => {
                let f = self.call("ramp");
                format!("{f}(x{i}, {}, {})", l(*s), l(*e))
            }
            Shape::Discrete(points) => {
                let f = self.call("discrete");
                format!("{f}(x{i}, P{i}_{t}, {}u)", points.len())
            }
        };
        match term.height {
            Some(h) => format!("{}({}, {mu})", self.call("t_prod"), l(h)),
            None => mu,
        }
    }

    fn call(&mut self, helper: &'static str) -> String {
        self.used.insert(helper);
        format!("rt_{helper}")
    }

    /// `<p>_evaluate`. With a per-cell path, the general path is a function of its own,
    /// `evaluate_general`, which `<p>_evaluate` calls for the inputs the per-cell path does
    /// not answer for: the compilers then keep the general path's frame (its membership
    /// arrays and spills) off the per-cell path's entry and inline the per-cell path into
    /// `<p>_evaluate` (gcc 12 `-O2`, the paper's system, random points: 32.4 → 28.2 ns per
    /// evaluation; BENCHMARKS.md).
    fn evaluate(&mut self, io: &Io, api: &Api, one: A::T) {
        let p = self.plan;
        let upper = api.prefix.to_uppercase();
        let num = interface_type::<A>(io);
        let signature = format!("{num} output[{upper}_N_OUTPUTS]");
        let mut o = String::new();
        let _ = writeln!(
            o,
            "void {}_evaluate(const {num} input[{upper}_N_INPUTS], {signature}) {{",
            api.prefix
        );
        for (i, v) in p.inputs.iter().enumerate() {
            let x = match io {
                Io::Direct => format!("input[{i}]"),
                Io::Q15 { inputs, .. } => {
                    format!("(int32_t)input[{i}] * {}", 1i64 << q15_shift(inputs[i]))
                }
            };
            let x = if v.clamp {
                let b = self.call("bound");
                format!("{b}({x}, {}, {})", Self::lit(v.min), Self::lit(v.max))
            } else {
                x
            };
            let _ = writeln!(o, "    const F x{i} = {x};");
        }
        let general = self.general(io, one);
        let Some(c) = crate::rust::emit::per_cell::<A>(p, io) else {
            o.push_str(&general);
            let _ = writeln!(o, "}}");
            self.out.push_str(&o);
            return;
        };
        o.push_str(&match c.form {
            CellForm::Tables => cells::dispatch(c),
            CellForm::Unrolled => unrolled::dispatch(c),
        });
        let xs: Vec<String> = (0..p.inputs.len()).map(|i| format!("x{i}")).collect();
        let params: Vec<String> = xs.iter().map(|x| format!("const F {x}")).collect();
        let _ = writeln!(o, "    evaluate_general({}, output);", xs.join(", "));
        let _ = writeln!(o, "}}");
        let _ = writeln!(
            self.out,
            "/* `{}_evaluate` for the inputs its per-cell path does not answer for: every",
            api.prefix
        );
        let _ = writeln!(
            self.out,
            "   membership, rule and defuzzifier, out of line so that the per-cell path's entry"
        );
        let _ = writeln!(self.out, "   stays small. */");
        let _ = writeln!(
            self.out,
            "static void evaluate_general({}, {signature}) {{",
            params.join(", ")
        );
        self.out.push_str(&general);
        let _ = writeln!(self.out, "}}");
        let _ = writeln!(self.out);
        self.out.push_str(&o);
    }

    /// The general path's body over the inputs `x{i}`: every membership, the rules and
    /// each output's defuzzifier, written to `output`.
    fn general(&mut self, io: &Io, one: A::T) -> String {
        let p = self.plan;
        let mut o = String::new();
        for (i, v) in p.inputs.iter().enumerate() {
            let _ = writeln!(
                o,
                "    /* {}: {} */",
                v.name,
                v.terms
                    .iter()
                    .map(|t| t.name.as_str())
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            let _ = writeln!(o, "    F m{i}[{}];", v.terms.len());
            for (t, term) in v.terms.iter().enumerate() {
                let mu = self.membership(i, t, term);
                let _ = writeln!(o, "    m{i}[{t}] = {mu};");
            }
        }
        let zero = Self::lit(A::zero());
        for (k, out) in p.outputs.iter().enumerate() {
            match &out.method {
                Method::Centroid { rows, .. } => {
                    let zeros = vec![zero.clone(); rows.len()].join(", ");
                    let _ = writeln!(o, "    F w{k}[{}] = {{{zeros}}};", rows.len());
                }
                Method::ExactCentroid { polylines, .. } => {
                    let zeros = vec![zero.clone(); polylines.len()].join(", ");
                    let _ = writeln!(o, "    F w{k}[{}] = {{{zeros}}};", polylines.len());
                }
                Method::FixedExact(c) => {
                    let zeros = vec![zero.clone(); c.terms.len()].join(", ");
                    let _ = writeln!(o, "    F w{k}[{}] = {{{zeros}}};", c.terms.len());
                }
                Method::Weighted { .. } => {
                    self.used.insert("sums");
                    let _ = writeln!(o, "    rt_sums s{k} = {{0, 0}};");
                }
            }
            let _ = writeln!(o, "    int fired{k} = 0;");
        }
        if !p.rules.is_empty() {
            let _ = writeln!(o, "    F d;");
        }
        self.rules(&mut o, one);
        for (k, out) in p.outputs.iter().enumerate() {
            let value = match &out.method {
                Method::Centroid { .. } | Method::ExactCentroid { .. } | Method::FixedExact(_) => {
                    format!("centroid{k}(w{k})")
                }
                Method::Weighted { average: true, .. } => {
                    format!("{}(s{k})", self.call("weighted_average"))
                }
                Method::Weighted { average: false, .. } => {
                    format!("{}(s{k})", self.call("weighted_sum"))
                }
            };
            let mut y = format!("(fired{k} ? {value} : {})", Self::lit(out.default));
            if out.clamp {
                let b = self.call("bound");
                y = format!("{b}({y}, {}, {})", Self::lit(out.min), Self::lit(out.max));
            }
            let y = match io {
                Io::Direct => y,
                Io::Q15 { outputs, .. } => {
                    format!("rt_to_q15({y}, {})", q15_shift(outputs[k]))
                }
            };
            let _ = writeln!(o, "    output[{k}] = {y};");
        }
        o
    }

    /// The rules, consecutive ones with one guard under one `if`, each quoted.
    fn rules(&mut self, o: &mut String, one: A::T) {
        let p = self.plan;
        let n = p.inputs.len();
        let zero = Self::lit(A::zero());
        let mut k = 0;
        while k < p.rules.len() {
            let guard = p.rules[k].guard;
            let end = p.rules[k..]
                .iter()
                .position(|r| r.guard != guard || guard.is_none())
                .map_or(p.rules.len(), |e| k + e.max(1));
            let indent = if let Some((i, t)) = guard {
                let _ = writeln!(o, "    if (m{i}[{t}] != {zero}) {{");
                "        "
            } else {
                "    "
            };
            for (r, rule) in p.rules.iter().enumerate().take(end).skip(k) {
                let _ = writeln!(
                    o,
                    "{indent}/* {} (rule {r}) */",
                    p.rule_text(rule).replace("*/", "* /")
                );
                let mut d = self.cond(&rule.cond);
                if let Some(w) = rule.weight {
                    d = format!("{}({}, {d})", self.call("t_prod"), Self::lit(w));
                }
                let _ = writeln!(o, "{indent}d = {d};");
                let fires = self.call(A::fires_helper(rule.firing));
                let _ = writeln!(o, "{indent}if ({fires}(d)) {{");
                for &(out, t) in &rule.consequents {
                    let _ = writeln!(o, "{indent}    fired{out} = 1;");
                    match &p.outputs[out].method {
                        Method::Centroid { .. }
                        | Method::ExactCentroid { .. }
                        | Method::FixedExact(_) => {
                            let f = self.call("s_max");
                            let _ = writeln!(o, "{indent}    w{out}[{t}] = {f}(w{out}[{t}], d);");
                        }
                        Method::Weighted { values, .. } => {
                            let z = self.ts_value(&values[t], n, one);
                            let f = self.call("weigh");
                            let _ = writeln!(o, "{indent}    {f}(&s{out}, d, {z});");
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

    fn cond(&mut self, c: &Cond) -> String {
        match c {
            Cond::Is {
                input,
                term,
                hedges,
            } => {
                let mut acc = format!("m{input}[{term}]");
                for h in hedges.iter().rev() {
                    let f = match h {
                        PlanHedge::Not => self.call("h_not"),
                        PlanHedge::Very => self.call("h_very"),
                    };
                    acc = format!("{f}({acc})");
                }
                acc
            }
            Cond::And(norm, l, r) => {
                let f = match norm {
                    TNorm::AlgebraicProduct => self.call("t_prod"),
                    _ => self.call("t_min"),
                };
                format!("{f}({}, {})", self.cond(l), self.cond(r))
            }
            Cond::Or(norm, l, r) => {
                let f = match norm {
                    SNorm::AlgebraicSum => self.call("s_asum"),
                    _ => self.call("s_max"),
                };
                format!("{f}({}, {})", self.cond(l), self.cond(r))
            }
            Cond::Not(e) => {
                let f = self.call("h_not");
                format!("{f}({})", self.cond(e))
            }
        }
    }

    fn ts_value(&mut self, v: &TsValue<A::T>, n: usize, one: A::T) -> String {
        match v {
            TsValue::Constant(c) => Self::lit(*c),
            TsValue::Linear(cs, c) => {
                let f = self.call("linear");
                let acc = cs
                    .iter()
                    .enumerate()
                    .take(n)
                    .fold(Self::lit(A::zero()), |acc, (i, &c)| {
                        format!("{f}({acc}, {}, x{i})", Self::lit(c))
                    });
                match c {
                    Some(c) => format!("{f}({acc}, {}, {})", Self::lit(one), Self::lit(*c)),
                    None => acc,
                }
            }
        }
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
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(res * size::<A>());
        let imply = match implication {
            TNorm::AlgebraicProduct => self.call("imply_prod"),
            _ => self.call("imply_min"),
        };
        let centroid = self.call("centroid");
        let zero = Self::lit(A::zero());
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/* `{}`: the centre of gravity of the activated terms over {res} samples. */",
            out.name
        );
        let _ = writeln!(o, "static F centroid{k}(const F w[{}]) {{", rows.len());
        let _ = writeln!(o, "    F y[{res}] = {{{zero}}};");
        let _ = writeln!(o, "    uint32_t lo = {res}u, hi = 0u;");
        for (t, row) in rows.iter().enumerate() {
            let Some(row) = row else { continue };
            let end = row.start + row.values.len();
            let _ = writeln!(o, "    if (w[{t}] > {zero}) {{");
            let _ = writeln!(
                o,
                "        {imply}(&y[{}], T{k}_{t}, {}u, w[{t}]);",
                row.start,
                row.values.len()
            );
            let _ = writeln!(
                o,
                "        if (lo > {}u) {{ lo = {}u; }}",
                row.start, row.start
            );
            let _ = writeln!(o, "        if (hi < {end}u) {{ hi = {end}u; }}");
            let _ = writeln!(o, "    }}");
        }
        let fallback = if A::CENTROID_FALLBACK {
            format!(", {}", Self::lit(out.default))
        } else {
            String::new()
        };
        let _ = writeln!(o, "    return {centroid}(y, X{k}, lo, hi{fallback});");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    /// The fixed-point analytic centroid of output `k` ([`fixed_exact`]).
    fn fixed_exact(&mut self, k: usize) {
        let out = &self.plan.outputs[k];
        let Method::FixedExact(c) = &out.method else {
            return;
        };
        // The two int64_t sums, the previous degree and a lens's two sums.
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(4 * 8 + 4);
        let helpers = (self.call("fx_term"), self.call("fx_centroid"));
        let text = fixed_exact::centroid(
            k,
            &out.name,
            c,
            &Self::lit(out.default),
            (&helpers.0, &helpers.1),
        );
        self.out.push_str(&text);
    }

    fn pairwise_centroid(&mut self, k: usize) {
        let out = &self.plan.outputs[k];
        let Method::ExactCentroid {
            pairwise: Some(shapes),
            ..
        } = &out.method
        else {
            return;
        };
        self.footprint.stack_bytes = self.footprint.stack_bytes.max(3 * size::<A>());
        let term = self.call("pairwise_term");
        let finish = self.call("pairwise_centroid");
        let zero = Self::lit(A::zero());
        let o = &mut self.out;
        let _ = writeln!(
            o,
            "/* `{}`: the exact centre of gravity of the activated terms' piecewise-linear",
            out.name
        );
        let _ = writeln!(
            o,
            "   aggregate in closed form (trapezoids overlapping only their neighbours). */"
        );
        let _ = writeln!(o, "static F centroid{k}(const F w[{}]) {{", shapes.len());
        let _ = writeln!(
            o,
            "    F area2 = {zero}, moment6 = {zero}, previous = {zero};"
        );
        for t in 0..shapes.len() {
            let _ = writeln!(
                o,
                "    {term}(&area2, &moment6, &previous, w[{t}], &S{k}_{t});"
            );
        }
        let _ = writeln!(o, "    return {finish}(area2, moment6);");
        let _ = writeln!(o, "}}");
        let _ = writeln!(o);
    }

    fn consts(&mut self) {
        let size = size::<A>();
        let p = self.plan;
        let l = Self::lit;
        let mut o = String::new();
        for (i, v) in p.inputs.iter().enumerate() {
            for (t, term) in v.terms.iter().enumerate() {
                if let Shape::Discrete(points) = &term.shape {
                    self.footprint.const_bytes += 2 * size * points.len();
                    let pts: Vec<String> = points
                        .iter()
                        .map(|(x, y)| format!("{}, {}", l(*x), l(*y)))
                        .collect();
                    let _ = writeln!(o, "/* `{}` is `{}`: its points. */", v.name, term.name);
                    let _ = writeln!(
                        o,
                        "static const F P{i}_{t}[{}] = {{{}}};",
                        2 * points.len(),
                        pts.join(", ")
                    );
                }
            }
        }
        for (k, out) in p.outputs.iter().enumerate() {
            match &out.method {
                Method::ExactCentroid {
                    pairwise: Some(shapes),
                    ..
                } => {
                    self.used.insert("shape");
                    for (t, slot) in shapes.iter().enumerate() {
                        self.footprint.const_bytes += 12 * size;
                        let clip = |c: &ClipSums<A::T>| {
                            format!(
                                "{{{}, {}, {}, {}, {}, {}}}",
                                l(c.top),
                                l(c.a0),
                                l(c.a1),
                                l(c.m0),
                                l(c.m1),
                                l(c.m2)
                            )
                        };
                        let _ = writeln!(
                            o,
                            "/* `{}` is `{}`: its clipped sums, and its lens's with the previous term. */",
                            out.name, out.terms[t]
                        );
                        let _ = writeln!(
                            o,
                            "static const rt_shape S{k}_{t} = {{{}, {}}};",
                            clip(&slot.term_sums),
                            clip(&slot.lens_sums)
                        );
                    }
                }
                Method::FixedExact(c) => {
                    self.used.insert("trap");
                    let (text, bytes) = fixed_exact::consts(k, &out.name, &out.terms, c);
                    self.footprint.const_bytes += bytes;
                    o.push_str(&text);
                }
                Method::Centroid { xs, rows, .. } => {
                    self.footprint.const_bytes += size * xs.len();
                    let _ = writeln!(o, "/* `{}`: the sample points. */", out.name);
                    let _ = writeln!(o, "static const F X{k}[{}] = {{", xs.len());
                    array_body::<A>(&mut o, xs);
                    let _ = writeln!(o, "}};");
                    for (t, row) in rows.iter().enumerate() {
                        let Some(row) = row else { continue };
                        self.footprint.const_bytes += size * row.values.len();
                        let _ = writeln!(
                            o,
                            "/* `{}` is `{}`: memberships at samples {}..{}. */",
                            out.name,
                            out.terms[t],
                            row.start,
                            row.start + row.values.len()
                        );
                        let _ = writeln!(o, "static const F T{k}_{t}[{}] = {{", row.values.len());
                        array_body::<A>(&mut o, &row.values);
                        let _ = writeln!(o, "}};");
                    }
                }
                _ => {}
            }
        }
        let _ = writeln!(o);
        self.consts = o;
    }
}

/// Values eight to a line, as a C initialiser's body.
pub fn array_body<A: CArith>(o: &mut String, values: &[A::T]) {
    for chunk in values.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|&v| A::c_literal(v)).collect();
        let _ = writeln!(o, "    {},", line.join(", "));
    }
}
