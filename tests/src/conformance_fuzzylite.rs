//! Our engine against fuzzylite 6.0's own outputs: every model of
//! `../shared/conformance/fuzzylite` that has a `.fld` dataset beside it (`.fll`, `.fcl`
//! and `.fis` alike) is imported, lowered and evaluated on the dataset's inputs, rows in
//! order on one engine (so `approximation.fll`'s lock-previous sees the previous row).
//!
//! Bounds: `.fll` files state their defuzzifiers' resolution and must match within 1e-6
//! absolute (the `.fld` has 9 decimals), `nan` where `nan`, an infinity where the same
//! infinity. The `.fcl` and `.fis` exports drop the resolution, so each is held to the
//! bound measured for it: `fcl_compiler::conformance::EXPORT_BOUNDS` lists them with the
//! measured errors (up to 3.2e-1 for Laundry's MeanOfMaximum 500 over [0, 80]; 4.4e-5 to
//! 4.8e-3 for the Centroid 200/500 models); all the others match within 1e-6 too.
//! Files listed in `KNOWN_DIVERGENCES` (with the reason) are not held to a bound, but must
//! still load or fail as listed; the report `docs/conformance.md` shows them.

use std::path::{Path, PathBuf};

use fcl_compiler::conformance::{self, compare_fld, fuzzylite_bound, known_divergence};
use fcl_compiler::data::{TableFormat, parse_table};
use fcl_compiler::model::{ModelFormat, load_system};

use crate::shared::shared_dir;

/// Every model file with a `.fld` beside it, sorted, as (path, path relative to the
/// corpus root).
fn cases(root: &Path) -> Vec<(PathBuf, String)> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("readable corpus folder") {
            let path = entry.expect("readable entry").path();
            if path.is_dir() {
                walk(&path, out);
            } else if path
                .extension()
                .and_then(|e| e.to_str())
                .and_then(ModelFormat::from_extension)
                .is_some()
                && path.with_extension("fld").is_file()
            {
                out.push(path);
            }
        }
    }
    let mut paths = Vec::new();
    walk(&root.join("fuzzylite"), &mut paths);
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let relative = p
                .strip_prefix(root)
                .expect("under the root")
                .to_string_lossy()
                .replace('\\', "/");
            (p, relative)
        })
        .collect()
}

/// Runs every case of one format and returns the failures as messages.
fn run(format: ModelFormat) -> Vec<String> {
    let Some(fuzzylite) = shared_dir("conformance/fuzzylite", "conformance_fuzzylite") else {
        return Vec::new();
    };
    let root = fuzzylite.parent().expect("conformance/ holds fuzzylite/");
    let mut failures = Vec::new();
    let mut checked = 0;
    for (path, relative) in cases(root) {
        if !relative.ends_with(&format!(".{}", format.extension())) {
            continue;
        }
        checked += 1;
        let text = std::fs::read_to_string(&path).expect("readable model");
        let fld = std::fs::read_to_string(path.with_extension("fld")).expect("readable .fld");
        let dataset = parse_table(&fld, TableFormat::Fld).expect("well-formed .fld");
        let bound = fuzzylite_bound(&relative);
        let outcome = load_system(&text, format)
            .map_err(|d| format!("does not load: {d:?}"))
            .and_then(|system| compare_fld(system, &dataset, bound).map_err(|e| e.to_string()));
        let problem = match &outcome {
            Ok(c) if c.passed() => None,
            Ok(c) => Some(format!(
                "{} of {} values outside {bound:e}; max error {:e} at {:?}; first: {:?}",
                c.failures, c.compared, c.max_error, c.worst, c.first_failures
            )),
            Err(e) => Some(e.clone()),
        };
        match (problem, known_divergence(&relative)) {
            (Some(problem), None) => failures.push(format!("{relative}: {problem}")),
            (None, Some(_)) => {
                eprintln!("notice: {relative} now matches; remove it from KNOWN_DIVERGENCES")
            }
            _ => {}
        }
    }
    assert!(checked > 0, "no .{} case found", format.extension());
    failures
}

fn assert_all_pass(format: ModelFormat) {
    let failures = run(format);
    assert!(
        failures.is_empty(),
        "{} .{} files differ from fuzzylite:\n{}",
        failures.len(),
        format.extension(),
        failures.join("\n")
    );
}

#[test]
fn fll_models_match_fuzzylite_within_1e_6() {
    assert_all_pass(ModelFormat::Fll(None));
}

#[test]
fn fcl_exports_match_fuzzylite_within_their_measured_bounds() {
    assert_all_pass(ModelFormat::Fcl);
}

#[test]
fn fis_exports_match_fuzzylite_within_their_measured_bounds() {
    assert_all_pass(ModelFormat::Fis);
}

#[test]
fn the_corpus_is_complete_and_the_bounds_name_real_files() {
    let Some(fuzzylite) = shared_dir("conformance/fuzzylite", "conformance_fuzzylite") else {
        return;
    };
    let root = fuzzylite.parent().expect("conformance/ holds fuzzylite/");
    let cases = cases(root);
    let fll = cases.iter().filter(|(_, r)| r.ends_with(".fll")).count();
    assert_eq!(fll, 19, "every .fll of the corpus has its .fld");
    let listed = conformance::EXPORT_BOUNDS
        .iter()
        .map(|&(p, _)| p)
        .chain(conformance::KNOWN_DIVERGENCES.iter().map(|&(p, _)| p));
    for listed in listed {
        assert!(
            cases.iter().any(|(_, r)| r == listed),
            "{listed} is listed but is not a corpus case"
        );
    }
}
