//! Data-driven fixtures: `fixtures/ok/*.fcl` must parse, keep their spans nested, and
//! format idempotently to text that parses back to the same tree; `fixtures/err/*.fcl`
//! must fail with a `syntax` diagnostic, snapshotted in plain words.

mod common;

use std::path::Path;

use fcl_lang::diagnostic::Code;

fn name(path: &Path) -> String {
    path.file_stem()
        .expect("fixture has a name")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn ok_fixtures_parse_with_nested_spans() {
    let files = common::fixtures("ok");
    assert!(files.len() >= 5);
    for path in files {
        let src = std::fs::read_to_string(&path).expect("readable fixture");
        let file = fcl_lang::parse(&src)
            .unwrap_or_else(|d| panic!("{}: {} at {:?}", path.display(), d.message, d.span));
        let violations = file.span_violations();
        assert!(violations.is_empty(), "{}: {violations:#?}", path.display());
        for c in &file.comments {
            assert_eq!(&src[c.span.range()], c.text, "{}", path.display());
        }
    }
}

#[test]
fn ok_fixtures_format_idempotently_to_the_same_tree() {
    for path in common::fixtures("ok") {
        let src = std::fs::read_to_string(&path).expect("readable fixture");
        common::check_round_trip(&path, &src);
    }
}

#[test]
fn formatted_fixtures_match_their_snapshots() {
    for path in common::fixtures("ok") {
        let src = std::fs::read_to_string(&path).expect("readable fixture");
        let formatted = fcl_lang::format_source(&src).expect("formats");
        insta::assert_snapshot!(format!("fmt__{}", name(&path)), formatted);
    }
}

#[test]
fn err_fixtures_fail_with_plain_syntax_diagnostics() {
    let files = common::fixtures("err");
    assert!(files.len() >= 10);
    for path in files {
        let src = std::fs::read_to_string(&path).expect("readable fixture");
        let d = match fcl_lang::parse(&src) {
            Ok(_) => panic!("{}: parsed, but should not", path.display()),
            Err(d) => d,
        };
        assert!(
            matches!(d.code, Code::Syntax | Code::Unterminated),
            "{}: {}",
            path.display(),
            d.code
        );
        assert!(d.span.start <= d.span.end && d.span.end <= src.len());
        for word in ["kw_", "_op", "rule_", "table_", "value_single", "expr_"] {
            assert!(
                !d.message.contains(word),
                "{}: rule name in {:?}",
                path.display(),
                d.message
            );
        }
        assert!(fcl_lang::format_source(&src).is_err());
        let line = src[..d.span.start].matches('\n').count() + 1;
        let col = d.span.start - src[..d.span.start].rfind('\n').map_or(0, |p| p + 1) + 1;
        let mut rendered = format!(
            "{line}:{col}: {} [{}]\n  under `{}`: {}\n",
            d.message,
            d.code,
            &src[d.span.range()],
            d.label
        );
        for note in &d.notes {
            rendered.push_str(&format!("  note: {note}\n"));
        }
        insta::assert_snapshot!(format!("err__{}", name(&path)), rendered);
    }
}
