//! `fcl convert` over the whole conformance corpus (every `.fcl`, `.fll` and `.fis` of
//! `../shared/conformance`) to each of the three formats: the command either writes a file
//! that fcl reads back and that evaluates as the original does, or refuses and writes
//! nothing. Never a file fcl cannot read.
//!
//! "Evaluates as the original": the same outputs, bit for bit (nan where nan), on a grid
//! over the original's input ranges, rows in order on one engine. FIS has no place for a
//! defuzzifier's resolution; there convert warns, and the `.fis` must evaluate as the
//! original does with every resolution set to fuzzylite's 100. FIS also writes a rule's
//! propositions in input order (one column per input): `a AND c AND b` under `PROD` becomes
//! `a AND b AND c`, and a floating-point product in another order differs in its last
//! bits (jFuzzyLogic's QoS models do this), so FIS outputs are held to 1e-12 relative.

use std::path::{Path, PathBuf};

use fcl_compiler::model::{ModelFormat, load_system};
use fcl_runtime::fuzzy::{Defuzzifier, Engine, FuzzySystem};

use crate::cli::fcl;
use crate::shared::shared_dir;

/// Points per input: at most this many grid rows in all.
const MAX_ROWS: usize = 343;

fn models(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable corpus folder") {
        let path = entry.expect("readable entry").path();
        if path.is_dir() {
            models(&path, out);
        } else if path
            .extension()
            .and_then(|e| e.to_str())
            .and_then(ModelFormat::from_extension)
            .is_some()
        {
            out.push(path);
        }
    }
}

/// A grid over the inputs' ranges, the last input changing fastest.
fn grid(system: &FuzzySystem) -> Vec<Vec<f64>> {
    let n = system.inputs.len() as u32;
    let mut k = 2usize;
    while (k + 1).pow(n) <= MAX_ROWS {
        k += 1;
    }
    let mut rows = vec![Vec::new()];
    for v in &system.inputs {
        let values: Vec<f64> = (0..k)
            .map(|i| v.min + (v.max - v.min) * i as f64 / (k - 1) as f64)
            .collect();
        rows = rows
            .into_iter()
            .flat_map(|r| {
                values.iter().map(move |&x| {
                    let mut r = r.clone();
                    r.push(x);
                    r
                })
            })
            .collect();
    }
    rows
}

/// The outputs on `rows`, in order on one engine.
fn outputs(system: FuzzySystem, rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut engine = Engine::try_new(system).expect("a lowered system is valid");
    let mut y = vec![0.0; engine.system().outputs.len()];
    rows.iter()
        .map(|x| {
            engine.evaluate(x, &mut y);
            y.clone()
        })
        .collect()
}

/// The first row and value where `a` and `b` differ by more than `relative` (nan equals
/// nan, an infinity only itself; `relative` 0 compares bits).
fn first_difference(a: &[Vec<f64>], b: &[Vec<f64>], relative: f64) -> Option<String> {
    for (row, (x, y)) in a.iter().zip(b).enumerate() {
        for (u, v) in x.iter().zip(y) {
            let same = (u.is_nan() && v.is_nan())
                || u.to_bits() == v.to_bits()
                || (u.is_finite() && v.is_finite() && (u - v).abs() <= relative * u.abs().max(1.0));
            if !same {
                return Some(format!("row {row}: {u:e} vs {v:e} (input {:?})", x));
            }
        }
    }
    (a.len() != b.len()).then(|| "different row counts".to_string())
}

/// `system` as a `.fis` is read back: every integral resolution is fuzzylite's 100.
fn at_fis_resolution(mut system: FuzzySystem) -> FuzzySystem {
    for o in &mut system.outputs {
        o.defuzzifier = match o.defuzzifier {
            Defuzzifier::Centroid { .. } => Defuzzifier::Centroid { resolution: 100 },
            Defuzzifier::Bisector { .. } => Defuzzifier::Bisector { resolution: 100 },
            Defuzzifier::SmallestOfMaximum { .. } => {
                Defuzzifier::SmallestOfMaximum { resolution: 100 }
            }
            Defuzzifier::LargestOfMaximum { .. } => {
                Defuzzifier::LargestOfMaximum { resolution: 100 }
            }
            Defuzzifier::MeanOfMaximum { .. } => Defuzzifier::MeanOfMaximum { resolution: 100 },
            other => other,
        };
    }
    system
}

