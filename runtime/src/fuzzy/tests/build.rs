//! Small builders for hand-written test systems, and the paper's controller.

use crate::fuzzy::*;

pub fn tri(name: &str, a: f64, b: f64, c: f64) -> NamedTerm {
    NamedTerm::new(name, Term::Triangle { a, b, c })
}

pub fn input(name: &str, min: f64, max: f64, terms: Vec<NamedTerm>) -> InputVariable {
    InputVariable {
        name: name.into(),
        min,
        max,
        enabled: true,
        lock_range: false,
        terms,
    }
}

pub fn output(
    name: &str,
    min: f64,
    max: f64,
    terms: Vec<NamedTerm>,
    aggregation: Option<SNorm>,
    defuzzifier: Defuzzifier,
) -> OutputVariable {
    OutputVariable {
        name: name.into(),
        min,
        max,
        enabled: true,
        lock_range: false,
        terms,
        aggregation,
        defuzzifier,
        default: f64::NAN,
        lock_previous: false,
    }
}

pub fn is(input: usize, term: usize) -> Antecedent {
    Antecedent::Proposition(Proposition {
        variable: VariableRef::Input(input),
        term: Some(term),
        hedges: vec![],
    })
}

pub fn and(a: Antecedent, b: Antecedent) -> Antecedent {
    Antecedent::And(Box::new(a), Box::new(b))
}

pub fn then(output: usize, term: usize) -> Consequent {
    Consequent {
        output,
        term,
        hedges: vec![],
    }
}

pub fn rule(antecedent: Antecedent, consequents: Vec<Consequent>) -> Rule {
    Rule {
        antecedent,
        consequents,
        weight: 1.0,
        enabled: true,
    }
}

pub fn block(implication: Option<TNorm>, rules: Vec<Rule>) -> RuleBlock {
    RuleBlock {
        name: String::new(),
        enabled: true,
        conjunction: Some(TNorm::Minimum),
        disjunction: Some(SNorm::Maximum),
        implication,
        activation: Activation::General,
        rules,
    }
}

/// Seven evenly spaced triangles on `[lo, hi]`, shoulders at both ends.
pub fn seven_terms(lo: f64, hi: f64) -> Vec<NamedTerm> {
    const NAMES: [&str; 7] = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"];
    let step = (hi - lo) / 6.0;
    (0..7)
        .map(|k| {
            let b = lo + k as f64 * step;
            let a = if k == 0 { f64::NEG_INFINITY } else { b - step };
            let c = if k == 6 { f64::INFINITY } else { b + step };
            tri(NAMES[k], a, b, c)
        })
        .collect()
}

/// The paper's fuzzy-PID gain scheduler: (e, ec) on [-3, 3] -> (dKp, dKi, dKd) on
/// [-1, 1], 49 rules, min/max/min.
pub fn paper_system(defuzzifier: Defuzzifier) -> FuzzySystem {
    let outputs = ["dKp", "dKi", "dKd"]
        .iter()
        .map(|n| {
            output(
                n,
                -1.0,
                1.0,
                seven_terms(-1.0, 1.0),
                Some(SNorm::Maximum),
                defuzzifier,
            )
        })
        .collect();
    let rules = (0..49)
        .map(|k| {
            let (e, ec) = (k / 7, k % 7);
            rule(
                and(is(0, e), is(1, ec)),
                crate::control::PAPER2018_RULE_TABLE
                    .iter()
                    .enumerate()
                    .map(|(o, t)| then(o, t[e][ec]))
                    .collect(),
            )
        })
        .collect();
    FuzzySystem {
        name: "paper".into(),
        inputs: vec![
            input("e", -3.0, 3.0, seven_terms(-3.0, 3.0)),
            input("ec", -3.0, 3.0, seven_terms(-3.0, 3.0)),
        ],
        outputs,
        rule_blocks: vec![block(Some(TNorm::Minimum), rules)],
    }
}

/// Seven terms on `[lo, hi]` as `PARTITION` lowers them (runtime/benches/common): shared
/// peaks, triangles inside, two-point shoulders.
pub fn partition_terms(lo: f64, hi: f64) -> Vec<NamedTerm> {
    let step = (hi - lo) / 6.0;
    let peak = |k: usize| if k == 6 { hi } else { lo + k as f64 * step };
    (0..7)
        .map(|k| {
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
            NamedTerm::new(["NB", "NM", "NS", "ZE", "PS", "PM", "PB"][k], term)
        })
        .collect()
}

/// [`paper_system`] with every variable's terms as `PARTITION` lowers them
/// ([`partition_terms`]): the system models/paper-fuzzy-pid.fcl lowers to.
pub fn lowered_paper_system(defuzzifier: Defuzzifier) -> FuzzySystem {
    let mut s = paper_system(defuzzifier);
    for v in &mut s.inputs {
        v.terms = partition_terms(v.min, v.max);
    }
    for v in &mut s.outputs {
        v.terms = partition_terms(v.min, v.max);
    }
    s
}
