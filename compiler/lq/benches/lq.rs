//! The LQ frontier's costs: one Riccati solve, the equal-constraints optimum of one road
//! and speed (target: under 1 s), and the 20-point trade-off curve (target: under 10 s).
//!
//! `cargo bench -p fcl-lq --bench lq`; figures in BENCHMARKS.md, "LQ frontier".

use criterion::{Criterion, criterion_group, criterion_main};

use fcl_lq::constrained::{Limits, constrained_optimum};
use fcl_lq::frontier::default_sweep;
use fcl_lq::synthesis::{OutputWeights, optimal_gain};
use fcl_lq::{DEFAULT_TOLERANCE, LqPlant, equal_constraints_on};
use fcl_runtime::control::LqWeights;
use fcl_runtime::road::RandomRoad;
use fcl_runtime::vehicle::VehicleParams;

fn plant() -> LqPlant {
    LqPlant::on_road(&VehicleParams::paper2018(), &RandomRoad::paper2018(), 20.0).unwrap()
}

fn riccati(c: &mut Criterion) {
    let plant = plant();
    let w = OutputWeights::from_lq(
        &LqWeights {
            vertical: 1.0,
            pitch: 0.5,
            roll: 0.5,
            deflection: 1e4,
            tyre: 1e5,
            force: 1e-7,
        },
        &plant.tyre_stiffness,
    );
    c.bench_function("lq/riccati_cold_19_states", |b| {
        b.iter(|| optimal_gain(&plant, &w, None, 200).unwrap())
    });
}

fn equal_constraints(c: &mut Criterion) {
    let plant = plant();
    let mut group = c.benchmark_group("lq");
    group.sample_size(10);
    group.bench_function("equal_constraints_20_m_per_s", |b| {
        b.iter(|| equal_constraints_on(&plant, 2000.0).unwrap())
    });
    let eq = equal_constraints_on(&plant, 2000.0).unwrap();
    group.bench_function("trade_off_curve_20_points", |b| {
        b.iter(|| {
            for point in default_sweep(2000.0) {
                let (travel, force) = (point.travel_factor, point.force_rms);
                let mut limits = Limits::equal_to_passive(&eq.passive, force);
                limits.deflection = eq.passive.deflection.map(|d| d * travel);
                let _ = constrained_optimum(&plant, &limits, DEFAULT_TOLERANCE, Some(&eq.optimum));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, riccati, equal_constraints);
criterion_main!(benches);
