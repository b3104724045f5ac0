//! The C99 backend on the paper's controller: every number type and strategy (and the
//! analytic centroid, `COG_EXACT`, in every number type) generated, compiled with gcc under
//! `-std=c99 -Wall -Wextra -Werror -pedantic -Wconversion -Wshadow` (and clang when it is
//! installed), run on 10 000 seeded points, and required to return the in-process
//! model's bits (so the stated bound holds for it) and to lie within the stated bound of
//! the engine. The fixed-point variants are compiled with
//! `-fsanitize=undefined -fno-sanitize-recover`, so an overflow or a bad shift aborts.

use std::path::Path;
use std::process::{Command, Stdio};

use fcl_codegen::c::{GeneratedC, generate};
use fcl_codegen::rust::{NumberType, RustOptions, Strategy};
use fcl_codegen::table::{GridSize, TableOptions};
use fcl_runtime::fuzzy::first_disagreement;

use crate::backend_points::{
    EXACT_MODEL, MODEL, cell_edge_points, engine_outputs, exact_firing_points, fuzzylite8_model,
    harness_points, model,
};
use crate::shared::workspace_root;

/// Whether `tool --version` runs; under `CI=true` a missing `required` tool fails.
pub(crate) fn have(tool: &str, required: bool, test: &str) -> bool {
    let ok = Command::new(tool)
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok && required {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "{test}: `{tool}` is missing, and CI=true"
        );
        eprintln!("{test}: skipped, `{tool}` not found");
    }
    ok
}

fn c_type(number: NumberType) -> &'static str {
    match number {
        NumberType::F64 => "double",
        NumberType::F32 => "float",
        NumberType::Q16_16 => "int32_t",
        NumberType::Q15 => "int16_t",
    }
}

/// A harness that reads one point of interface values per line and prints the outputs
/// exactly (floats with enough digits to round-trip, integers as integers).
fn harness(number: NumberType) -> String {
    let t = c_type(number);
    let (read, print) = match number {
        NumberType::F64 => ("strtod(s, &s)", "printf(\"%.17g\", y[k])"),
        NumberType::F32 => ("(float)strtod(s, &s)", "printf(\"%.9g\", (double)y[k])"),
        _ => ("(T)strtol(s, &s, 10)", "printf(\"%ld\", (long)y[k])"),
    };
    format!(
        r#"#include <stdio.h>
#include <stdlib.h>
#include "corner_gains.h"
typedef {t} T;
int main(void) {{
    char line[256];
    while (fgets(line, sizeof line, stdin)) {{
        T x[CORNER_GAINS_N_INPUTS], y[CORNER_GAINS_N_OUTPUTS];
        char *s = line;
        int i, k;
        for (i = 0; i < CORNER_GAINS_N_INPUTS; ++i) {{ x[i] = {read}; }}
        corner_gains_evaluate(x, y);
        for (k = 0; k < CORNER_GAINS_N_OUTPUTS; ++k) {{
            if (k > 0) {{ putchar(' '); }}
            {print};
        }}
        putchar('\n');
    }}
    return 0;
}}
"#
    )
}

