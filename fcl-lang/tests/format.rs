//! `format_file` on trees without source, and layout details of `format_source`.

mod common;

use fcl_lang::ast::*;
use fcl_lang::diagnostic::Code;

fn num(value: f64) -> Expr {
    Expr::Number {
        value,
        unit: None,
        span: Span::default(),
    }
}

fn id(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: Span::default(),
    }
}

fn path(name: &str) -> Path {
    Path {
        segments: vec![id(name)],
        span: Span::default(),
    }
}

fn setting(key: &str, value: Value) -> DataItem {
    DataItem::Setting(Setting {
        key: path(key),
        colon: false,
        value,
        span: Span::default(),
    })
}

#[test]
fn spanless_trees_of_every_fixture_format_to_the_same_tree() {
    for file in common::fixtures("ok") {
        let src = std::fs::read_to_string(&file).expect("readable fixture");
        let tree = fcl_lang::parse(&src).expect("parses").without_spans();
        let text = fcl_lang::format_file(&tree);
        assert_eq!(
            format!("{tree:?}"),
            common::tree(&text),
            "{}:\n{text}",
            file.display()
        );
    }
}

#[test]
fn constructed_values_that_need_care_read_back_unchanged() {
    let neg_five = Expr::Unary {
        op: UnaryOp::Neg,
        expr: Box::new(num(5.0)),
        span: Span::default(),
    };
    let call = Expr::Call {
        name: id("f"),
        args: vec![num(1.0)],
        span: Span::default(),
    };
    let file = File {
        items: vec![Item::Data(DataBlock {
            kind: id("VEHICLE"),
            name: id("v"),
            items: vec![
                setting("NEG", Value::Expr(neg_five)),
                setting(
                    "ONE",
                    Value::List {
                        items: vec![Value::Expr(num(1.0))],
                        span: Span::default(),
                    },
                ),
                setting("CALL", Value::Expr(call.clone())),
                setting(
                    "CTOR",
                    Value::Call {
                        name: id("g"),
                        args: vec![Value::Expr(num(2.0))],
                        span: Span::default(),
                    },
                ),
                setting("TINY", Value::Expr(num(1.5e-9))),
                setting("HUGE", Value::Expr(num(-2.5e20))),
                setting("INF", Value::Expr(num(f64::NEG_INFINITY))),
                DataItem::Statement(Statement {
                    keyword: id("PAIR"),
                    args: vec![Value::Expr(num(1.0)), Value::Expr(num(-5.0))],
                    span: Span::default(),
                }),
            ],
            span: Span::default(),
        })],
        comments: vec![],
    };
    let text = fcl_lang::format_file(&file);
    assert_eq!(format!("{:?}", file), common::tree(&text), "{text}");
    // A blank, not parentheses: a chain of signs must not become a tower of them.
    assert!(text.contains("NEG := - 5;"), "{text}");
    assert!(text.contains("ONE := (1,);"), "{text}");
    assert!(text.contains("CTOR := g (2);"), "{text}");
    assert!(text.contains("TINY := 1.5e-9;"), "{text}");
    assert!(text.contains("PAIR 1 (-5);"), "{text}");
}

#[test]
fn rule_tables_are_aligned_in_columns() {
    let src = "FUNCTION_BLOCK f RULEBLOCK r RULETABLE o (a \\ b) N ZERO P
        NEGATIVE: PB - PBIG; Z: ZE ZE ZE; END_RULETABLE END_RULEBLOCK END_FUNCTION_BLOCK";
    let text = fcl_lang::format_source(src).expect("formats");
    let table: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.contains("RULETABLE"))
        .take(5)
        .collect();
    assert_eq!(
        table,
        [
            "  RULETABLE o (a \\ b)",
            "              N  ZERO P",
            "    NEGATIVE: PB -    PBIG;",
            "    Z:        ZE ZE   ZE;",
            "  END_RULETABLE",
        ]
    );
}

#[test]
fn comments_stay_before_or_after_their_node() {
    let src = "VEHICLE v // header\n  (* lead *)\n  A := 1; // trail\n  B := 2;\n  // last\nEND_VEHICLE\n";
    let text = fcl_lang::format_source(src).expect("formats");
    assert_eq!(
        text,
        "VEHICLE v // header\n  (* lead *)\n  A := 1; // trail\n  B := 2;\n  // last\nEND_VEHICLE\n"
    );
}

#[test]
fn syntax_errors_pass_through_format_source() {
    let d = fcl_lang::format_source("VEHICLE v A := ; END_VEHICLE").expect_err("fails");
    assert_eq!(d.code, Code::Syntax);
}

#[test]
fn a_name_after_a_number_on_the_next_line_stays_a_name() {
    // On one line `3 u` is a quantity; across lines `u` is a separate argument, and the
    // formatter must keep it one when it joins them.
    for src in [
        "FUNCTION_BLOCK f FUZZIFY x TERM a := Cosine 3\nu 2; END_FUZZIFY END_FUNCTION_BLOCK",
        "TUNE t VARY x FROM 1000\nkg IN (0 .. 1); END_TUNE",
    ] {
        let text = fcl_lang::format_source(src).expect("formats");
        assert_eq!(common::tree(src), common::tree(&text), "{text}");
    }
    let sketch = "TUNE t VARY a.b FROM 1000 IN (0 .. 4000); END_TUNE";
    let text = fcl_lang::format_source(sketch).expect("formats");
    assert!(
        text.contains("VARY a.b FROM 1000 IN (0 .. 4000);"),
        "{text}"
    );
}
