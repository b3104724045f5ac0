//! The `no_std` Rust backend: one self-contained module per fuzzy system, with no
//! allocation, no dependencies and no panic paths, for firmware without an interpreter.
//!
//! # Pipeline
//!
//! [`plan::Plan::lower`] reduces the lowered system to the operations the generated code
//! performs (refusing, by name, every feature it would not reproduce); the plan is
//! quantised to the chosen number type; [`emit`] prints it; [`model`] runs the same plan
//! in-process through the very helper source that is copied into the module
//! (`prelude_float.rs`, `prelude_fixed.rs`). The stated error bound is measured on that
//! model against the exact engine, so it describes the generated arithmetic without
//! compiling anything (the test suite compiles the modules and checks that they agree).
//!
//! # Strategy `exact`
//!
//! Specialised inference: input memberships in closed form, rules unrolled and grouped
//! under the membership that gates them (only rules that can fire are visited), the
//! activation of each output term merged by maximum (exact for min and product
//! implication), and each centroid sampling only the activated terms over their non-zero
//! samples, from const tables. The defuzzification is the engine's: a sampled `Centroid`
//! is sampled at the same points, and `f64` code differs from the engine only in the order
//! of the centroid's sums (four lanes, for speed): a few ulps. The analytic centroid
//! (`COG_EXACT`) implies the activated terms' const polylines into a stack buffer sized
//! at generation time and integrates their upper envelope in one sweep over the vertices
//! (the engine merges pairwise, so the two agree to rounding); a fuzzy partition under the
//! minimum takes the closed form. In fixed point only the closed form is generated, with
//! the scaling of [`plan::fixed_exact`]'s range analysis (other systems are refused,
//! saying why).
//!
//! # Number types
//!
//! `f32` and `f64` run the engine's formulas (fuzzylite's 1e-6 tolerance included).
//! `q16.16` is `i32` with 16 fraction bits throughout; `q15` is `i16` at the interface,
//! with a power-of-two scale per variable (`real = q · 2^(e − 15)`, `e` the smallest with
//! `2^e ≥` the largest magnitude of the range, at least −1; the top of a range may
//! saturate to one unit below), and Q16.16 inside. Fixed-point inputs outside the range
//! saturate at the representation's limits; a fixed-point centroid with zero area gives
//! the output's `DEFAULT` (floats give NaN, as the engine).

pub mod arith;
pub mod emit;
pub mod model;
pub mod plan;
pub mod proven;
pub mod prune;
pub mod table;

use std::fmt::Write;

use fcl_runtime::fuzzy::{Defuzzifier, Engine, FuzzySystem};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;
use sha2::{Digest, Sha256};

use arith::{Arith, ConstantError, F32, F64, Fixed};
use emit::{Footprint, Io, q15_shift};
use plan::{Plan, Unsupported};

/// How the generated module computes.
#[derive(Clone, Debug, PartialEq)]
pub enum Strategy {
    /// Specialised inference (see the module docs).
    Exact,
    /// The table backend's grid as const arrays, interpolated multilinearly; inputs
    /// saturate to the table's box.
    Table(crate::table::TableOptions),
}

/// The number type of the generated module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumberType {
    /// IEEE binary32.
    F32,
    /// IEEE binary64.
    F64,
    /// `i16` q15 at the interface, Q16.16 inside.
    Q15,
    /// `i32` Q16.16.
    Q16_16,
}

impl NumberType {
    /// The spelling of `--float`.
    pub fn name(self) -> &'static str {
        match self {
            NumberType::F32 => "f32",
            NumberType::F64 => "f64",
            NumberType::Q15 => "q15",
            NumberType::Q16_16 => "q16.16",
        }
    }
}

impl std::str::FromStr for NumberType {
    type Err = UnknownNumberType;
    fn from_str(s: &str) -> Result<Self, UnknownNumberType> {
        match s {
            "f32" => Ok(NumberType::F32),
            "f64" => Ok(NumberType::F64),
            "q15" => Ok(NumberType::Q15),
            "q16.16" => Ok(NumberType::Q16_16),
            _ => Err(UnknownNumberType(s.to_string())),
        }
    }
}

