//! Cost of `fcl check` on a model: parse, check and lower (`model::check_model`, what the
//! command runs per file), on the largest of the project's fuzzy models and on generated
//! files of 2 500, 10 000 and 40 000 terms, so that near-linear scaling in the number of
//! terms (issue 14: it was quadratic, 0.7 s at 10k and 6.7 s at 40k) is measured.

use std::fmt::Write;
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fcl_compiler::model::{ModelFormat, check_model};

const LARGEST: &str = include_str!("../../../models/paper-fuzzy-pid-exact.fcl");

/// One input with `n` overlapping triangles over (0 .. n), an output with two terms, and
/// one rule per input term: every term is declared, referenced and range-checked.
fn generated(n: usize) -> String {
    let mut s = String::from("FUNCTION_BLOCK many\nVAR_INPUT x : REAL; END_VAR\n");
    s.push_str("VAR_OUTPUT y : REAL; END_VAR\nFUZZIFY x\n");
    writeln!(s, "  RANGE := (0 .. {n});").unwrap();
    for i in 0..n {
        writeln!(
            s,
            "  TERM t{i} := Triangle {} {i} {};",
            i.saturating_sub(1),
            i + 1
        )
        .unwrap();
    }
    s.push_str("END_FUZZIFY\nDEFUZZIFY y\n  RANGE := (0 .. 1);\n");
    s.push_str("  TERM low := Triangle 0 0 1;\n  TERM high := Triangle 0 1 1;\n");
    s.push_str("  METHOD : COG;\n  DEFAULT := 0;\nEND_DEFUZZIFY\nRULEBLOCK r\n");
    s.push_str("  AND : MIN;\n  ACT : MIN;\n  ACCU : MAX;\n");
    for i in 0..n {
        let out = if i % 2 == 0 { "low" } else { "high" };
        writeln!(s, "  RULE {} : IF x IS t{i} THEN y IS {out};", i + 1).unwrap();
    }
    s.push_str("END_RULEBLOCK\nEND_FUNCTION_BLOCK\n");
    s
}

fn errors(text: &str) -> usize {
    let (_, diagnostics) = check_model(text, ModelFormat::Fcl);
    diagnostics.iter().filter(|d| d.is_error()).count()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("check");
    group.sample_size(10);
    assert_eq!(errors(LARGEST), 0);
    group.bench_function("paper-fuzzy-pid-exact.fcl", |b| {
        b.iter(|| black_box(check_model(black_box(LARGEST), ModelFormat::Fcl)))
    });
    for n in [2_500, 10_000, 40_000] {
        let text = generated(n);
        assert_eq!(errors(&text), 0, "the generated file checks clean");
        group.bench_with_input(BenchmarkId::new("generated terms", n), &text, |b, text| {
            b.iter(|| black_box(check_model(black_box(text), ModelFormat::Fcl)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
