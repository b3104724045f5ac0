//! fcl's fuzzylite 8 mode (`--compat fuzzylite8`) against pyfuzzylite 8 itself: every
//! reference under `tests/data/fuzzylite8` (written by `generate.py` there with
//! pyfuzzylite 8.0.6, seeded points, full precision) is reproduced within 1e-6, and where
//! pyfuzzylite 8 refuses a model (`.refused`), fcl refuses it too. The models are the
//! conformance corpus's `.fll` files (read from `../shared`, never copied) and our own
//! (`models/`, each written to exercise one difference between fuzzylite 6 and 8).
//! Exceptions are listed with the reason in
//! `fcl_compiler::conformance::fuzzylite8::KNOWN_DIVERGENCES`.

use std::path::{Path, PathBuf};

use fcl_compiler::conformance::Verdict;
use fcl_compiler::conformance::fuzzylite8::{self, KNOWN_DIVERGENCES, Reference, judge};
use fcl_compiler::data::{TableFormat, parse_table};

use crate::shared::{shared_dir, workspace_root};

/// Every reference (`.fld` or `.refused`) under `dir`, sorted, as (path, stem relative
/// to the reference folder).
fn references(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, String)>) {
    for entry in std::fs::read_dir(dir).expect("readable reference folder") {
        let path = entry.expect("readable entry").path();
        if path.is_dir() {
            references(root, &path, out);
        } else if matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("fld" | "refused")
        ) {
            let stem = path
                .with_extension("")
                .strip_prefix(root)
                .expect("under the root")
                .to_string_lossy()
                .replace('\\', "/");
            out.push((path, stem));
        }
    }
}

fn reference(path: &Path) -> Reference {
    let text = std::fs::read_to_string(path).expect("readable reference");
    if path.extension().is_some_and(|e| e == "refused") {
        Reference::Refused(text.trim().to_string())
    } else {
        Reference::Outputs(parse_table(&text, TableFormat::Fld).expect("well-formed .fld"))
    }
}

/// The model a reference stem was generated from: `corpus/X` is the corpus's
/// `fuzzylite/X.fll`, `models/X` our own `models/X.fll`.
fn model(stem: &str, corpus: Option<&Path>, ours: &Path) -> Option<PathBuf> {
    match stem.strip_prefix("corpus/") {
        Some(rest) => corpus.map(|c| c.join(format!("{rest}.fll"))),
        None => Some(ours.join(format!("{stem}.fll"))),
    }
}

#[test]
fn fuzzylite8_mode_reproduces_pyfuzzylite_8_within_1e_6() {
    let ours = workspace_root().join(fuzzylite8::REFERENCE_DIR);
    let corpus = shared_dir("conformance/fuzzylite", "fuzzylite8");
    let mut cases = Vec::new();
    references(&ours, &ours, &mut cases);
    cases.sort();
    let (mut passed, mut refused, mut known, mut failures) = (0, 0, 0, Vec::new());
    for (path, stem) in &cases {
        let Some(model) = model(stem, corpus.as_deref(), &ours) else {
            continue;
        };
        let text = std::fs::read_to_string(&model)
            .unwrap_or_else(|e| panic!("{stem}: its model {}: {e}", model.display()));
        let reference = reference(path);
        let outcome = judge(stem, &text, &reference);
        match outcome.verdict {
            Verdict::Pass if matches!(reference, Reference::Refused(_)) => refused += 1,
            Verdict::Pass => passed += 1,
            Verdict::KnownFailure(_) => known += 1,
            other => failures.push(format!("{stem}: {other:?}")),
        }
    }
    eprintln!(
        "fuzzylite8: {passed} reproduced within 1e-6, {refused} refused by both, {known} known divergences"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Our own models are always there; the corpus's when ../shared is.
    assert!(passed >= 2 && refused >= 1, "too few references checked");
    if corpus.is_some() {
        // 19 corpus files less 4 known divergences, and no_resolution, repeated_terms.
        assert_eq!(passed, 15 + 2, "every corpus .fll and two of our models");
    }
    let expected_known = match corpus {
        Some(_) => KNOWN_DIVERGENCES.len(),
        None => KNOWN_DIVERGENCES
            .iter()
            .filter(|(stem, _)| stem.starts_with("models/"))
            .count(),
    };
    assert_eq!(known, expected_known, "every known divergence was seen");
}