/// A `--float` spelling that names no [`NumberType`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown number type `{0}` (expected f32, f64, q15 or q16.16)")]
pub struct UnknownNumberType(pub String);

/// What to generate, and what the header records about where it came from.
#[derive(Clone, Debug)]
pub struct RustOptions {
    /// The strategy.
    pub strategy: Strategy,
    /// The number type.
    pub number: NumberType,
    /// The source file's name as given, for the header.
    pub source_name: String,
    /// The source text, hashed into the header.
    pub source_text: String,
    /// The seed of the random measurement points (printed in the header).
    pub seed: u64,
    /// Random measurement points on top of the grid.
    pub random_points: usize,
    /// Emit the per-cell plan ([`plan::cells`]) when the system qualifies: faster on the
    /// host, but its tables cost flash (78 kB for the paper's system), so firmware opts in.
    pub cell_plan: bool,
    /// The `--compat` value the model was read with (`fuzzylite8`: pyfuzzylite 8's
    /// semantics, e.g. exact firing), for the header's options line; `None` without one.
    pub compat: Option<String>,
    /// Emit the per-cell plan unrolled ([`plan::unrolled`]): straight-line code per pair
    /// of wide cells, no firing tables; faster than [`RustOptions::cell_plan`], its cost
    /// is code (the header's memory line states how much). Wins over `cell_plan`.
    pub unroll: bool,
}

impl RustOptions {
    /// Options with the default measurement (seed 2018, 50 000 uniform and 50 000 near-face random points).
    pub fn new(strategy: Strategy, number: NumberType, source_name: &str, source: &str) -> Self {
        RustOptions {
            strategy,
            number,
            source_name: source_name.to_string(),
            source_text: source.to_string(),
            seed: 2018,
            random_points: 50_000,
            cell_plan: false,
            compat: None,
            unroll: false,
        }
    }
}

/// A generated module and what was measured about it.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The Rust source.
    pub code: String,
    /// Per output, the largest `|generated - engine|` seen over the measurement points.
    pub max_error: Vec<f64>,
    /// Per output, the stated bound: `max_error` rounded up to two significant digits.
    pub bound: Vec<f64>,
    /// How many points were measured.
    pub points: usize,
    /// Per output, the proven bound the header states beside the measured one (a
    /// sampled centroid of the exact strategy in `f64`; `None` for other outputs).
    pub proven: Vec<Option<f64>>,
    /// Static and stack sizes.
    pub footprint: Footprint,
    /// The in-process model of the generated code.
    pub model: Model,
}

/// The generated arithmetic, run in-process: what the module computes, bit for bit.
#[derive(Clone, Debug)]
pub struct Model {
    kind: ModelKind,
}

#[derive(Clone, Debug)]
enum ModelKind {
    F64(Runner<f64>),
    F32(Runner<f32>),
    Fixed(Runner<i32>, Io),
}

/// What a module computes: specialised inference or a table.
#[derive(Clone, Debug)]
pub(crate) enum Program<T> {
    /// Specialised inference.
    Exact(Plan<T>),
    /// A table.
    Table(table::TablePlan<T>),
}

/// A program as the model runs it: the exact strategy's plan specialised into flat
/// arrays once, a table as it is.
#[derive(Clone, Debug)]
enum Runner<T> {
    Exact(model::Specialised<T>),
    Table(table::TablePlan<T>),
}

impl<T: Copy + Default> Runner<T> {
    fn of<A: Arith<T = T>>(p: Program<T>) -> Runner<T> {
        match p {
            Program::Exact(plan) => Runner::Exact(model::Specialised::new::<A>(plan)),
            Program::Table(t) => Runner::Table(t),
        }
    }

    fn run<A: Arith<T = T>>(&self, x: &[T], one: T, s: &mut model::Scratch<A>, out: &mut Vec<T>) {
        match self {
            Runner::Exact(p) => model::evaluate_into::<A>(p, x, one, s, out),
            Runner::Table(t) => {
                out.clear();
                out.extend(table::evaluate::<A>(t, x));
            }
        }
    }
}

