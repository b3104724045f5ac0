//! Each defuzzifier on one-input systems whose answers can be computed by hand.

use super::build::*;
use crate::fuzzy::*;

/// `if x is all then y is <term>` with rule weight `weight`, x on [0, 1] fully `all`.
fn single(term: Term, min: f64, max: f64, defuzzifier: Defuzzifier, weight: f64) -> Engine {
    let mut r = rule(is(0, 0), vec![then(0, 0)]);
    r.weight = weight;
    Engine::new(FuzzySystem {
        name: "single".into(),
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
            min,
            max,
            vec![NamedTerm::new("t", term)],
            Some(SNorm::Maximum),
            defuzzifier,
        )],
        rule_blocks: vec![block(Some(TNorm::Minimum), vec![r])],
    })
}

fn run(engine: &mut Engine) -> f64 {
    let mut y = [0.0];
    engine.evaluate(&[0.5], &mut y);
    let mut reference = [0.0];
    engine.evaluate_reference(&[0.5], &mut reference);
    assert_eq!(y[0].to_bits(), reference[0].to_bits());
    y[0]
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} != {b}");
}

const SYMMETRIC: Term = Term::Triangle {
    a: 1.0,
    b: 2.0,
    c: 3.0,
};
const PLATEAU: Term = Term::Trapezoid {
    a: 0.0,
    b: 1.0,
    c: 3.0,
    d: 4.0,
};

#[test]
fn centroid_and_bisector_of_a_symmetric_triangle() {
    for d in [
        Defuzzifier::Centroid { resolution: 1000 },
        Defuzzifier::ExactCentroid,
    ] {
        close(run(&mut single(SYMMETRIC, 0.0, 4.0, d, 1.0)), 2.0, 1e-12);
    }
    // The bisector's two-sided sweep stops within one sample of the middle.
    let bisector = Defuzzifier::Bisector { resolution: 1000 };
    close(
        run(&mut single(SYMMETRIC, 0.0, 4.0, bisector, 1.0)),
        2.0,
        0.004,
    );
}

#[test]
fn maxima_of_a_plateau() {
    let som = Defuzzifier::SmallestOfMaximum { resolution: 400 };
    let lom = Defuzzifier::LargestOfMaximum { resolution: 400 };
    let mom = Defuzzifier::MeanOfMaximum { resolution: 400 };
    // Samples at 0.005, 0.015, ...: the plateau [1, 3] starts at 1.005, ends at 2.995.
    close(run(&mut single(PLATEAU, 0.0, 4.0, som, 1.0)), 1.005, 1e-12);
    close(run(&mut single(PLATEAU, 0.0, 4.0, lom, 1.0)), 2.995, 1e-12);
    close(run(&mut single(PLATEAU, 0.0, 4.0, mom, 1.0)), 2.0, 1e-12);
    // Clipped at 0.5 by a rule weight: the plateau becomes [1, 3] of a wider triangle.
    let wide = Term::Triangle {
        a: 0.0,
        b: 2.0,
        c: 4.0,
    };
    close(
        run(&mut single(wide.clone(), 0.0, 4.0, som, 0.5)),
        1.005,
        1e-12,
    );
    close(run(&mut single(wide, 0.0, 4.0, mom, 0.5)), 2.0, 1e-12);
}

#[test]
fn exact_centroid_of_a_clipped_right_triangle() {
    let right = Term::Triangle {
        a: 0.0,
        b: 0.0,
        c: 3.0,
    };
    let exact = Defuzzifier::ExactCentroid;
    close(
        run(&mut single(right.clone(), 0.0, 3.0, exact, 1.0)),
        1.0,
        1e-12,
    );
    // Clipped at 0.5: area 1.125, moment 1.3125.
    close(
        run(&mut single(right, 0.0, 3.0, exact, 0.5)),
        7.0 / 6.0,
        1e-12,
    );
}

#[test]
fn an_empty_aggregate_has_a_nan_centroid() {
    // A term outside the range contributes nothing: 0 / 0, as in fuzzylite.
    let outside = Term::Triangle {
        a: 5.0,
        b: 6.0,
        c: 7.0,
    };
    let d = Defuzzifier::Centroid { resolution: 100 };
    assert!(run(&mut single(outside, 0.0, 4.0, d, 1.0)).is_nan());
}

fn sugeno(defuzzifier: Defuzzifier, terms: Vec<NamedTerm>) -> f64 {
    let mut r0 = rule(is(0, 0), vec![then(0, 0)]);
    r0.weight = 0.5;
    let r1 = rule(is(0, 0), vec![then(0, 1)]);
    let mut e = Engine::new(FuzzySystem {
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
        outputs: vec![output("y", 0.0, 4.0, terms, None, defuzzifier)],
        rule_blocks: vec![block(None, vec![r0, r1])],
    });
    run(&mut e)
}

