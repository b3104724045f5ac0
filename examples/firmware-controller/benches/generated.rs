//! Evaluation time of the generated gain schedulers against the interpreted engine, on
//! seeded points spread over the input box (`cargo bench -p fcl-firmware-controller`).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fcl_codegen::rust::{NumberType, RustOptions, Strategy, generate};
use fcl_compiler::lower::compile_source;
use fcl_firmware_controller::{
    cog_exact_f64, cog_exact_f64_cells, exact_f64, exact_f64_cells, exact_q16_16, models_dir,
    table65_f64,
};
use fcl_runtime::fuzzy::Engine;

/// 1024 points of a fixed low-discrepancy sequence over [-3, 3]², the same for every case.
fn points() -> Vec<[f64; 2]> {
    (0..1024)
        .map(|i| {
            let u = (i as f64 * 0.618_033_988_749_895).fract();
            let v = (i as f64 * 0.754_877_666_246_693).fract();
            [6.0 * u - 3.0, 6.0 * v - 3.0]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let pts = points();
    let q: Vec<[i32; 2]> = pts
        .iter()
        .map(|p| p.map(|v| (v * 65536.0).round() as i32))
        .collect();
    let mut g = c.benchmark_group("paper_fuzzy_pid_1024_points");
    g.bench_function("generated_exact_f64", |b| {
        b.iter(|| {
            for p in &pts {
                black_box(exact_f64::evaluate(black_box(p)));
            }
        })
    });
    g.bench_function("generated_cog_exact_f64", |b| {
        b.iter(|| {
            for p in &pts {
                black_box(cog_exact_f64::evaluate(black_box(p)));
            }
        })
    });
    g.bench_function("generated_exact_f64_cells", |b| {
        b.iter(|| {
            for p in &pts {
                black_box(exact_f64_cells::evaluate(black_box(p)));
            }
        })
    });
    g.bench_function("generated_cog_exact_f64_cells", |b| {
        b.iter(|| {
            for p in &pts {
                black_box(cog_exact_f64_cells::evaluate(black_box(p)));
            }
        })
    });
    g.bench_function("generated_table65_f64", |b| {
        b.iter(|| {
            for p in &pts {
                black_box(table65_f64::evaluate(black_box(p)));
            }
        })
    });
    g.bench_function("generated_exact_q16_16", |b| {
        b.iter(|| {
            for p in &q {
                black_box(exact_q16_16::evaluate(black_box(p)));
            }
        })
    });
    let source = std::fs::read_to_string(models_dir().join("paper-fuzzy-pid.fcl")).unwrap();
    let system = compile_source("paper-fuzzy-pid.fcl", &source)
        .unwrap()
        .systems
        .remove(0);
    let mut engine = Engine::new(system);
    let mut y = [0.0; 3];
    g.bench_function("interpreted_engine", |b| {
        b.iter(|| {
            for p in &pts {
                engine.evaluate(black_box(p), &mut y);
                black_box(y);
            }
        })
    });
    let exact_source =
        std::fs::read_to_string(models_dir().join("paper-fuzzy-pid-exact.fcl")).unwrap();
    let exact_system = compile_source("paper-fuzzy-pid-exact.fcl", &exact_source)
        .unwrap()
        .systems
        .remove(0);
    let mut exact_engine = Engine::new(exact_system);
    g.bench_function("interpreted_engine_cog_exact", |b| {
        b.iter(|| {
            for p in &pts {
                exact_engine.evaluate(black_box(p), &mut y);
                black_box(y);
            }
        })
    });
    g.finish();

    // What `fcl compile --target rust` spends: lowering to a plan, emitting, and the
    // bound measurement on 119 881 model evaluations (which dominates).
    let system = compile_source("paper-fuzzy-pid.fcl", &source)
        .unwrap()
        .systems
        .remove(0);
    let mut g = c.benchmark_group("compile_paper_fuzzy_pid");
    g.sample_size(10);
    for (name, random_points) in [("exact_f64_with_bound", 50_000), ("exact_f64_grid_only", 0)] {
        let mut options = RustOptions::new(Strategy::Exact, NumberType::F64, "m.fcl", &source);
        options.random_points = random_points;
        g.bench_function(name, |b| {
            b.iter(|| black_box(generate(&system, &options).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
