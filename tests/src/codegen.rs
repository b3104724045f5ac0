//! The `no_std` Rust backend on the paper's controller: snapshots of the generated code,
//! and each module compiled by rustc twice — as a `no_std` object that must hold no
//! panic symbol, and linked into a harness whose outputs must equal the in-process model
//! bit for bit and lie within the stated bound of the exact engine on 10 000 seeded
//! points (a seed other than the one the bound was measured with).

use std::path::Path;
use std::process::{Command, Stdio};

use fcl_codegen::rust::{Generated, NumberType, RustOptions, Strategy, generate};
use fcl_codegen::table::{GridSize, TableOptions};
use fcl_compiler::lower::compile_source;
use fcl_runtime::fuzzy::{Engine, FuzzySystem, SAMPLED_SUMS_BOUND, first_disagreement};
use object::{Object, ObjectSymbol};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::backend_points::{
    EXACT_MODEL, MODEL, cell_edge_points, engine_outputs, exact_firing_points, fuzzylite8_model,
    harness_points, model,
};
use crate::shared::workspace_root;

const NUMBER_TYPES: [NumberType; 4] = [
    NumberType::F64,
    NumberType::F32,
    NumberType::Q16_16,
    NumberType::Q15,
];

fn paper() -> (String, FuzzySystem) {
    model(MODEL)
}

/// The paper's controller with `COG_EXACT`, generated for `number`.
fn generated_cog_exact(number: NumberType) -> Result<(FuzzySystem, Generated), String> {
    let (source, system) = model(EXACT_MODEL);
    let options = RustOptions::new(Strategy::Exact, number, EXACT_MODEL, &source);
    let g = generate(&system, &options).map_err(|e| e.0)?;
    Ok((system, g))
}

/// The table strategy as the tests use it: a uniform 17×17 grid (small snapshots).
fn table_strategy() -> Strategy {
    Strategy::Table(TableOptions {
        size: GridSize::Points(vec![17]),
        ..TableOptions::default()
    })
}

fn generated_with(strategy: Strategy, number: NumberType) -> (FuzzySystem, Generated) {
    let (source, system) = paper();
    let g = generate(&system, &RustOptions::new(strategy, number, MODEL, &source))
        .expect("the paper's system is supported");
    (system, g)
}

fn generated(number: NumberType) -> (FuzzySystem, Generated) {
    generated_with(Strategy::Exact, number)
}

fn slug(number: NumberType) -> String {
    number.name().replace('.', "_")
}

#[test]
fn generated_code_snapshots() {
    for number in NUMBER_TYPES {
        let (_, g) = generated(number);
        insta::assert_snapshot!(format!("rust_exact_{}", slug(number)), g.code);
        let (_, g) = generated_with(table_strategy(), number);
        insta::assert_snapshot!(format!("rust_table17_{}", slug(number)), g.code);
    }
    for number in NUMBER_TYPES {
        let (_, g) = generated_cog_exact(number).expect("COG_EXACT is generated");
        insta::assert_snapshot!(format!("rust_cog_exact_{}", slug(number)), g.code);
    }
}

/// Every helper function a module carries is called: the prelude is pruned to what the
/// code uses (a table module has no membership helpers, a module without ramps no ramp).
#[test]
fn generated_modules_carry_no_uncalled_helper_function() {
    for number in NUMBER_TYPES {
        for strategy in [Strategy::Exact, table_strategy()] {
            let (_, g) = generated_with(strategy, number);
            for line in g.code.lines() {
                let t = line.trim_start();
                let Some(rest) = t.strip_prefix("pub fn ").or_else(|| t.strip_prefix("fn ")) else {
                    continue;
                };
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if name == "evaluate" || name.ends_with("_f32") {
                    continue; // the API
                }
                let uses = g.code.matches(&format!("{name}(")).count();
                assert!(uses >= 2, "{}: `{name}` is never called", number.name());
            }
            assert!(
                !g.code.contains("fn ramp("),
                "{}: no ramp term",
                number.name()
            );
        }
    }
}

#[test]
fn f64_analytic_centroid_agrees_with_the_engine_to_a_few_ulps() {
    let (_, g) = generated_cog_exact(NumberType::F64).expect("generated");
    assert!(g.points >= 10_000, "{} points", g.points);
    for &e in &g.max_error {
        // Outputs lie in [-1, 1]; the envelope is swept in term order, not merged in the
        // engine's firing order, so crossings round differently.
        assert!(
            e <= 1e-14,
            "f64 analytic centroid differs from the engine by {e}"
        );
    }
    // The paper's output terms are triangles and shoulders that overlap only their
    // neighbours: the closed form, neither the chain nor the sweep.
    assert!(g.code.contains("rt::pairwise_term("));
    assert!(!g.code.contains("rt::exact_centroid_chain(&"), "no chain");
    assert!(!g.code.contains("rt::exact_centroid(&"), "no general sweep");
    assert!(!g.code.contains("rt::centroid("), "no sampled centroid");
}

/// Output terms in a chain (each overlaps only its neighbours) with jumps (Rectangle),
/// a plateau (Trapezoid), a Discrete list and a Ramp, and a term that never fires
/// between two that do: the pair-by-pair centroid, which generation must pick here.
fn chained_exact(implication: &str) -> String {
    format!(
        "FUNCTION_BLOCK ch
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY a RANGE := (0 .. 10); TERM low := Trapezoid 0 0 3 7; TERM mid := Triangle 2 5 8;
  TERM high := Ramp 3 10; END_FUZZIFY
FUZZIFY b RANGE := (-1 .. 1); TERM neg := Triangle -1 -1 0.5; TERM pos := Triangle -0.5 1 1;
  END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 10); TERM r := Rectangle 0 3; TERM t := Trapezoid 2 3 4 5;
  TERM never := Triangle 3 4 6; TERM c := Triangle 5 6 8;
  TERM d := (6, 0) (7, 0.8) (8, 0.3) (10, 1); TERM u := Ramp 8 10;
  METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : {implication};
  RULE 1 : IF a IS low THEN z IS r;
  RULE 2 : IF a IS mid AND b IS neg THEN z IS t;
  RULE 3 : IF a IS mid AND b IS pos THEN z IS d;
  RULE 4 : IF a IS high THEN z IS c;
  RULE 5 : IF a IS high AND b IS pos THEN z IS u WITH 0.5;
  RULE 6 : IF b IS neg THEN z IS r WITH 0.3;
END_RULEBLOCK
END_FUNCTION_BLOCK
"
    )
}

