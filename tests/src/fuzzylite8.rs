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
    assert!(passed >= 5 && refused >= 1, "too few references checked");
    if corpus.is_some() {
        // The 19 corpus files, and our arc, bisector, no_resolution, repeated_terms and
        // semi_ellipse.
        assert_eq!(passed, 19 + 5, "every corpus .fll and five of our models");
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

/// `fcl eval FILE -i x=-0.9 EXTRA...` in `dir`: the `z = ...` line and stderr.
fn eval_z(dir: &Path, file: &str, extra: &[&str]) -> (String, String) {
    let mut args = vec!["eval", file, "-i", "x=-0.9"];
    args.extend_from_slice(extra);
    let out = crate::cli::fcl(dir, &args);
    assert!(out.status.success(), "{args:?}: {out:?}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("z = "))
        .unwrap_or_else(|| panic!("no z in {stdout}"))
        .to_string();
    (line, String::from_utf8_lossy(&out.stderr).into_owned())
}

/// `fcl eval` on our repeated-term model at x = -0.9, where only the rule on `neg` fires:
/// `z is a` is 0.2 read as fuzzylite 6 (the first `a`) and 0.9 as fuzzylite 8 (the last).
#[test]
fn the_compat_flag_reaches_eval_and_wins_over_the_file_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let model = workspace_root().join("tests/data/fuzzylite8/models/repeated_terms.fll");
    let text = std::fs::read_to_string(&model).unwrap();
    std::fs::write(dir.join("plain.fll"), &text).unwrap();
    let declared = format!("# fcl: compat fuzzylite8\n{text}");
    std::fs::write(dir.join("declared.fll"), declared).unwrap();
    let (six, eight) = ("z = 0.200000000", "z = 0.900000000");
    assert_eq!(eval_z(dir, "plain.fll", &[]).0, six);
    assert_eq!(eval_z(dir, "plain.fll", &["--compat", "fuzzylite6"]).0, six);
    assert_eq!(
        eval_z(dir, "plain.fll", &["--compat", "fuzzylite8"]).0,
        eight
    );
    // The file's line decides without the flag, silently.
    let (line, stderr) = eval_z(dir, "declared.fll", &[]);
    assert_eq!(line, eight);
    assert!(!stderr.contains("compat-overridden"), "{stderr}");
    // The flag wins over the line, and says so at the line.
    let (line, stderr) = eval_z(dir, "declared.fll", &["--compat", "fuzzylite6"]);
    assert_eq!(line, six);
    assert!(
        stderr.contains("warning[compat-overridden]") && stderr.contains("declared.fll:1:1"),
        "{stderr}"
    );
    // A wrong value: clap's error with the values and the nearest one.
    let out = crate::cli::fcl(dir, &["check", "--compat", "fuzzylite7", "plain.fll"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("fuzzylite6, fuzzylite8") && stderr.contains("a similar value exists"),
        "{stderr}"
    );
}
