//! Bad FLL/FIS input gets diagnostics that point at the right line and column, and
//! exporters refuse, with a diagnostic, what the target format cannot express.

use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::interop::{fis, fll};

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// The single error's code, position and the text under its span.
fn one_error<'a>(text: &'a str, errors: &[Diagnostic]) -> (&'static str, (usize, usize), &'a str) {
    assert_eq!(errors.len(), 1, "{errors:#?}");
    let d = &errors[0];
    (
        d.code.as_str(),
        line_col(text, d.span.start),
        &text[d.span.range()],
    )
}

const FLL: &str = "Engine: e
InputVariable: x
  enabled: true
  range: 0.000 1.000
  term: low Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: a Triangle 0 0.5 1
RuleBlock: rb
  conjunction: Minimum
  rule: if x is low then y is a
";

#[test]
fn fll_errors_point_at_the_offending_text() {
    let bad = FLL.replace("range: 0.000 1.000", "range: 0.000 one");
    let e = fll::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (4, 16), "one"));

    let bad = FLL.replace("range: 0.000 1.000", "range: 0.000 1.000 2");
    let e = fll::import(&bad).unwrap_err();
    assert_eq!(
        one_error(&bad, &e),
        ("import-syntax", (4, 10), "0.000 1.000 2")
    );
    assert_eq!(e[0].message, "expected `range: minimum maximum`");

    let bad = FLL.replace("Triangle 0 0.5 1\nOutput", "Triangel 0 0.5 1\nOutput");
    let e = fll::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-unknown", (5, 13), "Triangel"));
    assert_eq!(e[0].notes, ["did you mean `Triangle`?"]);

    let bad = FLL.replace("aggregation: Maximum", "aggregation: Maxi");
    let e = fll::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-unknown", (8, 16), "Maxi"));

    let bad = FLL.replace("if x is low then", "if x is then");
    let e = fll::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (14, 17), "then"));

    let bad = FLL.replace("  enabled: true\n", "  colour: blue\n");
    let e = fll::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (3, 3), "colour"));

    // Every bad line is reported, not only the first.
    let bad = FLL.replace("0 0.5 1", "0 x 1");
    assert_eq!(fll::import(&bad).unwrap_err().len(), 2);
    assert!(fll::import("no engine here").is_err());
    assert!(fll::import("").is_err());
}

const FIS: &str = "[System]
Name='e'
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='low':'trimf',[0 0.5 1]
MF2='high':'gaussmf',[0.1 1]

[Output1]
Name='y'
Range=[0 1]
NumMFs=1
MF1='a':'trimf',[0 0.5 1]

[Rules]
1 , 1 (1) : 1
-2.2 , 1 (0.5) : 1
";

#[test]
fn fis_imports_hedges_and_reorders_parameters() {
    let file = fis::import(FIS).unwrap();
    let fll_text = fll::export(&file).unwrap();
    assert!(fll_text.contains("term: high Gaussian 1 0.1"), "{fll_text}");
    assert!(
        fll_text.contains("rule: if x is not very high then y is a with 0.5"),
        "{fll_text}"
    );
    // And back: the hedge code and MATLAB order are restored.
    let fis_text = fis::export(&file).unwrap();
    assert!(
        fis_text.contains("MF2='high':'gaussmf',[0.1 1]"),
        "{fis_text}"
    );
    assert!(fis_text.contains("-2.2 , 1 (0.5) : 1"), "{fis_text}");
}