/// Reusable buffers for [`Model::evaluate_with`], one set per number type, so that the
/// bound measurement does not allocate per point.
#[derive(Clone, Debug, Default)]
pub struct ModelScratch {
    raw: Vec<f64>,
    f64: (model::Scratch<F64>, Vec<f64>),
    f32: (model::Scratch<F32>, Vec<f32>, Vec<f32>),
    fixed: (model::Scratch<Fixed>, Vec<i32>, Vec<i32>),
}

impl Model {
    /// The interface value (`Num`, widened to `f64` exactly) of a real input `i`:
    /// rounded to the type, saturated for fixed point.
    pub fn raw_input(&self, i: usize, real: f64) -> f64 {
        match &self.kind {
            ModelKind::F64(_) => real,
            ModelKind::F32(_) => real as f32 as f64,
            ModelKind::Fixed(_, Io::Direct) => fixed_round(real * 65536.0, i32::MIN, i32::MAX),
            ModelKind::Fixed(_, Io::Q15 { inputs, .. }) => {
                let e = inputs[i];
                fixed_round(real * 2f64.powi(15 - e), i16::MIN as i32, i16::MAX as i32)
            }
        }
    }

    /// A real output from its interface value.
    pub fn real_output(&self, o: usize, raw: f64) -> f64 {
        match &self.kind {
            ModelKind::F64(_) | ModelKind::F32(_) => raw,
            ModelKind::Fixed(_, Io::Direct) => raw / 65536.0,
            ModelKind::Fixed(_, Io::Q15 { outputs, .. }) => raw * 2f64.powi(outputs[o] - 15),
        }
    }

    /// The module's `evaluate` on interface values (each an exact `Num` value as `f64`).
    pub fn evaluate_raw(&self, raw: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        self.evaluate_raw_with(raw, &mut ModelScratch::default(), &mut out);
        out
    }

    /// [`Model::evaluate_raw`] into `out`, with reusable buffers.
    fn evaluate_raw_with(&self, raw: &[f64], s: &mut ModelScratch, out: &mut Vec<f64>) {
        out.clear();
        match &self.kind {
            ModelKind::F64(p) => {
                let (scratch, y) = &mut s.f64;
                p.run::<F64>(raw, 1.0, scratch, y);
                out.extend_from_slice(y);
            }
            ModelKind::F32(p) => {
                let (scratch, x, y) = &mut s.f32;
                x.clear();
                x.extend(raw.iter().map(|&v| v as f32));
                p.run::<F32>(x, 1.0, scratch, y);
                out.extend(y.iter().map(|&v| f64::from(v)));
            }
            ModelKind::Fixed(p, io) => {
                let (scratch, x, y) = &mut s.fixed;
                x.clear();
                x.extend(raw.iter().enumerate().map(|(i, &v)| match io {
                    Io::Direct => v as i32,
                    Io::Q15 { inputs, .. } => (v as i32) << q15_shift(inputs[i]),
                }));
                p.run::<Fixed>(x, arith::fixed::ONE, scratch, y);
                out.extend(y.iter().enumerate().map(|(o, &v)| match io {
                    Io::Direct => v as f64,
                    Io::Q15 { outputs, .. } => {
                        let r = arith::fixed::div_round(v as i64, 1i64 << q15_shift(outputs[o]));
                        r.clamp(i16::MIN as i32, i16::MAX as i32) as f64
                    }
                }));
            }
        }
    }

    /// Real inputs in, real outputs out, through the interface representation.
    pub fn evaluate(&self, real: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        self.evaluate_with(real, &mut ModelScratch::default(), &mut out);
        out
    }

    /// [`Model::evaluate`] into `out`, with buffers reused across calls (no allocation
    /// once they have grown).
    pub fn evaluate_with(&self, real: &[f64], s: &mut ModelScratch, out: &mut Vec<f64>) {
        let mut raw = std::mem::take(&mut s.raw);
        raw.clear();
        raw.extend(real.iter().enumerate().map(|(i, &x)| self.raw_input(i, x)));
        self.evaluate_raw_with(&raw, s, out);
        s.raw = raw;
        for (o, y) in out.iter_mut().enumerate() {
            *y = self.real_output(o, *y);
        }
    }
}