/// A partition of a shoulder, trapezoids and a triangle on [0, 10]: the closed form
/// under the minimum, the chain under the product.
fn partition_exact(implication: &str) -> String {
    format!(
        "FUNCTION_BLOCK pa
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY a RANGE := (0 .. 10); TERM low := Trapezoid 0 0 3 7; TERM mid := Triangle 2 5 8;
  TERM high := Ramp 3 10; END_FUZZIFY
FUZZIFY b RANGE := (-1 .. 1); TERM neg := Triangle -1 -1 0.5; TERM pos := Triangle -0.5 1 1;
  END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 10); TERM s := Ramp 2 0; TERM t := Trapezoid 0 2 3 5;
  TERM c := Triangle 3 5 7; TERM d := Trapezoid 5 7 8 10;
  METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : {implication};
  RULE 1 : IF a IS low THEN z IS s;
  RULE 2 : IF a IS mid AND b IS neg THEN z IS t;
  RULE 3 : IF a IS mid AND b IS pos THEN z IS c;
  RULE 4 : IF a IS high THEN z IS d;
  RULE 5 : IF b IS neg THEN z IS c WITH 0.4;
END_RULEBLOCK
END_FUNCTION_BLOCK
"
    )
}

#[test]
fn analytic_centroid_of_a_partition_takes_the_closed_form_under_the_minimum_and_agrees() {
    for (implication, call) in [
        ("MIN", "rt::pairwise_term("),
        ("PROD", "rt::exact_centroid_chain("),
    ] {
        let source = partition_exact(implication);
        let system = compile_source("pa.fcl", &source).expect("compiles").systems[0].clone();
        for number in [NumberType::F64, NumberType::F32] {
            let g = generate(
                &system,
                &RustOptions::new(Strategy::Exact, number, "pa.fcl", &source),
            )
            .expect("supported");
            assert!(g.code.contains(call), "ACT {implication}: {call}");
            let limit = if number == NumberType::F64 {
                1e-13
            } else {
                1e-5
            };
            assert!(
                g.max_error[0] <= limit,
                "ACT {implication} {}: error {:?}",
                number.name(),
                g.max_error
            );
            eprintln!(
                "partition COG_EXACT, ACT {implication} {}: max error {:?}",
                number.name(),
                g.max_error
            );
        }
    }
}

#[test]
fn analytic_centroid_of_chained_terms_takes_the_pairwise_path_and_agrees() {
    for implication in ["MIN", "PROD"] {
        let source = chained_exact(implication);
        let system = compile_source("ch.fcl", &source).expect("compiles").systems[0].clone();
        for number in [NumberType::F64, NumberType::F32] {
            let g = generate(
                &system,
                &RustOptions::new(Strategy::Exact, number, "ch.fcl", &source),
            )
            .expect("supported");
            assert!(g.code.contains("rt::exact_centroid_chain("), "chain path");
            let limit = if number == NumberType::F64 {
                1e-13
            } else {
                1e-5
            };
            assert!(
                g.max_error[0] <= limit,
                "ACT {implication} {}: error {:?}",
                number.name(),
                g.max_error
            );
            eprintln!(
                "chained COG_EXACT, ACT {implication} {}: max error {:?}",
                number.name(),
                g.max_error
            );
        }
    }
}

/// Fixed point has the analytic centroid in closed form for a fuzzy partition under the
/// minimum; the systems whose aggregate it cannot bound are refused, saying why.
#[test]
fn fixed_point_refuses_the_analytic_centroids_it_cannot_bound_and_says_why() {
    for number in [NumberType::Q15, NumberType::Q16_16] {
        for (source, why) in [
            (
                overlapping_exact("MIN"),
                "not trapezoids overlapping only their neighbours",
            ),
            (partition_exact("PROD"), "implication is the product"),
        ] {
            let system = compile_source("x.fcl", &source).expect("compiles").systems[0].clone();
            let err = generate(
                &system,
                &RustOptions::new(Strategy::Exact, number, "x.fcl", &source),
            )
            .expect_err("not bounded")
            .0;
            assert!(
                err.contains("output `z`: COG_EXACT in fixed point")
                    && err.contains(number.name())
                    && err.contains(why)
                    && err.contains("COG with a RESOLUTION"),
                "{err}"
            );
        }
    }
}

/// A partition of a shoulder, trapezoids and a triangle on [0, 10] under the minimum, in
/// fixed point: the closed form with the range analysis's scaling, close to the engine.
#[test]
fn fixed_point_analytic_centroid_of_a_partition_is_generated_close_to_the_engine() {
    let source = partition_exact("MIN");
    let system = compile_source("pa.fcl", &source).expect("compiles").systems[0].clone();
    for number in [NumberType::Q15, NumberType::Q16_16] {
        let g = generate(
            &system,
            &RustOptions::new(Strategy::Exact, number, "pa.fcl", &source),
        )
        .expect("a partition under the minimum is bounded");
        assert!(g.code.contains("rt::fx_term(&mut sums"), "the closed form");
        assert!(
            g.code.contains("positions in units of 2^-"),
            "the scaling is stated"
        );
        // z in [0, 10]: Q16.16 degrees and inputs give 1.7e-4; q15 at exponent 4 has
        // an interface unit of 2^-11 (4.9e-4) on the inputs and the output: 1.5e-3.
        let limit = if number == NumberType::Q15 {
            2e-3
        } else {
            3e-4
        };
        assert!(
            g.max_error[0] > 0.0 && g.max_error[0] <= limit,
            "{}: error {:?}",
            number.name(),
            g.max_error
        );
        eprintln!(
            "partition COG_EXACT {}: max error {:?}, stated {:?}",
            number.name(),
            g.max_error,
            g.bound
        );
    }
}

/// Output terms that overlap three and four deep, with jumps (Rectangle), plateaus
/// (Trapezoid), a Ramp and a Discrete list, under both implications: the
/// upper envelope of more than two implied terms, which the paper's partition never
/// needs.
fn overlapping_exact(implication: &str) -> String {
    format!(
        "FUNCTION_BLOCK ov
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY a RANGE := (0 .. 10); TERM low := Trapezoid 0 0 3 7; TERM mid := Triangle 2 5 8;
  TERM high := Ramp 3 10; END_FUZZIFY
FUZZIFY b RANGE := (-1 .. 1); TERM neg := Triangle -1 -1 0.5; TERM pos := Triangle -0.5 1 1;
  END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 10); TERM r := Rectangle 2 6; TERM t := Trapezoid 1 4 5 9;
  TERM u := Ramp 3 8; TERM d := (0, 0) (2, 0.8) (5, 0.3) (7, 0.9) (10, 0);
  TERM s := Triangle 4 6 10;
  METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : {implication};
  RULE 1 : IF a IS low THEN z IS r;
  RULE 2 : IF a IS mid AND b IS neg THEN z IS t;
  RULE 3 : IF a IS high THEN z IS u;
  RULE 4 : IF b IS pos THEN z IS d;
  RULE 5 : IF a IS mid AND b IS pos THEN z IS s;
  RULE 6 : IF a IS high AND b IS neg THEN z IS r WITH 0.5;
END_RULEBLOCK
END_FUNCTION_BLOCK
"
    )
}