/// Compiles the generated files and the harness in `dir` with `cc` and `flags`.
fn build(cc: &str, dir: &Path, flags: &[&str], exe: &str) {
    let out = Command::new(cc)
        .args(fcl_codegen::c::WARNING_FLAGS)
        .args(flags)
        .args(["-o", exe, "corner_gains.c", "main.c"])
        .current_dir(dir)
        .output()
        .expect("the C compiler runs");
    assert!(
        out.status.success(),
        "{cc} {flags:?} in {} failed:\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `exe` on the points (as interface values of `number`) and returns its outputs.
fn run(dir: &Path, exe: &str, raw: &[Vec<f64>], number: NumberType) -> Vec<Vec<f64>> {
    let f32_text = number == NumberType::F32;
    let fixed = matches!(number, NumberType::Q15 | NumberType::Q16_16);
    // Integers as integers: `strtol` stops at a decimal point.
    let text: String = raw
        .iter()
        .map(|r| {
            if fixed {
                format!("{} {}\n", r[0] as i64, r[1] as i64)
            } else {
                format!("{:?} {:?}\n", r[0], r[1])
            }
        })
        .collect();
    std::fs::write(dir.join("points.txt"), text).unwrap();
    let out = Command::new(dir.join(exe))
        .stdin(Stdio::from(
            std::fs::File::open(dir.join("points.txt")).unwrap(),
        ))
        .output()
        .expect("the harness runs");
    assert!(
        out.status.success(),
        "{exe} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            l.split(' ')
                .map(|t| {
                    // `%.9g` round-trips a float only when read back as one.
                    if f32_text {
                        f64::from(t.parse::<f32>().expect(t))
                    } else {
                        t.parse().expect(t)
                    }
                })
                .collect()
        })
        .collect()
}

/// Checks a compiled variant: the model's bits, and within the stated bound.
fn check(
    name: &str,
    g: &GeneratedC,
    raw: &[Vec<f64>],
    got: &[Vec<f64>],
    exact: &[[f64; 3]],
) -> [f64; 3] {
    assert_eq!(got.len(), raw.len(), "{name}: one line per point");
    let mut worst = [0.0f64; 3];
    for ((r, got), want) in raw.iter().zip(got).zip(exact) {
        let model = g.model.evaluate_raw(r);
        for o in 0..3 {
            let same =
                got[o].to_bits() == model[o].to_bits() || (got[o].is_nan() && model[o].is_nan());
            assert!(same, "{name}: C {} != model {} at {r:?}", got[o], model[o]);
            let e = (g.model.real_output(o, got[o]) - want[o]).abs();
            worst[o] = worst[o].max(e);
        }
    }
    for (o, (w, b)) in worst.iter().zip(&g.bound).enumerate() {
        assert!(
            w <= b,
            "{name} output {o}: error {w} above the stated bound {b}"
        );
    }
    eprintln!(
        "{name}: C equals the model on {} points; worst error {worst:?}, stated {:?}",
        raw.len(),
        g.bound
    );
    worst
}

fn table17() -> Strategy {
    Strategy::Table(TableOptions {
        size: GridSize::Points(vec![17]),
        ..TableOptions::default()
    })
}

#[test]
fn c_modules_build_warning_free_and_equal_the_model() {
    let test = "c_modules_build_warning_free_and_equal_the_model";
    if !have("gcc", true, test) {
        return;
    }
    let clang = have("clang", false, test);
    if !clang {
        eprintln!("{test}: clang not installed, gcc only");
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let numbers = [
        NumberType::F64,
        NumberType::F32,
        NumberType::Q16_16,
        NumberType::Q15,
    ];
    let mut variants: Vec<(&str, &str, Strategy, NumberType)> = Vec::new();
    for n in numbers {
        variants.push(("exact", MODEL, Strategy::Exact, n));
        variants.push(("table17", MODEL, table17(), n));
    }
    for n in numbers {
        variants.push(("cog_exact", EXACT_MODEL, Strategy::Exact, n));
    }
    for (label, path, strategy, number) in variants {
        let (source, system) = model(path);
        let (pts, exact) = harness_points(&system);
        let options = RustOptions::new(strategy, number, path, &source);
        let g = generate(&system, &options).expect("the paper's system is generated in C");
        let name = format!("{label} {}", number.name());
        let sub = dir
            .path()
            .join(format!("{label}_{}", number.name().replace('.', "_")));
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join(format!("{}.h", g.prefix)), &g.header).unwrap();
        std::fs::write(sub.join(format!("{}.c", g.prefix)), &g.source).unwrap();
        std::fs::write(sub.join("main.c"), harness(number)).unwrap();
        let fixed = matches!(number, NumberType::Q15 | NumberType::Q16_16);
        // The fixed-point paths run under UBSan: an overflow or bad shift aborts.
        let flags: &[&str] = if fixed {
            &["-O1", "-fsanitize=undefined", "-fno-sanitize-recover"]
        } else {
            &["-O2"]
        };
        build("gcc", &sub, flags, "harness");
        if clang {
            build("clang", &sub, &["-O2", "-c"], "clang.o");
        }
        let raw: Vec<Vec<f64>> = pts
            .iter()
            .map(|x| vec![g.model.raw_input(0, x[0]), g.model.raw_input(1, x[1])])
            .collect();
        let got = run(&sub, "harness", &raw, number);
        let worst = check(&name, &g, &raw, &got, &exact);
        if label == "cog_exact" && number == NumberType::F64 {
            // The closed-form exact centroid in double: the engine's bits.
            assert_eq!(worst, [0.0; 3], "{name}: not the engine's bits");
        }
    }
}

#[test]
fn c_headers_state_the_api_and_include_only_what_they_need() {
    let (source, system) = model(MODEL);
    let g = generate(
        &system,
        &RustOptions::new(Strategy::Exact, NumberType::Q15, MODEL, &source),
    )
    .expect("generated");
    assert!(g.header.contains("#define CORNER_GAINS_N_INPUTS 2"));
    assert!(g.header.contains("#define CORNER_GAINS_N_OUTPUTS 3"));
    assert!(g.header.contains(
        "void corner_gains_evaluate(const int16_t input[CORNER_GAINS_N_INPUTS], \
         int16_t output[CORNER_GAINS_N_OUTPUTS]);"
    ));
    // The ranges are in the interface type, as evaluate takes it.
    assert!(g.source.contains("const int16_t corner_gains_input_min"));
    assert!(
        g.header
            .contains("int16_t corner_gains_input_from_float(uint32_t i, float v);")
    );
    assert!(
        !g.source.contains("math.h"),
        "fixed point needs no <math.h>"
    );
    assert!(g.source.contains("/* IF e IS NB AND ec IS NB THEN"));
    assert!(
        g.source
            .contains("// options: --target c --strategy exact --float q15")
    );
    let f = generate(
        &system,
        &RustOptions::new(Strategy::Exact, NumberType::F32, MODEL, &source),
    )
    .expect("generated");
    assert!(f.source.contains("#include <math.h>"));
    // No helper is emitted that nothing calls (gcc -Wall would reject it anyway).
    assert!(
        !f.source.contains("rt_ramp"),
        "no ramp term, no ramp helper"
    );
}

#[test]
fn fcl_compile_target_c_writes_the_header_and_source() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(MODEL);
    let model = model.to_str().expect("a UTF-8 path");
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "compile", model, "--target", "c", "--float", "q15", "-o", "gen",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(report.contains("corner_gains.h"), "{report}");
    let h = std::fs::read_to_string(dir.path().join("gen/corner_gains.h")).expect("header");
    assert!(h.contains("corner_gains_evaluate(const int16_t input"));
    let c = std::fs::read_to_string(dir.path().join("gen/corner_gains.c")).expect("source");
    assert!(c.contains("// options: --target c --strategy exact --float q15"));
}

