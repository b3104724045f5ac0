//! Engine semantics: defaults, lock-previous, ranges, NaN and infinite inputs, activation
//! methods, chained outputs, hedges in rules, validation and classification.

use super::agree::assert_outputs_agree;
use super::build::*;
use crate::evaluator::Evaluator;
use crate::fuzzy::*;

/// x on [0, 1] with LOW = Triangle(0, 0.25, 0.5) and HIGH = Triangle(0.5, 0.75, 1);
/// one Takagi-Sugeno output: LOW -> 1, HIGH -> 3.
fn two_rules(activation: Activation) -> FuzzySystem {
    let mut b = block(
        None,
        vec![
            rule(is(0, 0), vec![then(0, 0)]),
            rule(is(0, 1), vec![then(0, 1)]),
        ],
    );
    b.activation = activation;
    FuzzySystem {
        name: "two".into(),
        inputs: vec![input(
            "x",
            0.0,
            1.0,
            vec![tri("LOW", 0.0, 0.25, 0.5), tri("HIGH", 0.5, 0.75, 1.0)],
        )],
        outputs: vec![output(
            "y",
            0.0,
            4.0,
            vec![
                NamedTerm::new("one", Term::Constant { value: 1.0 }),
                NamedTerm::new("three", Term::Constant { value: 3.0 }),
            ],
            None,
            Defuzzifier::WeightedAverage {
                kind: WeightedKind::TakagiSugeno,
            },
        )],
        rule_blocks: vec![b],
    }
}

fn eval(engine: &mut Engine, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; engine.system().outputs.len()];
    engine.evaluate(x, &mut y);
    let mut reference = vec![0.0; y.len()];
    let mut twin = engine.clone();
    twin.evaluate_reference(x, &mut reference);
    assert_outputs_agree(
        engine.system(),
        &y,
        &reference,
        &format!("fast and reference paths at {x:?}"),
    );
    y
}

#[test]
fn no_rule_fired_gives_the_default() {
    let mut sys = two_rules(Activation::General);
    let mut e = Engine::new(sys.clone());
    assert!(eval(&mut e, &[0.5])[0].is_nan());
    sys.outputs[0].default = 7.0;
    let mut e = Engine::new(sys);
    assert_eq!(eval(&mut e, &[0.5]), vec![7.0]);
    assert_eq!(eval(&mut e, &[0.25]), vec![1.0]);
}

#[test]
fn lock_previous_keeps_the_last_value_until_reset() {
    let mut sys = two_rules(Activation::General);
    sys.outputs[0].lock_previous = true;
    let mut e = Engine::new(sys);
    assert!(eval(&mut e, &[0.5])[0].is_nan(), "nothing to keep yet");
    assert_eq!(eval(&mut e, &[0.75]), vec![3.0]);
    assert_eq!(eval(&mut e, &[0.5]), vec![3.0]);
    assert_eq!(eval(&mut e, &[0.5]), vec![3.0]);
    e.reset();
    assert!(eval(&mut e, &[0.5])[0].is_nan());
}

/// One engine may serve several corners only when no evaluation reads an earlier one:
/// not with `LOCK : PREVIOUS`, not with a `Function` term that reads an output; an input
/// `Function` term and chained rules (which read this evaluation's aggregate) keep it
/// stateless, and a stateless engine gives the same outputs shared as cloned.
#[test]
fn an_engine_is_stateless_unless_it_keeps_or_reads_previous_outputs() {
    use crate::fuzzy::expr::Expr;
    let sys = two_rules(Activation::General);
    let shared = Engine::new(sys.clone());
    assert!(shared.is_stateless());
    let mut locked = sys.clone();
    locked.outputs[0].lock_previous = true;
    assert!(!Engine::new(locked).is_stateless());
    let function = |expr| NamedTerm::new("f", Term::Function { expr });
    let mut reads_input = sys.clone();
    reads_input.inputs[0].terms.push(function(Expr::Input(0)));
    assert!(Engine::new(reads_input).is_stateless());
    let mut reads_output = sys.clone();
    reads_output.inputs[0]
        .terms
        .push(function(Expr::Neg(Box::new(Expr::Output(0)))));
    assert!(!Engine::new(reads_output).is_stateless());
    // Shared in one batch or called one point at a time on separate clones: the same bits.
    let points = [0.25, 0.5, 0.75, 0.1, 0.9, 0.6, 0.3, 0.5];
    let mut batch = [0.0; 8];
    let mut one = shared.boxed_clone();
    one.evaluate_batch(&points, &mut batch);
    for (x, y) in points.iter().zip(batch) {
        let mut fresh = Engine::new(sys.clone());
        let want = eval(&mut fresh, &[*x])[0];
        assert!(want.to_bits() == y.to_bits(), "at {x}: {y} != {want}");
    }
}

