//! The tuner's costs: one evaluation of models/paper2018-tune.fcl (4 scenarios of 30 s,
//! fuzzy-PID, in parallel) and one clarabel QP subproblem of its size (5 parameters,
//! 16 constraint rows). A whole tune is timed with `fcl tune` (BENCHMARKS.md, "Tuner").
//!
//! `cargo bench -p fcl-compiler --bench tune`.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};

use fcl_compiler::lower::experiment::SourceLoader;
use fcl_compiler::tune::experiment::ExperimentProblem;
use fcl_compiler::tune::problem::Problem;
use fcl_compiler::tune::qp::Model;

struct Models(PathBuf);

impl SourceLoader for Models {
    fn load(&self, path: &str) -> Result<String, String> {
        std::fs::read_to_string(self.0.join(path)).map_err(|e| e.to_string())
    }
}

fn evaluation(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models");
    let loader = Models(dir);
    let source = loader.load("paper2018-tune.fcl").expect("the tuning model");
    let (_, tunes) = fcl_compiler::tune::load("paper2018-tune.fcl", &source, &loader)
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

criterion_group!(benches, subproblem, evaluation);
criterion_main!(benches);
