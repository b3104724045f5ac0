//! Our engine against jFuzzyLogic's own JUnit tables: each `junit_<name>.txt` in
//! `../shared/conformance/jfuzzylogic/tests` is checked against its `junit_<name>.fcl`
//! exactly as jFuzzyLogic's `TestCaseJfuzzy` (membership functions) and `TestCaseTipper`
//! check them: inputs are the table's integers / 100, the first data row is skipped, and
//! every membership degree or output, ×100 and rounded half up (Java's `Math.round`),
//! must equal the table's integer. The integral defuzzifier samples 1000 points, which is
//! what our lowering uses for a jFuzzyLogic-style `DEFUZZIFY` without a `RANGE`.
//!
//! Every other `.fcl` of the jFuzzyLogic corpus has no reference values; it must at least
//! load, except those listed (with the reason) in `NOT_LOADING`.

use std::path::{Path, PathBuf};

use fcl_compiler::conformance::compare_junit;
use fcl_compiler::data::{TableFormat, parse_table};
use fcl_compiler::model::{ModelFormat, load_system};

use crate::shared::shared_dir;

/// jFuzzyLogic programs we do not load, and why: none since cinthia.fcl's on-line
/// parameters (`GAUSS meanGood stdGood`) load.
const NOT_LOADING: &[(&str, &str)] = &[];

fn fcl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable corpus folder") {
        let path = entry.expect("readable entry").path();
        if path.is_dir() {
            fcl_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "fcl") {
            out.push(path);
        }
    }
}

#[test]
fn junit_tables_match_as_jfuzzylogic_checks_them() {
    let Some(tests) = shared_dir("conformance/jfuzzylogic/tests", "conformance_jfuzzylogic") else {
        return;
    };
    let mut tables: Vec<PathBuf> = std::fs::read_dir(&tests)
        .expect("readable folder")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    tables.sort();
    let names: Vec<String> = tables
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "junit_gauss",
            "junit_gbell",
            "junit_sigmoid",
            "junit_tipper",
            "junit_trape",
            "junit_triang"
        ],
        "the corpus's JUnit tables"
    );
    let mut failures = Vec::new();
    for table_path in &tables {
        let model_path = table_path.with_extension("fcl");
        let model = std::fs::read_to_string(&model_path).expect("readable model");
        let table_text = std::fs::read_to_string(table_path).expect("readable table");
        let table = parse_table(&table_text, TableFormat::Fld).expect("well-formed table");
        assert!(
            table.rows.len() >= 100,
            "{}: a full table",
            table_path.display()
        );
        let outcome = load_system(&model, ModelFormat::Fcl)
            .map_err(|d| format!("does not load: {d:?}"))
            .and_then(|system| compare_junit(system, &table).map_err(|e| e.to_string()));
        match outcome {
            Ok(c) if c.passed() => {
                // Membership tables have one input column; the tipper has two.
                let outputs = if table.header[0] == "service" { 1 } else { 3 };
                assert_eq!(
                    c.compared,
                    (table.rows.len() - 1) * outputs,
                    "{}: every value of every row but the first compared",
                    table_path.display()
                );
            }
            Ok(c) => failures.push(format!(
                "{}: {} of {} values differ; max error {:e}; first: {:?}",
                table_path.display(),
                c.failures,
                c.compared,
                c.max_error,
                c.first_failures
            )),
            Err(e) => failures.push(format!("{}: {e}", table_path.display())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_other_jfuzzylogic_program_loads() {
    let Some(root) = shared_dir("conformance/jfuzzylogic", "conformance_jfuzzylogic") else {
        return;
    };
    let mut files = Vec::new();
    fcl_files(&root, &mut files);
    files.sort();
    assert!(files.len() >= 40, "the whole jFuzzyLogic corpus");
    let mut failures = Vec::new();
    for path in files {
        let relative = path
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(&path).expect("readable model");
        let loaded = load_system(&text, ModelFormat::Fcl);
        let excused = NOT_LOADING.iter().any(|(p, _)| *p == relative);
        match (loaded, excused) {
            (Err(d), false) => failures.push(format!(
                "{relative}: {}",
                d.iter()
                    .filter(|d| d.is_error())
                    .map(|d| d.message.clone())
                    .collect::<Vec<_>>()
                    .join("; ")
            )),
            (Ok(_), true) => {
                failures.push(format!("{relative} now loads: remove it from NOT_LOADING"))
            }
            (Err(_), true) => {}
            (Ok(_), false) => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// cinthia.fcl as written: `good := GAUSS meanGood stdGood` takes the inputs' current
/// values at every evaluation, as jFuzzyLogic's `MembershipFunctionGaussian` reads its
/// `Variable` parameters: `exp(-(x - mean)² / (2 sd²))`, worked by hand at inVar = 6
/// (mean 4, sd 2: `exp(-4 / 8) = exp(-0.5)`; mean 6: 1; sd 1: `exp(-2)`). Its one rule
/// (`poor`, GAUSS 1 2, fully true at inVar = 1) writes the `FUNCTION` term
/// `inVar * 3.5`, and COGS of one function term is its value.
#[test]
fn cinthia_reads_its_variable_parameters_at_every_evaluation() {
    let Some(root) = shared_dir("conformance/jfuzzylogic", "conformance_jfuzzylogic") else {
        return;
    };
    let text = std::fs::read_to_string(root.join("fcl/cinthia.fcl")).expect("readable model");
    assert!(
        text.contains("GAUSS meanGood stdGood"),
        "the corpus file as expected"
    );
    let system = load_system(&text, ModelFormat::Fcl).expect("loads");
    let names: Vec<&str> = system.inputs.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["meanGood", "stdGood", "inVar"]);
    let mut engine = fcl_runtime::fuzzy::Engine::new(system);
    let good = |engine: &mut fcl_runtime::fuzzy::Engine, mean: f64, sd: f64| {
        engine.explain(&[mean, sd, 6.0]).memberships[2][1]
    };
    let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-15, "{a} != {b}");
    close(good(&mut engine, 4.0, 2.0), (-0.5f64).exp());
    close(good(&mut engine, 6.0, 2.0), 1.0);
    close(good(&mut engine, 4.0, 1.0), (-2.0f64).exp());
    // The fast path reads them too, and the output is the function term's value.
    let mut y = [f64::NAN];
    engine.evaluate(&[5.0, 2.0, 1.0], &mut y);
    close(y[0], 3.5);
    let mut reference = [f64::NAN];
    engine.evaluate_reference(&[5.0, 2.0, 1.0], &mut reference);
    assert_eq!(y[0].to_bits(), reference[0].to_bits());
}