#[test]
fn analytic_centroid_of_deeply_overlapping_terms_agrees_and_compiles_panic_free() {
    for implication in ["MIN", "PROD"] {
        let source = overlapping_exact(implication);
        let system = compile_source("ov.fcl", &source).expect("compiles").systems[0].clone();
        for number in [NumberType::F64, NumberType::F32] {
            let g = generate(
                &system,
                &RustOptions::new(Strategy::Exact, number, "ov.fcl", &source),
            )
            .expect("supported");
            // Three and four deep: the general sweep, not the pair-by-pair chain.
            assert!(g.code.contains("rt::exact_centroid(&"), "general path");
            assert!(!g.code.contains("rt::exact_centroid_chain("), "no chain");
            // z in [0, 10]: a few ulps of 10 in f64, a few of f32's.
            let limit = if number == NumberType::F64 {
                1e-13
            } else {
                1e-5
            };
            assert!(
                g.max_error[0] <= limit,
                "ACT {implication} {}: error {:?}",
                number.name(),
                g.max_error
            );
            eprintln!(
                "overlapping COG_EXACT, ACT {implication} {}: max error {:?}",
                number.name(),
                g.max_error
            );
            let dir = tempfile::tempdir().expect("temp dir");
            std::fs::write(dir.path().join("gen.rs"), &g.code).unwrap();
            no_std_object(dir.path());
            let found = panic_symbols(&dir.path().join("lib.o"));
            assert!(
                found.is_empty(),
                "ACT {implication}: panic symbols {found:?}"
            );
        }
    }
}

#[test]
fn f64_exact_agrees_with_the_engine_to_a_few_ulps() {
    let (_, g) = generated(NumberType::F64);
    assert!(g.points >= 10_000, "{} points", g.points);
    for &e in &g.max_error {
        // Outputs lie in [-1, 1]; only the order of the centroid's sums differs.
        assert!(e <= 1e-14, "f64 exact code differs from the engine by {e}");
    }
}

#[test]
fn fixed_point_bounds_are_small_but_not_zero() {
    for number in [NumberType::Q15, NumberType::Q16_16, NumberType::F32] {
        let (_, g) = generated(number);
        for &b in &g.bound {
            assert!(b > 0.0 && b < 2e-3, "{}: bound {b}", number.name());
        }
    }
}

#[test]
fn unsupported_features_are_named() {
    let source = "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 1); TERM lo := gauss 0 0.2; TERM hi := gauss 1 0.2; END_FUZZIFY
DEFUZZIFY y RANGE := (0 .. 1); TERM lo := (0, 1) (1, 0); TERM hi := (0, 0) (1, 1);
  METHOD : COG; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN; RULE 1 : IF x IS lo THEN y IS lo; END_RULEBLOCK
END_FUNCTION_BLOCK";
    let system = compile_source("f.fcl", source).expect("compiles").systems[0].clone();
    let err = generate(
        &system,
        &RustOptions::new(Strategy::Exact, NumberType::F64, "f.fcl", source),
    )
    .expect_err("gaussian inputs are not generated");
    assert!(err.0.contains("Gaussian"), "{err}");
    assert!(err.0.contains("input `x` term `lo`"), "{err}");
}

fn rustc(args: &[&str], dir: &Path) {
    let out = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "rustc {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The symbols of a no_std object that would betray a panic path.
fn panic_symbols(object_file: &Path) -> Vec<String> {
    let bytes = std::fs::read(object_file).expect("object file");
    let file = object::File::parse(&*bytes).expect("an object file");
    file.symbols()
        .filter_map(|s| s.name().ok().map(str::to_string))
        .filter(|name| {
            [
                "panic",
                "unwrap_failed",
                "expect_failed",
                "bounds_check",
                "slice_index",
                "unreachable",
            ]
            .iter()
            .any(|p| name.contains(p))
        })
        .collect()
}

fn harness_source(number: NumberType) -> String {
    let num = match number {
        NumberType::F64 => "f64",
        NumberType::F32 => "f32",
        NumberType::Q16_16 => "i32",
        NumberType::Q15 => "i16",
    };
    // The fixed-point API: ranges in the interface type, conversions to and from f32
    // (q15: e and ec at exponent 2, outputs at 0; Q16.16: 65536 per unit).
    let api = match number {
        NumberType::Q15 | NumberType::Q16_16 => format!(
            "assert_eq!(g::input_from_f32(0, -3.0), g::INPUT_MIN[0]);
    assert_eq!(g::input_from_f32(1, 3.0), g::INPUT_MAX[1]);
    assert_eq!(g::input_from_f32(0, f32::NAN), 0);
    assert_eq!(g::input_from_f32(2, 1.0), 0);
    assert_eq!(g::input_from_f32(0, 1e9), {num}::MAX);
    assert_eq!(g::output_to_f32(0, 16384), {});",
            if number == NumberType::Q15 {
                "0.5"
            } else {
                "0.25"
            }
        ),
        _ => String::new(),
    };
    format!(
        r#"#[allow(dead_code, clippy::all)]
mod g {{
    include!("gen.rs");
}}
fn main() {{
    use std::io::{{BufRead, Write}};
    let _: g::Num = 0 as {num};
    let _: [g::Num; 2] = g::INPUT_MIN;
    {api}
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout());
    for line in stdin.lock().lines() {{
        let line = line.unwrap();
        let v: Vec<f64> = line.split_whitespace().map(|t| t.parse().unwrap()).collect();
        let input: [g::Num; 2] = [v[0] as g::Num, v[1] as g::Num];
        let y = g::evaluate(&input);
        writeln!(out, "{{:?}} {{:?}} {{:?}}", y[0] as f64, y[1] as f64, y[2] as f64).unwrap();
    }}
}}
"#
    )
}

