//! Every FLL and FIS model of the fuzzylite conformance corpus imports, survives
//! import → export → import unchanged, and the FLL and FIS imports of one model agree.

use std::path::{Path, PathBuf};

use fcl_lang::ast::{FbMember, File, Item, Term, VarItem};
use fcl_lang::diagnostic::Diagnostic;
use fcl_lang::interop::{fis, fll};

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
        assert!(
            out.len() >= 18,
            "expected the whole corpus, found {}",
            out.len()
        );
    }
    out.sort();
    out
}

fn show(path: &Path, errors: &[Diagnostic]) -> String {
    format!("{}: {errors:#?}", path.display())
}

type Import = fn(&str) -> Result<File, Vec<Diagnostic>>;
type Export = fn(&File) -> Result<String, Diagnostic>;

/// import → export → import gives the same tree, and exporting that gives the same text.
fn round_trip(path: &Path, import: Import, export: Export) -> (File, String) {
    let text = std::fs::read_to_string(path).expect("readable file");
    let first = import(&text).unwrap_or_else(|e| panic!("{}", show(path, &e)));
    let exported = export(&first).unwrap_or_else(|e| panic!("{}", show(path, &[e])));
    let second = import(&exported).unwrap_or_else(|e| panic!("{}\n{exported}", show(path, &e)));
    // Compared through Debug: `nan` literals (fuzzylite's default) are never `==`.
    assert_eq!(
        format!("{:?}", first.without_spans()),
        format!("{:?}", second.without_spans()),
        "{}\n{exported}",
        path.display()
    );
    let again = export(&second).unwrap_or_else(|e| panic!("{}", show(path, &[e])));
    assert_eq!(exported, again, "{}", path.display());
    (first, exported)
}

/// FLL lines with comments dropped, whitespace removed and numbers in one spelling, so
/// that fuzzylite's `0.500` and our `0.5` compare equal.
fn normalized_fll(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|w| match w.parse::<f64>() {
                    Ok(v) => format!("{v:?}"),
                    Err(_) => w.to_string(),
                })
                .collect::<String>()
        })
        .collect()
}

#[test]
fn every_fll_file_round_trips_and_exports_as_fuzzylite_wrote_it() {
    for path in files("fll") {
        let (_, exported) = round_trip(&path, fll::import, fll::export);
        let original = std::fs::read_to_string(&path).expect("readable file");
        assert_eq!(
            normalized_fll(&original),
            normalized_fll(&exported),
            "{}",
            path.display()
        );
    }
}

#[test]
fn every_fis_file_round_trips() {
    for path in files("fis") {
        round_trip(&path, fis::import, fis::export);
    }
}

/// The terms of every variable, in order, spans removed.
fn terms(file: &File) -> Vec<(String, Vec<Term>)> {
    let Item::FunctionBlock(fb) = &file.without_spans().items[0] else {
        panic!("importers make one function block");
    };
    fb.members
        .iter()
        .filter_map(|m| match m {
            FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => Some((
                s.var.name.clone(),
                s.items
                    .iter()
                    .filter_map(|i| match i {
                        VarItem::Term(t) => Some(t.clone()),
                        VarItem::Setting(_) => None,
                    })
                    .collect(),
            )),
            _ => None,
        })
        .collect()
}

#[test]
fn fll_and_fis_imports_of_one_model_have_the_same_terms() {
    // Checks every FIS parameter reordering against fuzzylite's own FLL of the same model.
    for path in files("fis") {
        let fll_path = path.with_extension("fll");
        let fis_file = fis::import(&std::fs::read_to_string(&path).expect("readable"))
            .unwrap_or_else(|e| panic!("{}", show(&path, &e)));
        let fll_file = fll::import(&std::fs::read_to_string(&fll_path).expect("paired .fll"))
            .unwrap_or_else(|e| panic!("{}", show(&fll_path, &e)));
        assert_eq!(terms(&fis_file), terms(&fll_file), "{}", path.display());
    }
}

/// The rules of every rule block, in order, spans removed.
fn rules(file: &File) -> Vec<fcl_lang::ast::Rule> {
    let Item::FunctionBlock(fb) = &file.without_spans().items[0] else {
        panic!("importers make one function block");
    };
    fb.members
        .iter()
        .filter_map(|m| match m {
            FbMember::RuleBlock(b) => Some(b.items.clone()),
            _ => None,
        })
        .flatten()
        .filter_map(|i| match i {
            fcl_lang::ast::RuleBlockItem::Rule(r) => Some(r),
            _ => None,
        })
        .collect()
}

#[test]
fn fuzzylite_fcl_exports_to_the_terms_and_rules_of_its_fll() {
    // fuzzylite's FCL of a model, parsed, desugared and exported to FLL, has the terms and
    // rules of fuzzylite's FLL of the same model (FCL drops resolutions, so settings differ).
    for path in files("fcl") {
        let fcl_text = std::fs::read_to_string(&path).expect("readable");
        let parsed = fcl_lang::parse(&fcl_text).unwrap_or_else(|e| panic!("{}", show(&path, &[e])));
        let exported = fll::export(&fcl_lang::desugar::desugar(&parsed))
            .unwrap_or_else(|e| panic!("{}", show(&path, &[e])));
        let via_fcl = fll::import(&exported).unwrap_or_else(|e| panic!("{}", show(&path, &e)));
        let fll_path = path.with_extension("fll");
        let direct = fll::import(&std::fs::read_to_string(&fll_path).expect("paired .fll"))
            .unwrap_or_else(|e| panic!("{}", show(&fll_path, &e)));
        assert_eq!(terms(&via_fcl), terms(&direct), "{}", path.display());
        assert_eq!(rules(&via_fcl), rules(&direct), "{}", path.display());
    }
}