fn fixed_round(v: f64, lo: i32, hi: i32) -> f64 {
    v.round().clamp(lo as f64, hi as f64)
}

/// The q15 exponent of a range: the smallest `e >= -1` with `2^e >= max(|min|, |max|)`.
fn q15_exponent(min: f64, max: f64) -> i32 {
    let m = min.abs().max(max.abs());
    let mut e = -1;
    while 2f64.powi(e) < m && e < 15 {
        e += 1;
    }
    e
}

/// A program quantised to one number type: what every backend prints.
#[derive(Clone, Debug)]
pub(crate) enum Typed {
    /// `f64`.
    F64(Program<f64>),
    /// `f32`.
    F32(Program<f32>),
    /// Q16.16 inside (also q15 at the interface).
    Fixed(Program<i32>),
}

/// A system lowered, quantised and measured once, so that the Rust and the C backend
/// print one plan and state one bound for it.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    /// The program in the chosen number type.
    pub typed: Typed,
    /// The interface representation.
    pub io: Io,
    /// The in-process model of the program.
    pub model: Model,
    /// Per output, the largest error seen.
    pub max_error: Vec<f64>,
    /// Per output, the stated bound.
    pub bound: Vec<f64>,
    /// Points measured.
    pub points: usize,
    /// Grid points per axis of the measurement.
    pub grid: usize,
}

/// Lowers `system` to a program, quantises it and measures its model against the engine.
///
/// # Errors
/// When the system uses a feature the backends do not generate (named in the message),
/// or a constant the number type cannot represent.
/// Marks `plan`'s per-cell plan, if it has one, for the unrolled form, or refuses when
/// its code would exceed [`plan::unrolled::MAX_UNROLLED_OPS`] or an input has more wide
/// cells than the dispatch's byte tables number ([`plan::unrolled::MAX_WIDE_CELLS`]).
fn unroll(plan: &mut Plan<f64>) -> Result<(), Unsupported> {
    let outputs = plan.outputs.len();
    let Some(cells) = plan.cells.as_deref_mut() else {
        return Ok(());
    };
    let pairs = plan::unrolled::unrolled_pairs(cells, outputs);
    let size = plan::unrolled::unrolled_size(cells, &pairs);
    if size.ops() > plan::unrolled::MAX_UNROLLED_OPS {
        return Err(Unsupported(format!(
            "--unroll: {} pairs of cells with {} firings and {} slot sums is {} operations of \
             straight-line code, above the limit of {}; use --cell-plan (tables, within their own 128 KiB) or neither",
            size.pairs,
            size.firings,
            size.slots,
            size.ops(),
            plan::unrolled::MAX_UNROLLED_OPS
        )));
    }
    if plan::unrolled::WideNumbers::of(cells).is_none() {
        return Err(Unsupported(format!(
            "--unroll: an input has more than {} wide cells (open intervals between the \
             terms' vertices), which the dispatch's byte tables cannot number; use --cell-plan or neither",
            plan::unrolled::MAX_WIDE_CELLS
        )));
    }
    cells.form = plan::cells::CellForm::Unrolled;
    Ok(())
}