#[test]
fn ranges_clamp_only_when_locked() {
    let mut sys = two_rules(Activation::General);
    sys.outputs[0].lock_range = true;
    sys.outputs[0].min = 1.5;
    let mut e = Engine::new(sys.clone());
    assert_eq!(eval(&mut e, &[0.25]), vec![1.5], "output clamped");
    // Inputs beyond the range are used as given: x = 1.1 is outside HIGH, no rule fires.
    sys.outputs[0].lock_range = false;
    sys.outputs[0].min = 0.0;
    let mut e = Engine::new(sys.clone());
    assert!(eval(&mut e, &[-0.9])[0].is_nan());
    sys.inputs[0].lock_range = true;
    sys.inputs[0].terms[0] = tri("LOW", f64::NEG_INFINITY, 0.0, 0.5);
    let mut e = Engine::new(sys);
    assert_eq!(
        eval(&mut e, &[-0.9]),
        vec![1.0],
        "input clamped to 0, LOW is 1"
    );
}

#[test]
fn nan_and_infinite_inputs_have_defined_results() {
    let mut e = Engine::new(two_rules(Activation::General));
    // A NaN membership never fires a rule on its own.
    assert!(eval(&mut e, &[f64::NAN])[0].is_nan());
    assert!(eval(&mut e, &[f64::INFINITY])[0].is_nan());
    // Under min conjunction fuzzylite's min ignores the NaN operand.
    let mut p = Engine::new(paper_system(Defuzzifier::Centroid { resolution: 100 }));
    let with_nan = eval(&mut p, &[f64::NAN, 0.0]);
    assert!(with_nan.iter().all(|v| v.is_finite()), "{with_nan:?}");
    // Infinite inputs fall in the shoulders.
    let at_inf = eval(&mut p, &[f64::INFINITY, f64::NEG_INFINITY]);
    let at_edge = eval(&mut p, &[3.0, -3.0]);
    assert_eq!(at_inf, at_edge);
}

#[test]
fn activation_methods_choose_the_rules_fuzzylite_chooses() {
    let overlap = |activation| {
        let mut sys = two_rules(activation);
        sys.inputs[0].terms = vec![tri("LOW", 0.0, 0.25, 0.75), tri("HIGH", 0.25, 0.75, 1.0)];
        Engine::new(sys)
    };
    // At x = 0.375: LOW = 0.75, HIGH = 0.25.
    let x = [0.375];
    let general = (0.75 * 1.0 + 0.25 * 3.0) / 1.0;
    assert_eq!(eval(&mut overlap(Activation::General), &x), vec![general]);
    assert_eq!(
        eval(&mut overlap(Activation::Proportional), &x),
        vec![general]
    );
    let first = Activation::First {
        n: 1,
        threshold: 0.0,
    };
    assert_eq!(eval(&mut overlap(first), &x), vec![1.0]);
    let last = Activation::Last {
        n: 1,
        threshold: 0.0,
    };
    assert_eq!(eval(&mut overlap(last), &x), vec![3.0]);
    let highest = Activation::Highest {
        n: 1,
        threshold: 0.0,
    };
    assert_eq!(eval(&mut overlap(highest), &x), vec![1.0]);
    let lowest = Activation::Lowest {
        n: 1,
        threshold: 0.0,
    };
    assert_eq!(eval(&mut overlap(lowest), &x), vec![3.0]);
    let above = Activation::Threshold {
        comparison: Comparison::GreaterThan,
        value: 0.5,
    };
    assert_eq!(eval(&mut overlap(above), &x), vec![1.0]);
    let first_above = Activation::First {
        n: 2,
        threshold: 0.5,
    };
    assert_eq!(eval(&mut overlap(first_above), &x), vec![1.0]);
}

#[test]
fn hedges_and_any_in_rules() {
    let mut sys = two_rules(Activation::General);
    let Antecedent::Proposition(p) = &mut sys.rule_blocks[0].rules[0].antecedent else {
        unreachable!()
    };
    p.hedges = vec![Hedge::Very];
    let Antecedent::Proposition(q) = &mut sys.rule_blocks[0].rules[1].antecedent else {
        unreachable!()
    };
    q.hedges = vec![Hedge::Any];
    q.term = None;
    let mut e = Engine::new(sys);
    // LOW(0.125) = 0.5, very -> 0.25; any -> 1.
    assert_eq!(eval(&mut e, &[0.125]), vec![(0.25 * 1.0 + 3.0) / 1.25]);
}

