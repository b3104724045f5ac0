//! Checker behaviour beyond the one-fixture-per-class snapshots: what is accepted, and
//! the finer points of each class.

use super::*;
use fcl_lang::diagnostic::Code;

fn codes_of(source: &str) -> Vec<Code> {
    let file = fcl_lang::parse(source).unwrap_or_else(|d| panic!("{d:?}"));
    check(&file).into_iter().map(|d| d.code).collect()
}

fn block(inputs: &str, outputs: &str, rules: &str) -> String {
    format!(
        "FUNCTION_BLOCK b
VAR_INPUT e : REAL; ec : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY e RANGE := (-1 .. 1); {inputs} END_FUZZIFY
FUZZIFY ec RANGE := (-1 .. 1); TERM N := Triangle -2 -1 0; TERM P := Triangle 0 1 2; END_FUZZIFY
DEFUZZIFY u RANGE := (-1 .. 1); {outputs} METHOD : COG; ACCU : MAX; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN; {rules} END_RULEBLOCK
END_FUNCTION_BLOCK"
    )
}

const E_TERMS: &str = "TERM N := Triangle -2 -1 0; TERM P := Triangle 0 1 2;";
const U_TERMS: &str = "TERM N := Triangle -2 -1 0; TERM P := Triangle 0 1 2;";

#[test]
fn a_complete_grid_with_or_and_not_has_no_gaps() {
    let rules = "RULE 1 : IF e IS N OR ec IS N THEN u IS P;
                 RULE 2 : IF e IS NOT N AND ec IS P THEN u IS N;";
    // `e IS P` is reached only through `NOT N`, so P is reported unused; no cell is a gap.
    assert_eq!(
        codes_of(&block(E_TERMS, U_TERMS, rules)),
        vec![Code::UnusedTerm]
    );
}

#[test]
fn an_incomplete_grid_names_the_missing_cell() {
    let rules = "RULE 1 : IF e IS N AND ec IS N THEN u IS P;
                 RULE 2 : IF e IS N AND ec IS P THEN u IS N;
                 RULE 3 : IF e IS P AND ec IS N THEN u IS N;";
    let file = fcl_lang::parse(&block(E_TERMS, U_TERMS, rules)).unwrap();
    let diags = check(&file);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0].code, Code::CoverageGap);
    assert_eq!(diags[0].message, "no rule covers e IS P AND ec IS P");
}

#[test]
fn chained_outputs_any_and_hedges_are_accepted() {
    let source = "FUNCTION_BLOCK b
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; z : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 1); TERM lo := Ramp 1 0; TERM hi := Ramp 0 1; END_FUZZIFY
DEFUZZIFY y RANGE := (0 .. 1); TERM lo := Ramp 1 0; TERM hi := Ramp 0 1; END_DEFUZZIFY
DEFUZZIFY z RANGE := (0 .. 1); TERM lo := Ramp 1 0; TERM hi := Ramp 0 1; END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS very lo THEN y IS hi;
  RULE 2 : IF x IS somewhat hi THEN y IS lo;
  RULE 3 : IF y IS hi THEN z IS lo;
  RULE 4 : IF x IS any THEN z IS hi WITH 0.25;
END_RULEBLOCK
END_FUNCTION_BLOCK";
    assert_eq!(codes_of(source), Vec::<Code>::new());
}

#[test]
fn triangle_vertices_must_be_ordered_and_weights_in_range() {
    let codes = codes_of(&block(
        "TERM N := Triangle 0 -1 1; TERM P := Trapezoid 0 1 2 3;",
        U_TERMS,
        "RULE 1 : IF e IS N THEN u IS P WITH 1.5; RULE 2 : IF e IS P THEN u IS N;",
    ));
    assert!(codes.contains(&Code::UnorderedPoints), "{codes:?}");
    assert!(codes.contains(&Code::InvalidNumber), "{codes:?}");
}

#[test]
fn shoulders_may_be_infinite_but_peaks_may_not() {
    let ok = codes_of(&block(
        "TERM N := Trapezoid -inf -inf -1 0; TERM P := Triangle 0 1 inf;",
        U_TERMS,
        "RULE 1 : IF e IS N THEN u IS P; RULE 2 : IF e IS P THEN u IS N;",
    ));
    assert!(!ok.contains(&Code::InvalidNumber), "{ok:?}");
    let bad = codes_of(&block(
        "TERM N := Gaussian inf 1; TERM P := Triangle 0 1 2;",
        U_TERMS,
        "RULE 1 : IF e IS N THEN u IS P; RULE 2 : IF e IS P THEN u IS N;",
    ));
    assert!(bad.contains(&Code::InvalidNumber), "{bad:?}");
}

#[test]
fn jfuzzylogic_cogf_is_a_weighted_average() {
    assert_eq!(
        defuzzifier("COGF"),
        Some(fcl_lang::vocab::DefuzzifierKind::WeightedAverage)
    );
    assert_eq!(
        defuzzifier("cog"),
        Some(fcl_lang::vocab::DefuzzifierKind::Centroid)
    );
    assert_eq!(defuzzifier("COGG"), None);
}