#[test]
fn oversized_grids_are_refused_with_a_clear_error_not_an_abort() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = workspace_root().join(MODEL);
    let model = model.to_str().expect("a UTF-8 path");
    for args in [
        &["--target", "table", "--grid", "1000000", "-o", "t.fclt"][..],
        &["--target", "table", "--grid", "4294967297", "-o", "t.fclt"][..],
        &[
            "--target",
            "rust",
            "--strategy",
            "table",
            "--grid",
            "1000000",
            "-o",
            "t.rs",
        ][..],
        &[
            "--target",
            "c",
            "--strategy",
            "table",
            "--grid",
            "3000,3000",
            "-o",
            "gen",
        ][..],
    ] {
        let mut all = vec!["compile", model];
        all.extend_from_slice(args);
        let out = crate::cli::fcl(dir.path(), &all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("above the limit"), "{args:?}: {err}");
    }
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "nothing is written: {left:?}");
}

/// The per-cell path of the float C modules, as tables and unrolled, on 10 000 seeded
/// points in the box and the edge points of the Rust test
/// ([`cell_edge_points`]: breaks, tolerance bands, range ends, beyond,
/// ±inf, NaN): the model's bits, and for the analytic centroid in `double` the engine's
/// (the stated bound is measured inside the range and not checked here).
#[test]
fn c_per_cell_path_matches_at_breaks_range_ends_infinities_and_nan() {
    let test = "c_per_cell_path_matches_at_breaks_range_ends_infinities_and_nan";
    if !have("gcc", true, test) {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    for (label, path) in [("cog100", MODEL), ("cog_exact", EXACT_MODEL)] {
        let (source, system) = model(path);
        // The edge points and 10 000 seeded ones inside the box, where the unrolled
        // form's pairs of wide cells answer.
        let mut pts = cell_edge_points();
        pts.extend(harness_points(&system).0);
        let exact = engine_outputs(&system, &pts);
        for (number, unroll) in [NumberType::F64, NumberType::F32]
            .into_iter()
            .flat_map(|n| [(n, false), (n, true)])
        {
            let mut options = RustOptions::new(Strategy::Exact, number, path, &source);
            options.cell_plan = !unroll;
            options.unroll = unroll;
            let g = generate(&system, &options).expect("generated");
            let (form, entry) = if unroll {
                ("unrolled", "evaluate_pairs(")
            } else {
                ("cells", "evaluate_cells(")
            };
            assert!(g.source.contains(entry), "{label}: no {form} path");
            let name = format!("{form} {label} {}", number.name());
            let sub = dir.path().join(format!("{form}_{label}_{}", number.name()));
            std::fs::create_dir(&sub).unwrap();
            std::fs::write(sub.join(format!("{}.h", g.prefix)), &g.header).unwrap();
            std::fs::write(sub.join(format!("{}.c", g.prefix)), &g.source).unwrap();
            std::fs::write(sub.join("main.c"), harness(number)).unwrap();
            build("gcc", &sub, &["-O2"], "harness");
            let raw: Vec<Vec<f64>> = pts
                .iter()
                .map(|x| vec![g.model.raw_input(0, x[0]), g.model.raw_input(1, x[1])])
                .collect();
            let got = run(&sub, "harness", &raw, number);
            for (r, (got, model)) in raw.iter().zip(got.iter().zip(&model_outputs(&g, &raw))) {
                for o in 0..3 {
                    let same = got[o].to_bits() == model[o].to_bits()
                        || (got[o].is_nan() && model[o].is_nan());
                    assert!(same, "{name}: C {} != model {} at {r:?}", got[o], model[o]);
                }
            }
            if label == "cog_exact" && number == NumberType::F64 {
                for (r, (got, want)) in raw.iter().zip(got.iter().zip(&exact)) {
                    for o in 0..3 {
                        assert!(
                            got[o].to_bits() == want[o].to_bits(),
                            "{name}: C {} != engine {} at {r:?}",
                            got[o],
                            want[o]
                        );
                    }
                }
            }
        }
    }
}

/// The model's outputs at the raw points.
fn model_outputs(g: &GeneratedC, raw: &[Vec<f64>]) -> Vec<[f64; 3]> {
    raw.iter()
        .map(|r| {
            let y = g.model.evaluate_raw(r);
            [y[0], y[1], y[2]]
        })
        .collect()
}

/// The paper's controller read as pyfuzzylite 8 reads it (`GENERAL_EXACT`), generated in
/// C for `double` and `float`, with and without the per-cell path, built warning-free
/// and run on seeded points and on points where degrees lie in `(0, 1e-6)` (where
/// fuzzylite 6's `General` gives other outputs, [`exact_firing_points`]): the model's
/// bits; in `double` the engine's as two of its paths agree ([`first_disagreement`]), in
/// `float` within the stated bound. The modules call `rt_fires_exact`, and carry no
/// tolerant `rt_fires`.
#[test]
fn c_fuzzylite8_exact_firing_matches_the_engine() {
    let test = "c_fuzzylite8_exact_firing_matches_the_engine";
    if !have("gcc", true, test) {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let (source, path, system) = fuzzylite8_model(dir.path());
    let (pts, exact) = exact_firing_points(&system);
    for number in [NumberType::F64, NumberType::F32] {
        for cell_plan in [false, true] {
            let mut options = RustOptions::new(Strategy::Exact, number, &path, &source);
            options.cell_plan = cell_plan;
            let g = generate(&system, &options).expect("GENERAL_EXACT is generated in C");
            assert!(g.source.contains("rt_fires_exact(d)"), "exact firing");
            assert!(!g.source.contains("rt_fires("), "no tolerant firing");
            assert_eq!(g.source.contains("evaluate_cells("), cell_plan);
            let name = format!(
                "fuzzylite8 {}{}",
                number.name(),
                if cell_plan { " cells" } else { "" }
            );
            let sub = dir
                .path()
                .join(format!("fl8_{}_{cell_plan}", number.name()));
            std::fs::create_dir(&sub).unwrap();
            std::fs::write(sub.join(format!("{}.h", g.prefix)), &g.header).unwrap();
            std::fs::write(sub.join(format!("{}.c", g.prefix)), &g.source).unwrap();
            std::fs::write(sub.join("main.c"), harness(number)).unwrap();
            build("gcc", &sub, &["-O2"], "harness");
            let raw: Vec<Vec<f64>> = pts
                .iter()
                .map(|x| vec![g.model.raw_input(0, x[0]), g.model.raw_input(1, x[1])])
                .collect();
            let got = run(&sub, "harness", &raw, number);
            if number == NumberType::F32 {
                // The model's bits, and within the stated bound of the engine.
                check(&name, &g, &raw, &got, &exact);
                continue;
            }
            for ((r, got), want) in raw.iter().zip(&got).zip(&exact) {
                let model = g.model.evaluate_raw(r);
                for o in 0..3 {
                    assert!(
                        got[o].to_bits() == model[o].to_bits(),
                        "{name}: C {} != model {} at {r:?}",
                        got[o],
                        model[o]
                    );
                }
                assert_eq!(
                    first_disagreement(&system, got, want),
                    None,
                    "{name}: C {got:?} != engine {want:?} at {r:?}"
                );
            }
        }
    }
}
