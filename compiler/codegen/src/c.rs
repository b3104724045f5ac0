//! The C99 backend: a header and a source file per fuzzy system, for firmware written in
//! C. It prints the very plan the Rust backend prints ([`crate::rust::prepare`]: one
//! lowering, one quantisation, one measured bound), through C helpers that repeat the
//! Rust preludes operation for operation ([`prelude`]), so the bound the in-process
//! model measures holds for the C code too (the test suite compiles it and checks that
//! it returns the model's bits).
//!
//! The code is freestanding-friendly: no allocation, no recursion, no mutable static
//! state, `<stdint.h>` always and `<math.h>` in float modules only (for the `NAN` and
//! `INFINITY` macros; no libm function is called, so nothing needs `-lm`). It builds
//! without a warning under `-std=c99 -Wall -Wextra -Werror -pedantic -Wconversion
//! -Wshadow`; the fixed-point paths shift no negative value and overflow no signed
//! integer. Float modules assume IEEE arithmetic in the declared type
//! (`FLT_EVAL_METHOD == 0`, as on x86-64 SSE and Cortex-M4F) and no contraction into
//! fused multiply-adds (GCC's default under `-std=c99`; pass `-ffp-contract=off`
//! with `-std=gnu99`).
//!
//! Inputs out of range: an input with `lock_range` is clamped first; otherwise the
//! memberships are evaluated where the input lies (shoulders extend, other terms give 0),
//! as the engine does; a fixed-point input saturates at its representation's limits.
//! A NaN float input gives NaN memberships; rules ignore NaN operands of min and max as
//! the engine does, so outputs follow the engine (NaN or DEFAULT). A table module
//! saturates inputs to its box; a NaN input gives NaN outputs.

pub mod emit;
pub mod prelude;
pub mod table;

/// The flags the generated C is written to build under without a warning (errors with
/// `-Werror`): the test suite and the comparison bench compile with exactly these, so a
/// firmware team can copy them into its own build and expect the same.
pub const WARNING_FLAGS: [&str; 7] = [
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wconversion",
    "-Wshadow",
];

use fcl_runtime::fuzzy::FuzzySystem;

use crate::rust::arith::{Arith, F32, F64, Fixed};
use crate::rust::emit::{Footprint, Io};
use crate::rust::plan::{Method, Plan, Unsupported};
use crate::rust::{
    HeaderTarget, Model, NumberType, Prepared, Program, RustOptions, Strategy, Typed, header,
    prepare,
};

/// A number type as C spells it.
pub trait CArith: Arith {
    /// The C type of [`Arith::T`].
    const C_TYPE: &'static str;
    /// The helpers of this type.
    const HELPERS: &'static [prelude::Helper];
    /// The float literal suffix that replaces `@` in the helpers.
    const SUFFIX: &'static str;
    /// Whether the module needs `<math.h>` (for `NAN` and `INFINITY`).
    const MATH_H: bool;
    /// The helper that finds an input's direct bin from the bits of a sum, which a
    /// union of `F` with the unsigned integer of its width reads (`direct_bin64`,
    /// `direct_bin32`; fixed point has no unrolled path).
    const DIRECT_BIN: &'static str;
    /// The C literal of a constant.
    fn c_literal(v: Self::T) -> String;
}

fn float_literal(finite: String, nan: bool, inf: Option<bool>) -> String {
    match (nan, inf) {
        (true, _) => "NAN".to_string(),
        (_, Some(true)) => "INFINITY".to_string(),
        (_, Some(false)) => "(-INFINITY)".to_string(),
        _ => finite,
    }
}

impl CArith for F64 {
    const C_TYPE: &'static str = "double";
    const HELPERS: &'static [prelude::Helper] = prelude::FLOAT;
    const SUFFIX: &'static str = "";
    const MATH_H: bool = true;
    const DIRECT_BIN: &'static str = "direct_bin64";
    fn c_literal(v: f64) -> String {
        let inf = v.is_infinite().then_some(v > 0.0);
        float_literal(format!("{v:e}"), v.is_nan(), inf)
    }
}

impl CArith for F32 {
    const C_TYPE: &'static str = "float";
    const HELPERS: &'static [prelude::Helper] = prelude::FLOAT;
    const SUFFIX: &'static str = "f";
    const MATH_H: bool = true;
    const DIRECT_BIN: &'static str = "direct_bin32";
    fn c_literal(v: f32) -> String {
        let inf = v.is_infinite().then_some(v > 0.0);
        float_literal(format!("{v:e}f"), v.is_nan(), inf)
    }
}

impl CArith for Fixed {
    const C_TYPE: &'static str = "int32_t";
    const HELPERS: &'static [prelude::Helper] = prelude::FIXED;
    const SUFFIX: &'static str = "";
    const MATH_H: bool = false;
    const DIRECT_BIN: &'static str = "";
    fn c_literal(v: i32) -> String {
        if v == i32::MIN {
            "INT32_MIN".to_string()
        } else {
            v.to_string()
        }
    }
}