#[test]
fn weighted_average_and_sum() {
    let constants = || {
        vec![
            NamedTerm::new("one", Term::Constant { value: 1.0 }),
            NamedTerm::new("three", Term::Constant { value: 3.0 }),
        ]
    };
    let avg = Defuzzifier::WeightedAverage {
        kind: WeightedKind::Automatic,
    };
    let sum = Defuzzifier::WeightedSum {
        kind: WeightedKind::TakagiSugeno,
    };
    close(sugeno(avg, constants()), 3.5 / 1.5, 1e-12);
    close(sugeno(sum, constants()), 3.5, 1e-12);
    // Linear: 2 x + 1 at x = 0.5 is 2; both rules give 2.
    let linear = || {
        vec![
            NamedTerm::new(
                "a",
                Term::Linear {
                    coefficients: vec![2.0, 1.0],
                },
            ),
            NamedTerm::new(
                "b",
                Term::Linear {
                    coefficients: vec![2.0, 1.0],
                },
            ),
        ]
    };
    close(sugeno(avg, linear()), 2.0, 1e-12);
    // Tsukamoto: ramps inverted at w = 0.5 and 1: 0.5 and 1, weighted 0.5 and 1.
    let ramps = vec![
        NamedTerm::new(
            "a",
            Term::Ramp {
                start: 0.0,
                end: 1.0,
            },
        ),
        NamedTerm::new(
            "b",
            Term::Ramp {
                start: 0.0,
                end: 1.0,
            },
        ),
    ];
    close(sugeno(avg, ramps), (0.25 + 1.0) / 1.5, 1e-12);
}

/// Two plateaus at the maximum: `[0.5, 1]` and `[3, 3.9]`, sampled at 400 midpoints of
/// `[0, 4]` (0.005, 0.015, ...): 50 samples of mean 0.75 and 90 of mean 3.45.
fn two_plateaus() -> Term {
    Term::Discrete {
        points: vec![
            (0.0, 0.0),
            (0.5, 1.0),
            (1.0, 1.0),
            (1.5, 0.0),
            (2.5, 0.0),
            (3.0, 1.0),
            (3.9, 1.0),
            (4.0, 0.0),
        ],
    }
}

#[test]
fn pyfuzzylite_8s_mean_of_maximum_averages_every_plateau() {
    let six = Defuzzifier::MeanOfMaximum { resolution: 400 };
    let eight = Defuzzifier::MeanOfAllMaxima { resolution: 400 };
    // fuzzylite 6: the middle of the first plateau only.
    close(
        run(&mut single(two_plateaus(), 0.0, 4.0, six, 1.0)),
        0.75,
        1e-12,
    );
    // pyfuzzylite 8: (50 · 0.75 + 90 · 3.45) / 140.
    let mean = (50.0 * 0.75 + 90.0 * 3.45) / 140.0;
    close(
        run(&mut single(two_plateaus(), 0.0, 4.0, eight, 1.0)),
        mean,
        1e-12,
    );
    // One plateau: both are its middle.
    close(run(&mut single(PLATEAU, 0.0, 4.0, eight, 1.0)), 2.0, 1e-12);
}

#[test]
fn pyfuzzylite_8s_bisector_takes_the_sample_nearest_half_the_area() {
    let bisector = |resolution| Defuzzifier::NearestBisector { resolution };
    // A falling ramp on [0, 1] has half its area left of 1 - 1/√2; the nearest sample is
    // within one sample width of it.
    let ramp = Term::Triangle {
        a: 0.0,
        b: 0.0,
        c: 1.0,
    };
    let half = 1.0 - 0.5f64.sqrt();
    close(
        run(&mut single(ramp, 0.0, 1.0, bisector(1000), 1.0)),
        half,
        1e-3,
    );
    // Four samples 0.5, 1.5, 2.5, 3.5 of degrees 1, 0, 0, 1: the running share of the
    // area is 1/2 at the first three, which tie; their mean is 1.5.
    let ends = Term::Discrete {
        points: vec![
            (0.0, 1.0),
            (1.0, 1.0),
            (1.1, 0.0),
            (2.9, 0.0),
            (3.0, 1.0),
            (4.0, 1.0),
        ],
    };
    close(
        run(&mut single(ends.clone(), 0.0, 4.0, bisector(4), 1.0)),
        1.5,
        1e-12,
    );
    // fuzzylite 6's two-sided sweep on the same samples: left 0.5 (area 1), right 3.5
    // (area 1), left 1.5 and 2.5 (area still 1); (1 · 3.5 + 1 · 2.5) / 2 = 3.
    let six = Defuzzifier::Bisector { resolution: 4 };
    close(run(&mut single(ends, 0.0, 4.0, six, 1.0)), 3.0, 1e-12);
}
