//! Rendered diagnostics, one insta snapshot per class: `fixtures/err/<class>.fcl` must
//! produce a diagnostic of class `<class>`, and the snapshot holds everything it produces,
//! rendered as the `fcl` binary prints it. `fixtures/ok/*.fcl` check without any
//! diagnostic and lower. A property test mutates the fixtures and asserts that checking
//! and lowering whatever still parses never panics.

use std::path::{Path, PathBuf};

use fcl_compiler::check::check;
use fcl_compiler::explicit::spell_out;
use fcl_compiler::lower::lower_file;
use fcl_compiler::model::{ModelFormat, load_system, load_systems, read_model};
use fcl_compiler::render::render_plain;
use fcl_lang::diagnostic::Diagnostic;
use fcl_lang::interop::fll::Compat;
use proptest::prelude::*;

/// The fixtures in `fixtures/<kind>` with one of `extensions`, sorted.
fn fixtures_with(kind: &str, extensions: &[&str]) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension()
                .is_some_and(|e| extensions.iter().any(|x| e == *x))
        })
        .collect();
    files.sort();
    files
}

fn fixtures(kind: &str) -> Vec<PathBuf> {
    fixtures_with(kind, &["fcl"])
}

/// Everything the pipeline reports for `source`: the syntax error, or the checker's
/// diagnostics, or (when the checker finds no error) what lowering reports.
fn diagnose(source: &str) -> Vec<Diagnostic> {
    let file = match fcl_lang::parse(source) {
        Ok(file) => file,
        Err(d) => return vec![d],
    };
    let diags = check(&file);
    if diags.iter().any(Diagnostic::is_error) {
        return diags;
    }
    match lower_file(&file) {
        Ok(compiled) => compiled.warnings,
        Err(all) => all,
    }
}

#[test]
fn every_class_renders_as_snapshotted() {
    let files = fixtures("err");
    assert!(
        files.len() >= 29,
        "one fixture per class, found {}",
        files.len()
    );
    for path in files {
        let class = path.file_stem().unwrap().to_string_lossy().into_owned();
        let source = std::fs::read_to_string(&path).unwrap();
        let diags = diagnose(&source);
        assert!(
            diags.iter().any(|d| d.code.as_str() == class),
            "err/{class}.fcl produced no `{class}` diagnostic: {diags:#?}"
        );
        let rendered = render_plain(&format!("err/{class}.fcl"), &source, &diags);
        insta::with_settings!({ snapshot_suffix => class.clone(), omit_expression => true, prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!("diagnostic", rendered);
        });
    }
}

/// What converting a model file reports, as the conformance runner and `fcl convert` see
/// it: the import, check or lowering errors of loading it as one fuzzy system, or, once
/// it loads, its warnings and why the other interchange format (FIS for `.fcl` and
/// `.fll`, FLL for `.fis`) cannot express it, after the derived settings are written out
/// as `fcl convert` does.
fn diagnose_model(source: &str, format: ModelFormat) -> Vec<Diagnostic> {
    if let Err(errors) = load_system(source, format) {
        return errors;
    }
    let compiled = load_systems(source, format).expect("it loads");
    let mut diags = compiled.warnings.clone();
    let desugared = fcl_lang::desugar::desugar(&read_model(source, format).unwrap());
    let file = match spell_out(&desugared, &compiled) {
        Ok(file) => file,
        Err(errors) => {
            diags.extend(errors);
            return diags;
        }
    };
    let exported = match format {
        ModelFormat::Fis => fcl_lang::interop::fll::export(&file),
        ModelFormat::Fcl | ModelFormat::Fll(_) | ModelFormat::JFuzzyLogic => {
            fcl_lang::interop::fis::export(&file)
        }
    };
    diags.extend(exported.err());
    diags
}

/// The classes of model loading and interchange, one snapshot each like the checker's:
/// `fixtures/model/<class>.<fcl|fll|fis>` must produce a diagnostic of class `<class>`.
#[test]
fn every_model_class_renders_as_snapshotted() {
    let files = fixtures_with("model", &["fcl", "fll", "fis"]);
    assert_eq!(files.len(), 8, "one fixture per class");
    for path in files {
        let class = path.file_stem().unwrap().to_string_lossy().into_owned();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let format = ModelFormat::from_extension(&path.extension().unwrap().to_string_lossy())
            .expect("a model extension");
        // The one class that needs a command-line choice: `--compat fuzzylite6` against
        // the fixture's `# fcl: compat fuzzylite8` line.
        let format = match class.as_str() {
            "compat-overridden" => format.with_compat(Some(Compat::Fuzzylite6)),
            _ => format,
        };
        let source = std::fs::read_to_string(&path).unwrap();
        let diags = diagnose_model(&source, format);
        assert!(
            diags.iter().any(|d| d.code.as_str() == class),
            "model/{name} produced no `{class}` diagnostic: {diags:#?}"
        );
        let rendered = render_plain(&format!("model/{name}"), &source, &diags);
        insta::with_settings!({ snapshot_suffix => class.clone(), omit_expression => true, prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!("model", rendered);
        });
    }
}

#[test]
fn ok_fixtures_check_clean_and_lower() {
    for path in fixtures("ok") {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let source = std::fs::read_to_string(&path).unwrap();
        let diags = diagnose(&source);
        assert!(diags.is_empty(), "{}", render_plain(&name, &source, &diags));
        let file = fcl_lang::parse(&source).unwrap();
        let compiled = lower_file(&file).unwrap();
        assert!(!compiled.systems.is_empty(), "{name}");
    }
}

/// All fixture sources, to mutate.
fn corpus() -> Vec<String> {
    fixtures("err")
        .into_iter()
        .chain(fixtures("ok"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect()
}

/// Words that make mutated sources interesting to the checker rather than the parser.
const WORDS: &[&str] = &[
    "ambient",
    "power",
    "dark",
    "low",
    "high",
    "e",
    "ec",
    "N",
    "Z",
    "P",
    "nan",
    "inf",
    "-1",
    "0",
    "1e308",
    "very",
    "any",
    "NOT",
    "AND",
    "OR",
    "RANGE",
    "PARTITION",
    "METHOD",
    "COGS",
    "NC",
    "Triangle",
    "(",
    ")",
    ";",
    "-",
    "/",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn checking_and_lowering_never_panic(pick in 0usize..64, edits in prop::collection::vec((0usize..4096, 0usize..3, 0usize..32), 1..6)) {
        let sources = corpus();
        let mut words: Vec<String> = sources[pick % sources.len()].split(' ').map(str::to_string).collect();
        for (at, op, word) in edits {
            let at = at % words.len().max(1);
            let word = WORDS[word % WORDS.len()].to_string();
            match op {
                0 if !words.is_empty() => { words.remove(at); }
                1 => words.insert(at, word),
                _ if !words.is_empty() => words[at] = word,
                _ => {}
            }
        }
        let source = words.join(" ");
        if let Ok(file) = fcl_lang::parse(&source) {
            let diags = check(&file);
            let _ = render_plain("m.fcl", &source, &diags);
            let _ = lower_file(&file);
        }
    }
}