#[test]
fn fis_errors_point_at_the_offending_text() {
    let bad = FIS.replace("-2.2 , 1", "3 , 1");
    let e = fis::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (24, 1), "3"));

    let bad = FIS.replace("-2.2 , 1", "1.7 , 1");
    let e = fis::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (24, 1), "1.7"));

    let bad = FIS.replace("'gaussmf'", "'gausmf'");
    let e = fis::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-unknown", (14, 13), "gausmf"));
    assert_eq!(e[0].notes, ["did you mean `gaussmf`?"]);

    let bad = FIS.replace("'centroid'", "'centriod'");
    let e = fis::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-unknown", (7, 15), "centriod"));

    let bad = FIS.replace("Range=[0 1]\nNumMFs=2", "Range=[0 1\nNumMFs=2");
    let e = fis::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (11, 7), "[0 1"));

    // A range of one number: the error covers the bracketed value and says the form.
    let bad = FIS.replace("Range=[0 1]\nNumMFs=2", "Range=[0]\nNumMFs=2");
    let e = fis::import(&bad).unwrap_err();
    assert_eq!(one_error(&bad, &e), ("import-syntax", (11, 7), "[0]"));
    assert_eq!(e[0].message, "expected `Range=[min max]`");

    let bad = FIS.replace("1 , 1 (1) : 1", "1 1 , 1 (1) : 1");
    assert!(fis::import(&bad).is_err());
    assert!(fis::import("").is_err());
}

#[test]
fn exporters_refuse_what_the_target_cannot_express() {
    let with = |from: &str, to: &str| fll::import(&FLL.replace(from, to)).unwrap();

    // FIS has only fuzzylite's hedge codes: `somewhat very` has none.
    let f = with("if x is low", "if x is somewhat very low");
    let d = fis::export(&f).unwrap_err();
    assert_eq!(d.code, Code::ExportUnsupported);
    assert!(fll::export(&f).is_ok());

    // FIS rules cannot mix AND and OR, nor test an output.
    let f = with(
        "if x is low then",
        "if x is low or x is low and y is a then",
    );
    assert!(
        fis::export(&f)
            .unwrap_err()
            .message
            .contains("mixes AND and OR")
    );
    let f = with("if x is low then", "if y is a then");
    assert!(
        fis::export(&f)
            .unwrap_err()
            .message
            .contains("not an input")
    );

    // FIS has one defuzzifier for the whole system.
    let two = FLL.replace(
        "RuleBlock:",
        "OutputVariable: z\n  range: 0 1\n  defuzzifier: Bisector 100\n  term: b Triangle 0 0.5 1\nRuleBlock:",
    );
    let f = fll::import(&two).unwrap();
    let d = fis::export(&f).unwrap_err();
    assert!(d.message.contains("different defuzzifiers"), "{d:#?}");
    assert_eq!(d.secondary.len(), 1);
}

#[test]
fn exporters_refuse_unexpanded_shorthands() {
    // A desugared PARTITION exports; an unexpanded one is refused with a hint.
    let src = "FUNCTION_BLOCK f
VAR_INPUT e : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY e RANGE := (-3 .. 3); PARTITION := (N, Z, P); END_FUZZIFY
DEFUZZIFY u RANGE := (-1 .. 1); PARTITION := (N, Z, P); METHOD : COG; END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF e IS N THEN u IS P;
END_RULEBLOCK
END_FUNCTION_BLOCK
";
    let parsed = fcl_lang::parse(src).unwrap();
    let d = fll::export(&parsed).unwrap_err();
    assert!(d.notes.iter().any(|n| n.contains("desugar")), "{d:#?}");
    let out = fll::export(&fcl_lang::desugar::desugar(&parsed)).unwrap();
    assert!(out.contains("term: N Discrete -3 1 0 0"), "{out}");
    assert!(out.contains("term: Z Triangle -3 0 3"), "{out}");
    assert!(out.contains("term: P Discrete 0 0 1 1"), "{out}");
    assert!(out.contains("rule: if e is N then u is P"), "{out}");
    assert!(fis::export(&fcl_lang::desugar::desugar(&parsed)).is_ok());
}

mod never_panic {
    use proptest::prelude::*;

    use super::{FIS, FLL};
    use fcl_lang::interop::{fis, fll};

