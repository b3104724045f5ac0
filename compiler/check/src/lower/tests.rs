//! Lowering tests: defaults and conventions on small sources, and the conformance corpus
//! (every `.fcl` in `../shared/conformance` checks without errors and lowers).

use std::path::{Path, PathBuf};

use fcl_runtime::fuzzy::{Defuzzifier, Hedge, SNorm, TNorm, Term, VariableRef};

use super::*;
use crate::render::render_plain;

fn compile(source: &str) -> Compiled {
    match compile_source("t.fcl", source) {
        Ok(c) => c,
        Err(d) => panic!("{}", render_plain("t.fcl", source, &d)),
    }
}

const JFL_STYLE: &str = "FUNCTION_BLOCK b
VAR_INPUT x : REAL; y : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY x TERM lo := (0, 1) (4, 0); TERM hi := TRIAN 2 6 10; END_FUZZIFY
FUZZIFY y TERM lo := GAUSS 2 1; TERM hi := SIGM 2 5; END_FUZZIFY
DEFUZZIFY z TERM small := (0,0) (5,1) (10,0); TERM big := GBELL 2 4 20; METHOD : COG; END_DEFUZZIFY
RULEBLOCK r
  AND : PROD;
  RULE 1 : IF x IS lo OR y IS NOT lo THEN z IS small;
  RULE 2 : IF x IS very hi AND y IS any THEN z IS big WITH 0.5;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn jfuzzylogic_style_defaults() {
    let c = compile(JFL_STYLE);
    let s = c.system("b").unwrap();
    let z = &s.outputs[0];
    // No RANGE: the universe of the terms (the bell reaches 20 + 999^(1/8) * 2).
    assert_eq!(z.min, 0.0);
    assert!((z.max - (20.0 + 999f64.powf(1.0 / 8.0) * 2.0)).abs() < 1e-12);
    assert_eq!(
        z.defuzzifier,
        Defuzzifier::Centroid {
            resolution: JFUZZYLOGIC_RESOLUTION
        }
    );
    assert_eq!(z.aggregation, Some(SNorm::UnboundedSum));
    assert!(z.default.is_nan() && !z.lock_previous);
    let y = &s.inputs[1];
    assert_eq!((y.min, y.max), (-2.0, 5.0 + 9.0 / 2.0));
    let b = &s.rule_blocks[0];
    assert_eq!(b.conjunction, Some(TNorm::AlgebraicProduct));
    assert_eq!(
        b.disjunction,
        Some(SNorm::AlgebraicSum),
        "OR is AND's De Morgan dual"
    );
    assert_eq!(b.implication, Some(TNorm::Minimum));
    assert_eq!(b.rules[1].weight, 0.5);
    let Antecedent::Or(_, right) = &b.rules[0].antecedent else {
        panic!("{:?}", b.rules[0].antecedent)
    };
    assert_eq!(
        **right,
        Antecedent::Proposition(Proposition {
            variable: VariableRef::Input(1),
            term: Some(0),
            hedges: vec![Hedge::Not]
        })
    );
    let Antecedent::And(left, any) = &b.rules[1].antecedent else {
        panic!()
    };
    assert_eq!(
        **left,
        Antecedent::Proposition(Proposition {
            variable: VariableRef::Input(0),
            term: Some(1),
            hedges: vec![Hedge::Very]
        })
    );
    assert_eq!(
        **any,
        Antecedent::Proposition(Proposition {
            variable: VariableRef::Input(1),
            term: None,
            hedges: vec![Hedge::Any]
        })
    );
    // jFuzzyLogic's gbell a b mean is fuzzylite's Bell(center, width, slope).
    assert_eq!(
        z.terms[1].term,
        Term::Bell {
            center: 20.0,
            width: 2.0,
            slope: 4.0
        }
    );
    assert_eq!(
        s.inputs[1].terms[1].term,
        Term::Sigmoid {
            inflection: 5.0,
            slope: 2.0
        }
    );
}

