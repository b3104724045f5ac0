//! The closed-loop cost per plant step: four corners, 1 kHz control, paper road.
//!
//! Each iteration simulates 10 s (20 000 plant steps at 0.5 ms, 10 000 control updates), so
//! the figure divided by 20 000 is the loop cost per plant step. The fuzzy-PID case uses a
//! trivial evaluator to isolate the loop from the inference engine.

use criterion::{Criterion, criterion_group, criterion_main};
use fcl_runtime::control::{ControllerSpec, FuzzyPid, GainIncrementScale, InputScaling, PidGains};
use fcl_runtime::evaluator::Evaluator;
use fcl_runtime::road::{RandomRoad, RoadSpec};
use fcl_runtime::sim::{Scenario, SimSettings, simulate};
use fcl_runtime::vehicle::VehicleParams;

/// Constant increments: the cheapest possible evaluator.
#[derive(Clone)]
struct Constant;

impl Evaluator for Constant {
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        3
    }
    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        outputs[0] = 0.1 * inputs[0];
        outputs[1] = 0.0;
        outputs[2] = 0.1 * inputs[1];
    }
    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(Constant)
    }
}

fn scenario(controller: ControllerSpec) -> Scenario {
    Scenario {
        vehicle: VehicleParams::paper2018(),
        road: RoadSpec::Random(RandomRoad::paper2018()),
        speed: 20.0,
        controller,
        settings: SimSettings {
            duration: 10.0,
            discard: 0.0,
            ..SimSettings::default()
        },
    }
}

fn bench(c: &mut Criterion) {
    let fuzzy_pid = ControllerSpec::FuzzyPid(FuzzyPid {
        evaluator: Box::new(Constant),
        gains: PidGains::paper2018(),
        alpha: GainIncrementScale {
            p: 1000.0,
            i: 10.0,
            d: 10.0,
        },
        scaling: InputScaling {
            k_e: 30.0,
            k_ec: 0.5,
            input_range: (-3.0, 3.0),
        },
    });
    let mut group = c.benchmark_group("simulate_10s_20000_steps");
    for controller in [
        ControllerSpec::Passive,
        ControllerSpec::Pid(PidGains::paper2018()),
        fuzzy_pid,
    ] {
        let s = scenario(controller);
        group.bench_function(s.controller.name(), |b| {
            b.iter(|| simulate(std::hint::black_box(&s), &mut |_| {}).unwrap())
        });
    }
    group.finish();
    // Construction alone (matrix exponential, controller set-up, two steps), to subtract.
    let mut setup = scenario(ControllerSpec::Pid(PidGains::paper2018()));
    setup.settings.duration = 1e-3;
    c.bench_function("simulate_setup_only", |b| {
        b.iter(|| simulate(std::hint::black_box(&setup), &mut |_| {}).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