const RUSTC_COMMON: [&str; 6] = [
    "--edition",
    "2024",
    "-C",
    "opt-level=3",
    "-C",
    "panic=abort",
];

/// Compiles `dir/gen.rs` as a `no_std` library object, `dir/lib.o`.
fn no_std_object(dir: &Path) {
    no_std_object_with(dir, "");
}

/// [`no_std_object`] in a crate with the inner attributes `crate_attributes` (lines of
/// `#![…]`) as well.
fn no_std_object_with(dir: &Path, crate_attributes: &str) {
    std::fs::write(
        dir.join("lib.rs"),
        format!(
            "#![no_std]\n{crate_attributes}#[allow(dead_code)]\nmod g {{\n    include!(\"gen.rs\");\n}}\npub use g::*;\n"
        ),
    )
    .unwrap();
    let mut lib = RUSTC_COMMON.to_vec();
    lib.extend([
        "--crate-type",
        "lib",
        "--emit",
        "obj",
        "-o",
        "lib.o",
        "lib.rs",
    ]);
    rustc(&lib, dir);
}

/// Compiles a generated module for the paper's interface as a `no_std` object (no panic
/// symbols) and into a harness, runs the harness on `points`, and checks that it returns
/// the model's bits and, given the engine's `exact` outputs at points the bound was
/// stated for, lies within the stated bound of them.
fn check_compiled(
    sub: &Path,
    name: &str,
    g: &Generated,
    points: &[[f64; 2]],
    exact: Option<&[[f64; 3]]>,
    number: NumberType,
) {
    std::fs::create_dir(sub).unwrap();
    std::fs::write(sub.join("gen.rs"), &g.code).unwrap();
    no_std_object(sub);
    let found = panic_symbols(&sub.join("lib.o"));
    assert!(found.is_empty(), "{}: panic symbols {found:?}", name);
    std::fs::write(sub.join("main.rs"), harness_source(number)).unwrap();
    let mut bin = RUSTC_COMMON.to_vec();
    bin.extend(["-o", "harness", "main.rs"]);
    rustc(&bin, sub);

    let raw: Vec<Vec<f64>> = points
        .iter()
        .map(|x| vec![g.model.raw_input(0, x[0]), g.model.raw_input(1, x[1])])
        .collect();
    // Through a file: a pipe written in full before reading would deadlock once the
    // harness's output fills the other pipe.
    let text: String = raw
        .iter()
        .map(|r| format!("{:?} {:?}\n", r[0], r[1]))
        .collect();
    std::fs::write(sub.join("points.txt"), text).unwrap();
    let out = Command::new(sub.join("harness"))
        .stdin(Stdio::from(
            std::fs::File::open(sub.join("points.txt")).unwrap(),
        ))
        .output()
        .expect("harness runs");
    assert!(out.status.success());
    let lines: Vec<Vec<f64>> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split(' ').map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(lines.len(), points.len());
    for (r, got) in raw.iter().zip(&lines) {
        let model = g.model.evaluate_raw(r);
        for o in 0..3 {
            assert!(
                got[o].to_bits() == model[o].to_bits(),
                "{}: compiled {} != model {} at {r:?}",
                name,
                got[o],
                model[o]
            );
        }
    }
    // The bound is checked only on points it was stated for.
    let Some(exact) = exact else { return };
    let mut worst = [0.0f64; 3];
    for (got, want) in lines.iter().zip(exact) {
        for o in 0..3 {
            let e = (g.model.real_output(o, got[o]) - want[o]).abs();
            worst[o] = worst[o].max(e);
        }
    }
    for (o, (w, b)) in worst.iter().zip(&g.bound).enumerate() {
        assert!(
            w <= b,
            "{} output {o}: error {w} above the stated bound {b}",
            name
        );
    }
    eprintln!(
        "{}: worst error on {} fresh points {worst:?}, stated {:?}",
        name,
        points.len(),
        g.bound
    );
}

#[test]
fn compiled_modules_are_panic_free_and_match_the_engine() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (_, system) = paper();
    let (points, exact) = harness_points(&system);
    let variants = NUMBER_TYPES.iter().flat_map(|&n| {
        [
            ("exact", Strategy::Exact, n),
            ("table17", table_strategy(), n),
        ]
    });
    for (strategy_name, strategy, number) in variants {
        let (_, g) = generated_with(strategy, number);
        let name = format!("{strategy_name} {}", number.name());
        let sub = dir.path().join(format!("{strategy_name}_{}", slug(number)));
        check_compiled(&sub, &name, &g, &points, Some(&exact), number);
    }
}

#[test]
fn compiled_analytic_centroid_modules_are_panic_free_and_match_the_engine() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (_, system) = model(EXACT_MODEL);
    let (points, exact) = harness_points(&system);
    for number in NUMBER_TYPES {
        let (_, g) = generated_cog_exact(number).expect("generated");
        let name = format!("COG_EXACT {}", number.name());
        let sub = dir.path().join(format!("cog_exact_{}", slug(number)));
        check_compiled(&sub, &name, &g, &points, Some(&exact), number);
    }
}

#[test]
fn fcl_compile_writes_the_module_and_prints_the_bound() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(MODEL);
    let model = model.to_str().expect("utf-8 path");
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "compile", model, "--target", "rust", "--float", "q16.16", "-o", "gains",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("dKd <= "), "{stdout}");
    let code = std::fs::read_to_string(dir.path().join("gains.rs")).expect("gains.rs");
    assert!(
        code.contains("--strategy exact --float q16.16"),
        "header: {code:.400}"
    );
    assert!(code.contains("pub fn evaluate(input: &[Num; 2]) -> [Num; 3]"));
}

/// `--cell-plan` and `--unroll` are opt-in (tables or code cost flash): without them the
/// module has no per-cell path; with one the header records it and the module carries
/// `evaluate_cells` (tables) or `evaluate_pairs` (unrolled), not the other.
#[test]
fn fcl_compile_emits_the_per_cell_plan_only_when_asked() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(EXACT_MODEL);
    let model = model.to_str().expect("utf-8 path");
    for (flag, out_name) in [
        (None, "plain"),
        (Some("--cell-plan"), "cells"),
        (Some("--unroll"), "unrolled"),
    ] {
        let mut args = vec!["compile", model, "--target", "rust", "-o", out_name];
        args.extend(flag);
        let out = crate::cli::fcl(dir.path(), &args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let code = std::fs::read_to_string(dir.path().join(format!("{out_name}.rs")))
            .expect("module written");
        for (entry, asked) in [
            ("fn evaluate_cells(", Some("--cell-plan")),
            ("fn evaluate_pairs(", Some("--unroll")),
        ] {
            assert_eq!(
                code.contains(entry),
                flag == asked,
                "{out_name}: {entry} present = {}",
                code.contains(entry)
            );
            let option = format!("--float f64 {}", asked.unwrap_or_default());
            assert_eq!(code.contains(&option), flag == asked, "header: {code:.400}");
        }
    }
}

