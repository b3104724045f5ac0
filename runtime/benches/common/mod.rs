//! The paper's fuzzy gain scheduler (models/paper-fuzzy-pid.fcl), built by hand as the
//! compiler lowers it, so that the runtime's benches need not depend on the compiler.
//! Shared by the `fuzzy` and `sim` benches.

use fcl_runtime::control::PAPER2018_RULE_TABLE;
use fcl_runtime::fuzzy::{
    Activation, Antecedent, Consequent, Defuzzifier, FuzzySystem, InputVariable, NamedTerm,
    OutputVariable, Proposition, Rule, RuleBlock, SNorm, TNorm, Term, VariableRef,
};

/// Seven evenly spaced terms on `[lo, hi]` (NB .. PB) as `PARTITION` lowers them:
/// triangles inside, two-point (`Discrete`) shoulders at both ends.
fn seven_terms(lo: f64, hi: f64) -> Vec<NamedTerm> {
    let step = (hi - lo) / 6.0;
    let peak = |k: usize| if k == 6 { hi } else { lo + k as f64 * step };
    ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let term = match k {
                0 => Term::Discrete {
                    points: vec![(lo, 1.0), (peak(1), 0.0)],
                },
                6 => Term::Discrete {
                    points: vec![(peak(5), 0.0), (hi, 1.0)],
                },
                _ => Term::Triangle {
                    a: peak(k - 1),
                    b: peak(k),
                    c: peak(k + 1),
                },
            };
            NamedTerm::new(*name, term)
        })
        .collect()
}

/// The three-output system of Table 1 (49 cells per output) with the given defuzzifier
/// on every output: min/min/max, seven-term partitions on [-3, 3] and [-1, 1]. A test
/// (tests/src/paper.rs) checks that it evaluates to the same bits as the lowered model.
pub fn paper_system(defuzzifier: Defuzzifier) -> FuzzySystem {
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
        default: 0.0,
        lock_previous: false,
    };
    let is = |variable, term| {
        Box::new(Antecedent::Proposition(Proposition {
            variable: VariableRef::Input(variable),
            term: Some(term),
            hedges: vec![],
        }))
    };
    // Three RULETABLEs, one per output, each row by row: 147 single-consequent rules, as
    // the desugaring writes them.
    let rules = (0..3 * 49)
        .map(|k| {
            let (o, e, ec) = (k / 49, k % 49 / 7, k % 7);
            Rule {
                antecedent: Antecedent::And(is(0, e), is(1, ec)),
                consequents: vec![Consequent {
                    output: o,
                    term: PAPER2018_RULE_TABLE[o][e][ec],
                    hedges: vec![],
                }],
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
