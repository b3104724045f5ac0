//! The trees the parser builds for each construct: what a checker will rely on.

use fcl_lang::ast::*;
use fcl_lang::diagnostic::Code;

fn parse(src: &str) -> File {
    fcl_lang::parse(src).unwrap_or_else(|d| panic!("{} at {:?} in {src}", d.message, d.span))
}

/// The members of the only function block in `src`.
fn members(src: &str) -> Vec<FbMember> {
    match parse(src).items.into_iter().next() {
        Some(Item::FunctionBlock(fb)) => fb.members,
        other => panic!("expected a function block, got {other:?}"),
    }
}

fn rules(body: &str) -> Vec<RuleBlockItem> {
    let src = format!("FUNCTION_BLOCK f RULEBLOCK r {body} END_RULEBLOCK END_FUNCTION_BLOCK");
    match members(&src).into_iter().next() {
        Some(FbMember::RuleBlock(rb)) => rb.items,
        other => panic!("expected a rule block, got {other:?}"),
    }
}

fn only_rule(body: &str) -> Rule {
    match rules(body).into_iter().next() {
        Some(RuleBlockItem::Rule(r)) => r,
        other => panic!("expected a rule, got {other:?}"),
    }
}

fn setting_value(value: &str) -> Value {
    let src = format!("VEHICLE v K := {value}; END_VEHICLE");
    match parse(&src).items.into_iter().next() {
        Some(Item::Data(d)) => match d.items.into_iter().next() {
            Some(DataItem::Setting(s)) => s.value,
            other => panic!("expected a setting, got {other:?}"),
        },
        other => panic!("expected a data block, got {other:?}"),
    }
}

fn expr_of(value: &str) -> Expr {
    match setting_value(value) {
        Value::Expr(e) => e,
        other => panic!("expected an expression, got {other:?}"),
    }
}

fn number(e: &Expr) -> f64 {
    match e {
        Expr::Number { value, .. } => *value,
        other => panic!("expected a number, got {other:?}"),
    }
}

fn unit_of(value: &str) -> Vec<(String, i32)> {
    match expr_of(value) {
        Expr::Number { unit: Some(u), .. } => {
            u.factors.into_iter().map(|f| (f.symbol, f.power)).collect()
        }
        other => panic!("expected a number with a unit, got {other:?}"),
    }
}

fn names(ids: &[Ident]) -> Vec<&str> {
    ids.iter().map(|i| i.name.as_str()).collect()
}

#[test]
fn keywords_are_case_insensitive_and_names_are_kept_as_written() {
    let lower = "function_block Fb var_input X : real; end_var end_function_block";
    let Some(Item::FunctionBlock(fb)) = parse(lower).items.into_iter().next() else {
        panic!("expected a function block");
    };
    assert_eq!(fb.name.map(|n| n.name).as_deref(), Some("Fb"));
    let FbMember::Vars(v) = &fb.members[0] else {
        panic!("expected VAR_INPUT");
    };
    assert_eq!(v.kind, VarKind::Input);
    assert_eq!(v.decls[0].name.name, "X");
    assert_eq!(v.decls[0].ty.name, "real");
}

#[test]
fn names_containing_keywords_are_names() {
    let r = only_rule("RULE 1 : IF WTV IS satISfactory AND ORx IS ANDy THEN t IS ISx;");
    let Condition::And(a, b, _) = r.condition else {
        panic!("expected AND");
    };
    assert!(matches!(*a, Condition::Is { ref term, .. } if term.name == "satISfactory"));
    assert!(
        matches!(*b, Condition::Is { ref var, ref term, .. } if var.name == "ORx" && term.name == "ANDy")
    );
    assert_eq!(r.conclusions[0].term.name, "ISx");
}

#[test]
fn and_binds_tighter_than_or_and_parentheses_group() {
    let r = only_rule("RULE 1 : IF a IS x OR b IS y AND c IS z THEN o IS p;");
    let Condition::Or(_, rhs, _) = r.condition else {
        panic!("expected OR at the top");
    };
    assert!(matches!(*rhs, Condition::And(..)));
    let r = only_rule("RULE 1 : IF (a IS x OR b IS y) AND c IS z THEN o IS p;");
    let Condition::And(lhs, _, _) = r.condition else {
        panic!("expected AND at the top");
    };
    assert!(matches!(*lhs, Condition::Or(..)));
}

