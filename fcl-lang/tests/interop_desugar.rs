//! Desugaring parsed sources: rule tables become rules whose spans are the cells, and
//! partitions become terms, so that the exporters (and the checker) see plain FCL.

use fcl_lang::ast::{Condition, FbMember, File, Item, Rule, RuleBlockItem, Shape, VarItem};
use fcl_lang::interop::fll;

const SOURCE: &str = "FUNCTION_BLOCK gains
VAR_INPUT e : REAL; ec : REAL; END_VAR
VAR_OUTPUT dKi : REAL; dKd : REAL; END_VAR
FUZZIFY e RANGE := (-3 .. 3); PARTITION := (NB, ZE, PB); END_FUZZIFY
FUZZIFY ec RANGE := (-3 .. 3); PARTITION := (NB, ZE, PB); END_FUZZIFY
DEFUZZIFY dKi RANGE := (-1 .. 1); PARTITION := (NB, ZE, PB); METHOD : COG; END_DEFUZZIFY
DEFUZZIFY dKd RANGE := (0 .. 1); PARTITION := (S, M, L, XL); METHOD : COG; END_DEFUZZIFY
RULEBLOCK tables
  RULETABLE (dKi, dKd) (e \\ ec)
        NB        ZE       PB
    NB: NB/L      NB/S     ZE/XL;
    ZE: ZE/M      -/-      ZE/S;
    PB: PB/S      -/M      PB/L;
    WITH 0.5;
  END_RULETABLE
  RULE 99 : IF e IS ZE AND ec IS ZE THEN dKi IS ZE;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

fn rules(file: &File) -> Vec<&Rule> {
    let Item::FunctionBlock(fb) = &file.items[0] else {
        panic!("one function block");
    };
    fb.members
        .iter()
        .filter_map(|m| match m {
            FbMember::RuleBlock(b) => Some(&b.items),
            _ => None,
        })
        .flatten()
        .filter_map(|i| match i {
            RuleBlockItem::Rule(r) => Some(r),
            RuleBlockItem::RuleTable(_) => panic!("a table survived desugaring"),
            RuleBlockItem::Setting(_) => None,
        })
        .collect()
}

#[test]
fn rule_tables_expand_to_rules_pointing_at_their_cells() {
    let file = fcl_lang::desugar::desugar(&fcl_lang::parse(SOURCE).unwrap());
    let rules = rules(&file);
    // 9 cells, one all-empty: 8 rules from the table, then the ordinary rule.
    assert_eq!(rules.len(), 9);
    assert_eq!(rules[8].label.as_ref().map(|l| l.name.as_str()), Some("99"));
    let cells = [
        "NB/L", "NB/S", "ZE/XL", "ZE/M", "ZE/S", "PB/S", "-/M", "PB/L",
    ];
    let rows = ["NB", "NB", "NB", "ZE", "ZE", "PB", "PB", "PB"];
    let cols = ["NB", "ZE", "PB", "NB", "PB", "NB", "ZE", "PB"];
    for (i, r) in rules[..8].iter().enumerate() {
        assert_eq!(&SOURCE[r.span.range()], cells[i], "rule {i}");
        let Condition::And(row, col, _) = &r.condition else {
            panic!("rule {i}: expected row AND column");
        };
        let Condition::Is { var, term, .. } = row.as_ref() else {
            panic!("rule {i}: row proposition")
        };
        assert_eq!((var.name.as_str(), term.name.as_str()), ("e", rows[i]));
        let Condition::Is { var, term, .. } = col.as_ref() else {
            panic!("rule {i}: column proposition")
        };
        assert_eq!((var.name.as_str(), term.name.as_str()), ("ec", cols[i]));
        assert!(r.weight.is_some(), "the table's WITH applies to every rule");
        for c in &r.conclusions {
            // Each conclusion's term is the one written in the cell.
            assert_eq!(&SOURCE[c.term.span.range()], c.term.name);
        }
    }
    // `-/M`: only dKd.
    assert_eq!(rules[6].conclusions.len(), 1);
    assert_eq!(rules[6].conclusions[0].var.name, "dKd");
}

#[test]
fn partitions_expand_over_the_range_and_export() {
    let file = fcl_lang::desugar::desugar(&fcl_lang::parse(SOURCE).unwrap());
    let Item::FunctionBlock(fb) = &file.items[0] else {
        panic!("one function block");
    };
    let dkd = fb
        .members
        .iter()
        .find_map(|m| match m {
            FbMember::Defuzzify(s) if s.var.name == "dKd" => Some(s),
            _ => None,
        })
        .unwrap();
    let terms: Vec<_> = dkd
        .items
        .iter()
        .filter_map(|i| match i {
            VarItem::Term(t) => Some(t),
            VarItem::Setting(s) => {
                assert!(!s.key.segments[0].name.eq_ignore_ascii_case("PARTITION"));
                None
            }
        })
        .collect();
    assert_eq!(terms.len(), 4);
    assert!(matches!(terms[0].shape, Shape::Points(_)));
    assert!(matches!(terms[1].shape, Shape::Named { .. }));
    assert_eq!(&SOURCE[terms[2].span.range()], "L");
    let out = fll::export(&file).unwrap();
    for line in [
        "term: S Discrete 0 1 0.3333333333333333 0",
        "term: M Triangle 0 0.3333333333333333 0.6666666666666666",
        "term: L Triangle 0.3333333333333333 0.6666666666666666 1",
        "term: XL Discrete 0.6666666666666666 0 1 1",
        "rule: if e is ZE and ec is ZE then dKi is ZE",
        "rule: if e is PB and ec is ZE then dKd is M with 0.5",
    ] {
        assert!(out.contains(line), "missing `{line}` in\n{out}");
    }
}
