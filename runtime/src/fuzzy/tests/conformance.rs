//! A few fuzzylite examples built by hand, checked row by row against the outputs
//! fuzzylite 6.0 wrote (`../shared/conformance`). The full corpus runs in the
//! integration tests through the compiler; these pin the engine's semantics on its own.

use super::build::*;
use crate::fuzzy::expr::{BinaryOp, Expr, Function1};
use crate::fuzzy::*;
use std::path::PathBuf;

/// The `.fld` file, or `None` (with a notice) when `../shared` is absent outside CI.
fn fld(relative: &str) -> Option<Vec<Vec<f64>>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let shared = root.parent()?.parent()?.join("shared");
    if !shared.is_dir() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "../shared is missing under CI=true"
        );
        eprintln!(
            "notice: {} missing, conformance check skipped",
            shared.display()
        );
        return None;
    }
    let text = std::fs::read_to_string(shared.join("conformance/fuzzylite").join(relative))
        .expect("conformance file is readable");
    Some(
        text.lines()
            .skip(1)
            .map(|l| l.split(' ').map(|v| v.parse().expect("number")).collect())
            .collect(),
    )
}

/// Runs `engine` over the rows in order (inputs rebuilt from the grid, as fuzzylite
/// wrote them) and compares every output to 9 decimals.
fn check(engine: &mut Engine, rows: &[Vec<f64>]) {
    let n_in = engine.system().inputs.len();
    assert_eq!(n_in, 1, "single-input grids only");
    let v = &engine.system().inputs[0];
    let (min, max) = (v.min, v.max);
    let mut y = vec![0.0; engine.system().outputs.len()];
    for (j, row) in rows.iter().enumerate() {
        let x = min + j as f64 * (max - min) / (rows.len() - 1) as f64;
        assert!((x - row[0]).abs() < 1e-9, "grid row {j}");
        engine.evaluate(&[x], &mut y);
        for (o, (&ours, &theirs)) in y.iter().zip(&row[1..]).enumerate() {
            let same = (ours.is_nan() && theirs.is_nan()) || (ours - theirs).abs() <= 1e-9;
            assert!(
                same,
                "row {j} (x = {x}) output {o}: ours {ours}, fuzzylite {theirs}"
            );
        }
    }
}

fn dimmer_terms() -> Vec<NamedTerm> {
    vec![
        tri("LOW", 0.0, 0.25, 0.5),
        tri("MEDIUM", 0.25, 0.5, 0.75),
        tri("HIGH", 0.5, 0.75, 1.0),
    ]
}

fn none_block(implication: Option<TNorm>, rules: Vec<Rule>) -> RuleBlock {
    RuleBlock {
        conjunction: None,
        disjunction: None,
        ..block(implication, rules)
    }
}

#[test]
fn mamdani_simple_dimmer() {
    let Some(rows) = fld("mamdani/SimpleDimmer.fld") else {
        return;
    };
    let centroid = Defuzzifier::Centroid { resolution: 200 };
    let mut engine = Engine::new(FuzzySystem {
        name: "SimpleDimmer".into(),
        inputs: vec![input("Ambient", 0.0, 1.0, dimmer_terms())],
        outputs: vec![output(
            "Power",
            0.0,
            1.0,
            dimmer_terms(),
            Some(SNorm::Maximum),
            centroid,
        )],
        rule_blocks: vec![none_block(
            Some(TNorm::Minimum),
            vec![
                rule(is(0, 0), vec![then(0, 2)]),
                rule(is(0, 1), vec![then(0, 1)]),
                rule(is(0, 2), vec![then(0, 0)]),
            ],
        )],
    });
    check(&mut engine, &rows);
}

