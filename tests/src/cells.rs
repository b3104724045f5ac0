//! The engine's per-cell plan (runtime/src/fuzzy/cells.rs) on real systems: every model
//! in models/ and the fuzzylite conformance corpus, each put under the plan's operators
//! (AND min, implication min, aggregation max) with each defuzzifier the plan serves
//! (`COG_EXACT`, and `COG` at the output's own resolution or 100) where its shapes allow. A
//! system that then gets a plan must give the same bits by the plan, by the general
//! fast path and by the reference path (a sampled centroid: within
//! `SAMPLED_SUMS_BOUND`, as the plan sums its samples by runs) on 10 000 seeded points (a
//! tenth beyond the ranges) and on its inputs' edges (range ends, ±inf, NaN).

use std::path::Path;

use fcl_compiler::lower::compile_source;
use fcl_compiler::model::{ModelFormat, load_systems};
use fcl_runtime::fuzzy::{Defuzzifier, Engine, FuzzySystem, SNorm, TNorm, first_disagreement};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::shared::{shared_dir, workspace_root};

const POINTS: usize = 10_000;

/// The defuzzifiers the plan serves, by name: what [`under_plan_operators`] sets.
const KINDS: [&str; 2] = ["COG_EXACT", "COG"];

/// `system` under the plan's operators with every output's defuzzifier of kind `kind`
/// (one of [`KINDS`]), if the engine accepts it so.
fn under_plan_operators(mut system: FuzzySystem, kind: &str) -> Option<Engine> {
    for o in &mut system.outputs {
        o.defuzzifier = match (kind, o.defuzzifier) {
            ("COG_EXACT", _) => Defuzzifier::ExactCentroid,
            (_, d @ Defuzzifier::Centroid { .. }) => d,
            _ => Defuzzifier::Centroid { resolution: 100 },
        };
        o.aggregation = Some(SNorm::Maximum);
    }
    for b in &mut system.rule_blocks {
        b.implication = Some(TNorm::Minimum);
        if b.conjunction.is_some() {
            b.conjunction = Some(TNorm::Minimum);
        }
    }
    Engine::try_new(system).ok().filter(Engine::has_cell_plan)
}

/// Asserts a plan's outputs `a` against another path's `b` by the engine's contract
/// ([`first_disagreement`]: the same bits, or within `SAMPLED_SUMS_BOUND` for a `COG`
/// output, as the plan sums its samples by runs when the fired terms allow).
fn assert_outputs_agree(system: &FuzzySystem, a: &[f64], b: &[f64], what: &str) {
    if let Some(o) = first_disagreement(system, a, b) {
        panic!("{what}: output {o}: {a:?} vs {b:?}");
    }
}

/// Asserts that plan, general path and reference agree bit for bit (see the module
/// documentation).
fn assert_agrees(name: &str, plan: Engine, seed: u64) {
    let system = plan.system().clone();
    let mut plan = plan;
    let mut general = Engine::new(system.clone()).without_cell_plan();
    let mut reference = Engine::new(system.clone());
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let edge = |v: &fcl_runtime::fuzzy::InputVariable, k: usize| {
        [
            v.min,
            v.max,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            0.0,
        ][k % 6]
    };
    let (n, k) = (system.inputs.len(), system.outputs.len());
    let (mut a, mut b, mut c) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
    for p in 0..POINTS + 36 {
        let x: Vec<f64> = system
            .inputs
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if p >= POINTS {
                    edge(v, if i == 0 { p } else { (p - POINTS) / 6 })
                } else {
                    let span = v.max - v.min;
                    v.min - 0.05 * span + 1.1 * span * rng.random::<f64>()
                }
            })
            .collect();
        assert_eq!(x.len(), n);
        plan.evaluate(&x, &mut a);
        general.evaluate(&x, &mut b);
        reference.evaluate_reference(&x, &mut c);
        assert_outputs_agree(
            &system,
            &a,
            &b,
            &format!("{name}: plan vs general at {x:?}"),
        );
        assert_outputs_agree(
            &system,
            &a,
            &c,
            &format!("{name}: plan vs reference at {x:?}"),
        );
    }
}

#[test]
fn the_models_get_a_plan_that_agrees() {
    let mut planned = Vec::new();
    let dir = workspace_root().join("models");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("models/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fcl"))
        .collect();
    files.sort();
    for path in files {
        let source = std::fs::read_to_string(&path).expect("model");
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .to_string();
        let Ok(compiled) = compile_source(&name, &source) else {
            continue;
        };
        for system in compiled.systems {
            if name == "paper-fuzzy-pid.fcl" {
                // As written (`METHOD : COG`): what the fuzzy-PID tune evaluates.
                assert!(
                    Engine::new(system.clone()).has_cell_plan(),
                    "{name}/{} should get a plan as written",
                    system.name
                );
            }
            for kind in KINDS {
                let label = format!("{name}/{} ({kind})", system.name);
                if let Some(engine) = under_plan_operators(system.clone(), kind) {
                    assert_agrees(&label, engine, 0xce11);
                    planned.push(label);
                }
            }
        }
    }
    eprintln!("systems with a cell plan: {planned:?}");
    for must in ["paper-fuzzy-pid.fcl", "paper-fuzzy-pid-exact.fcl"] {
        for kind in KINDS {
            assert!(
                planned
                    .iter()
                    .any(|p| p.starts_with(must) && p.ends_with(&format!("({kind})"))),
                "{must} should get a {kind} plan: {planned:?}"
            );
        }
    }
}

#[test]
fn corpus_systems_with_a_plan_agree() {
    let Some(dir) = shared_dir("conformance/fuzzylite", "corpus_systems_with_a_plan_agree") else {
        return;
    };
    let mut planned = Vec::new();
    let mut checked = 0;
    for kind in ["mamdani", "hybrid", "takagi-sugeno", "tsukamoto"] {
        let Ok(entries) = std::fs::read_dir(dir.join(kind)) else {
            continue;
        };
        let mut files: Vec<_> = entries
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "fll"))
            .collect();
        files.sort();
        for path in files {
            checked += 1;
            planned.extend(check_corpus_file(&path));
        }
    }
    eprintln!("{checked} corpus files; systems with a cell plan: {planned:?}");
    assert!(checked > 0, "no .fll files under {}", dir.display());
}

/// The labels of the systems of one corpus file that got a plan (and agreed).
fn check_corpus_file(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("corpus file");
    let Ok(compiled) = load_systems(&text, ModelFormat::Fll(None)) else {
        return Vec::new();
    };
    let mut planned = Vec::new();
    for system in compiled.systems {
        for kind in KINDS {
            let label = format!("{}/{} ({kind})", path.display(), system.name);
            if let Some(engine) = under_plan_operators(system.clone(), kind) {
                assert_agrees(&label, engine, 0xc0de);
                planned.push(label);
            }
        }
    }
    planned
}