pub(crate) fn prepare(
    system: &FuzzySystem,
    options: &RustOptions,
) -> Result<Prepared, Unsupported> {
    for v in &system.inputs {
        if !(v.min.is_finite() && v.max.is_finite()) {
            return Err(Unsupported(format!(
                "input `{}`: an infinite range (the error bound is measured over the input box)",
                v.name
            )));
        }
    }
    // A table's own measurement (the one `--target table` states), kept so that both
    // routes to the same grid state one bound.
    let mut table_bound = None;
    let program = match &options.strategy {
        Strategy::Exact => {
            let mut plan = Plan::lower(system)?;
            let tables_fit = plan
                .cells
                .as_ref()
                .is_some_and(|c| c.fits() && c.bytes(8) <= plan::cells::MAX_PLAN_BYTES);
            if options.unroll {
                unroll(&mut plan)?;
            } else if !(options.cell_plan && tables_fit) {
                plan.cells = None;
            }
            Program::Exact(plan)
        }
        Strategy::Table(t) => {
            let compiled = crate::table::build(system, t)
                .map_err(|e| Unsupported(format!("table strategy: {e}")))?;
            table_bound = Some(compiled.bound.clone());
            Program::Table(table::TablePlan::of(&compiled.table))
        }
    };
    let io = match options.number {
        NumberType::Q15 => Io::Q15 {
            inputs: system
                .inputs
                .iter()
                .map(|v| q15_exponent(v.min, v.max))
                .collect(),
            outputs: system
                .outputs
                .iter()
                .map(|v| q15_exponent(v.min, v.max))
                .collect(),
        },
        _ => Io::Direct,
    };
    let (typed, model) = match options.number {
        NumberType::F64 => (
            Typed::F64(program.clone()),
            ModelKind::F64(Runner::of::<F64>(program)),
        ),
        NumberType::F32 => {
            let p = map_program(&program, &|v| F32::constant(v))?;
            (Typed::F32(p.clone()), ModelKind::F32(Runner::of::<F32>(p)))
        }
        NumberType::Q16_16 | NumberType::Q15 => {
            let program = fixed_exact_centroids(program, options.number)?;
            let p = map_program(&program, &Fixed::constant)?;
            (
                Typed::Fixed(p.clone()),
                ModelKind::Fixed(Runner::of::<Fixed>(p), io.clone()),
            )
        }
    };
    let model = Model { kind: model };
    // The model is also measured where the table's own check found its worst error.
    let extra = table_bound.as_ref().map_or(&[][..], |b| &b.worst_input[..]);
    let (mut max_error, points, grid) = measure(system, &model, options, extra)?;
    if let Some(t) = &table_bound {
        // One bound per grid: never below what `--target table` states for it.
        for (e, &f) in max_error.iter_mut().zip(&t.per_output) {
            *e = e.max(f);
        }
    }
    let bound: Vec<f64> = max_error.iter().map(|&e| round_up(e)).collect();
    Ok(Prepared {
        typed,
        io,
        model,
        max_error,
        bound,
        points,
        grid,
    })
}

/// Generates the module for `system`, measures its error against the exact engine, and
/// writes the header.
///
/// # Errors
/// When the system uses a feature the backend does not generate (named in the message),
/// or a constant the number type cannot represent.
pub fn generate(system: &FuzzySystem, options: &RustOptions) -> Result<Generated, Unsupported> {
    let p = prepare(system, options)?;
    let (body, footprint) = match &p.typed {
        Typed::F64(program) => emit_program::<F64>(program, &p.io, 1.0),
        Typed::F32(program) => emit_program::<F32>(program, &p.io, 1.0),
        Typed::Fixed(program) => emit_program::<Fixed>(program, &p.io, arith::fixed::ONE),
    };
    let target = HeaderTarget {
        name: "rust",
        api: "INPUTS, OUTPUTS, INPUT_MIN/MAX, OUTPUT_MIN/MAX, evaluate(&[Num; N]) -> [Num; M]",
    };
    let mut code = header(system, options, &p, footprint, &target);
    code.push_str(&body);
    let proven = proven_bounds(system, options, &p.typed)
        .into_iter()
        .map(|b| b.map(|b| b.proof))
        .collect();
    Ok(Generated {
        code,
        max_error: p.max_error,
        bound: p.bound,
        points: p.points,
        proven,
        footprint,
        model: p.model,
    })
}

/// The fixed-point form of every `COG_EXACT` output ([`plan::fixed_exact`]), or the
/// reason one cannot be bounded.
fn fixed_exact_centroids(p: Program<f64>, number: NumberType) -> Result<Program<f64>, Unsupported> {
    match p {
        Program::Exact(mut plan) => {
            plan::fixed_exact::convert(&mut plan, number.name())
                .map_err(|e| Unsupported(e.to_string()))?;
            Ok(Program::Exact(plan))
        }
        table => Ok(table),
    }
}

fn map_program<U>(
    p: &Program<f64>,
    q: &impl Fn(f64) -> Result<U, ConstantError>,
) -> Result<Program<U>, Unsupported> {
    Ok(match p {
        Program::Exact(plan) => Program::Exact(plan.map(q)?),
        Program::Table(t) => Program::Table(t.map(q)?),
    })
}