/// A generated header and source and what was measured about them.
#[derive(Clone, Debug)]
pub struct GeneratedC {
    /// The file stem and identifier prefix (the block's name, lower case, `[a-z0-9_]`).
    pub prefix: String,
    /// `<prefix>.h`.
    pub header: String,
    /// `<prefix>.c`.
    pub source: String,
    /// Per output, the largest `|generated - engine|` seen.
    pub max_error: Vec<f64>,
    /// Per output, the stated bound.
    pub bound: Vec<f64>,
    /// Points measured.
    pub points: usize,
    /// Static and stack sizes (as the emitter counts them).
    pub footprint: Footprint,
    /// The in-process model: what the C code computes, bit for bit.
    pub model: Model,
}

/// The identifier prefix of a block: its name in lower case, other characters as `_`,
/// with a leading `_` added when it would start with a digit.
pub fn prefix(block: &str) -> String {
    let mut p: String = block
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if p.is_empty() || p.starts_with(|c: char| c.is_ascii_digit()) {
        p.insert(0, '_');
    }
    p
}

/// Generates `<block>.h` and `<block>.c` for `system`, with the bound measured on the
/// shared plan's model.
///
/// # Errors
/// What [`crate::rust::generate`] refuses, and the analytic centroid of outputs whose
/// terms are not a trapezoid partition (C has the closed form only, not the sweep).
pub fn generate(system: &FuzzySystem, options: &RustOptions) -> Result<GeneratedC, Unsupported> {
    // Fixed point has its own refusals (`rust::plan::fixed_exact`), made by `prepare`.
    let fixed = matches!(options.number, NumberType::Q15 | NumberType::Q16_16);
    if options.strategy == Strategy::Exact && !fixed {
        refuse_sweep(&Plan::lower(system)?)?;
    }
    let p = prepare(system, options)?;
    let prefix = prefix(&system.name);
    let parts = match &p.typed {
        Typed::F64(program) => emit_program::<F64>(system, program, &p, &prefix, 1.0),
        Typed::F32(program) => emit_program::<F32>(system, program, &p, &prefix, 1.0),
        Typed::Fixed(program) => {
            emit_program::<Fixed>(system, program, &p, &prefix, crate::rust::arith::fixed::ONE)
        }
    };
    let target = HeaderTarget {
        name: "c",
        api: "<P>_N_INPUTS/OUTPUTS, <p>_input_names/min/max, <p>_output_names/min/max, \
              <p>_evaluate(input, output)",
    };
    let head = header(system, options, &p, parts.footprint, &target);
    let api = target.api.replace("<P>", &prefix.to_uppercase());
    let head = head.replace(target.api, &api.replace("<p>", &prefix));
    Ok(GeneratedC {
        header: format!("{head}{}", parts.header),
        source: format!("{head}{}", parts.source),
        prefix,
        max_error: p.max_error,
        bound: p.bound,
        points: p.points,
        footprint: parts.footprint,
        model: p.model,
    })
}

/// The analytic centroid is generated in C in closed form only: outputs whose terms are
/// trapezoids overlapping only their neighbours under the minimum implication.
fn refuse_sweep(plan: &Plan<f64>) -> Result<(), Unsupported> {
    for o in &plan.outputs {
        if let Method::ExactCentroid { pairwise: None, .. } = o.method {
            return Err(Unsupported(format!(
                "output `{}`: COG_EXACT in C is generated in closed form only, for terms that \
                 are trapezoids (or triangles) overlapping only their neighbours under the \
                 minimum implication; these terms need the general sweep, which the Rust \
                 backend has (--target rust) or use COG with a RESOLUTION",
                o.name
            )));
        }
    }
    Ok(())
}

/// The two files' bodies and the footprint.
pub struct Parts {
    /// After the header comment: the `.h`.
    pub header: String,
    /// After the header comment: the `.c`.
    pub source: String,
    /// Sizes.
    pub footprint: Footprint,
}

fn emit_program<A: CArith>(
    system: &FuzzySystem,
    program: &Program<A::T>,
    p: &Prepared,
    prefix: &str,
    one: A::T,
) -> Parts {
    let api = emit::Api::of::<A>(system, p, prefix);
    match program {
        Program::Exact(plan) => emit::module::<A>(plan, &p.io, &api, one),
        Program::Table(t) => table::module::<A>(t, &p.io, &api),
    }
}

/// The interface type of a module: the internal type, or `int16_t` for q15.
pub fn interface_type<A: CArith>(io: &Io) -> &'static str {
    match io {
        Io::Direct => A::C_TYPE,
        Io::Q15 { .. } => "int16_t",
    }
}