/// One grid, one bound: the table strategy states at least what `--target table` measures
/// on the same grid (its dense grid, random points and local search), and the model of
/// the generated arithmetic is also measured at that check's worst point.
#[test]
fn the_table_strategy_states_the_bound_the_table_target_measures_on_the_same_grid() {
    let (_, system) = paper();
    let Strategy::Table(options) = table_strategy() else {
        unreachable!("table_strategy is a table")
    };
    let table = fcl_codegen::table::build(&system, &options).expect("the table builds");
    for number in [NumberType::F64, NumberType::Q15] {
        let (_, g) = generated_with(table_strategy(), number);
        for (o, (&e, &t)) in g.max_error.iter().zip(&table.bound.per_output).enumerate() {
            assert!(
                e >= t,
                "{} output {o}: {e} below the table's {t}",
                number.name()
            );
        }
        if number == NumberType::F64 {
            // f64 interpolates the same nodes: the table's check decides the bound.
            let worst = g.max_error.iter().copied().fold(0.0, f64::max);
            assert_eq!(worst, table.bound.max_abs, "one measurement, one number");
        }
    }
}

#[test]
fn fcl_compile_puts_table_nodes_on_term_corners_and_says_where_the_worst_error_is() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(MODEL);
    let model = model.to_str().expect("utf-8 path");
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "compile",
            model,
            "--target",
            "table",
            "--grid-kind",
            "breakpoints",
            "--grid",
            "17",
            "-o",
            "bp.fclt",
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("grid breakpoints 19x19 (from grid 17)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("worst error ") && stdout.contains(" at e = "),
        "{stdout}"
    );
    let refused = crate::cli::fcl(
        dir.path(),
        &[
            "compile",
            model,
            "--target",
            "rust",
            "--grid-kind",
            "breakpoints",
            "-o",
            "x.rs",
        ],
    );
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("use them with --strategy table"),
        "{stderr}"
    );
}

#[test]
fn fcl_compile_routes_q15_tables_to_generated_code() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(MODEL);
    let model = model.to_str().expect("utf-8 path");
    // The .fclt layout holds f64 nodes: the refusal names the route that works.
    let refused = crate::cli::fcl(
        dir.path(),
        &[
            "compile", model, "--target", "table", "--float", "q15", "-o", "t.fclt",
        ],
    );
    assert!(!refused.status.success());
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("--target rust --strategy table --float q15"),
        "{stderr}"
    );
    assert!(!dir.path().join("t.fclt").exists());
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "compile",
            model,
            "--target",
            "rust",
            "--strategy",
            "table",
            "--grid",
            "17",
            "--float",
            "q15",
            "-o",
            "lut_q15.rs",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("dKd <= "), "{stdout}");
    let code = std::fs::read_to_string(dir.path().join("lut_q15.rs")).expect("lut_q15.rs");
    assert!(code.contains("--float q15"), "header: {code:.600}");
    assert!(code.contains("pub fn evaluate(input: &[Num; 2]) -> [Num; 3]"));
}

#[test]
fn fcl_compile_generates_the_fixed_point_analytic_centroid_and_refuses_what_it_cannot_bound() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(EXACT_MODEL);
    let model = model.to_str().expect("utf-8 path");
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "compile", model, "--target", "rust", "--float", "q16.16", "-o", "g.rs",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let code = std::fs::read_to_string(dir.path().join("g.rs")).expect("g.rs");
    assert!(code.contains("rt::fx_centroid("), "{code:.600}");
    std::fs::write(dir.path().join("ov.fcl"), overlapping_exact("MIN")).unwrap();
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "compile", "ov.fcl", "--target", "c", "--float", "q15", "-o", "gen",
        ],
    );
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("fcl compile: ")
            && stderr.contains("COG_EXACT in fixed point (--float q15)")
            && stderr.contains("general sweep"),
        "{stderr}"
    );
    assert!(!dir.path().join("gen").exists(), "nothing is written");
}

#[test]
fn fcl_compile_refuses_unsupported_systems_and_keeps_the_old_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("g.fcl"),
        "FUNCTION_BLOCK g
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 1); TERM lo := gauss 0 0.2; END_FUZZIFY
DEFUZZIFY y RANGE := (0 .. 1); TERM lo := (0, 1) (1, 0);
  METHOD : COG; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN; RULE 1 : IF x IS lo THEN y IS lo; END_RULEBLOCK
END_FUNCTION_BLOCK
",
    )
    .unwrap();
    std::fs::write(dir.path().join("g.rs"), "old").unwrap();
    let out = crate::cli::fcl(
        dir.path(),
        &["compile", "g.fcl", "--target", "rust", "-o", "g.rs"],
    );
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot generate Rust") && stderr.contains("Gaussian"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("g.rs")).unwrap(),
        "old"
    );
}

/// A Takagi-Sugeno system with what the paper's system does not use: product and
/// algebraic-sum operators, `not` and `very`, a rule weight, Trapezoid, Ramp, Rectangle and
/// Triangle inputs, Constant and Linear outputs, a weighted average. Rule 3 keeps the sum
/// of weights away from 0 (where the weighted average jumps to the default, a rounding of
/// the degrees in fixed point would cost the whole jump).
const TAKAGI_SUGENO: &str = "FUNCTION_BLOCK ts
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY a RANGE := (0 .. 10); TERM low := Trapezoid 0 0 3 6; TERM high := Ramp 4 10; END_FUZZIFY
FUZZIFY b RANGE := (-1 .. 1); TERM pos := Triangle -1 1 3; TERM neg := Rectangle -1 0; END_FUZZIFY
DEFUZZIFY z RANGE := (-20 .. 40); TERM c := 2.5; TERM l := Linear 1.0 -2.0 0.5;
  METHOD : COGS; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : PROD; OR : ASUM;
  RULE 1 : IF a IS low AND b IS NOT pos THEN z IS c;
  RULE 2 : IF a IS very high OR b IS neg THEN z IS l WITH 0.5;
  RULE 3 : IF b IS pos THEN z IS c WITH 0.25;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn takagi_sugeno_systems_generate_and_compile_panic_free() {
    let system = compile_source("ts.fcl", TAKAGI_SUGENO)
        .expect("compiles")
        .systems[0]
        .clone();
    for number in [NumberType::F64, NumberType::Q16_16] {
        let g = generate(
            &system,
            &RustOptions::new(Strategy::Exact, number, "ts.fcl", TAKAGI_SUGENO),
        )
        .expect("supported");
        if number == NumberType::F64 {
            // The weighted sums run in rule order, as the engine's: the same bits.
            assert_eq!(
                g.max_error,
                vec![0.0],
                "f64 Takagi-Sugeno code differs from the engine"
            );
        } else {
            assert!(g.bound[0] > 0.0 && g.bound[0] < 1e-2, "bound {:?}", g.bound);
        }
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::write(dir.path().join("gen.rs"), &g.code).unwrap();
        no_std_object(dir.path());
        let found = panic_symbols(&dir.path().join("lib.o"));
        assert!(
            found.is_empty(),
            "{}: panic symbols {found:?}",
            number.name()
        );
    }
}