#[test]
fn fuzzylite_style_defaults_and_settings() {
    let c = compile(
        "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT z : REAL; w : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 1); LOCK : RANGE; TERM a := Triangle 0 0.5 1 0.8; END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 2); TERM a := Ramp 0 2; METHOD : COG; DEFAULT := nan | NC; END_DEFUZZIFY
DEFUZZIFY w RANGE := (0 .. 2); TERM k := 1.5; TERM f := Function 2 * x + z; METHOD : COGS; DEFAULT := 0; RESOLUTION := 7; END_DEFUZZIFY
RULEBLOCK OR : MAX; RULE 1 : if x is a then z is a and w is k RULE 2 : if z is a then w is f END_RULEBLOCK
END_FUNCTION_BLOCK",
    );
    let s = &c.systems[0];
    assert!(s.inputs[0].lock_range);
    assert_eq!(s.inputs[0].terms[0].height, 0.8);
    let (z, w) = (&s.outputs[0], &s.outputs[1]);
    assert_eq!(
        z.defuzzifier,
        Defuzzifier::Centroid {
            resolution: FUZZYLITE_RESOLUTION
        }
    );
    assert_eq!(z.aggregation, Some(SNorm::Maximum));
    assert!(z.default.is_nan() && z.lock_previous);
    assert_eq!(
        w.defuzzifier,
        Defuzzifier::WeightedAverage {
            kind: WeightedKind::Automatic
        }
    );
    assert_eq!(w.aggregation, None);
    assert_eq!((w.default, w.lock_previous), (0.0, false));
    assert_eq!(w.terms[0].term, Term::Constant { value: 1.5 });
    let Term::Function { expr } = &w.terms[1].term else {
        panic!()
    };
    assert_eq!(expr.eval(0.0, &[0.25], &[3.0, 0.0]), 3.5);
    assert_eq!(
        s.rule_blocks[0].conjunction,
        Some(TNorm::Minimum),
        "AND is OR's dual"
    );
    // Rule 2 reads output z: a chained proposition.
    let Antecedent::Proposition(p) = &s.rule_blocks[0].rules[1].antecedent else {
        panic!()
    };
    assert_eq!(p.variable, VariableRef::Output(0));
}

#[test]
fn unnamed_blocks_take_the_file_stem_and_errors_are_returned() {
    let ok = compile_source(
        "dir/dimmer.fcl",
        "FUNCTION_BLOCK VAR_INPUT x : REAL; END_VAR END_FUNCTION_BLOCK",
    )
    .unwrap();
    assert_eq!(ok.systems[0].name, "dimmer");
    let err = compile_source(
        "t.fcl",
        "FUNCTION_BLOCK b VAR_INPUT x : REAL; x : REAL; END_VAR END_FUNCTION_BLOCK",
    )
    .unwrap_err();
    assert_eq!(err[0].code, Code::DuplicateVariable);
    let syntax = compile_source("t.fcl", "FUNCTION_BLOCK b VAR_INPUT x REAL; END_VAR").unwrap_err();
    assert!(syntax[0].is_error());
}

#[test]
fn paper_model_lowers_to_147_single_consequent_rules() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/paper-fuzzy-pid.fcl");
    let source = std::fs::read_to_string(&path).unwrap();
    let c = compile_source("paper-fuzzy-pid.fcl", &source)
        .unwrap_or_else(|d| panic!("{}", render_plain("m", &source, &d)));
    assert!(
        c.warnings.is_empty(),
        "{}",
        render_plain("paper-fuzzy-pid.fcl", &source, &c.warnings)
    );
    let s = c.system("corner_gains").unwrap();
    assert_eq!(s.inputs.len(), 2);
    assert_eq!(s.outputs.len(), 3);
    assert!(
        s.inputs
            .iter()
            .all(|v| v.terms.len() == 7 && (v.min, v.max) == (-3.0, 3.0))
    );
    assert!(
        s.outputs
            .iter()
            .all(|o| o.terms.len() == 7 && o.default == 0.0 && (o.min, o.max) == (-1.0, 1.0))
    );
    assert_eq!(s.rule_blocks[0].rules.len(), 147);
    assert_eq!(s.validate(), Ok(()));
}

/// The conformance corpus files that cannot be lowered, with the reason's class code:
/// none since cinthia.fcl's `GAUSS meanGood stdGood` (jFuzzyLogic's on-line parameters)
/// lowers to a term whose parameters follow those inputs.
const CORPUS_EXCEPTIONS: &[(&str, Code)] = &[];

fn fcl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            fcl_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "fcl") {
            out.push(path);
        }
    }
}

fn conformance_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/conformance");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{} is missing, and CI=true", dir.display());
    }
    eprintln!("corpus test skipped: {} not found", dir.display());
    None
}

