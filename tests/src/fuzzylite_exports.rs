//! fuzzylite's MATLAB exports: a term name repeated in one variable and an empty
//! Takagi-Sugeno output range (`tests/data/fuzzylite/matlab_export.fll`, our own model in
//! that style). fcl loads it with warnings and gives fuzzylite 6.0's numbers (its `.fld`,
//! written by the Debian `fuzzylite` binary, see `generate.py` there). pyfuzzylite 8 reads
//! the repeated name as the last term of that name: its `.fuzzylite8.fld` differs exactly
//! where the repeated term fires, which is what a fuzzylite 8 reading would have to match.

use fcl_compiler::conformance::compare_fld;
use fcl_compiler::data::{TableFormat, parse_table};
use fcl_compiler::model::{ModelFormat, load_systems};
use fcl_runtime::fuzzy::FuzzySystem;

use crate::shared::workspace_root;

fn data(name: &str) -> String {
    let path = workspace_root().join("tests/data/fuzzylite").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn load() -> (FuzzySystem, Vec<String>) {
    let compiled = load_systems(&data("matlab_export.fll"), ModelFormat::Fll(None))
        .unwrap_or_else(|d| panic!("the MATLAB-style export loads: {d:?}"));
    let codes = compiled
        .warnings
        .iter()
        .map(|d| d.code.as_str().to_string())
        .collect();
    (compiled.systems[0].clone(), codes)
}

#[test]
fn repeated_terms_and_empty_ranges_load_with_warnings() {
    let (system, codes) = load();
    assert_eq!(codes, ["unused-empty-range", "repeated-import-term"]);
    let names: Vec<&str> = system.outputs[0]
        .terms
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    assert_eq!(
        names,
        ["k", "m"],
        "the first `k` is kept, the second dropped"
    );
}

#[test]
fn matlab_export_gives_fuzzylite_6_numbers() {
    let (system, _) = load();
    let table = parse_table(&data("matlab_export.fld"), TableFormat::Fld).unwrap();
    let comparison = compare_fld(system, &table, 1e-6).unwrap();
    assert_eq!(comparison.compared, 1024);
    assert!(
        comparison.passed(),
        "max error {} at {:?}",
        comparison.max_error,
        comparison.worst
    );
}

#[test]
fn pyfuzzylite_8_differs_exactly_where_the_repeated_term_fires() {
    let (system, _) = load();
    let table = parse_table(&data("matlab_export.fuzzylite8.fld"), TableFormat::Fld).unwrap();
    let comparison = compare_fld(system, &table, 1e-6).unwrap();
    // Rule 1 (`a is low`, low = Triangle 0 0 10) fires on every row but the last (a = 10).
    assert_eq!(comparison.failures, 1023, "{:?}", comparison.first_failures);
}