fn emit_program<A: Arith>(p: &Program<A::T>, io: &Io, one: A::T) -> (String, Footprint) {
    match p {
        Program::Exact(plan) => emit::module::<A>(plan, io, one),
        Program::Table(t) => {
            let (mut body, fp) = table::module::<A>(t, io);
            let prelude = emit::prelude::<A>(io, &body);
            body.push_str(&prelude);
            (body, fp)
        }
    }
}

/// The largest error per output over a grid and seeded random points in the input box;
/// also the number of points and the grid's points per axis.
///
/// The points are generated sequentially from the seed (so the set does not depend on the
/// thread count) and checked in parallel chunks, each with its own engine; the reduction
/// is a maximum, which is independent of the order, so the result is deterministic.
fn measure(
    system: &FuzzySystem,
    model: &Model,
    options: &RustOptions,
    extra: &[f64],
) -> Result<(Vec<f64>, usize, usize), Unsupported> {
    let engine = Engine::try_new(system.clone()).map_err(|e| Unsupported(e.to_string()))?;
    let n = system.inputs.len();
    let outputs = system.outputs.len();
    let per_axis = if n == 0 {
        1
    } else {
        ((20_000f64).powf(1.0 / n as f64).floor() as usize).max(2)
    };
    let total = per_axis.pow(n as u32);
    let count = total + 2 * options.random_points + extra.len() / n.max(1);
    // Flat storage, one row of `n` inputs per point.
    let mut points = Vec::with_capacity(count * n);
    for k in 0..total {
        let mut rest = k;
        for v in &system.inputs {
            let j = rest % per_axis;
            rest /= per_axis;
            points.push(v.min + (v.max - v.min) * j as f64 / (per_axis - 1).max(1) as f64);
        }
    }
    // Uniform points, then as many again near the box's faces and corners (each input,
    // with probability 1/2, within 1 % of the range from an end): there a shoulder term
    // is nearly alone and rounding errors are largest.
    let mut rng = Pcg64Mcg::seed_from_u64(options.seed);
    let mut x = vec![0.0; n];
    for k in 0..2 * options.random_points {
        for (xi, v) in x.iter_mut().zip(&system.inputs) {
            *xi = v.min + (v.max - v.min) * rng.random::<f64>();
        }
        if k >= options.random_points {
            for (xi, v) in x.iter_mut().zip(&system.inputs) {
                if rng.random::<bool>() {
                    let d = 0.01 * (v.max - v.min) * rng.random::<f64>();
                    *xi = if rng.random::<bool>() {
                        v.min + d
                    } else {
                        v.max - d
                    };
                }
            }
        }
        points.extend_from_slice(&x);
    }
    points.extend_from_slice(extra);
    let chunk = 4096 * n.max(1);
    let worst = points
        .par_chunks(chunk)
        .map(|block| {
            let mut engine = engine.clone();
            let mut worst = vec![0.0f64; outputs];
            let mut exact = vec![0.0; outputs];
            let (mut scratch, mut got) = (ModelScratch::default(), Vec::with_capacity(outputs));
            for x in block.chunks(n.max(1)) {
                let x = &x[..n];
                engine.reset();
                engine.evaluate(x, &mut exact);
                model.evaluate_with(x, &mut scratch, &mut got);
                for ((w, &e), &g) in worst.iter_mut().zip(&exact).zip(&got) {
                    *w = w.max(distance(e, g));
                }
            }
            worst
        })
        .reduce(
            || vec![0.0f64; outputs],
            |a, b| a.iter().zip(&b).map(|(&a, &b)| a.max(b)).collect(),
        );
    Ok((worst, count, per_axis))
}

/// `|a - b|`, 0 when both are NaN, infinite when only one is.
pub fn distance(a: f64, b: f64) -> f64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0.0,
        (false, false) if a == b => 0.0,
        (false, false) => (a - b).abs(),
        _ => f64::INFINITY,
    }
}