    /// Mutations of a valid file: a byte range replaced by arbitrary text.
    fn mutated(base: &'static str) -> impl Strategy<Value = String> {
        (0..base.len(), 0..12usize, "\\PC{0,12}").prop_map(move |(at, len, insert)| {
            let mut at = at;
            while !base.is_char_boundary(at) {
                at -= 1;
            }
            let mut end = (at + len).min(base.len());
            while !base.is_char_boundary(end) {
                end -= 1;
            }
            format!("{}{insert}{}", &base[..at], &base[end..])
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        #[test]
        fn fll_import_and_export_never_panic(text in mutated(FLL)) {
            if let Ok(file) = fll::import(&text) {
                let _ = fll::export(&file);
                let _ = fis::export(&file);
            }
        }

        #[test]
        fn fis_import_and_export_never_panic(text in mutated(FIS)) {
            if let Ok(file) = fis::import(&text) {
                let _ = fis::export(&file);
                let _ = fll::export(&file);
            }
        }

        #[test]
        fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
            let _ = fll::import(&text);
            let _ = fis::import(&text);
        }
    }
}

#[test]
fn jfuzzylogic_fcl_exports_with_fuzzylite_names_and_orders() {
    let src = "FUNCTION_BLOCK tipper
VAR_INPUT service : REAL; END_VAR
VAR_OUTPUT tip : REAL; END_VAR
FUZZIFY service
  TERM poor := GBELL 2 4 5;
  TERM good := SIGM 4 7;
  TERM great := TRIAN 5 7.5 10;
END_FUZZIFY
DEFUZZIFY tip
  TERM cheap := (0, 0) (5, 1) (10, 0);
  METHOD : COG;
  DEFAULT := 0;
  RANGE := (0 .. 30);
END_DEFUZZIFY
RULEBLOCK No1
  AND : MIN;
  ACT : MIN;
  ACCU : MAX;
  RULE 1 : IF service IS poor OR service IS good THEN tip IS cheap;
END_RULEBLOCK
END_FUNCTION_BLOCK
";
    let file = fcl_lang::parse(src).unwrap();
    let out = fll::export(&fcl_lang::desugar::desugar(&file)).unwrap();
    for line in [
        "term: poor Bell 5 2 4",
        "term: good Sigmoid 7 4",
        "term: great Triangle 5 7.5 10",
        "term: cheap Discrete 0 0 5 1 10 0",
        // jFuzzyLogic's ACCU in the rule block applies to the outputs.
        "aggregation: Maximum",
        "defuzzifier: Centroid\n",
        "default: 0\n",
        "range: 0 30",
        // No range on the input: fuzzylite's unbounded default.
        "range: -inf inf",
        "conjunction: Minimum",
        "disjunction: Maximum",
        "implication: Minimum",
        "rule: if service is poor or service is good then tip is cheap",
    ] {
        assert!(out.contains(line), "missing `{line}` in\n{out}");
    }
    // FIS has one code per input in a rule: `service` twice is refused ...
    let d = fis::export(&fcl_lang::desugar::desugar(&file)).unwrap_err();
    assert!(d.message.contains("two conditions on `service`"), "{d:#?}");
    // ... and with one condition the terms go out in MATLAB's orders.
    let one = fcl_lang::parse(&src.replace(" OR service IS good", "")).unwrap();
    let fis_text = fis::export(&fcl_lang::desugar::desugar(&one)).unwrap();
    for line in [
        "MF1='poor':'gbellmf',[2 4 5]",
        "MF2='good':'sigmf',[4 7]",
        "MF1='cheap':'discretemf',[0 0 5 1 10 0]",
        "Type='mamdani'",
        "1 , 1 (1) : 1",
    ] {
        assert!(fis_text.contains(line), "missing `{line}` in\n{fis_text}");
    }
}

/// An FLL engine with a repeated term name, a Centroid without a resolution and the
/// rule block's `activation` line given as `ACTIVATION`.
const FLL8: &str = "Engine: e
InputVariable: x
  enabled: true
  range: 0.000 1.000
  term: low Triangle 0 0.5 1
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid
  term: k Triangle 0 0.2 0.4
  term: k Triangle 0.6 0.8 1
RuleBlock: r
  implication: Minimum
  ACTIVATION
  rule: if x is low then y is k
";

/// The debug rendering of the one output's terms and settings, for comparisons.
fn output_of(imported: &fcl_lang::interop::Imported) -> String {
    format!("{:?}", imported.file.without_spans())
}

#[test]
fn fuzzylite8_keeps_the_last_repeated_term_and_states_resolution_1000() {
    let text = FLL8.replace("  ACTIVATION\n", "");
    let six = fll::import_as(&text, fll::Compat::Fuzzylite6).unwrap();
    let eight = fll::import_as(&text, fll::Compat::Fuzzylite8).unwrap();
    let (six, eight) = (output_of(&six), output_of(&eight));
    assert!(six.contains("0.2") && !six.contains("0.8"), "{six}");
    assert!(eight.contains("0.8") && !eight.contains("0.2"), "{eight}");
    assert!(
        eight.contains("RESOLUTION") && eight.contains("1000"),
        "{eight}"
    );
    assert!(!six.contains("RESOLUTION"), "{six}");
    // The warning points at the definition each version uses.
    let warned = fll::import_as(&text, fll::Compat::Fuzzylite8)
        .unwrap()
        .warnings;
    assert_eq!(warned.len(), 1);
    assert_eq!(warned[0].code, Code::RepeatedImportTerm);
    assert_eq!(line_col(&text, warned[0].span.start), (12, 9));
    assert!(warned[0].message.contains("fuzzylite 8 uses the last"));
    // A `# fcl: compat` line before `Engine:` says it in the file.
    let declared = format!("# fcl: compat fuzzylite8\n{text}");
    let read = fll::import_with_warnings(&declared).unwrap();
    assert!(output_of(&read).contains("0.8"));
}

#[test]
fn fuzzylite8_refuses_activation_none_and_accumulation() {
    for (line, at) in [
        ("  activation: none\n", "none"),
        ("  accumulation: Maximum\n", "accumulation"),
    ] {
        let text = if line.contains("accumulation") {
            FLL8.replace("  ACTIVATION\n", "")
                .replace("  aggregation: Maximum\n", line)
        } else {
            FLL8.replace("  ACTIVATION\n", line)
        };
        assert!(
            fll::import_as(&text, fll::Compat::Fuzzylite6).is_ok(),
            "{line}"
        );
        let errors = fll::import_as(&text, fll::Compat::Fuzzylite8).unwrap_err();
        let (code, _, under) = one_error(&text, &errors);
        assert_eq!((code, under), ("compat-refused", at), "{line}");
    }
}

#[test]
fn the_command_line_compat_wins_over_the_file_with_a_warning() {
    let text = format!(
        "# fcl: compat fuzzylite8\n{}",
        FLL8.replace("  ACTIVATION\n", "")
    );
    // No --compat: the file's line decides (the last `k` wins), without a new warning.
    let read = fll::import_with_compat(&text, None).unwrap();
    assert!(output_of(&read).contains("0.8"));
    assert!(
        read.warnings
            .iter()
            .all(|w| w.code != Code::CompatOverridden)
    );
    // --compat fuzzylite6 against the line: fuzzylite 6's reading, and the line is named.
    let six = fll::import_with_compat(&text, Some(fll::Compat::Fuzzylite6)).unwrap();
    assert!(output_of(&six).contains("0.2") && !output_of(&six).contains("0.8"));
    let overridden: Vec<_> = six
        .warnings
        .iter()
        .filter(|w| w.code == Code::CompatOverridden)
        .collect();
    assert_eq!(overridden.len(), 1, "{:?}", six.warnings);
    assert_eq!(line_col(&text, overridden[0].span.start), (1, 1));
    assert_eq!(
        &text[overridden[0].span.start..overridden[0].span.end],
        "# fcl: compat fuzzylite8"
    );
    // Agreeing with the line: no warning.
    let same = fll::import_with_compat(&text, Some(fll::Compat::Fuzzylite8)).unwrap();
    assert!(
        same.warnings
            .iter()
            .all(|w| w.code != Code::CompatOverridden)
    );
}