#[test]
fn every_corpus_fcl_checks_and_lowers() {
    let Some(root) = conformance_dir() else {
        return;
    };
    let mut files = Vec::new();
    fcl_files(&root, &mut files);
    assert!(files.len() >= 60, "found only {} .fcl files", files.len());
    let mut failures = Vec::new();
    for path in &files {
        let rel = path
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let source = std::fs::read_to_string(path).unwrap();
        let result = compile_source(&rel, &source);
        match (CORPUS_EXCEPTIONS.iter().find(|(f, _)| *f == rel), result) {
            (None, Ok(c)) => assert!(!c.systems.is_empty(), "{rel}: no systems"),
            (None, Err(d)) => failures.push(render_plain(&rel, &source, &d)),
            (Some((_, code)), Err(d)) => assert!(d.iter().any(|d| d.code == *code), "{rel}: {d:?}"),
            (Some(_), Ok(_)) => failures.push(format!(
                "{rel} lowers now: remove it from CORPUS_EXCEPTIONS"
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn activation_enabled_and_description_settings() {
    let c = compile(
        "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY x DESCRIPTION := \"light\"; ENABLED := FALSE; RANGE := (0 .. 1); TERM a := Ramp 0 1; END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 1); TERM a := Ramp 0 1; METHOD : COG; END_DEFUZZIFY
RULEBLOCK r ACTIVATION : Highest 2; ENABLED := FALSE; RULE 1 : IF x IS a THEN z IS a; END_RULEBLOCK
RULEBLOCK s ACTIVATION : Threshold (\">\", 0.25); RULE 1 : IF x IS a THEN z IS a; END_RULEBLOCK
END_FUNCTION_BLOCK",
    );
    let s = &c.systems[0];
    assert!(!s.inputs[0].enabled && s.outputs[0].enabled);
    assert!(!s.rule_blocks[0].enabled && s.rule_blocks[1].enabled);
    assert_eq!(
        s.rule_blocks[0].activation,
        Activation::Highest {
            n: 2,
            threshold: 0.0
        }
    );
    assert_eq!(
        s.rule_blocks[1].activation,
        Activation::Threshold {
            comparison: fcl_runtime::fuzzy::Comparison::GreaterThan,
            value: 0.25
        }
    );
}

/// A flat rule of a thousand AND'd clauses (the parser's bound is 1024 operators): checked,
/// lowered and evaluated without exhausting a test thread's stack, with the right result.
#[test]
fn a_flat_rule_of_a_thousand_clauses_checks_lowers_and_evaluates() {
    let clauses = ["x IS hi"; 1000].join(" AND ");
    let source = format!(
        "FUNCTION_BLOCK b
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 1); TERM hi := TRIAN 0 1 1; END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 1); TERM a := 0.25; METHOD : COGS; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r
  AND : MIN;
  RULE 1 : IF {clauses} THEN z IS a;
END_RULEBLOCK
END_FUNCTION_BLOCK
"
    );
    let compiled = compile(&source);
    let mut engine = fcl_runtime::fuzzy::Engine::new(compiled.systems[0].clone());
    let mut out = [0.0];
    engine.evaluate(&[0.5], &mut out);
    assert_eq!(out[0], 0.25);
}

/// The widest range the checker allows (ends at ±1e150, see `check/degenerate.rs`) still
/// gives finite centroids: the sums of x·µ·dx stay far below f64's limit.
#[test]
fn the_widest_allowed_range_gives_finite_centroids() {
    let source = "FUNCTION_BLOCK b
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 1); TERM lo := TRIAN 0 0 1; TERM hi := TRIAN 0 1 1; END_FUZZIFY
DEFUZZIFY z
  RANGE := (-1e150 .. 1e150);
  TERM neg := TRIAN -1e150 -1e150 0;
  TERM pos := TRIAN 0 1e150 1e150;
  METHOD : COG;
END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS lo THEN z IS neg;
  RULE 2 : IF x IS hi THEN z IS pos;
END_RULEBLOCK
END_FUNCTION_BLOCK
";
    let compiled = compile(source);
    let mut engine = fcl_runtime::fuzzy::Engine::new(compiled.systems[0].clone());
    let mut out = [0.0];
    for (x, sign) in [(0.1, -1.0), (0.9, 1.0)] {
        engine.evaluate(&[x], &mut out);
        assert!(out[0].is_finite(), "x = {x}: {}", out[0]);
        assert_eq!(out[0].signum(), sign, "x = {x}: {}", out[0]);
        assert!(out[0].abs() > 1e148, "x = {x}: {}", out[0]);
    }
    let too_wide = source.replace("(-1e150 .. 1e150)", "(-1e151 .. 1e151)");
    let diags = compile_source("t.fcl", &too_wide).unwrap_err();
    assert!(
        diags
            .iter()
            .any(|d| d.code == fcl_lang::diagnostic::Code::RangeTooWide),
        "{diags:?}"
    );
}
