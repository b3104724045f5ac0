//! The tuner's costs: one evaluation of models/paper2018-tune.fcl (4 scenarios of 30 s,
//! fuzzy-PID, in parallel) and one clarabel QP subproblem of its size (5 parameters,
//! 16 constraint rows). A whole tune is timed with `fcl tune` (BENCHMARKS.md, "Tuner").
//!
//! `cargo bench -p fcl-tune --bench tune`.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};

use fcl_experiment::SourceLoader;
use fcl_tune::experiment::ExperimentProblem;
use fcl_tune::problem::Problem;
use fcl_tune::qp::Model;

struct Models(PathBuf);

impl SourceLoader for Models {
    fn load(&self, path: &str) -> std::io::Result<String> {
        std::fs::read_to_string(self.0.join(path))
    }
}

fn evaluation(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let loader = Models(dir);
    let source = loader.load("paper2018-tune.fcl").expect("the tuning model");
    let (_, tunes) = fcl_tune::load("paper2018-tune.fcl", &source, &loader)
        .unwrap_or_else(|_| panic!("models/paper2018-tune.fcl has errors"));
    let problem = ExperimentProblem::new(&tunes[0]).expect("reference runs");
    let start: Vec<f64> = problem.parameters().iter().map(|p| p.start).collect();
    let mut group = c.benchmark_group("tune");
    group.sample_size(10);
    group.bench_function("evaluation_4_scenarios_30s", |b| {
        b.iter(|| problem.evaluate(&start).expect("runs"))
    });
    group.finish();
}

fn subproblem(c: &mut Criterion) {
    let n = 5;
    let m = 16;
    let mut hessian = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            hessian[i * n + j] = if i == j { 2.0 } else { 0.3 };
        }
    }
    let gradient: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.2).collect();
    let values: Vec<f64> = (0..m).map(|k| -0.05 + 0.01 * (k % 7) as f64).collect();
    let rows: Vec<f64> = (0..m * n)
        .map(|k| ((k * 37) % 11) as f64 / 11.0 - 0.4)
        .collect();
    let lower = vec![-0.2; n];
    let upper = vec![0.2; n];
    let model = Model {
        n,
        hessian: &hessian,
        gradient: &gradient,
        one_sided: (&[], &[]),
        constraints: (&values, &rows),
        penalty: 10.0,
        lower: &lower,
        upper: &upper,
    };
    c.bench_function("tune/qp_5_parameters_16_constraints", |b| {
        b.iter(|| model.solve().expect("solved"))
    });
}

/// Re-lowering the tuned controller from its edited function block: what each evaluated
/// point costs on top of its simulations when a VARY names a function-block number
/// (compiler/tune/src/term.rs). The damper of models/damper-tune.fcl (8 terms, 5 rules),
/// and the paper's corner_gains (147 rules from three rule tables, PARTITION terms) with
/// two RANGE ends varied.
fn function_block_edit(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let loader = Models(dir);
    let paper = loader.load("paper-fuzzy-pid.fcl").expect("the rule base")
        + "
IMPORT \"paper2018.fcl\";
CONTROLLER edited_pid
  FUZZY_PID USING corner_gains;
  KP := 800 N*s/m;  KI := 20 N/m;  KD := 30 kg;
  ALPHA := (P 300 N*s/m, I 10 N/m, D 10 kg);
  SCALE := (E 10 s/m, EC 1 s^2/m);
END_CONTROLLER
EXPERIMENT runs
  VEHICLE := paper2018;  ROADS := (white_noise);  SPEEDS := (20 m/s);
  CONTROLLERS := (passive, edited_pid);  DURATION := 2 s;  DISCARD := 1 s;
END_EXPERIMENT
TUNE ranges
  EXPERIMENT := runs;
  VARY corner_gains.dKp.RANGE.HI IN (0.5 .. 2);
  VARY corner_gains.e.RANGE.HI IN (1 .. 5);
  MINIMIZE RMS(vertical) / PASSIVE;
END_TUNE
";
    let damper = loader.load("damper-tune.fcl").expect("the damper model");
    let mut group = c.benchmark_group("tune");
    for (name, source, values) in [
        ("relower_damper_2_numbers", &damper, vec![-0.3, 0.3]),
        ("relower_paper_fuzzy_pid_2_ranges", &paper, vec![1.5, 4.0]),
    ] {
        let (_, tunes) = fcl_tune::load("edit.fcl", source, &loader)
            .unwrap_or_else(|_| panic!("{name}: the source has errors"));
        let edit = tunes[0]
            .function_block
            .clone()
            .expect("a function-block number is varied");
        group.bench_function(name, |b| {
            b.iter(|| edit.controller(&values).expect("lowers"))
        });
    }
    group.finish();
}

criterion_group!(benches, subproblem, evaluation, function_block_edit);
criterion_main!(benches);
