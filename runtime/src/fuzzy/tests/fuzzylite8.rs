//! pyfuzzylite 8's rules where they differ from fuzzylite 6's, at points worked by hand
//! from its sources (term.py, defuzzifier.py, activation.py), and jFuzzyLogic's
//! parameters that follow inputs.

use super::build::*;
use crate::fuzzy::*;

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

/// pyfuzzylite 8's `tsukamoto`: each inversion gives back the point whose membership,
/// height included, is the degree.
#[test]
fn pyfuzzylite_8s_tsukamoto_inversions() {
    let with_height = |term: Term, h: f64| {
        let mut t = NamedTerm::new("t", term);
        t.height = h;
        t
    };
    let cases = [
        // s + (e - s) y / h: 0.25 of a half-height ramp is its middle.
        (
            with_height(
                Term::Ramp {
                    start: 0.0,
                    end: 1.0,
                },
                0.5,
            ),
            0.25,
            0.5,
        ),
        // h (i - e) / y + 2e - i: 0.1 / 0.5 + 0.8 - 0.5.
        (
            with_height(
                Term::Concave {
                    inflection: 0.5,
                    end: 0.4,
                },
                1.0,
            ),
            0.5,
            0.5,
        ),
        // y <= h/2: s + (e - s) sqrt(y / 2h) = sqrt(0.0625); 2 · 0.25² = 0.125.
        (
            with_height(
                Term::SShape {
                    start: 0.0,
                    end: 1.0,
                },
                1.0,
            ),
            0.125,
            0.25,
        ),
        // y <= h/2: e - (e - s) sqrt(y / 2h) = 0.75; 2 (0.75 - 1)² = 0.125.
        (
            with_height(
                Term::ZShape {
                    start: 0.0,
                    end: 1.0,
                },
                1.0,
            ),
            0.125,
            0.75,
        ),
        // y > h/2: e - (e - s) sqrt((h - y) / 2h) = 1 - 0.25.
        (
            with_height(
                Term::SShape {
                    start: 0.0,
                    end: 1.0,
                },
                1.0,
            ),
            0.875,
            0.75,
        ),
        // i + ln(h / y - 1) / -s: the inflection at half the height.
        (
            with_height(
                Term::Sigmoid {
                    inflection: 0.5,
                    slope: 10.0,
                },
                0.8,
            ),
            0.4,
            0.5,
        ),
    ];
    for (term, y, x) in cases {
        close(term.tsukamoto_fuzzylite8(y), x);
        close(term.membership(x, TermContext::EMPTY), y);
    }
    // A non-monotonic term has no inversion: pyfuzzylite raises, here NaN.
    assert!(tri("t", 0.0, 0.5, 1.0).tsukamoto_fuzzylite8(0.5).is_nan());
    // fuzzylite 6 divides Concave by membership(degree) instead, a different point: at
    // 0.25, membership(0.25) = 1 (left of `end`), so 0.1 / 1 + 0.3 = 0.4, where
    // pyfuzzylite 8's 0.1 / 0.25 + 0.3 = 0.7 is the true inverse (0.1 / 0.4 = 0.25).
    let concave = with_height(
        Term::Concave {
            inflection: 0.5,
            end: 0.4,
        },
        1.0,
    );
    close(concave.tsukamoto(0.25, 0.0, 1.0, TermContext::EMPTY), 0.4);
    close(concave.tsukamoto_fuzzylite8(0.25), 0.7);
    close(concave.membership(0.7, TermContext::EMPTY), 0.25);
}

/// `x` all true; `y` has Constant terms p = 1 and q = 0; rules 1 and 2 write p at 0.5
/// and 0.25 (rule weights), rule 3 writes q at 0.5.
fn takagi_sugeno(defuzzifier: Defuzzifier, aggregation: Option<SNorm>) -> Engine {
    let weighted = |weight: f64, term: usize| {
        let mut r = rule(is(0, 0), vec![then(0, term)]);
        r.weight = weight;
        r
    };
    Engine::new(FuzzySystem {
        name: "ts".into(),
        inputs: vec![input(
            "x",
            0.0,
            1.0,
            vec![NamedTerm::new(
                "all",
                Term::Rectangle {
                    start: 0.0,
                    end: 1.0,
                },
            )],
        )],
        outputs: vec![output(
            "y",
            0.0,
            1.0,
            vec![
                NamedTerm::new("p", Term::Constant { value: 1.0 }),
                NamedTerm::new("q", Term::Constant { value: 0.0 }),
            ],
            aggregation,
            defuzzifier,
        )],
        rule_blocks: vec![block(
            None,
            vec![weighted(0.5, 0), weighted(0.25, 0), weighted(0.5, 1)],
        )],
    })
}

