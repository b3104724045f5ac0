//! Import → export → import for every `.fll` and `.fis` of the fuzzylite corpus: the second
//! import must give the same tree (spans aside), the same lowered system, and the same
//! outputs on the `.fld` inputs, bit for bit (nan where nan).
//!
//! Models that do not lower (the FIS exports that lost chained rules, listed in
//! `KNOWN_DIVERGENCES`) are held to the tree comparison only.

use std::path::{Path, PathBuf};

use fcl_compiler::conformance::{evaluate_rows, known_divergence};
use fcl_compiler::data::{TableFormat, parse_table};
use fcl_compiler::model::{ModelFormat, load_system, read_model};
use fcl_lang::ast::File;
use fcl_lang::interop::{fis, fll};
use fcl_runtime::fuzzy::Engine;

use crate::shared::shared_dir;

fn models(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable corpus folder") {
        let path = entry.expect("readable entry").path();
        if path.is_dir() {
            models(&path, ext, out);
        } else if path.extension().is_some_and(|e| e == ext) {
            out.push(path);
        }
    }
}

fn export(file: &File, format: ModelFormat) -> String {
    let desugared = fcl_lang::desugar::desugar(file);
    match format {
        ModelFormat::Fll(_) => fll::export(&desugared),
        ModelFormat::Fis => fis::export(&desugared),
        ModelFormat::Fcl | ModelFormat::JFuzzyLogic => {
            unreachable!("only .fll and .fis are round-tripped here")
        }
    }
    .unwrap_or_else(|d| panic!("export failed: {d:?}"))
}

/// The outputs of `text` on the `.fld` beside `path`, rows in order on one engine.
fn outputs(text: &str, format: ModelFormat, fld: &Path) -> Vec<Vec<u64>> {
    let system = load_system(text, format).expect("loads");
    let dataset = parse_table(&std::fs::read_to_string(fld).unwrap(), TableFormat::Fld)
        .expect("well-formed .fld");
    let columns: Vec<usize> = system
        .inputs
        .iter()
        .map(|v| dataset.column(&v.name).expect("input column"))
        .collect();
    let mut engine = Engine::try_new(system).expect("valid system");
    evaluate_rows(&mut engine, &dataset, &columns)
        .into_iter()
        // Compare bits, with every NaN alike, so that nan == nan.
        .map(|row| {
            row.into_iter()
                .map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() })
                .collect()
        })
        .collect()
}

fn round_trip(format: ModelFormat) {
    let Some(fuzzylite) = shared_dir("conformance/fuzzylite", "roundtrip") else {
        return;
    };
    let root = fuzzylite.parent().unwrap();
    let mut paths = Vec::new();
    models(&fuzzylite, format.extension(), &mut paths);
    paths.sort();
    assert!(paths.len() >= 18, "the whole corpus");
    let mut lowered = 0;
    for path in &paths {
        let relative = path
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let original = std::fs::read_to_string(path).unwrap();
        let first = read_model(&original, format)
            .unwrap_or_else(|d| panic!("{relative}: import failed: {d:?}"));
        let exported = export(&first, format);
        let second = read_model(&exported, format)
            .unwrap_or_else(|d| panic!("{relative}: re-import failed: {d:?}\n{exported}"));
        let (a, b) = (
            format!("{:#?}", first.without_spans()),
            format!("{:#?}", second.without_spans()),
        );
        if a != b {
            let line = a
                .lines()
                .zip(b.lines())
                .position(|(x, y)| x != y)
                .unwrap_or(0);
            let context = |t: &str| {
                t.lines()
                    .skip(line.saturating_sub(8))
                    .take(12)
                    .collect::<Vec<_>>()
                    .join("\n")
            };
            panic!(
                "{relative}: the tree changed at line {line} of its dump:\n{}\n--- vs ---\n{}",
                context(&a),
                context(&b)
            );
        }
        match load_system(&original, format) {
            Ok(system) => {
                let again = load_system(&exported, format).expect("the export lowers");
                // Debug text, not `==`: a nan default must equal itself. Floats print in
                // their shortest round-trip form, so this is still exact.
                assert_eq!(
                    format!("{system:#?}"),
                    format!("{again:#?}"),
                    "{relative}: the lowered system changed"
                );
                let fld = path.with_extension("fld");
                if fld.is_file() {
                    assert_eq!(
                        outputs(&original, format, &fld),
                        outputs(&exported, format, &fld),
                        "{relative}: outputs changed"
                    );
                    lowered += 1;
                }
            }
            Err(d) => assert!(
                known_divergence(&relative).is_some(),
                "{relative} does not lower and is not a known divergence: {d:?}"
            ),
        }
    }
    assert!(
        lowered >= 15,
        "most models compared by their outputs, got {lowered}"
    );
}

#[test]
fn fll_import_export_import_is_the_same_system() {
    round_trip(ModelFormat::Fll(None));
}

#[test]
fn fis_import_export_import_is_the_same_system() {
    round_trip(ModelFormat::Fis);
}
