//! The paper's controller in every form, one criterion run (`cargo bench -p
//! fcl-codegen-bench --bench compare`): the exact engine, the generated Rust (the firmware
//! example's modules), the generated C (`-O2`, `double` and `float`, with and without the
//! per-cell plan) and fuzzylite 6.0 (Centroid 100 only: fuzzylite has no analytic
//! centroid). One group per defuzzifier; each iteration evaluates the same 1024 seeded
//! points ([`fcl_codegen_bench::points`]), and the throughput is per evaluation.
//! `tests/agree.rs` checks that the forms compute the same system on those points.

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use fcl_codegen_bench::{Centroid, POINTS, c, engine, points, points_f32};
use fcl_firmware_controller::{cog_exact_f64, cog_exact_f64_cells, exact_f64, exact_f64_cells};

/// Times `evaluate` over every point of `pts`, as one iteration.
fn case<P, Y>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    pts: &[P],
    mut evaluate: impl FnMut(&P) -> Y,
) {
    g.bench_function(name, |b| {
        b.iter(|| {
            for p in pts {
                black_box(evaluate(black_box(p)));
            }
        })
    });
}

fn bench(c: &mut Criterion) {
    let pts = points();
    let pts32 = points_f32(&pts);

    let mut g = c.benchmark_group("exact centroid (COG_EXACT)");
    g.throughput(Throughput::Elements(POINTS as u64));
    let mut exact = engine(Centroid::Exact);
    case(&mut g, "engine", &pts, |p| {
        let mut y = [0.0; 3];
        exact.evaluate(p, &mut y);
        y
    });
    case(&mut g, "rust f64", &pts, cog_exact_f64::evaluate);
    case(
        &mut g,
        "rust f64 cell plan",
        &pts,
        cog_exact_f64_cells::evaluate,
    );
    case(&mut g, "c f64", &pts, c::cog_exact_f64::evaluate);
    case(
        &mut g,
        "c f64 cell plan",
        &pts,
        c::cog_exact_f64_cells::evaluate,
    );
    case(&mut g, "c f32", &pts32, c::cog_exact_f32::evaluate);
    case(
        &mut g,
        "c f32 cell plan",
        &pts32,
        c::cog_exact_f32_cells::evaluate,
    );
    g.finish();

    let mut g = c.benchmark_group("centroid 100 (COG)");
    g.throughput(Throughput::Elements(POINTS as u64));
    let mut sampled = engine(Centroid::Sampled100);
    case(&mut g, "engine", &pts, |p| {
        let mut y = [0.0; 3];
        sampled.evaluate(p, &mut y);
        y
    });
    case(&mut g, "rust f64", &pts, exact_f64::evaluate);
    case(
        &mut g,
        "rust f64 cell plan",
        &pts,
        exact_f64_cells::evaluate,
    );
    case(&mut g, "c f64", &pts, c::cog100_f64::evaluate);
    case(
        &mut g,
        "c f64 cell plan",
        &pts,
        c::cog100_f64_cells::evaluate,
    );
    case(&mut g, "c f32", &pts32, c::cog100_f32::evaluate);
    case(
        &mut g,
        "c f32 cell plan",
        &pts32,
        c::cog100_f32_cells::evaluate,
    );
    fuzzylite_case(&mut g, &pts);
    g.finish();
}

/// fuzzylite 6.0 on the FLL of the paper's model (Centroid 100).
#[cfg(fuzzylite)]
fn fuzzylite_case(g: &mut BenchmarkGroup<'_, WallTime>, pts: &[[f64; 2]]) {
    use fcl_codegen_bench::PAPER_FLL;
    use fcl_codegen_bench::fuzzylite::Fuzzylite;
    let mut fl = Fuzzylite::<2, 3>::load(PAPER_FLL).expect("fuzzylite loads the paper's FLL");
    case(g, "fuzzylite 6.0", pts, |p| {
        fl.evaluate(p).expect("fuzzylite evaluates")
    });
}

/// Without libfuzzylite (build.rs warned), the case is skipped, saying so.
#[cfg(not(fuzzylite))]
fn fuzzylite_case(_: &mut BenchmarkGroup<'_, WallTime>, _: &[[f64; 2]]) {
    eprintln!("fuzzylite 6.0: skipped, libfuzzylite was not found when this crate was built");
}

criterion_group!(benches, bench);
criterion_main!(benches);