/// Rounds a non-negative error up to two significant digits (0 stays 0).
pub fn round_up(e: f64) -> f64 {
    if e == 0.0 || !e.is_finite() {
        return e;
    }
    let exp = e.log10().floor() as i32 - 1;
    let mut digits = (e / 10f64.powi(exp)).ceil() as u64;
    loop {
        // Through the decimal text, so that the bound prints as its two digits.
        let r: f64 = format!("{digits}e{exp}").parse().unwrap_or(f64::INFINITY);
        if r >= e {
            return r;
        }
        digits += 1;
    }
}

/// What the header says about the backend: its `--target` and its API in one line.
pub(crate) struct HeaderTarget {
    /// The `--target` spelling.
    pub name: &'static str,
    /// The API summary.
    pub api: &'static str,
}

/// The header comment shared by the backends (`//` comments are C99 and Rust alike).
pub(crate) fn header(
    system: &FuzzySystem,
    o: &RustOptions,
    p: &Prepared,
    fp: Footprint,
    target: &HeaderTarget,
) -> String {
    let hash = Sha256::digest(o.source_text.as_bytes());
    let hex: String = hash.iter().map(|b| format!("{b:02x}")).collect();
    let mut h = String::new();
    let _ = writeln!(
        h,
        "// Generated by `fcl compile` (fcl-compiler {}); do not edit, regenerate.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(h, "// source:  {} (sha256 {hex})", o.source_name);
    let _ = writeln!(h, "// block:   {}", system.name);
    let _ = writeln!(
        h,
        "// options: --target {} --strategy {} --float {}{}{}",
        target.name,
        match &o.strategy {
            Strategy::Exact => "exact".to_string(),
            Strategy::Table(t) => format!("table ({})", table_options(t)),
        },
        o.number.name(),
        if o.unroll {
            " --unroll"
        } else if o.cell_plan {
            " --cell-plan"
        } else {
            ""
        },
        o.compat
            .as_ref()
            .map_or(String::new(), |c| format!(" --compat {c}"))
    );
    error_lines(&mut h, system, o, p);
    let _ = writeln!(h, "// memory:  {}", memory_line(fp));
    let _ = writeln!(h, "// api:     {}", target.api);
    let _ = writeln!(h);
    h
}

/// The header's `error:` lines: how the bound per output was measured and, where one
/// is proven, the proof's figure beside it.
fn error_lines(h: &mut String, system: &FuzzySystem, o: &RustOptions, p: &Prepared) {
    let (bound, points, grid) = (&p.bound, p.points, p.grid);
    let grid_text = vec![grid.to_string(); system.inputs.len()].join("x");
    let _ = writeln!(
        h,
        "// error:   max |generated - exact engine| per output, measured on an in-process model"
    );
    let _ = writeln!(
        h,
        "//          of this arithmetic over {points} points ({grid_text} grid, {} seeded random and {} more",
        o.random_points, o.random_points
    );
    let _ = writeln!(
        h,
        "//          within 1 % of a face, seed {}), inputs quantised to the number type;",
        o.seed
    );
    if matches!(o.strategy, Strategy::Table(_)) {
        let _ = writeln!(
            h,
            "//          and at the worst point of the table's own check; per output the larger of"
        );
        let _ = writeln!(
            h,
            "//          this and that check (the bound `--target table` states for this grid);"
        );
    }
    let _ = writeln!(h, "//          rounded up to two digits:");
    let proven = proven_bounds(system, o, &p.typed);
    if proven.iter().all(Option::is_none) {
        let b: Vec<String> = system
            .outputs
            .iter()
            .zip(bound)
            .map(|(v, e)| format!("{} <= {e:e}", v.name))
            .collect();
        let _ = writeln!(h, "//          {}", b.join(", "));
        let _ = writeln!(
            h,
            "//          (measured, not proven: no bound is proven for this {})",
            if o.number == NumberType::F64 {
                "strategy or defuzzifier"
            } else {
                "number type"
            }
        );
    } else {
        for ((v, e), p) in system.outputs.iter().zip(bound).zip(&proven) {
            let _ = match p {
                Some(p) => writeln!(
                    h,
                    "//          {} <= {e:e} measured, <= {:e} proven (its {} samples' sums in any \
                     order{}), <= {:e} by the engine's contract (SAMPLED_SUMS_BOUND)",
                    v.name,
                    p.proof,
                    p.resolution,
                    if p.runs {
                        ", and its closed-form runs"
                    } else {
                        ""
                    },
                    p.contract
                ),
                None => writeln!(h, "//          {} <= {e:e} measured", v.name),
            };
        }
        let _ = writeln!(
            h,
            "//          (proofs: docs/backends.md, \"Number types and the stated bound\")"
        );
    }
}

/// The header's `memory:` line: the constant tables (and what the per-cell path's are),
/// the unrolled code's counts and the stack scratch.
fn memory_line(fp: Footprint) -> String {
    let plan = match (fp.unrolled, fp.plan_bytes) {
        (Some(u), bytes) => format!(
            " ({bytes} of them the cell breaks and dispatch tables{}) and the unrolled per-cell \
             path's code: {} pairs \
             of cells, {} firings, {} slot sums",
            if fp.lane_bytes > 0 {
                format!(
                    ", {} the padded sample rows of its lane-wise sums",
                    fp.lane_bytes
                )
            } else {
                String::new()
            } + &if fp.run_bytes > 0 {
                format!(
                    ", {} the cumulative sums and constants of its closed-form runs and \
                     crossings (their statics' addresses and indices aside)",
                    fp.run_bytes
                )
            } else {
                String::new()
            },
            u.pairs,
            u.firings,
            u.slots
        ),
        (None, 0) => String::new(),
        (None, bytes) => format!(" ({bytes} of them the per-cell plan)"),
    };
    format!(
        "{} bytes of const tables{plan}, {} bytes of stack scratch per centroid, no heap",
        fp.const_bytes, fp.stack_bytes
    )
}

/// What the header states beside the measured bound of a sampled centroid (`COG`) of the
/// exact strategy in `f64`, both figures rounded up to two digits.
struct ProvenBound {
    /// The output's samples.
    resolution: usize,
    /// The proven bound against the engine ([`proven::sums_bound`], or
    /// [`proven::runs_bound`] when the unrolled code sums some stretches in closed form).
    proof: f64,
    /// Whether the unrolled code sums closed-form runs for the output.
    runs: bool,
    /// The engine's contract: `SAMPLED_SUMS_BOUND` of the output's scale.
    contract: f64,
}

/// Per output, its [`ProvenBound`], `None` for every output that has none.
fn proven_bounds(system: &FuzzySystem, o: &RustOptions, typed: &Typed) -> Vec<Option<ProvenBound>> {
    let proves = o.number == NumberType::F64 && matches!(o.strategy, Strategy::Exact);
    let plan = match typed {
        Typed::F64(Program::Exact(plan)) => Some(plan),
        _ => None,
    };
    system
        .outputs
        .iter()
        .enumerate()
        .map(|(k, v)| match v.defuzzifier {
            Defuzzifier::Centroid { resolution } if proves => {
                let scale = v.min.abs().max(v.max.abs());
                let runs = plan.and_then(|plan| plan::sampled::runs::runs_proof(plan, k));
                let proof = match runs {
                    Some(r) => proven::runs_bound(resolution, scale, r),
                    None => proven::sums_bound(resolution, scale),
                };
                Some(ProvenBound {
                    resolution,
                    proof: round_up(proof),
                    runs: runs.is_some(),
                    contract: round_up(fcl_runtime::fuzzy::SAMPLED_SUMS_BOUND * scale),
                })
            }
            _ => None,
        })
        .collect()
}

/// The grid of a table strategy, as the header states it.
fn table_options(t: &crate::table::TableOptions) -> String {
    use crate::table::{GridKind, GridSize};
    let kind = match t.kind {
        GridKind::Uniform => "uniform",
        GridKind::Breakpoints => "breakpoints",
    };
    match &t.size {
        GridSize::Points(c) => {
            let c: Vec<String> = c.iter().map(usize::to_string).collect();
            format!("{kind} grid {}", c.join(","))
        }
        GridSize::MaxError(e) => format!("{kind} grid for max error {e:e}"),
    }
}
