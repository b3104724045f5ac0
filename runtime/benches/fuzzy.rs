//! Cost of one evaluation of the paper's controller (2 inputs, 3 outputs, three 7×7 rule
//! tables lowered to 147 single-consequent rules; AND min, implication min, aggregation
//! max), all three outputs, by the exact engine.
//!
//! The system is built by hand (benches/common), as the compiler lowers it. Inputs cycle through
//! 1024 seeded random points of [-3, 3]², so that the figure is an average over the input
//! space rather than one lucky branch pattern. The "general path (no cell plan)" cases
//! measure the same system without the per-cell plan (runtime/src/fuzzy/cells.rs), for
//! an A/B in one run: `cargo bench -p fcl-runtime --bench fuzzy -- centroid`. Centroid
//! 1000 (fuzzylite 8's default resolution) shows what the plan's sums by runs make of the
//! resolution. The "trajectory" group evaluates the cell plan on a slowly varying
//! trajectory instead (the codegen bench's Lissajous curve), where consecutive points
//! mostly share their pair of cells, so that the difference to the random points is what
//! mispredicted branches cost.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fcl_runtime::fuzzy::{Defuzzifier, Engine, EvaluationPath, WeightedKind};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

mod common;
use common::paper_system;

fn inputs() -> Vec<[f64; 2]> {
    let mut rng = Pcg64Mcg::seed_from_u64(2018);
    (0..1024)
        .map(|_| {
            [
                rng.random::<f64>() * 6.0 - 3.0,
                rng.random::<f64>() * 6.0 - 3.0,
            ]
        })
        .collect()
}

/// 1024 points of a slowly varying trajectory through the input box, as the codegen
/// bench's (`e = 2.9 sin(3 u)`, `ec = 2.9 sin(2 u + 1)`, `u` one turn over the points).
fn trajectory() -> Vec<[f64; 2]> {
    (0..1024)
        .map(|i| {
            let u = std::f64::consts::TAU * i as f64 / 1024.0;
            [2.9 * (3.0 * u).sin(), 2.9 * (2.0 * u + 1.0).sin()]
        })
        .collect()
}

/// The cell plan on [`trajectory`].
fn bench_trajectory(c: &mut Criterion) {
    let points = trajectory();
    let mut group = c.benchmark_group("paper controller, 3 outputs, trajectory");
    let cases = [
        ("exact centroid", Defuzzifier::ExactCentroid),
        ("centroid 100", Defuzzifier::Centroid { resolution: 100 }),
    ];
    for (name, defuzzifier) in cases {
        let mut engine = Engine::new(paper_system(defuzzifier));
        assert!(
            engine.has_cell_plan(),
            "{name}: the system should get a cell plan"
        );
        let mut out = [0.0; 3];
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                let x = &points[k & 1023];
                k += 1;
                engine.evaluate(black_box(x), &mut out);
                black_box(out)
            })
        });
    }
    group.finish();
}

fn bench(c: &mut Criterion) {
    let points = inputs();
    let mut group = c.benchmark_group("paper controller, 3 outputs");
    let cases = [
        (
            "centroid 100, fast path",
            Defuzzifier::Centroid { resolution: 100 },
            EvaluationPath::Fast,
        ),
        (
            "centroid 1000, fast path",
            Defuzzifier::Centroid { resolution: 1000 },
            EvaluationPath::Fast,
        ),
        (
            "centroid 1000, general path (no cell plan)",
            Defuzzifier::Centroid { resolution: 1000 },
            EvaluationPath::Fast,
        ),
        (
            "centroid 100, general path (no cell plan)",
            Defuzzifier::Centroid { resolution: 100 },
            EvaluationPath::Fast,
        ),
        (
            "centroid 100, reference path",
            Defuzzifier::Centroid { resolution: 100 },
            EvaluationPath::Reference,
        ),
        (
            "exact centroid",
            Defuzzifier::ExactCentroid,
            EvaluationPath::Fast,
        ),
        (
            "exact centroid, general path (no cell plan)",
            Defuzzifier::ExactCentroid,
            EvaluationPath::Fast,
        ),
        (
            "weighted average (rule phase only)",
            Defuzzifier::WeightedAverage {
                kind: WeightedKind::Tsukamoto,
            },
            EvaluationPath::Fast,
        ),
    ];
    for (name, defuzzifier, path) in cases {
        let mut engine = Engine::new(paper_system(defuzzifier));
        if name.contains("no cell plan") {
            engine = engine.without_cell_plan();
        } else if name.starts_with("centroid") && name.contains("fast path") {
            assert!(
                engine.has_cell_plan(),
                "{name}: the system should get a cell plan"
            );
        }
        let mut out = [0.0; 3];
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                let x = &points[k & 1023];
                k += 1;
                engine.evaluate_by(path, black_box(x), &mut out);
                black_box(out)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench, bench_trajectory);
criterion_main!(benches);