/// The point budget of the stated bound: the bound measured with 5 000 to 200 000 random
/// points per kind (uniform and near faces) on top of the grid, for each strategy and
/// number type of the paper's system, printed for comparison (docs/backends.md records
/// the figures). Slow (minutes): `cargo test --release -p fcl-tests -- --ignored
/// codegen::point_budget_study --nocapture`.
#[test]
#[ignore]
fn point_budget_study() {
    let (source, system) = paper();
    for strategy in [Strategy::Exact, table_strategy()] {
        for number in NUMBER_TYPES {
            for random_points in [0, 5_000, 15_000, 50_000, 200_000] {
                let mut options = RustOptions::new(strategy.clone(), number, MODEL, &source);
                options.random_points = random_points;
                let g = generate(&system, &options).expect("supported");
                eprintln!(
                    "{:?} {} random {random_points}: max error {:?}, stated {:?}",
                    matches!(strategy, Strategy::Exact),
                    number.name(),
                    g.max_error,
                    g.bound
                );
            }
        }
    }
}

/// The per-cell path of the float modules (both paper models qualify), as tables
/// (`--cell-plan`) and unrolled (`--unroll`), on the edge points and 10 000 seeded points
/// in the box: compiled, it returns the model's bits (the general path's) and, for the
/// analytic centroid in `f64`, the engine's bits. (The stated bound is not checked
/// here: it is measured inside the range, and the sampled centroid's four-lane sums
/// differ from the engine by a few ulps more at some corners, on both paths alike.)
#[test]
fn per_cell_path_matches_at_breaks_range_ends_infinities_and_nan() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (label, path) in [("cog100", MODEL), ("cog_exact", EXACT_MODEL)] {
        let (source, system) = model(path);
        // The edge points and 10 000 seeded ones inside the box, where the unrolled
        // form's pairs of wide cells answer.
        let mut points = cell_edge_points();
        assert!(points.len() >= 6000);
        points.extend(harness_points(&system).0);
        let exact = engine_outputs(&system, &points);
        for (number, unroll) in [NumberType::F64, NumberType::F32]
            .into_iter()
            .flat_map(|n| [(n, false), (n, true)])
        {
            let mut options = RustOptions::new(Strategy::Exact, number, path, &source);
            options.cell_plan = !unroll;
            options.unroll = unroll;
            let g = generate(&system, &options).expect("generated");
            let (form, entry) = if unroll {
                ("unrolled", "fn evaluate_pairs(")
            } else {
                ("cells", "fn evaluate_cells(")
            };
            assert!(g.code.contains(entry), "{label}: no {form} path");
            let name = format!("{form} {label} {}", number.name());
            let sub = dir.path().join(format!("{form}_{label}_{}", slug(number)));
            check_compiled(&sub, &name, &g, &points, None, number);
            if label == "cog_exact" && number == NumberType::F64 {
                for (x, want) in points.iter().zip(&exact) {
                    let got = g.model.evaluate_raw(&[x[0], x[1]]);
                    for o in 0..3 {
                        assert!(
                            got[o].to_bits() == want[o].to_bits()
                                || (got[o].is_nan() && want[o].is_nan()),
                            "{name}: {} != engine {} at {x:?}",
                            got[o],
                            want[o]
                        );
                    }
                }
            }
        }
    }
}

/// The unrolled `f64` module's slot sums as the targets without SSE2 compile them (the
/// pair of lanes as two numbers, `prelude_lanes.rs`), compiled here with the x86-64
/// pair's `cfg` made false: the model's bits (the engine's) at the edge points and at
/// 10 000 seeded ones, as the SSE2 pair gives them in the test above. And the module as
/// generated compiles in a crate that denies unsafe code.
#[test]
fn unrolled_slot_sums_in_two_numbers_match_the_model() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (source, system) = model(EXACT_MODEL);
    let mut points = cell_edge_points();
    points.extend(harness_points(&system).0);
    let mut options = RustOptions::new(Strategy::Exact, NumberType::F64, EXACT_MODEL, &source);
    options.unroll = true;
    let mut g = generate(&system, &options).expect("generated");
    let sse2 = "#[cfg(all(target_arch = \"x86_64\", target_feature = \"sse2\"))]";
    assert!(
        g.code.contains("let s0_") && g.code.contains(sse2),
        "lanes in the module"
    );
    // A crate that denies unsafe code compiles the module: its `rt` allows the lanes'
    // intrinsics.
    let deny = dir.path().join("deny_unsafe");
    std::fs::create_dir(&deny).unwrap();
    std::fs::write(deny.join("gen.rs"), &g.code).unwrap();
    no_std_object_with(&deny, "#![deny(unsafe_code)]\n");
    g.code = g
        .code
        .replace("target_arch = \"x86_64\"", "target_arch = \"none\"");
    check_compiled(
        &dir.path().join("two_numbers"),
        "unrolled COG_EXACT f64, two numbers",
        &g,
        &points,
        None,
        NumberType::F64,
    );
}

/// Two inputs and three `COG_EXACT` outputs whose middle terms differ in what bounds
/// their degrees: `z1`'s is 0.5 high under rules of degree up to 1, so its clips keep
/// their cap; `z2`'s is 1 high; `z3`'s is 0.5 high under rules weighted 0.4.
const CAPS_MODEL: &str = "FUNCTION_BLOCK caps
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT z1 : REAL; z2 : REAL; z3 : REAL; END_VAR
FUZZIFY a RANGE := (-3 .. 3); TERM n := Triangle -3 -3 0; TERM z := Triangle -3 0 3;
  TERM p := Triangle 0 3 3; END_FUZZIFY
