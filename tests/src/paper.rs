//! Table 3 of Chen & Zhou (2018), reproduced from models/paper2018.fcl: the orderings
//! between the four control modes that our reproduction supports, checked on every input
//! and speed.
//!
//! The white-noise runs are shortened to [`WHITE_NOISE_DURATION`] (the model uses 300 s
//! for a ±2 % statistical error per RMS). The comparisons below are paired (every mode of
//! a road and speed drives the same road realisation), so their error is much smaller
//! than that of each RMS, and the margins asserted are several times that error. What the
//! reproduction does NOT support (Fuzzy-PID better than PID) is documented in
//! docs/paper2018.md, not asserted.

use std::path::PathBuf;

use fcl_experiment::SourceLoader;
use fcl_experiment::program;
use fcl_experiment::run::{CellResult, run_all};

use crate::shared::workspace_root;

/// Simulated time of the shortened white-noise runs (s), transient included.
const WHITE_NOISE_DURATION: f64 = 60.0;

struct ModelsDir(PathBuf);

impl SourceLoader for ModelsDir {
    fn load(&self, path: &str) -> std::io::Result<String> {
        std::fs::read_to_string(self.0.join(path))
    }
}

fn table3() -> Vec<CellResult> {
    let dir = workspace_root().join("models");
    let source = std::fs::read_to_string(dir.join("paper2018.fcl")).expect("models/paper2018.fcl");
    let mut program = program::load("paper2018.fcl", &source, &ModelsDir(dir))
        .unwrap_or_else(|files| panic!("paper2018.fcl does not load: {files:?}"));
    for e in &mut program.experiments {
        if e.name == "table3_white_noise" {
            e.settings.duration = WHITE_NOISE_DURATION;
        }
    }
    let results = run_all(&program.experiments, None, &|_, _| {});
    for r in &results {
        assert!(r.outcome.is_ok(), "{:?}: {:?}", r.label, r.outcome);
    }
    results
}

/// (vertical, pitch, roll) RMS of one cell.
fn rms(results: &[CellResult], input: &str, speed: f64, mode: &str) -> [f64; 3] {
    let r = results
        .iter()
        .find(|r| r.label.input.name() == input && r.label.speed == speed && r.label.mode == mode)
        .unwrap_or_else(|| panic!("no cell {input} {speed} {mode}"));
    let m = &r.outcome.as_ref().expect("ran").0;
    [m.vertical_accel_rms, m.pitch_accel_rms, m.roll_accel_rms]
}

const INPUTS: [&str; 3] = ["white_noise", "sinusoidal", "pulse"];
const SPEEDS: [f64; 2] = [20.0, 30.0];
const ACTIVE: [&str; 3] = ["pid", "fuzzy", "fuzzy_pid"];
const METRICS: [&str; 3] = ["vertical", "pitch", "roll"];

#[test]
fn table3_orderings() {
    let results = table3();
    assert_eq!(
        results.len(),
        24,
        "Table 3 has 24 cells with the pulse rows"
    );
    let mut failures = Vec::new();
    for input in INPUTS {
        for speed in SPEEDS {
            let passive = rms(&results, input, speed, "passive");
            let pid = rms(&results, input, speed, "pid");
            for mode in ACTIVE {
                let active = rms(&results, input, speed, mode);
                for k in 0..3 {
                    // Every active mode lowers every RMS against passive by at least 5 %
                    // (the smallest reduction we see is about 12 %: pitch on the pulse
                    // at 30 m/s).
                    if active[k] >= 0.95 * passive[k] {
                        failures.push(format!(
                            "{input} {speed} m/s {mode} {}: {:.4} vs passive {:.4}",
                            METRICS[k], active[k], passive[k]
                        ));
                    }
                }
            }
            // The fuzzy increments move the PID's gains by at most a third and mostly
            // much less, so Fuzzy-PID stays within 10 % of the fixed-gain PID.
            let fuzzy_pid = rms(&results, input, speed, "fuzzy_pid");
            for k in 0..3 {
                if (fuzzy_pid[k] / pid[k] - 1.0).abs() > 0.10 {
                    failures.push(format!(
                        "{input} {speed} m/s {}: fuzzy_pid {:.4} vs pid {:.4}",
                        METRICS[k], fuzzy_pid[k], pid[k]
                    ));
                }
            }
        }
    }
    // A rougher ride at the higher speed on the random road: the road's velocity PSD
    // grows with v, as in the paper (0.5383 vs 0.3800 m/s^2).
    let slow = rms(&results, "white_noise", 20.0, "passive")[0];
    let fast = rms(&results, "white_noise", 30.0, "passive")[0];
    if fast <= 1.2 * slow {
        failures.push(format!(
            "passive vertical at 30 m/s {fast:.4} vs 20 m/s {slow:.4}"
        ));
    }
    assert!(
        failures.is_empty(),
        "orderings that failed:\n{}",
        failures.join("\n")
    );
}

/// The hand-built system the runtime's benches measure (runtime/benches/common), so that
/// BENCHMARKS.md's figures are those of the real model.
#[path = "../../runtime/benches/common/mod.rs"]
mod bench_system;

#[test]
fn the_benches_measure_the_lowered_paper_model() {
    use fcl_runtime::fuzzy::{Defuzzifier, Engine};
    use rand::{RngExt, SeedableRng};

    let path = workspace_root().join("models/paper-fuzzy-pid.fcl");
    let source = std::fs::read_to_string(&path).expect("models/paper-fuzzy-pid.fcl");
    let compiled = fcl_compiler::lower::compile_source("paper-fuzzy-pid.fcl", &source)
        .unwrap_or_else(|d| panic!("{d:#?}"));
    let lowered = compiled
        .system("corner_gains")
        .expect("FUNCTION_BLOCK corner_gains")
        .clone();
    let built = bench_system::paper_system(Defuzzifier::Centroid { resolution: 100 });
    assert_eq!(lowered.outputs[0].defuzzifier, built.outputs[0].defuzzifier);
    let count = |s: &fcl_runtime::fuzzy::FuzzySystem| {
        s.rule_blocks.iter().map(|b| b.rules.len()).sum::<usize>()
    };
    assert_eq!(count(&lowered), count(&built), "same number of rules");
    let (mut model, mut bench) = (Engine::new(lowered), Engine::new(built));
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(2018);
    let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
    for k in 0..5000 {
        let x = if k < 49 {
            // Every partition peak, where a single rule fires fully.
            [-3.0 + (k / 7) as f64, -3.0 + (k % 7) as f64]
        } else {
            [
                rng.random::<f64>() * 6.0 - 3.0,
                rng.random::<f64>() * 6.0 - 3.0,
            ]
        };
        model.evaluate(&x, &mut a);
        bench.evaluate(&x, &mut b);
        assert_eq!(
            a.map(f64::to_bits),
            b.map(f64::to_bits),
            "at {x:?}: model {a:?}, bench {b:?}"
        );
    }
}
