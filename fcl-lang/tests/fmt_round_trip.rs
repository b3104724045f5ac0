//! `fmt`'s output always re-parses to the same tree: over the project's models and
//! examples, the conformance corpus, and random valid files built to stress what the
//! formatter must put back (prefix chains, powers, nested conditions, signed literals,
//! `inf`/`nan` arguments), up to the nesting bound.
//!
//! The regression that started it: 66 unary minus signs became 66 nested parentheses,
//! past the nesting bound, so a valid file formatted to one that did not parse.

mod common;

use std::path::Path;

use proptest::prelude::*;

/// Every `.fcl` file under the workspace's `models/` and `examples/`.
fn project_models() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = common::files_with_ext(&root.join("models"), "fcl");
    files.extend(common::files_with_ext(&root.join("examples"), "fcl"));
    files
}

#[test]
fn every_project_model_formats_to_the_same_tree() {
    let files = project_models();
    assert!(files.len() >= 5, "only {} models found", files.len());
    for path in files {
        let src = std::fs::read_to_string(&path).expect("readable model");
        common::check_round_trip(&path, &src);
    }
}

/// A valid setting in a data block whose value is `expr`.
fn in_block(expr: &str) -> String {
    format!("VEHICLE v\n  X := {expr};\nEND_VEHICLE\n")
}

/// Parses, formats and re-parses `src`, which must be valid.
fn round_trip(src: &str) {
    let path = Path::new("<generated>");
    assert!(
        fcl_lang::parse(src).is_ok(),
        "generated source does not parse: {:?}\n{src}",
        fcl_lang::parse(src).err()
    );
    common::check_round_trip(path, src);
}

#[test]
fn sixty_six_unary_minus_signs_stay_sixty_six_signs() {
    for inner in ["5", "x", "(a + b)", "-5", "inf", "2 kg"] {
        let src = in_block(&format!("{}{inner}", "- ".repeat(66)));
        round_trip(&src);
        let text = fcl_lang::format_source(&src).unwrap();
        assert!(
            !text.contains("(-"),
            "signs became parentheses for {inner}:\n{text}"
        );
    }
}

#[test]
fn deep_conditions_get_no_parentheses_beyond_their_own() {
    // 63 levels of needed parentheses, each an OR inside an AND: a reader's pair around
    // every AND inside an OR would double the depth.
    let mut cond = "v IS a".to_string();
    for _ in 0..63 {
        cond = format!("v IS a AND (v IS b OR v IS c AND {cond})");
    }
    let src = format!(
        "FUNCTION_BLOCK f\nRULEBLOCK r\n  RULE 1 : IF {cond} THEN y IS z;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n"
    );
    round_trip(&src);
}

#[test]
fn a_flat_rule_of_a_thousand_clauses_is_no_nesting() {
    let clauses: Vec<String> = (0..1000).map(|i| format!("v{i} IS a")).collect();
    let src = format!(
        "FUNCTION_BLOCK f\nRULEBLOCK r\n  RULE 1 : IF {} THEN y IS z;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n",
        clauses.join(" AND ")
    );
    round_trip(&src);
    let too_many: Vec<String> = (0..1100).map(|i| format!("v{i} IS a")).collect();
    let src = src.replace(&clauses.join(" AND "), &too_many.join(" AND "));
    let d = fcl_lang::parse(&src).unwrap_err();
    assert!(d.message.contains("chained"), "{}", d.message);
    assert!(!d.message.contains("nests"), "{}", d.message);
}

