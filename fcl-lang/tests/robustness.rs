//! `parse` and `format_source` never panic, whatever the input; and whatever parses,
//! formats to text that parses back to the same tree.
//!
//! Bounded (256 cases per property) so that it runs in CI in a few seconds; the `fuzz/`
//! crate runs the same properties open-ended.

mod common;

use proptest::prelude::*;

/// Parses and formats `src`; when it parses, the formatted text must parse to the same
/// tree and be stable under a second formatting.
fn check(src: &str) {
    let parsed = fcl_lang::parse(src);
    let formatted = fcl_lang::format_source(src);
    match (parsed, formatted) {
        (Ok(file), Ok(text)) => {
            assert_eq!(
                format!("{:?}", file.without_spans()),
                common::tree(&text),
                "tree changed; input:\n{src}\nformatted:\n{text}"
            );
            assert!(
                file.span_violations().is_empty(),
                "{:?}",
                file.span_violations()
            );
            let again = fcl_lang::format_source(&text).expect("formatted text parses");
            assert_eq!(text, again, "not idempotent; input:\n{src}");
        }
        (Err(a), Err(b)) => {
            assert_eq!(a, b);
            assert!(a.span.start <= a.span.end && a.span.end <= src.len());
            assert!(src.is_char_boundary(a.span.start) && src.is_char_boundary(a.span.end));
        }
        (p, f) => panic!("parse and format_source disagree: {p:?} vs {f:?}"),
    }
}

/// Valid sources to mutate: every ok fixture.
fn seeds() -> Vec<String> {
    common::fixtures("ok")
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("readable fixture"))
        .collect()
}

/// One edit of a token list or of the bytes of a source.
#[derive(Clone, Debug)]
enum Edit {
    DeleteToken(usize),
    DuplicateToken(usize),
    SwapTokens(usize, usize),
    DeleteByte(usize),
    InsertByte(usize, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::DeleteToken),
        any::<usize>().prop_map(Edit::DuplicateToken),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapTokens(a, b)),
        any::<usize>().prop_map(Edit::DeleteByte),
        (
            any::<usize>(),
            prop::sample::select(b"();:=,.\\/*-+|\"\n ^<>!a1_".to_vec())
        )
            .prop_map(|(a, b)| Edit::InsertByte(a, b)),
    ]
}

fn apply(src: &str, edits: &[Edit]) -> String {
    let mut tokens: Vec<String> = src
        .split_inclusive(char::is_whitespace)
        .map(String::from)
        .collect();
    let mut bytes_edits = Vec::new();
    for e in edits {
        let n = tokens.len().max(1);
        match *e {
            Edit::DeleteToken(i) if !tokens.is_empty() => {
                tokens.remove(i % n);
            }
            Edit::DuplicateToken(i) if !tokens.is_empty() => {
                let t = tokens[i % n].clone();
                tokens.insert(i % n, t);
            }
            Edit::SwapTokens(a, b) if !tokens.is_empty() => tokens.swap(a % n, b % n),
            Edit::DeleteByte(_) | Edit::InsertByte(..) => bytes_edits.push(e.clone()),
            _ => {}
        }
    }
    let mut bytes = tokens.concat().into_bytes();
    for e in bytes_edits {
        let n = bytes.len().max(1);
        match e {
            Edit::DeleteByte(i) if !bytes.is_empty() => {
                bytes.remove(i % n);
            }
            Edit::InsertByte(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            _ => {}
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_fcl_words_never_panic(words in prop::collection::vec(prop::sample::select(vec![
        "FUNCTION_BLOCK", "END_FUNCTION_BLOCK", "VAR_INPUT", "END_VAR", "FUZZIFY", "END_FUZZIFY",
        "TERM", ":=", ":", ";", "(", ")", ",", "..", "RULEBLOCK", "END_RULEBLOCK", "RULE", "IF",
        "THEN", "IS", "NOT", "AND", "OR", "WITH", "x", "1", "-2.5", "kg", "m/s", "\\", "/", "-",
        "RULETABLE", "END_RULETABLE", "VEHICLE", "END_VEHICLE", "(*", "*)", "//", "\n", "|",
    ]), 0..60)) {
        check(&words.join(" "));
    }

    #[test]
    fn mutated_fixtures_never_panic(
        seed in any::<prop::sample::Index>(),
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        let seeds = seeds();
        let src = seed.get(&seeds);
        check(&apply(src, &edits));
    }
}

#[test]
fn the_deepest_allowed_nesting_parses_and_formats() {
    let depth = 64;
    let src = format!(
        "VEHICLE v X := {}1{}; END_VEHICLE",
        "(".repeat(depth),
        ")".repeat(depth)
    );
    check(&src);
    assert!(fcl_lang::parse(&src).is_ok());
}