FUZZIFY b RANGE := (-3 .. 3); TERM n := Triangle -3 -3 0; TERM z := Triangle -3 0 3;
  TERM p := Triangle 0 3 3; END_FUZZIFY
DEFUZZIFY z1 RANGE := (-1 .. 1); TERM lo := Ramp 0 -1; TERM mid := Triangle -1 0 1 0.5;
  TERM hi := Ramp 0 1; METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
DEFUZZIFY z2 RANGE := (-1 .. 1); TERM lo := Ramp 0 -1; TERM mid := Triangle -1 0 1;
  TERM hi := Ramp 0 1; METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
DEFUZZIFY z3 RANGE := (-1 .. 1); TERM lo := Ramp 0 -1; TERM mid := Triangle -1 0 1 0.5;
  TERM hi := Ramp 0 1; METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN;
  RULE 1 : IF a IS n AND b IS n THEN z1 IS lo, z2 IS lo, z3 IS lo;
  RULE 2 : IF a IS n AND b IS z THEN z1 IS mid, z2 IS mid;
  RULE 3 : IF a IS z AND b IS z THEN z1 IS mid, z2 IS mid;
  RULE 4 : IF a IS z AND b IS p THEN z1 IS hi, z2 IS hi, z3 IS hi;
  RULE 5 : IF a IS p AND b IS p THEN z1 IS hi, z2 IS lo, z3 IS hi;
  RULE 6 : IF a IS p AND b IS n THEN z1 IS lo, z2 IS hi, z3 IS lo;
  RULE 7 : IF a IS z AND b IS n THEN z3 IS mid WITH 0.4;
  RULE 8 : IF a IS n AND b IS p THEN z3 IS mid WITH 0.4;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

/// The unrolled `f64` module of [`CAPS_MODEL`] caps the clips of `z1`'s middle term only,
/// and, compiled, returns the model's bits, which are the engine's, at the edge points
/// and at 10 000 seeded ones: a cap left out is one no input needs.
#[test]
fn unrolled_clips_keep_their_cap_where_a_degree_can_pass_the_top() {
    let dir = tempfile::tempdir().expect("temp dir");
    let system = compile_source("caps.fcl", CAPS_MODEL)
        .expect("the model compiles")
        .systems
        .remove(0);
    let mut points = cell_edge_points();
    points.extend(harness_points(&system).0);
    let exact = engine_outputs(&system, &points);
    let mut options = RustOptions::new(Strategy::Exact, NumberType::F64, "caps.fcl", CAPS_MODEL);
    options.unroll = true;
    let g = generate(&system, &options).expect("generated");
    assert!(g.code.contains("fn evaluate_pairs("), "an unrolled path");
    assert!(
        g.code.contains("rt::splat(rt::min_num(w0_1, 0.5))"),
        "z1 keeps its cap"
    );
    for k in 0..3 {
        for t in 0..3 {
            let (capped, bare) = (
                format!("rt::splat(rt::min_num(w{k}_{t}, "),
                format!("rt::splat(w{k}_{t})"),
            );
            let cap = (k, t) == (0, 1);
            assert_eq!(g.code.contains(&capped), cap, "{capped}");
            assert_eq!(g.code.contains(&bare), !cap, "{bare}");
        }
    }
    check_compiled(
        &dir.path().join("caps"),
        "caps f64 unrolled",
        &g,
        &points,
        None,
        NumberType::F64,
    );
    for (x, want) in points.iter().zip(&exact) {
        let got = g.model.evaluate_raw(&[x[0], x[1]]);
        for o in 0..3 {
            assert!(
                got[o].to_bits() == want[o].to_bits() || (got[o].is_nan() && want[o].is_nan()),
                "caps: {} != engine {} at {x:?}",
                got[o],
                want[o]
            );
        }
    }
}

/// The paper's controller read as pyfuzzylite 8 reads it (`GENERAL_EXACT`: a rule fires
/// when its degree is above 0, compared exactly), generated in `f64` and `f32`, with and
/// without the per-cell path, compiled: the module returns its model's bits on seeded
/// points and on points where degrees lie in `(0, 1e-6)` (where fuzzylite 6's `General`
/// gives other outputs, [`exact_firing_points`]); in `f64` the model agrees with the
/// engine as two of its paths do ([`first_disagreement`]), in `f32` within the stated
/// bound. The modules fire with `fires_exact`, never the tolerant `fires`.
#[test]
fn fuzzylite8_exact_firing_is_generated_and_matches_the_engine() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (source, name, system) = fuzzylite8_model(dir.path());
    let (points, exact) = exact_firing_points(&system);
    for number in [NumberType::F64, NumberType::F32] {
        for cell_plan in [false, true] {
            let mut options = RustOptions::new(Strategy::Exact, number, &name, &source);
            options.cell_plan = cell_plan;
            let g = generate(&system, &options).expect("GENERAL_EXACT is generated");
            assert!(g.code.contains("rt::fires_exact(d)"), "exact firing");
            assert!(!g.code.contains("fn fires("), "no tolerant firing");
            assert_eq!(g.code.contains("fn evaluate_cells("), cell_plan);
            let label = format!(
                "fuzzylite8 {}{}",
                number.name(),
                if cell_plan { " cells" } else { "" }
            );
            let sub = dir.path().join(format!("fl8_{}_{cell_plan}", slug(number)));
            check_compiled(&sub, &label, &g, &points, None, number);
            let mut worst = [0.0f64; 3];
            for (x, want) in points.iter().zip(&exact) {
                let got = g
                    .model
                    .evaluate_raw(&[g.model.raw_input(0, x[0]), g.model.raw_input(1, x[1])]);
                let got: Vec<f64> = (0..3).map(|o| g.model.real_output(o, got[o])).collect();
                if number == NumberType::F64 {
                    assert_eq!(
                        first_disagreement(&system, &got, want),
                        None,
                        "{label}: {got:?} != engine {want:?} at {x:?}"
                    );
                }
                for o in 0..3 {
                    worst[o] = worst[o].max((got[o] - want[o]).abs());
                }
            }
            if number == NumberType::F32 {
                for (o, (w, b)) in worst.iter().zip(&g.bound).enumerate() {
                    assert!(
                        w <= b,
                        "{label} output {o}: error {w} above the stated bound {b}"
                    );
                }
            }
            eprintln!("{label}: worst error {worst:?}, stated {:?}", g.bound);
        }
    }
}