/// Random expressions as text, with every construct whose printing needs care.
fn expr_text() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        (0u32..1000).prop_map(|n| n.to_string()),
        (0u32..100).prop_map(|n| format!("-{n}.5")),
        (0u32..100).prop_map(|n| format!("{n} kg")),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("x".to_string()),
        Just("a.b".to_string()),
        Just("1e300".to_string()),
    ];
    leaf.prop_recursive(6, 64, 4, |inner| {
        prop_oneof![
            (0usize..80, inner.clone()).prop_map(|(n, e)| format!("{}{e}", "- ".repeat(n))),
            (
                inner.clone(),
                prop::sample::select(vec!["+", "-", "*", "/", "^", "%"]),
                inner.clone()
            )
                .prop_map(|(a, op, b)| format!("{a} {op} {b}")),
            inner.clone().prop_map(|e| format!("({e})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("max({a}, {b})")),
            inner.clone().prop_map(|e| format!("!{e}")),
        ]
    })
}

/// Random rule conditions as text: chains, NOT, hedges and parentheses.
fn condition_text() -> impl Strategy<Value = String> {
    let clause = prop_oneof![
        Just("v IS a".to_string()),
        Just("w IS NOT b".to_string()),
        Just("v IS very a".to_string()),
    ];
    clause.prop_recursive(8, 64, 3, |inner| {
        prop_oneof![
            (
                inner.clone(),
                prop::sample::select(vec!["AND", "OR"]),
                inner.clone()
            )
                .prop_map(|(a, op, b)| format!("{a} {op} {b}")),
            inner.clone().prop_map(|c| format!("({c})")),
            inner.clone().prop_map(|c| format!("NOT ({c})")),
            inner.clone().prop_map(|c| format!("NOT {c}")),
        ]
    })
}

/// A named shape's kind, pyfuzzylite 8's and jFuzzyLogic's spellings included.
fn shape_kind() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "Trapezoid",
        "ARC",
        "Arc",
        "SEMI_ELLIPSE",
        "SemiEllipse",
        "GAUSS",
        "COSINE",
    ])
}

/// Arguments of a named shape: numbers, `inf`, `nan`, signed and parenthesised values,
/// and names (jFuzzyLogic's parameters that follow input variables).
fn shape_args() -> impl Strategy<Value = Vec<String>> {
    prop::collection::vec(
        prop::sample::select(vec![
            "0", "5", "-2", "inf", "-inf", "nan", "(-x)", "(1 + 2)", "1e-300", "x", "meanGood",
        ]),
        1..6,
    )
    .prop_map(|v| v.into_iter().map(String::from).collect())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_expressions_format_to_the_same_tree(e in expr_text()) {
        let src = in_block(&e);
        // Generated text may nest past the bound; what parses must round-trip.
        if fcl_lang::parse(&src).is_ok() {
            round_trip(&src);
        }
    }

    #[test]
    fn random_conditions_format_to_the_same_tree(c in condition_text(), w in expr_text()) {
        let src = format!(
            "FUNCTION_BLOCK f\nRULEBLOCK r\n  RULE 1 : IF {c} THEN y IS z WITH ({w});\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n"
        );
        if fcl_lang::parse(&src).is_ok() {
            round_trip(&src);
        }
    }

    #[test]
    fn random_shapes_format_to_the_same_tree(kind in shape_kind(), args in shape_args()) {
        let src = format!(
            "FUNCTION_BLOCK f\nFUZZIFY v\n  TERM t := {kind} {};\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n",
            args.join(" ")
        );
        round_trip(&src);
    }
}

#[test]
fn inf_and_nan_after_a_number_are_numbers_not_units() {
    use fcl_lang::ast::{FbMember, Item, Shape, VarItem};
    for (args, n) in [
        ("0 5 inf", 3),
        ("0 2 inf inf", 4),
        ("0 nan 1", 3),
        ("-inf 0 5", 3),
    ] {
        let src = format!(
            "FUNCTION_BLOCK f\nFUZZIFY v\n  TERM t := TRAPE {args};\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n"
        );
        let file = fcl_lang::parse(&src).unwrap_or_else(|d| panic!("{args}: {}", d.message));
        let Item::FunctionBlock(fb) = &file.items[0] else {
            panic!("a function block")
        };
        let FbMember::Fuzzify(section) = &fb.members[0] else {
            panic!("a FUZZIFY section")
        };
        let VarItem::Term(term) = &section.items[0] else {
            panic!("a term")
        };
        let Shape::Named { args: parsed, .. } = &term.shape else {
            panic!("a named shape")
        };
        assert_eq!(parsed.len(), n, "{args}: {parsed:?}");
        round_trip(&src);
    }
}
