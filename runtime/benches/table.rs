//! Cost of one table evaluation of the paper's controller (2 inputs, 3 outputs), all three
//! outputs: the lookup-table backend's hot path, against the exact engine's figure in the
//! `fuzzy` bench.
//!
//! The tables sample the hand-built paper system (benches/common) at their nodes, as the
//! compiler does. Inputs cycle through 1024 seeded random points of [-3, 3]², a few
//! outside the box so that saturation is exercised.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fcl_runtime::fuzzy::{Defuzzifier, Engine};
use fcl_runtime::table::{Axis, Table};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

mod common;
use common::paper_system;

fn inputs() -> Vec<[f64; 2]> {
    let mut rng = Pcg64Mcg::seed_from_u64(2018);
    (0..1024)
        .map(|_| {
            [
                rng.random::<f64>() * 6.4 - 3.2,
                rng.random::<f64>() * 6.4 - 3.2,
            ]
        })
        .collect()
}

/// The paper's system sampled on `axes` (one per input).
fn table(axes: [Axis; 2]) -> Table {
    let mut engine = Engine::new(paper_system(Defuzzifier::Centroid { resolution: 100 }));
    Table::from_fn(
        vec!["e".into(), "ec".into()],
        vec!["dKp".into(), "dKi".into(), "dKd".into()],
        axes.into(),
        |x, out| {
            engine.reset();
            engine.evaluate(x, out);
        },
    )
    .expect("a valid grid")
}

/// 33 points on [-3, 3], denser near 0: exercises the non-uniform cell search.
fn graded_axis() -> Axis {
    let points = (0..33)
        .map(|i| {
            let s = -1.0 + 2.0 * i as f64 / 32.0;
            3.0 * s.signum() * s.abs().powf(1.5)
        })
        .collect();
    Axis::new(points).expect("increasing points")
}

fn bench(c: &mut Criterion) {
    let points = inputs();
    let mut group = c.benchmark_group("paper table, 3 outputs");
    let uniform = |n| Axis::uniform(-3.0, 3.0, n).expect("a valid axis");
    let cases = [
        ("uniform 17x17", table([uniform(17), uniform(17)])),
        ("uniform 33x33", table([uniform(33), uniform(33)])),
        ("uniform 65x65", table([uniform(65), uniform(65)])),
        ("non-uniform 33x33", table([graded_axis(), graded_axis()])),
    ];
    // The loop around the evaluation (point fetch, black boxes) without it: the part of
    // each figure below that is the harness's, not the table's.
    {
        let mut out = [0.0; 3];
        let mut k = 0;
        group.bench_function("harness only", |b| {
            b.iter(|| {
                let x = &points[k & 1023];
                k += 1;
                out[0] = black_box(x)[0];
                black_box(out)
            })
        });
    }
    for (name, t) in &cases {
        assert_eq!(t.axes()[0].is_uniform(), !name.starts_with("non"));
        let mut out = [0.0; 3];
        let mut k = 0;
        group.bench_function(*name, |b| {
            b.iter(|| {
                let x = &points[k & 1023];
                k += 1;
                t.evaluate(black_box(x), &mut out);
                black_box(out)
            })
        });
    }
    group.finish();
    // The same tables over all 1024 points per iteration: the per-call harness cost is
    // amortised, so the figure (per evaluation) is the table's throughput.
    let mut group = c.benchmark_group("paper table, 3 outputs, 1024 points per iteration");
    group.throughput(Throughput::Elements(points.len() as u64));
    for (name, t) in &cases {
        group.bench_function(*name, |b| {
            b.iter(|| {
                let mut out = [0.0; 3];
                let mut sum = 0.0;
                for x in &points {
                    t.evaluate(black_box(x), &mut out);
                    sum += out[0] + out[1] + out[2];
                }
                black_box(sum)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