/// Tallies of one target format.
#[derive(Default)]
struct Tally {
    converted: usize,
    refused: usize,
}

#[test]
fn convert_never_writes_a_file_fcl_cannot_read_and_keeps_the_numbers() {
    let Some(corpus) = shared_dir("conformance", "convert_corpus") else {
        return;
    };
    let mut paths = Vec::new();
    models(&corpus, &mut paths);
    paths.sort();
    assert!(paths.len() >= 100, "the whole corpus, got {}", paths.len());
    let dir = tempfile::tempdir().unwrap();
    let targets = [ModelFormat::Fcl, ModelFormat::Fll(None), ModelFormat::Fis];
    let mut tallies: Vec<Tally> = targets.iter().map(|_| Tally::default()).collect();
    let mut from_jfuzzylogic_to_fll = 0;
    for path in &paths {
        let relative = path.strip_prefix(&corpus).unwrap().display().to_string();
        let from = ModelFormat::from_extension(path.extension().unwrap().to_str().unwrap())
            .expect("a model");
        let Ok(original) = load_system(&std::fs::read_to_string(path).unwrap(), from) else {
            continue; // does not load: convert refuses it (the conformance report says why)
        };
        let rows = grid(&original);
        for (target, tally) in targets.iter().zip(&mut tallies) {
            let out = dir.path().join(format!("out.{}", target.extension()));
            let _ = std::fs::remove_file(&out);
            let run = fcl(
                dir.path(),
                &["convert", path.to_str().unwrap(), out.to_str().unwrap()],
            );
            let stderr = String::from_utf8_lossy(&run.stderr).to_string();
            if !run.status.success() {
                assert!(
                    !out.exists(),
                    "{relative} -> {target:?}: refused but wrote a file"
                );
                assert!(
                    stderr.contains("was not written") && !stderr.contains("a bug in convert"),
                    "{relative} -> {target:?}: not a clear refusal:\n{stderr}"
                );
                tally.refused += 1;
                continue;
            }
            let text = std::fs::read_to_string(&out).unwrap();
            let again = load_system(&text, *target).unwrap_or_else(|d| {
                panic!("{relative} -> {target:?}: fcl cannot read the file back: {d:?}\n{text}")
            });
            let expected = if *target == ModelFormat::Fis {
                let lossy = original
                    .outputs
                    .iter()
                    .any(|o| o.defuzzifier.resolution().is_some_and(|r| r != 100));
                assert_eq!(
                    stderr.contains("FIS cannot state resolutions"),
                    lossy,
                    "{relative} -> Fis: warns exactly when a resolution is lost:\n{stderr}"
                );
                at_fis_resolution(original.clone())
            } else {
                original.clone()
            };
            let tolerance = if *target == ModelFormat::Fis {
                1e-12
            } else {
                0.0
            };
            if let Some(at) =
                first_difference(&outputs(expected, &rows), &outputs(again, &rows), tolerance)
            {
                panic!(
                    "{relative} -> {target:?}: the converted model evaluates differently, {at}\n{text}"
                );
            }
            if relative.starts_with("jfuzzylogic") && *target == ModelFormat::Fll(None) {
                from_jfuzzylogic_to_fll += 1;
            }
            tally.converted += 1;
        }
    }
    for (target, tally) in targets.iter().zip(&tallies) {
        eprintln!(
            "convert to {target:?}: {} converted, {} refused",
            tally.converted, tally.refused
        );
    }
    assert!(
        tallies[0].converted >= 90,
        "nearly every model converts to FCL"
    );
    assert!(
        from_jfuzzylogic_to_fll >= 30,
        "jFuzzyLogic models without ranges convert to FLL, got {from_jfuzzylogic_to_fll}"
    );
}
