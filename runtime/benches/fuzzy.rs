//! Cost of one evaluation of the paper's controller (2 inputs, 3 outputs, 49 rules,
//! min/max/min), all three outputs, by the exact engine.
//!
//! The system is built by hand here, as the compiler would lower it. Inputs cycle through
//! 1024 seeded random points of [-3, 3]², so that the figure is an average over the input
//! space rather than one lucky branch pattern.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fcl_runtime::fuzzy::{
    Activation, Antecedent, Consequent, Defuzzifier, Engine, FuzzySystem, InputVariable, NamedTerm,
    OutputVariable, Proposition, Rule, RuleBlock, SNorm, TNorm, Term, VariableRef, WeightedKind,
};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Seven evenly spaced triangles on `[lo, hi]`, shoulders at both ends (NB .. PB).
fn seven_terms(lo: f64, hi: f64) -> Vec<NamedTerm> {
    let step = (hi - lo) / 6.0;
    ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let b = lo + k as f64 * step;
            let a = if k == 0 { f64::NEG_INFINITY } else { b - step };
            let c = if k == 6 { f64::INFINITY } else { b + step };
            NamedTerm::new(*name, Term::Triangle { a, b, c })
        })
        .collect()
}

/// Table 1 of Chen & Zhou (2018): `TABLE[output][e][ec]`, terms 0..6 = NB..PB.
const TABLE: [[[usize; 7]; 7]; 3] = [
    [
        [6, 6, 5, 5, 4, 3, 3],
        [6, 6, 5, 4, 4, 3, 2],
        [5, 5, 5, 4, 3, 2, 2],
        [5, 5, 4, 3, 2, 1, 1],
        [4, 4, 3, 2, 2, 1, 1],
        [4, 3, 2, 1, 1, 1, 0],
        [3, 3, 1, 1, 1, 0, 0],
    ],
    [
        [0, 0, 1, 1, 2, 3, 3],
        [0, 0, 1, 2, 2, 3, 3],
        [0, 1, 2, 2, 3, 4, 4],
        [1, 1, 2, 3, 4, 5, 5],
        [1, 2, 3, 4, 4, 5, 5],
        [3, 3, 4, 4, 5, 6, 6],
        [3, 3, 4, 5, 5, 6, 6],
    ],
    [
        [4, 2, 0, 0, 0, 1, 4],
        [4, 2, 1, 1, 1, 2, 3],
        [3, 2, 1, 1, 2, 2, 3],
        [3, 2, 2, 2, 2, 2, 3],
        [3, 3, 3, 3, 3, 3, 3],
        [5, 2, 4, 4, 4, 4, 6],
        [6, 5, 5, 5, 4, 4, 6],
    ],
];

fn paper_system(defuzzifier: Defuzzifier) -> FuzzySystem {
    let input = |name: &str| InputVariable {
        name: name.into(),
        min: -3.0,
        max: 3.0,
        enabled: true,
        lock_range: false,
        terms: seven_terms(-3.0, 3.0),
    };
    let output = |name: &str| OutputVariable {
        name: name.into(),
        min: -1.0,
        max: 1.0,
        enabled: true,
        lock_range: false,
        terms: seven_terms(-1.0, 1.0),
        aggregation: Some(SNorm::Maximum),
        defuzzifier,
        default: f64::NAN,
        lock_previous: false,
    };
    let is = |variable, term| {
        Box::new(Antecedent::Proposition(Proposition {
            variable: VariableRef::Input(variable),
            term: Some(term),
            hedges: vec![],
        }))
    };
    let rules = (0..49)
        .map(|k| {
            let (e, ec) = (k / 7, k % 7);
            Rule {
                antecedent: Antecedent::And(is(0, e), is(1, ec)),
                consequents: (0..3)
                    .map(|o| Consequent {
                        output: o,
                        term: TABLE[o][e][ec],
                        hedges: vec![],
                    })
                    .collect(),
                weight: 1.0,
                enabled: true,
            }
        })
        .collect();
    FuzzySystem {
        name: "paper".into(),
        inputs: vec![input("e"), input("ec")],
        outputs: vec![output("dKp"), output("dKi"), output("dKd")],
        rule_blocks: vec![RuleBlock {
            name: "gains".into(),
            enabled: true,
            conjunction: Some(TNorm::Minimum),
            disjunction: Some(SNorm::Maximum),
            implication: Some(TNorm::Minimum),
            activation: Activation::General,
            rules,
        }],
    }
}

fn inputs() -> Vec<[f64; 2]> {
    let mut rng = Pcg64Mcg::seed_from_u64(2018);
    (0..1024)
        .map(|_| {
            [
                rng.random::<f64>() * 6.0 - 3.0,
                rng.random::<f64>() * 6.0 - 3.0,
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let points = inputs();
    let mut group = c.benchmark_group("paper controller, 3 outputs");
    let cases = [
        (
            "centroid 100, fast path",
            Defuzzifier::Centroid { resolution: 100 },
            true,
        ),
        (
            "centroid 100, reference path",
            Defuzzifier::Centroid { resolution: 100 },
            false,
        ),
        ("exact centroid", Defuzzifier::ExactCentroid, true),
        (
            "weighted average (rule phase only)",
            Defuzzifier::WeightedAverage {
                kind: WeightedKind::Tsukamoto,
            },
            true,
        ),
    ];
    for (name, defuzzifier, fast) in cases {
        let mut engine = Engine::new(paper_system(defuzzifier));
        let mut out = [0.0; 3];
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                let x = &points[k & 1023];
                k += 1;
                if fast {
                    engine.evaluate(black_box(x), &mut out);
                } else {
                    engine.evaluate_reference(black_box(x), &mut out);
                }
                black_box(out)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