#[test]
fn not_negation_and_hedges() {
    let r =
        only_rule("RULE 1 : IF NOT (a IS x) AND b IS NOT very somewhat y THEN o IS extremely p;");
    let Condition::And(lhs, rhs, _) = r.condition else {
        panic!("expected AND");
    };
    assert!(
        matches!(*lhs, Condition::Not(ref inner, _) if matches!(**inner, Condition::Is { .. }))
    );
    let Condition::Is {
        negated,
        hedges,
        term,
        ..
    } = *rhs
    else {
        panic!("expected an IS clause");
    };
    assert!(negated);
    assert_eq!(names(&hedges), ["very", "somewhat"]);
    assert_eq!(term.name, "y");
    assert_eq!(names(&r.conclusions[0].hedges), ["extremely"]);
}

#[test]
fn with_after_the_last_conclusion_weighs_the_rule_and_earlier_ones_their_conclusion() {
    let r = only_rule("RULE 1 : IF a IS x THEN o IS p WITH 0.5, q IS s WITH 0.8;");
    assert_eq!(r.conclusions.len(), 2);
    assert_eq!(
        number(r.conclusions[0].weight.as_ref().expect("weight")),
        0.5
    );
    assert!(r.conclusions[1].weight.is_none());
    assert_eq!(number(r.weight.as_ref().expect("rule weight")), 0.8);
}

#[test]
fn fuzzylite_rules_need_no_semicolon_and_join_conclusions_with_and() {
    let items = rules(
        "rule 1 : if a is x then o is p and q is s with 1.0\n rule 2 : if a is any  then o is p",
    );
    assert_eq!(items.len(), 2);
    let RuleBlockItem::Rule(r1) = &items[0] else {
        panic!("expected a rule");
    };
    assert_eq!(r1.label.as_ref().map(|l| l.name.as_str()), Some("1"));
    assert_eq!(r1.conclusions.len(), 2);
    assert_eq!(number(r1.weight.as_ref().expect("weight")), 1.0);
    let RuleBlockItem::Rule(r2) = &items[1] else {
        panic!("expected a rule");
    };
    assert!(matches!(&r2.condition, Condition::Is { term, .. } if term.name == "any"));
}

#[test]
fn a_rule_without_semicolon_may_be_followed_by_a_setting() {
    let items = rules("RULE 1 : IF a IS x THEN o IS p ACCU : MAX;");
    assert!(
        matches!(&items[1], RuleBlockItem::Setting(s) if s.key.segments[0].name == "ACCU" && s.colon)
    );
}

#[test]
fn rule_tables_keep_rows_columns_and_multi_output_cells() {
    let items = rules(
        "RULETABLE (u, v) (e \\ ec)  N  Z\n N: P/N -;\n Z: -/Z Z/Z;\n WITH 0.5; END_RULETABLE",
    );
    let RuleBlockItem::RuleTable(t) = &items[0] else {
        panic!("expected a rule table");
    };
    assert_eq!(names(&t.outputs), ["u", "v"]);
    assert_eq!(
        (t.row_var.name.as_str(), t.col_var.name.as_str()),
        ("e", "ec")
    );
    assert_eq!(names(&t.columns), ["N", "Z"]);
    assert_eq!(t.rows.len(), 2);
    let cell = |r: usize, c: usize| -> Vec<Option<&str>> {
        t.rows[r].cells[c]
            .terms
            .iter()
            .map(|x| x.as_ref().map(|i| i.name.as_str()))
            .collect()
    };
    assert_eq!(cell(0, 0), [Some("P"), Some("N")]);
    // A lone `-` is empty for every output.
    assert_eq!(cell(0, 1), [None, None]);
    assert_eq!(cell(1, 0), [None, Some("Z")]);
    assert_eq!(number(t.weight.as_ref().expect("weight")), 0.5);
}

#[test]
fn shapes_of_every_kind() {
    let src = "FUNCTION_BLOCK f FUZZIFY x
        TERM a := (0, 1) (2.5, 0);
        TERM b := Triangle 0 -1 2;
        TERM c := 0.840;
        TERM d := SINGLETONS (1, 0.5) (2, 1);
        TERM e := Function sin(x)/x;
        TERM g := y;
        END_FUZZIFY END_FUNCTION_BLOCK";
    let Some(FbMember::Fuzzify(s)) = members(src).into_iter().next() else {
        panic!("expected FUZZIFY");
    };
    let shapes: Vec<Shape> = s
        .items
        .into_iter()
        .map(|i| match i {
            VarItem::Term(t) => t.shape,
            VarItem::Setting(_) => panic!("expected only terms"),
        })
        .collect();
    assert!(matches!(&shapes[0], Shape::Points(p) if p.len() == 2 && number(&p[1].x) == 2.5));
    let Shape::Named { kind, args } = &shapes[1] else {
        panic!("expected a named shape");
    };
    assert_eq!(kind.name, "Triangle");
    assert_eq!(
        args.iter().map(number).collect::<Vec<_>>(),
        [0.0, -1.0, 2.0]
    );
    assert!(matches!(&shapes[2], Shape::Singleton(e) if number(e) == 0.84));
    assert!(matches!(&shapes[3], Shape::Singletons(p) if p.len() == 2));
    assert!(matches!(
        &shapes[4],
        Shape::Function(Expr::Binary {
            op: BinaryOp::Div,
            ..
        })
    ));
    assert!(matches!(&shapes[5], Shape::Singleton(Expr::Path(_))));
}

