//! Every FCL file that fuzzylite and jFuzzyLogic ship parses.

mod common;

use fcl_lang::ast::{FbMember, Item, RuleBlockItem};

#[test]
fn every_conformance_fcl_file_parses() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let files = common::files_with_ext(&shared.join("conformance"), "fcl");
    assert!(
        files.len() >= 60,
        "expected the whole corpus, found {} files",
        files.len()
    );
    let mut failures = Vec::new();
    for path in &files {
        let src = std::fs::read_to_string(path).expect("readable corpus file");
        match fcl_lang::parse(&src) {
            Ok(file) => {
                for v in file.span_violations() {
                    failures.push(format!("{}: {v}", path.display()));
                }
                let blocks = file
                    .items
                    .iter()
                    .filter(|i| matches!(i, Item::FunctionBlock(_)))
                    .count();
                if blocks == 0 {
                    failures.push(format!("{}: no FUNCTION_BLOCK", path.display()));
                }
            }
            Err(d) => failures.push(format!("{}: {} at {:?}", path.display(), d.message, d.span)),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_conformance_fcl_file_formats_to_the_same_tree() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    for path in common::files_with_ext(&shared.join("conformance"), "fcl") {
        let src = std::fs::read_to_string(&path).expect("readable corpus file");
        common::check_round_trip(&path, &src);
    }
}

#[test]
fn fuzzylite_rules_without_semicolons_are_read_one_by_one() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let path = shared.join("conformance/fuzzylite/mamdani/AllTerms.fcl");
    let src = std::fs::read_to_string(path).expect("readable corpus file");
    let file = fcl_lang::parse(&src).expect("parses");
    let Item::FunctionBlock(fb) = &file.items[0] else {
        panic!("expected a function block");
    };
    let rules: Vec<_> = fb
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::RuleBlock(rb) => Some(rb),
            _ => None,
        })
        .flat_map(|rb| rb.items.iter())
        .filter(|i| matches!(i, RuleBlockItem::Rule(_)))
        .collect();
    assert_eq!(rules.len(), 20);
}