/// `--unroll` refuses, saying why and what to use instead, a system whose unrolled code
/// would exceed the stated limit (`MAX_UNROLLED_OPS`): two partitions of 25 terms and a
/// full rule table give about 800 pairs of wide cells; without `--unroll` the same system
/// is generated.
#[test]
fn unroll_refuses_above_its_code_size_limit() {
    let names: Vec<String> = (0..25).map(|t| format!("T{t}")).collect();
    let list = names.join(", ");
    let mut rules = String::new();
    for (i, a) in names.iter().enumerate() {
        for (j, b) in names.iter().enumerate() {
            let y = ["LO", "MID", "HI"][(i + j) % 3];
            rules.push_str(&format!(
                "    RULE r{i}_{j} : IF x IS {a} AND z IS {b} THEN y IS {y};\n"
            ));
        }
    }
    let source = format!(
        "FUNCTION_BLOCK big\nVAR_INPUT\n  x : REAL;\n  z : REAL;\nEND_VAR\nVAR_OUTPUT\n  y : REAL;\nEND_VAR\n\
         FUZZIFY x\n  RANGE := (-12 .. 12);\n  PARTITION := ({list});\nEND_FUZZIFY\n\
         FUZZIFY z\n  RANGE := (-12 .. 12);\n  PARTITION := ({list});\nEND_FUZZIFY\n\
         DEFUZZIFY y\n  RANGE := (-1 .. 1);\n  PARTITION := (LO, MID, HI);\n  METHOD : COG_EXACT;\n  ACCU : MAX;\n  DEFAULT := 0;\nEND_DEFUZZIFY\n\
         RULEBLOCK rules\n  AND : MIN;\n  ACT : MIN;\n{rules}END_RULEBLOCK\nEND_FUNCTION_BLOCK\n"
    );
    let system = compile_source("big.fcl", &source)
        .expect("the system compiles")
        .systems
        .remove(0);
    let mut options = RustOptions::new(Strategy::Exact, NumberType::F64, "big.fcl", &source);
    options.random_points = 100;
    options.unroll = true;
    let err = generate(&system, &options).expect_err("above the limit");
    let text = err.to_string();
    assert!(
        text.contains("--unroll")
            && text.contains("above the limit of 2048")
            && text.contains("--cell-plan"),
        "{text}"
    );
    options.unroll = false;
    let g = generate(&system, &options).expect("the general path is generated");
    assert!(!g.code.contains("fn evaluate_pairs("), "no unrolled path");
}

/// A two-input system whose output terms are uneven (triangles of unequal slopes, a
/// trapezoid, overlaps that cross below and above one half) on 160 samples, so that the
/// unrolled sampled centroid's crossings and closed-form runs meet other rows than the
/// paper's even partition.
const UNEVEN_COG: &str = "FUNCTION_BLOCK uneven
VAR_INPUT e : REAL; ec : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY e RANGE := (-3 .. 3); PARTITION := (N, Z, P); END_FUZZIFY
FUZZIFY ec RANGE := (-3 .. 3); PARTITION := (N, Z, P); END_FUZZIFY
DEFUZZIFY u
  RANGE := (-2 .. 2);
  TERM A := TRIAN -2 -1.7 -0.3;
  TERM B := TRAPE -1.2 -0.6 -0.2 0.5;
  TERM C := TRIAN -0.1 0.2 1.4;
  TERM D := TRIAN 0.6 1.5 2;
  METHOD : COG; RESOLUTION := 160; DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK r
  AND : MIN; ACT : MIN; ACCU : MAX;
  RULETABLE u (e \\ ec)
        N  Z  P
    N:  A  A  B;
    Z:  B  C  C;
    P:  C  D  D;
  END_RULETABLE
END_RULEBLOCK
END_FUNCTION_BLOCK
";

/// The header's proven bound holds where it is measured: for the paper's system, the
/// one-output paper controller and [`UNEVEN_COG`], `--unroll` in `f64` (whose sampled
/// centroids sum crossings and closed-form runs), the model of the generated arithmetic
/// (the compiled module's bits, [`per_cell_path_matches_at_breaks_range_ends_infinities_and_nan`])
/// lies within the stated proven bound of the engine on the cell edges and 20 000 seeded
/// points of the input box, and so does the header's own measurement; the proven bound
/// is within the engine's contract.
#[test]
fn unrolled_sampled_centroid_stays_within_its_proven_bound() {
    let paper = model(MODEL);
    let one = model("models/paper-fuzzy.fcl");
    let uneven = compile_source("uneven.fcl", UNEVEN_COG).expect("the uneven model compiles");
    let systems = [
        (MODEL, paper.0, paper.1),
        ("models/paper-fuzzy.fcl", one.0, one.1),
        (
            "uneven.fcl",
            UNEVEN_COG.to_string(),
            uneven.systems[0].clone(),
        ),
    ];
    let mut rng = Pcg64Mcg::seed_from_u64(0xb0_0d_12);
    let mut points: Vec<[f64; 2]> = cell_edge_points()
        .into_iter()
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .collect();
    points
        .extend((0..20_000).map(|_| [rng.random_range(-3.0..=3.0), rng.random_range(-3.0..=3.0)]));
    for (label, source, system) in systems {
        let mut options = RustOptions::new(Strategy::Exact, NumberType::F64, label, &source);
        options.unroll = true;
        let g = generate(&system, &options).expect("generated");
        // Crossings and runs as statics, called one piece at a time or in one call per
        // output (`rt::crossed_centroid`, `rt::run_centroid`: plan/sampled/forms.rs).
        assert!(
            g.code.contains("rt::Crossing {") && g.code.contains("rt::ClosedRun {"),
            "{label}: the unrolled sums have crossings and runs"
        );
        let mut engine = Engine::new(system.clone());
        let mut want = vec![0.0; system.outputs.len()];
        let mut worst = vec![0.0f64; system.outputs.len()];
        for x in &points {
            engine.evaluate(x, &mut want);
            let got = g.model.evaluate_raw(x);
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                worst[k] = worst[k].max((g - w).abs());
            }
        }
        for (k, out) in system.outputs.iter().enumerate() {
            let proven = g.proven[k].expect("a proven bound for a COG output in f64");
            let contract = SAMPLED_SUMS_BOUND * out.min.abs().max(out.max.abs());
            assert!(
                worst[k] <= proven && g.max_error[k] <= proven && proven <= contract,
                "{label} output {k}: measured {:e} here and {:e} by the header, proven {proven:e}, contract {contract:e}",
                worst[k],
                g.max_error[k]
            );
        }
    }
}