#[test]
fn settings_keep_colon_ranges_lists_and_alternatives() {
    let src = "FUNCTION_BLOCK f DEFUZZIFY y RANGE := (-1 .. 1); METHOD : COG; \
               PARTITION := (NB, ZE, PB); DEFAULT := nan | NC; END_DEFUZZIFY END_FUNCTION_BLOCK";
    let Some(FbMember::Defuzzify(s)) = members(src).into_iter().next() else {
        panic!("expected DEFUZZIFY");
    };
    let settings: Vec<Setting> = s
        .items
        .into_iter()
        .map(|i| match i {
            VarItem::Setting(s) => s,
            VarItem::Term(_) => panic!("expected only settings"),
        })
        .collect();
    assert!(
        matches!(&settings[0].value, Value::Range { lo, hi, .. } if number(lo) == -1.0 && number(hi) == 1.0)
    );
    assert!(!settings[0].colon && settings[1].colon);
    assert!(matches!(&settings[2].value, Value::List { items, .. } if items.len() == 3));
    let Value::Alternatives { items, .. } = &settings[3].value else {
        panic!("expected alternatives");
    };
    assert!(matches!(&items[0], Value::Expr(e) if number(e).is_nan()));
    assert!(matches!(&items[1], Value::Expr(Expr::Path(p)) if p.segments[0].name == "NC"));
}

#[test]
fn units_are_products_of_powers() {
    assert_eq!(unit_of("770 kg"), [("kg".to_string(), 1)]);
    assert_eq!(unit_of("20.6 kN/m"), [("kN".into(), 1), ("m".into(), -1)]);
    assert_eq!(
        unit_of("1570 N*s/m"),
        [("N".into(), 1), ("s".into(), 1), ("m".into(), -1)]
    );
    assert_eq!(unit_of("830 kg*m^2"), [("kg".into(), 1), ("m".into(), 2)]);
    assert_eq!(unit_of("0.1 1/m"), [("m".into(), -1)]);
    assert_eq!(unit_of("2 s^-1"), [("s".into(), -1)]);
    assert_eq!(number(&expr_of("256e-6 m^3")), 256e-6);
    assert!(matches!(
        expr_of("1.1 * PASSIVE"),
        Expr::Binary {
            op: BinaryOp::Mul,
            ..
        }
    ));
}

#[test]
fn arithmetic_precedence_and_associativity() {
    // 1 - 2 - 3 is (1 - 2) - 3.
    let Expr::Binary {
        op: BinaryOp::Sub,
        lhs,
        ..
    } = expr_of("1 - 2 - 3")
    else {
        panic!("expected subtraction");
    };
    assert!(matches!(
        *lhs,
        Expr::Binary {
            op: BinaryOp::Sub,
            ..
        }
    ));
    // 2 ^ 3 ^ 2 is 2 ^ (3 ^ 2).
    let Expr::Binary {
        op: BinaryOp::Pow,
        rhs,
        ..
    } = expr_of("2 ^ 3 ^ 2")
    else {
        panic!("expected a power");
    };
    assert!(matches!(
        *rhs,
        Expr::Binary {
            op: BinaryOp::Pow,
            ..
        }
    ));
    // 1 + 2 * 3 is 1 + (2 * 3).
    let Expr::Binary {
        op: BinaryOp::Add,
        rhs,
        ..
    } = expr_of("1 + 2 * 3")
    else {
        panic!("expected an addition");
    };
    assert!(matches!(
        *rhs,
        Expr::Binary {
            op: BinaryOp::Mul,
            ..
        }
    ));
    // -x is negation; -5 is a literal.
    assert!(matches!(
        expr_of("-x"),
        Expr::Unary {
            op: UnaryOp::Neg,
            ..
        }
    ));
    assert_eq!(number(&expr_of("-5")), -5.0);
    assert!(matches!(
        expr_of("a <= 2"),
        Expr::Binary {
            op: BinaryOp::Le,
            ..
        }
    ));
}