fn run(engine: &mut Engine) -> f64 {
    let (mut y, mut reference) = ([0.0], [0.0]);
    engine.evaluate(&[0.5], &mut y);
    engine.evaluate_reference(&[0.5], &mut reference);
    assert_eq!(y[0].to_bits(), reference[0].to_bits());
    y[0]
}

#[test]
fn pyfuzzylite_8s_weighted_defuzzifiers_group_a_terms_activations() {
    let kind = WeightedKind::Automatic;
    // fuzzylite 6: each activation apart, (0.5 + 0.25) / 1.25.
    let six = Defuzzifier::WeightedAverage { kind };
    close(run(&mut takagi_sugeno(six, Some(SNorm::Maximum))), 0.6);
    // pyfuzzylite 8 groups p's activations by the aggregation: max(0.5, 0.25) = 0.5, so
    // 0.5 / (0.5 + 0.5); without an aggregation they add up, 0.75 / 1.25.
    let eight = Defuzzifier::GroupedWeightedAverage { kind };
    close(run(&mut takagi_sugeno(eight, Some(SNorm::Maximum))), 0.5);
    close(run(&mut takagi_sugeno(eight, None)), 0.6);
    // The sum: 0.5 · 1 + 0.5 · 0.
    let sum = Defuzzifier::GroupedWeightedSum { kind };
    close(run(&mut takagi_sugeno(sum, Some(SNorm::Maximum))), 0.5);
}

/// `GAUSS m s` on `x` with `m` and `s` inputs: jFuzzyLogic's Gaussian
/// `exp(-(x - m)² / 2s²)` at the inputs' values of each evaluation.
#[test]
fn parameters_that_follow_inputs_are_read_at_every_evaluation() {
    let mut good = NamedTerm::new(
        "good",
        Term::Gaussian {
            mean: f64::NAN,
            std_dev: f64::NAN,
        },
    );
    good.variable_parameters = vec![
        VariableParameter {
            slot: ParameterSlot::Shape(0),
            input: 0,
            scale: 1.0,
        },
        VariableParameter {
            slot: ParameterSlot::Shape(1),
            input: 1,
            scale: 1.0,
        },
    ];
    assert_eq!(
        good.zero_outside(),
        (f64::NEG_INFINITY, f64::INFINITY),
        "no fixed support"
    );
    let any = || vec![tri("any", -100.0, 0.0, 100.0)];
    let system = FuzzySystem {
        name: "online".into(),
        inputs: vec![
            input("m", -10.0, 10.0, any()),
            input("s", 0.0, 10.0, any()),
            input("x", -10.0, 10.0, vec![good]),
        ],
        outputs: vec![output(
            "y",
            0.0,
            1.0,
            vec![
                NamedTerm::new("one", Term::Constant { value: 1.0 }),
                NamedTerm::new("zero", Term::Constant { value: 0.0 }),
            ],
            None,
            Defuzzifier::WeightedAverage {
                kind: WeightedKind::TakagiSugeno,
            },
        )],
        // y = the degree of `x is good` (COGS of 1 under it and 0 under its complement).
        rule_blocks: vec![block(
            None,
            vec![
                rule(is(2, 0), vec![then(0, 0)]),
                rule(Antecedent::Not(Box::new(is(2, 0))), vec![then(0, 1)]),
            ],
        )],
    };
    assert_eq!(system.validate(), Ok(()));
    let mut engine = Engine::new(system.clone());
    for (m, s, x, want) in [
        (4.0, 2.0, 6.0, (-0.5f64).exp()),
        (6.0, 2.0, 6.0, 1.0),
        (4.0, 1.0, 6.0, (-2.0f64).exp()),
    ] {
        let (mut y, mut reference) = ([0.0], [0.0]);
        engine.evaluate(&[m, s, x], &mut y);
        engine.evaluate_reference(&[m, s, x], &mut reference);
        close(y[0], want);
        assert_eq!(y[0].to_bits(), reference[0].to_bits());
    }
    // A slot the shape lacks, an input that does not exist, or an output term reading one
    // is refused when the engine is built.
    let mut bad = system.clone();
    bad.inputs[2].terms[0].variable_parameters[0].slot = ParameterSlot::Shape(2);
    assert!(matches!(
        bad.validate(),
        Err(SystemError::VariableParameter { .. })
    ));
    let mut bad = system.clone();
    bad.inputs[2].terms[0].variable_parameters[0].input = 3;
    assert!(matches!(
        bad.validate(),
        Err(SystemError::VariableParameter { .. })
    ));
    let mut bad = system;
    bad.outputs[0].terms[0].variable_parameters = vec![VariableParameter {
        slot: ParameterSlot::Height,
        input: 0,
        scale: 1.0,
    }];
    assert!(matches!(
        bad.validate(),
        Err(SystemError::VariableParameter { .. })
    ));
}