#[test]
fn imported_trees_are_expressible_in_our_fcl() {
    // The settings importers choose (RESOLUTION, WEIGHTED, DEFAULT := nan | NC, ...) print
    // as FCL that parses back to the same tree.
    let imports: [(&str, Import); 2] = [("fll", fll::import), ("fis", fis::import)];
    for (ext, import) in imports {
        for path in files(ext) {
            let text = std::fs::read_to_string(&path).expect("readable");
            let file = import(&text).unwrap_or_else(|e| panic!("{}", show(&path, &e)));
            let fcl = fcl_lang::format_file(&file);
            let back =
                fcl_lang::parse(&fcl).unwrap_or_else(|e| panic!("{}\n{fcl}", show(&path, &[e])));
            assert_eq!(
                format!("{:?}", file.without_spans()),
                format!("{:?}", back.without_spans()),
                "{}\n{fcl}",
                path.display()
            );
        }
    }
}

/// Every name the FLL importer takes from the text, with its span.
fn written_names(file: &File) -> Vec<&fcl_lang::ast::Ident> {
    use fcl_lang::ast::{Condition, RuleBlockItem};
    fn condition<'a>(c: &'a Condition, out: &mut Vec<&'a fcl_lang::ast::Ident>) {
        match c {
            Condition::Is {
                var, hedges, term, ..
            } => {
                out.push(var);
                out.extend(hedges);
                out.push(term);
            }
            Condition::And(a, b, _) | Condition::Or(a, b, _) => {
                condition(a, out);
                condition(b, out);
            }
            Condition::Not(a, _) => condition(a, out),
        }
    }
    let mut out = Vec::new();
    let Item::FunctionBlock(fb) = &file.items[0] else {
        panic!("importers make one function block");
    };
    out.extend(&fb.name);
    for m in &fb.members {
        match m {
            FbMember::Vars(vb) => out.extend(vb.decls.iter().map(|d| &d.name)),
            FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => {
                out.push(&s.var);
                for i in &s.items {
                    if let VarItem::Term(t) = i {
                        out.push(&t.name);
                    }
                }
            }
            FbMember::RuleBlock(rb) => {
                out.extend(&rb.name);
                for i in &rb.items {
                    if let RuleBlockItem::Rule(r) = i {
                        condition(&r.condition, &mut out);
                        for c in &r.conclusions {
                            out.push(&c.var);
                            out.extend(&c.hedges);
                            out.push(&c.term);
                        }
                    }
                }
            }
            FbMember::Options(_) => {}
        }
    }
    out
}

#[test]
fn fll_import_spans_cover_the_names_they_stand_for() {
    for path in files("fll") {
        let text = std::fs::read_to_string(&path).expect("readable");
        let file = fll::import(&text).unwrap_or_else(|e| panic!("{}", show(&path, &e)));
        let names = written_names(&file);
        assert!(names.len() > 5, "{}", path.display());
        for ident in names {
            assert_eq!(
                &text[ident.span.range()],
                ident.name,
                "{} at {:?}",
                path.display(),
                ident.span
            );
        }
    }
}

#[test]
fn fll_models_fis_can_express_keep_their_terms_and_rules_through_fis() {
    // A rule weight of 1 is no weight in FIS.
    fn normalized(mut rules: Vec<fcl_lang::ast::Rule>) -> Vec<fcl_lang::ast::Rule> {
        for r in &mut rules {
            if matches!(r.weight, Some(fcl_lang::ast::Expr::Number { value, .. }) if value == 1.0) {
                r.weight = None;
            }
        }
        rules
    }
    let mut exported = 0;
    for path in files("fll") {
        let fll_file = fll::import(&std::fs::read_to_string(&path).expect("readable"))
            .unwrap_or_else(|e| panic!("{}", show(&path, &e)));
        let text = match fis::export(&fll_file) {
            Ok(text) => text,
            Err(d) => {
                // Only what FIS truly lacks: one defuzzifier for mixed Mamdani/Takagi-Sugeno
                // outputs, conditions on output variables (chained systems).
                assert!(
                    d.message.contains("different defuzzifiers")
                        || d.message.contains("not an input variable"),
                    "{}: {d:#?}",
                    path.display()
                );
                continue;
            }
        };
        exported += 1;
        let fis_file = fis::import(&text).unwrap_or_else(|e| panic!("{}\n{text}", show(&path, &e)));
        assert_eq!(terms(&fis_file), terms(&fll_file), "{}", path.display());
        assert_eq!(
            normalized(rules(&fis_file)),
            normalized(rules(&fll_file)),
            "{}\n{text}",
            path.display()
        );
    }
    if corpus().is_some() {
        assert!(exported >= 14, "only {exported} models exported to FIS");
    }
}