#[test]
fn data_values_tagged_calls_and_strings() {
    let Value::List { items, .. } = setting_value("(UNSPRUNG 35 kg, SPRING 20.6 kN/m)") else {
        panic!("expected a list");
    };
    assert!(matches!(&items[0], Value::Tagged { tag, .. } if tag.name == "UNSPRUNG"));
    let Value::Call { name, args, .. } =
        setting_value("FILTERED_WHITE_NOISE (GQ 256e-6 m^3, N0 0.1 1/m)")
    else {
        panic!("expected a constructor call");
    };
    assert_eq!(name.name, "FILTERED_WHITE_NOISE");
    assert_eq!(args.len(), 2);
    assert!(matches!(
        setting_value("RMS(x)"),
        Value::Expr(Expr::Call { .. })
    ));
    assert!(matches!(setting_value("\"a b\""), Value::Str { text, .. } if text == "a b"));
    assert!(matches!(setting_value("(a,)"), Value::List { items, .. } if items.len() == 1));
}

#[test]
fn statements_keep_their_words_and_bare_expressions_have_no_keyword() {
    let src = "TUNE t VARY a.b.c FROM 1000 IN (0 .. 4000); x <= 2; END_TUNE";
    let Some(Item::Data(d)) = parse(src).items.into_iter().next() else {
        panic!("expected a data block");
    };
    assert_eq!(d.kind.name, "TUNE");
    let DataItem::Statement(vary) = &d.items[0] else {
        panic!("expected a statement");
    };
    assert_eq!(vary.keyword.name, "VARY");
    assert_eq!(vary.args.len(), 5, "{:?}", vary.args);
    assert!(matches!(&vary.args[2], Value::Expr(e) if number(e) == 1000.0));
    assert!(matches!(&vary.args[4], Value::Range { .. }));
    let DataItem::Statement(bare) = &d.items[1] else {
        panic!("expected a statement");
    };
    assert_eq!(bare.keyword.name, "");
    assert!(matches!(
        &bare.args[..],
        [Value::Expr(Expr::Binary {
            op: BinaryOp::Le,
            ..
        })]
    ));
}

#[test]
fn imports_and_several_function_blocks() {
    let f = parse(
        "IMPORT \"a.fcl\"; FUNCTION_BLOCK a END_FUNCTION_BLOCK FUNCTION_BLOCK END_FUNCTION_BLOCK",
    );
    assert!(matches!(&f.items[0], Item::Import(i) if i.path == "a.fcl"));
    assert!(matches!(&f.items[2], Item::FunctionBlock(fb) if fb.name.is_none()));
}

#[test]
fn spans_point_at_the_source_text() {
    let src = "VEHICLE v  MASS := 770 kg; END_VEHICLE";
    let Some(Item::Data(d)) = parse(src).items.into_iter().next() else {
        panic!("expected a data block");
    };
    let DataItem::Setting(s) = &d.items[0] else {
        panic!("expected a setting");
    };
    assert_eq!(&src[s.span.range()], "MASS := 770 kg;");
    assert_eq!(&src[s.key.span.range()], "MASS");
    let Value::Expr(e) = &s.value else {
        panic!("expected an expression");
    };
    assert_eq!(&src[e.span().range()], "770 kg");
    assert_eq!(&src[d.span.range()], src);
}

#[test]
fn overly_deep_trees_are_rejected_not_overflowed() {
    let long_sum = format!("VEHICLE v X := {}1; END_VEHICLE", "1 + ".repeat(1100));
    let d = fcl_lang::parse(&long_sum).expect_err("too deep");
    assert_eq!(d.code, Code::Syntax);
    // A chain is no nesting: the message must not call it that.
    assert!(d.message.contains("chained"), "{}", d.message);
    let fine = format!("VEHICLE v X := {}1; END_VEHICLE", "1 + ".repeat(1000));
    assert!(fcl_lang::parse(&fine).is_ok());
    let long_rule = format!(
        "FUNCTION_BLOCK f RULEBLOCK r RULE 1 : IF {}a IS b THEN c IS d; END_RULEBLOCK END_FUNCTION_BLOCK",
        "a IS b OR ".repeat(1100)
    );
    assert_eq!(
        fcl_lang::parse(&long_rule).expect_err("too deep").code,
        Code::Syntax
    );
}
