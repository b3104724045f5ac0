//! The closed-loop cost per plant step: four corners, 1 kHz control, paper road.
//!
//! Each iteration simulates 10 s (20 000 plant steps at 0.5 ms, 10 000 control updates), so
//! the figure divided by 20 000 is the loop cost per plant step and by 10 000 the cost per
//! control step. The fuzzy-PID cases run the paper's controller (models/paper2018.fcl:
//! base gains, alphas and scaling as written there) with a trivial evaluator, to isolate
//! the loop, with the exact engine on the paper's rule base (Centroid 100 and the exact
//! centroid), and with a 65×65 lookup table of that engine (Centroid 100), four corners
//! each (the engine as four clones; the table, being stateless, as one instance evaluated
//! for all four corners in one batch per control step).

use criterion::{Criterion, criterion_group, criterion_main};
use fcl_runtime::control::{ControllerSpec, FuzzyPid, GainIncrementScale, InputScaling, PidGains};
use fcl_runtime::evaluator::Evaluator;
use fcl_runtime::fuzzy::{Defuzzifier, Engine};
use fcl_runtime::road::{RandomRoad, RoadSpec};
use fcl_runtime::sim::{Scenario, SimSettings, simulate};
use fcl_runtime::table::{Axis, Table};
use fcl_runtime::vehicle::VehicleParams;

mod common;
use common::paper_system;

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

/// The `fuzzy_pid` controller of models/paper2018.fcl around `evaluator`: the model's
/// `ERROR := SETPOINT_MINUS_MEASURED` lowers to negative scaling factors.
fn paper_fuzzy_pid(evaluator: Box<dyn Evaluator>) -> ControllerSpec {
    ControllerSpec::FuzzyPid(FuzzyPid {
        evaluator,
        gains: PidGains::paper2018(),
        alpha: GainIncrementScale {
            p: 1000.0,
            i: 10.0,
            d: 10.0,
        },
        scaling: InputScaling {
            k_e: -10.0,
            k_ec: -1.0,
            input_range: (-3.0, 3.0),
        },
    })
}

/// The paper's system (Centroid 100) sampled on a uniform `n`×`n` grid of [-3, 3]², as
/// the compiler's table backend fills it.
fn paper_table(n: usize) -> Table {
    let mut engine = Engine::new(paper_system(Defuzzifier::Centroid { resolution: 100 }));
    let axis = || Axis::uniform(-3.0, 3.0, n).expect("a valid axis");
    Table::from_fn(
        vec!["e".into(), "ec".into()],
        vec!["dKp".into(), "dKi".into(), "dKd".into()],
        vec![axis(), axis()],
        |x, out| {
            engine.reset();
            engine.evaluate(x, out);
        },
    )
    .expect("a valid grid")
}

fn bench(c: &mut Criterion) {
    let engine = |d| Box::new(Engine::new(paper_system(d)));
    let cases = [
        ("passive", ControllerSpec::Passive),
        ("pid", ControllerSpec::Pid(PidGains::paper2018())),
        (
            "fuzzy_pid, trivial evaluator",
            paper_fuzzy_pid(Box::new(Constant)),
        ),
        (
            "fuzzy_pid, exact engine, centroid 100",
            paper_fuzzy_pid(engine(Defuzzifier::Centroid { resolution: 100 })),
        ),
        (
            "fuzzy_pid, exact engine, exact centroid",
            paper_fuzzy_pid(engine(Defuzzifier::ExactCentroid)),
        ),
        (
            "fuzzy_pid, 65x65 table",
            paper_fuzzy_pid(Box::new(paper_table(65))),
        ),
    ];
    let mut group = c.benchmark_group("simulate_10s_20000_steps");
    for (name, controller) in cases {
        let s = scenario(controller);
        group.bench_function(name, |b| {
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