#[test]
fn chained_outputs_read_the_aggregate_of_earlier_rules() {
    // SimpleDimmerChained's shape: Power from Ambient, InversePower from Power's terms.
    let terms = || {
        vec![
            tri("LOW", 0.0, 0.25, 0.5),
            tri("MEDIUM", 0.25, 0.5, 0.75),
            tri("HIGH", 0.5, 0.75, 1.0),
        ]
    };
    let on_power = |t| {
        Antecedent::Proposition(Proposition {
            variable: VariableRef::Output(0),
            term: Some(t),
            hedges: vec![],
        })
    };
    let centroid = Defuzzifier::Centroid { resolution: 200 };
    let sys = FuzzySystem {
        name: "chained".into(),
        inputs: vec![input("Ambient", 0.0, 1.0, terms())],
        outputs: vec![
            output("Power", 0.0, 1.0, terms(), Some(SNorm::Maximum), centroid),
            output(
                "InversePower",
                0.0,
                1.0,
                terms(),
                Some(SNorm::Maximum),
                centroid,
            ),
        ],
        rule_blocks: vec![block(
            Some(TNorm::Minimum),
            vec![
                rule(is(0, 0), vec![then(0, 2)]),
                rule(is(0, 1), vec![then(0, 1)]),
                rule(is(0, 2), vec![then(0, 0)]),
                rule(on_power(0), vec![then(1, 2)]),
                rule(on_power(1), vec![then(1, 1)]),
                rule(on_power(2), vec![then(1, 0)]),
            ],
        )],
    };
    let mut e = Engine::new(sys);
    let y = eval(&mut e, &[0.25]);
    // Ambient DARK = 1 -> Power HIGH = 1 -> InversePower LOW = 1.
    assert!(
        (y[0] - 0.75).abs() < 1e-9 && (y[1] - 0.25).abs() < 1e-9,
        "{y:?}"
    );
}

#[test]
fn validation_names_the_problem() {
    let mut sys = paper_system(Defuzzifier::ExactCentroid);
    assert_eq!(sys.validate(), Ok(()));
    sys.outputs[1].terms[2].term = Term::Gaussian {
        mean: 0.0,
        std_dev: 1.0,
    };
    let err = sys.validate().unwrap_err().to_string();
    assert!(
        err.contains("not piecewise linear") && err.contains("dKi"),
        "{err}"
    );
    assert!(Engine::try_new(sys).is_err());

    let mut sys = paper_system(Defuzzifier::Centroid { resolution: 100 });
    sys.rule_blocks[0].rules[3].consequents[0].term = 7;
    assert!(
        sys.validate()
            .unwrap_err()
            .to_string()
            .contains("term index 7")
    );
    let mut sys = paper_system(Defuzzifier::Centroid { resolution: 100 });
    sys.outputs[0].aggregation = None;
    assert!(
        sys.validate()
            .unwrap_err()
            .to_string()
            .contains("aggregation")
    );
    let mut sys = paper_system(Defuzzifier::Centroid { resolution: 100 });
    sys.rule_blocks[0].conjunction = None;
    assert!(
        sys.validate()
            .unwrap_err()
            .to_string()
            .contains("conjunction")
    );
    let mut sys = paper_system(Defuzzifier::Centroid { resolution: 0 });
    assert!(
        sys.validate()
            .unwrap_err()
            .to_string()
            .contains("resolution")
    );
    sys.outputs.clear();
    assert!(
        sys.validate()
            .unwrap_err()
            .to_string()
            .contains("out of range")
    );
}

#[test]
fn engine_types() {
    let centroid = Defuzzifier::Centroid { resolution: 100 };
    let mut sys = paper_system(centroid);
    assert_eq!(sys.engine_type(), EngineType::Mamdani);
    sys.rule_blocks[0].implication = Some(TNorm::AlgebraicProduct);
    assert_eq!(sys.engine_type(), EngineType::Larsen);
    assert_eq!(
        two_rules(Activation::General).engine_type(),
        EngineType::TakagiSugeno
    );
    let mut ts = two_rules(Activation::General);
    ts.outputs[0].terms = vec![
        NamedTerm::new(
            "a",
            Term::Ramp {
                start: 0.0,
                end: 1.0,
            },
        ),
        NamedTerm::new(
            "b",
            Term::Sigmoid {
                inflection: 0.5,
                slope: 3.0,
            },
        ),
    ];
    assert_eq!(ts.engine_type(), EngineType::Tsukamoto);
    ts.outputs[0].terms[0].term = Term::Triangle {
        a: 0.0,
        b: 0.5,
        c: 1.0,
    };
    assert_eq!(ts.engine_type(), EngineType::InverseTsukamoto);
    let mut hybrid = paper_system(centroid);
    hybrid.outputs[2].defuzzifier = Defuzzifier::WeightedAverage {
        kind: WeightedKind::Automatic,
    };
    assert_eq!(hybrid.engine_type(), EngineType::Hybrid);
}

#[test]
fn evaluator_clones_own_their_state() {
    let mut sys = two_rules(Activation::General);
    sys.outputs[0].lock_previous = true;
    let mut a: Box<dyn Evaluator> = Box::new(Engine::new(sys));
    assert_eq!((a.n_inputs(), a.n_outputs()), (1, 1));
    let mut y = [0.0];
    a.evaluate(&[0.75], &mut y);
    let mut b = a.boxed_clone();
    b.evaluate(&[0.25], &mut y);
    assert_eq!(y, [1.0]);
    a.evaluate(&[0.5], &mut y);
    assert_eq!(y, [3.0], "a keeps its own previous value");
}
