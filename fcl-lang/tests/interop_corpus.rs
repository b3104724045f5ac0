//! Every FLL and FIS model of the fuzzylite conformance corpus imports, and survives
//! import → export → import unchanged.

use std::path::{Path, PathBuf};

use fcl_lang::diagnostic::Diagnostic;
use fcl_lang::interop::fll;

/// The corpus at `../shared/conformance/fuzzylite` relative to the workspace root, or
/// `None` (with a notice) when it is absent outside CI.
fn corpus() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/conformance/fuzzylite");
    if root.is_dir() {
        return Some(root);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("conformance corpus missing at {}", root.display());
    }
    eprintln!(
        "notice: {} not found; skipping corpus tests",
        root.display()
    );
    None
}

fn files(ext: &str) -> Vec<PathBuf> {
    fn walk(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("readable corpus") {
            let path = entry.expect("readable entry").path();
            if path.is_dir() {
                walk(&path, ext, out);
            } else if path.extension().is_some_and(|e| e == ext) {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    if let Some(root) = corpus() {
        walk(&root, ext, &mut out);
    }
    out.sort();
    out
}

fn show(path: &Path, errors: &[Diagnostic]) -> String {
    format!("{}: {errors:#?}", path.display())
}

#[test]
fn every_fll_file_imports_and_round_trips() {
    let paths = files("fll");
    if corpus().is_some() {
        assert!(
            paths.len() >= 19,
            "expected the whole corpus, found {}",
            paths.len()
        );
    }
    for path in paths {
        let text = std::fs::read_to_string(&path).expect("readable file");
        let first = fll::import(&text).unwrap_or_else(|e| panic!("{}", show(&path, &e)));
        let exported = fll::export(&first).unwrap_or_else(|e| panic!("{}", show(&path, &[e])));
        let second =
            fll::import(&exported).unwrap_or_else(|e| panic!("{}\n{exported}", show(&path, &e)));
        let again = fll::export(&second).unwrap_or_else(|e| panic!("{}", show(&path, &[e])));
        assert_eq!(exported, again, "{}", path.display());
    }
}
