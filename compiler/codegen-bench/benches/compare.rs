//! The paper's controller in every form, one criterion run (`cargo bench -p
//! fcl-codegen-bench --bench compare`): the exact engine, the generated Rust (the firmware
//! example's modules), the generated C (`-O2`, `double` and `float`, with and without the
//! per-cell plan) and fuzzylite 6.0 (Centroid 100 only: fuzzylite has no analytic
//! centroid). One group per defuzzifier; each iteration evaluates the same 1024 seeded
//! points ([`fcl_codegen_bench::points`]), and the throughput is per evaluation.
//! Two more groups time the engine and the unrolled `f64` forms writing each point's
//! outputs into one output buffer (`cases::buffer_cases`), as a controller does: the
//! functions' own time, without the per-result copy of the first groups. A last group runs the
//! engine and the unrolled exact-centroid forms on a slowly varying trajectory
//! ([`fcl_codegen_bench::trajectory`]), where their dispatch is predicted.
//! `tests/agree.rs` checks that the forms compute the same system on those points.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fcl_codegen_bench::{Centroid, POINTS};

mod cases;

fn bench(c: &mut Criterion) {
    group(
        c,
        "exact centroid (COG_EXACT)",
        cases::cases(Centroid::Exact),
    );
    group(c, "centroid 100 (COG)", cases::cases(Centroid::Sampled100));
    group(
        c,
        "exact centroid (COG_EXACT), into a buffer",
        cases::buffer_cases(Centroid::Exact),
    );
    group(
        c,
        "centroid 100 (COG), into a buffer",
        cases::buffer_cases(Centroid::Sampled100),
    );
    group(
        c,
        "exact centroid (COG_EXACT), trajectory",
        cases::trajectory_cases(),
    );
}

/// One criterion group of `cases`, its throughput per evaluation.
fn group(c: &mut Criterion, name: &str, cases: Vec<cases::Case>) {
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(POINTS as u64));
    for mut case in cases {
        g.bench_function(case.name, |b| b.iter(&mut case.pass));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
