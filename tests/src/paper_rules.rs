//! The paper's rule base, typed in from Chen & Zhou (2018) Table 1, checked cell by cell
//! against the rules that `models/paper-fuzzy-pid.fcl` LOWERS to (not against its text):
//! every (output, e, ec) cell must have exactly one rule, with the paper's consequent.

use std::collections::BTreeMap;

use fcl_compiler::lower::compile_source;
use fcl_runtime::fuzzy::{Antecedent, FuzzySystem, Proposition, VariableRef};

use crate::shared::workspace_root;

const TERMS: [&str; 7] = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"];

/// Table 1, dKp: rows e = NB..PB, columns ec = NB..PB.
const DKP: [[&str; 7]; 7] = [
    ["PB", "PB", "PM", "PM", "PS", "ZE", "ZE"],
    ["PB", "PB", "PM", "PS", "PS", "ZE", "NS"],
    ["PM", "PM", "PM", "PS", "ZE", "NS", "NS"],
    ["PM", "PM", "PS", "ZE", "NS", "NM", "NM"],
    ["PS", "PS", "ZE", "NS", "NS", "NM", "NM"],
    ["PS", "ZE", "NS", "NM", "NM", "NM", "NB"],
    ["ZE", "ZE", "NM", "NM", "NM", "NB", "NB"],
];

/// Table 1, dKi.
const DKI: [[&str; 7]; 7] = [
    ["NB", "NB", "NM", "NM", "NS", "ZE", "ZE"],
    ["NB", "NB", "NM", "NS", "NS", "ZE", "ZE"],
    ["NB", "NM", "NS", "NS", "ZE", "PS", "PS"],
    ["NM", "NM", "NS", "ZE", "PS", "PM", "PM"],
    ["NM", "NS", "ZE", "PS", "PS", "PM", "PM"],
    ["ZE", "ZE", "PS", "PS", "PM", "PB", "PB"],
    ["ZE", "ZE", "PS", "PM", "PM", "PB", "PB"],
];

/// Table 1, dKd.
const DKD: [[&str; 7]; 7] = [
    ["PS", "NS", "NB", "NB", "NB", "NM", "PS"],
    ["PS", "NS", "NM", "NM", "NM", "NS", "ZE"],
    ["ZE", "NS", "NM", "NM", "NS", "NS", "ZE"],
    ["ZE", "NS", "NS", "NS", "NS", "NS", "ZE"],
    ["ZE", "ZE", "ZE", "ZE", "ZE", "ZE", "ZE"],
    ["PM", "NS", "PS", "PS", "PS", "PS", "PB"],
    ["PB", "PM", "PM", "PM", "PS", "PS", "PB"],
];

fn lowered_model() -> FuzzySystem {
    let path = workspace_root().join("models/paper-fuzzy-pid.fcl");
    let source = std::fs::read_to_string(&path).expect("models/paper-fuzzy-pid.fcl");
    let compiled =
        compile_source("paper-fuzzy-pid.fcl", &source).unwrap_or_else(|d| panic!("{d:#?}"));
    compiled
        .system("corner_gains")
        .expect("FUNCTION_BLOCK corner_gains")
        .clone()
}

/// `(input, term)` of a plain proposition.
fn clause(a: &Antecedent) -> (VariableRef, usize) {
    match a {
        Antecedent::Proposition(Proposition {
            variable,
            term: Some(t),
            hedges,
        }) if hedges.is_empty() => (*variable, *t),
        other => panic!("expected `var IS term`, found {other:?}"),
    }
}

#[test]
fn lowered_rules_match_table_1_cell_by_cell() {
    let system = lowered_model();
    assert_eq!(
        system
            .inputs
            .iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>(),
        ["e", "ec"]
    );
    assert_eq!(
        system
            .outputs
            .iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>(),
        ["dKp", "dKi", "dKd"]
    );
    for var in system
        .inputs
        .iter()
        .map(|v| &v.terms)
        .chain(system.outputs.iter().map(|v| &v.terms))
    {
        assert_eq!(
            var.iter().map(|t| t.name.as_str()).collect::<Vec<_>>(),
            TERMS
        );
    }
    // (output, e term, ec term) -> consequent term name, from the lowered rules.
    let mut cells: BTreeMap<(usize, usize, usize), &str> = BTreeMap::new();
    let mut consequents = 0;
    for block in &system.rule_blocks {
        for rule in &block.rules {
            let Antecedent::And(a, b) = &rule.antecedent else {
                panic!(
                    "expected `e IS .. AND ec IS ..`, found {:?}",
                    rule.antecedent
                )
            };
            let ((va, row), (vb, col)) = (clause(a), clause(b));
            assert_eq!((va, vb), (VariableRef::Input(0), VariableRef::Input(1)));
            assert_eq!(rule.weight, 1.0);
            for c in &rule.consequents {
                consequents += 1;
                assert!(c.hedges.is_empty());
                let term = system.outputs[c.output].terms[c.term].name.as_str();
                let previous = cells.insert((c.output, row, col), term);
                assert!(
                    previous.is_none(),
                    "two rules for output {} cell ({row}, {col})",
                    c.output
                );
            }
        }
    }
    assert_eq!(consequents, 147);
    for (k, table) in [DKP, DKI, DKD].iter().enumerate() {
        for (row, cells_of_row) in table.iter().enumerate() {
            for (col, expected) in cells_of_row.iter().enumerate() {
                assert_eq!(
                    cells.get(&(k, row, col)).copied(),
                    Some(*expected),
                    "{} at e = {}, ec = {}",
                    system.outputs[k].name,
                    TERMS[row],
                    TERMS[col]
                );
            }
        }
    }
}

#[test]
fn the_paper_example_reads_as_printed() {
    // "if e is NB and ec is NB then dKp is PB, dKi is NB, dKd is PS".
    assert_eq!((DKP[0][0], DKI[0][0], DKD[0][0]), ("PB", "NB", "PS"));
    // The three cells where the paper differs from the common textbook table.
    assert_eq!((DKD[1][2], DKI[4][6], DKD[5][0]), ("NM", "PM", "PM"));
}