#[test]
fn tsukamoto_as_fuzzylite_6_computes_it() {
    let Some(rows) = fld("tsukamoto-v6.0/tsukamoto.fld") else {
        return;
    };
    let bell = |n: &str, c| {
        NamedTerm::new(
            n,
            Term::Bell {
                center: c,
                width: 5.0,
                slope: 3.0,
            },
        )
    };
    let automatic = Defuzzifier::WeightedAverage {
        kind: WeightedKind::Automatic,
    };
    let out = |n: &str, min, terms| output(n, min, 1.0, terms, None, automatic);
    let t = |n: &str, term| NamedTerm::new(n, term);
    let ramp = |start, end| Term::Ramp { start, end };
    let sig = |inflection, slope| Term::Sigmoid { inflection, slope };
    let concave = |inflection, end| Term::Concave { inflection, end };
    let outputs = vec![
        out(
            "Ramps",
            0.0,
            vec![
                t("b", ramp(0.6, 0.4)),
                t("a", ramp(0.0, 0.25)),
                t("c", ramp(0.7, 1.0)),
            ],
        ),
        out(
            "Sigmoids",
            0.02,
            vec![
                t("b", sig(0.5, -30.0)),
                t("a", sig(0.13, 30.0)),
                t("c", sig(0.83, 30.0)),
            ],
        ),
        out(
            "ZSShapes",
            0.0,
            vec![
                t(
                    "b",
                    Term::ZShape {
                        start: 0.3,
                        end: 0.6,
                    },
                ),
                t(
                    "a",
                    Term::SShape {
                        start: 0.0,
                        end: 0.25,
                    },
                ),
                t(
                    "c",
                    Term::SShape {
                        start: 0.7,
                        end: 1.0,
                    },
                ),
            ],
        ),
        out(
            "Concaves",
            0.0,
            vec![
                t("b", concave(0.5, 0.4)),
                t("a", concave(0.24, 0.25)),
                t("c", concave(0.9, 1.0)),
            ],
        ),
    ];
    // small -> a, medium -> b, large -> c (term indices a = 1, b = 0, c = 2).
    let rules = [(0, 1), (1, 0), (2, 2)]
        .into_iter()
        .map(|(i, o)| rule(is(0, i), (0..4).map(|v| then(v, o)).collect()))
        .collect();
    let mut engine = Engine::new(FuzzySystem {
        name: "tsukamoto".into(),
        inputs: vec![input(
            "X",
            -10.0,
            10.0,
            vec![
                bell("small", -10.0),
                bell("medium", 0.0),
                bell("large", 10.0),
            ],
        )],
        outputs,
        rule_blocks: vec![none_block(None, rules)],
    });
    assert_eq!(engine.system().engine_type(), EngineType::Tsukamoto);
    check(&mut engine, &rows);
}

#[test]
fn takagi_sugeno_approximation_with_functions_and_lock_previous() {
    let Some(rows) = fld("takagi-sugeno/approximation.fld") else {
        return;
    };
    let near = (1..=9)
        .map(|k| {
            tri(
                &format!("NEAR_{k}"),
                k as f64 - 1.0,
                k as f64,
                k as f64 + 1.0,
            )
        })
        .collect();
    let constants = [0.84, 0.45, 0.04, -0.18, -0.19, -0.04, 0.09, 0.12, 0.04];
    let ts = Defuzzifier::WeightedAverage {
        kind: WeightedKind::TakagiSugeno,
    };
    let automatic = Defuzzifier::WeightedAverage {
        kind: WeightedKind::Automatic,
    };
    let mut fx = output(
        "outputFx",
        -1.0,
        1.0,
        constants
            .iter()
            .enumerate()
            .map(|(k, &value)| NamedTerm::new(format!("f{}", k + 1), Term::Constant { value }))
            .collect(),
        None,
        ts,
    );
    fx.lock_previous = true;
    let sin_x_over_x = Expr::Binary(
        BinaryOp::Div,
        Box::new(Expr::Call1(Function1::Sin, Box::new(Expr::Input(0)))),
        Box::new(Expr::Input(0)),
    );
    let mut true_fx = output(
        "trueFx",
        -1.0,
        1.0,
        vec![NamedTerm::new("fx", Term::Function { expr: sin_x_over_x })],
        None,
        automatic,
    );
    true_fx.lock_previous = true;
    let diff = Expr::Call1(
        Function1::Abs,
        Box::new(Expr::Binary(
            BinaryOp::Sub,
            Box::new(Expr::Output(0)),
            Box::new(Expr::Output(1)),
        )),
    );
    let diff_fx = output(
        "diffFx",
        -1.0,
        1.0,
        vec![NamedTerm::new("diff", Term::Function { expr: diff })],
        None,
        automatic,
    );
    let mut rules: Vec<Rule> = (0..9).map(|k| rule(is(0, k), vec![then(0, k)])).collect();
    let any = Antecedent::Proposition(Proposition {
        variable: VariableRef::Input(0),
        term: None,
        hedges: vec![Hedge::Any],
    });
    rules.push(rule(any, vec![then(1, 0), then(2, 0)]));
    let mut engine = Engine::new(FuzzySystem {
        name: "approximation".into(),
        inputs: vec![input("inputX", 0.0, 10.0, near)],
        outputs: vec![fx, true_fx, diff_fx],
        rule_blocks: vec![none_block(None, rules)],
    });
    check(&mut engine, &rows);
}
