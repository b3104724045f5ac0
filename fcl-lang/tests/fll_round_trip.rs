//! `fcl convert` between FLL and our FCL keeps pyfuzzylite 8's constructs: random engines
//! with its `Arc` and `SemiEllipse` terms (any parameters, with or without a height) and
//! each integral defuzzifier and activation, read as fuzzylite 6 or 8, export to FLL and
//! re-import to the same tree; those that need fuzzylite 8 carry the `# fcl: compat
//! fuzzylite8` line, so that the re-import, without any flag, reads them as written.

use fcl_lang::interop::fll::{self, Compat};
use proptest::prelude::*;

/// A number as FLL writes it, including the edge values the terms define.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1000i32..1000).prop_map(|n| format!("{}", f64::from(n) / 100.0)),
        prop::sample::select(vec!["0", "1", "-1", "0.5", "1e-9", "250"]).prop_map(String::from),
    ]
}

/// `Arc`/`SemiEllipse start end [height]`, or a plain triangle beside them.
fn term() -> impl Strategy<Value = String> {
    let kind = prop::sample::select(vec!["Arc", "SemiEllipse", "Triangle"]);
    (kind, number(), number(), number(), any::<bool>()).prop_map(|(k, a, b, c, height)| {
        match (k, height) {
            ("Triangle", _) => "Triangle 0 0.5 1".to_string(),
            (k, true) => format!("{k} {a} {b} {c}"),
            (k, false) => format!("{k} {a} {b}"),
        }
    })
}

fn engine() -> impl Strategy<Value = String> {
    let method = prop::sample::select(vec![
        "Centroid 200",
        "Bisector 100",
        "MeanOfMaximum 500",
        "SmallestOfMaximum",
        "MeanOfMaximum",
    ]);
    (term(), term(), term(), method).prop_map(|(i, o1, o2, method)| {
        format!(
            "Engine: e
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: a {i}
  term: b Triangle 0 0.5 1
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: {method}
  default: nan
  lock-previous: false
  term: p {o1}
  term: q {o2}
RuleBlock: r
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is a then y is p
  rule: if x is b then y is q
"
        )
    })
}

fn tree(text: &str, compat: Compat) -> String {
    let file = fll::import_as(text, compat).expect("imports").file;
    format!("{:?}", file.without_spans())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn fll_with_pyfuzzylite_8s_constructs_round_trips(text in engine(), eight in any::<bool>()) {
        let compat = if eight { Compat::Fuzzylite8 } else { Compat::Fuzzylite6 };
        let read = fll::import_as(&text, compat).expect("imports").file;
        let written = fll::export(&read).expect("exports");
        // fuzzylite 8's reading of `General` (GENERAL_EXACT) needs the line, in either
        // direction; fuzzylite 6's never has it.
        prop_assert_eq!(written.starts_with("# fcl: compat fuzzylite8\n"), eight, "{}", written);
        // Read back as the file says (the line, or fuzzylite 6 without it): the same tree.
        prop_assert_eq!(tree(&written, Compat::Fuzzylite6), tree(&text, compat));
        // And the export is stable.
        let again = fll::export(&fll::import_as(&written, Compat::Fuzzylite6).unwrap().file).unwrap();
        prop_assert_eq!(again, written);
    }
}
