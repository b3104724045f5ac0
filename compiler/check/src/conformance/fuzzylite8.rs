//! The fuzzylite 8 column of the conformance report: FLL models read as pyfuzzylite 8
//! reads them (`--compat fuzzylite8`), against pyfuzzylite 8's own outputs.
//!
//! The references are not the corpus's (its `.fld` files are fuzzylite 6.0's, one 7.0's):
//! `tests/data/fuzzylite8/generate.py` evaluates pyfuzzylite 8.0.6 on seeded points of
//! every corpus `.fll` (read in place) and of our own models, and writes the values at
//! full precision, or pyfuzzylite's message where it refuses the model. The rules for
//! matching live here once, for the test and for `fcl conformance`.

use fcl_lang::interop::fll::Compat;

use super::{Verdict, compare_fld};
use crate::data::Table;
use crate::model::{ModelFormat, load_system};

/// The folder of pyfuzzylite 8's references, relative to the workspace root.
pub const REFERENCE_DIR: &str = "tests/data/fuzzylite8";

/// The bound on every value: the references are exact doubles, so this is the engines'
/// difference, held to the same 1e-6 as fuzzylite 6's `.fld` files.
pub const TOLERANCE: f64 = 1e-6;

/// Models that are known to differ from pyfuzzylite 8 in fuzzylite 8 mode, by reference
/// stem (see [`reference_stem`]), with the reason. The test holds every other reference
/// to [`TOLERANCE`] and reports a listed one that starts matching.
pub const KNOWN_DIVERGENCES: &[(&str, &str)] = &[];

/// Where the reference of a corpus model is, relative to [`REFERENCE_DIR`] and without
/// its extension: `fuzzylite/mamdani/SimpleDimmer.fll` has `corpus/mamdani/SimpleDimmer`.
/// `None` for a file that is not one of the corpus's FLL models.
pub fn reference_stem(relative: &str) -> Option<String> {
    let path = relative.strip_prefix("fuzzylite/")?;
    let stem = path.strip_suffix(".fll")?;
    Some(format!("corpus/{stem}"))
}

/// pyfuzzylite 8's verdict on a model, as `generate.py` wrote it.
#[derive(Clone, Debug, PartialEq)]
pub enum Reference {
    /// Its outputs on the points (`STEM.fld`).
    Outputs(Table),
    /// Its refusal (`STEM.refused`: the exception it raised reading or evaluating).
    Refused(String),
}

/// The fuzzylite 8 result of one model.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The verdict: a refusal matches a refusal.
    pub verdict: Verdict,
    /// The largest error measured, when values were compared.
    pub max_error: Option<f64>,
}

/// Reads `text` as pyfuzzylite 8 does and compares it with pyfuzzylite 8's `reference`;
/// `stem` (as [`reference_stem`] gives it) finds the reason of a known divergence.
pub fn judge(stem: &str, text: &str, reference: &Reference) -> Outcome {
    let outcome = compare(text, reference);
    let Some(why) = known_divergence(stem) else {
        return outcome;
    };
    let verdict = match outcome.verdict {
        Verdict::Fail(what) | Verdict::Unsupported(what) => {
            Verdict::KnownFailure(format!("{why}. Measured: {what}"))
        }
        other => Verdict::Fail(format!(
            "listed in fuzzylite8::KNOWN_DIVERGENCES but now {other:?}: remove it from the list"
        )),
    };
    Outcome { verdict, ..outcome }
}

/// Why the reference `stem` is known to differ, if it is.
pub fn known_divergence(stem: &str) -> Option<&'static str> {
    KNOWN_DIVERGENCES
        .iter()
        .find(|(s, _)| *s == stem)
        .map(|&(_, why)| why)
}

fn compare(text: &str, reference: &Reference) -> Outcome {
    let loaded = load_system(text, ModelFormat::Fll(Some(Compat::Fuzzylite8)));
    let first_error = |diagnostics: &[fcl_lang::diagnostic::Diagnostic]| {
        diagnostics
            .iter()
            .find(|d| d.is_error())
            .map_or("it does not load".to_string(), |d| {
                format!("does not load: {} [{}]", d.message, d.code)
            })
    };
    let (verdict, max_error) = match (reference, loaded) {
        (Reference::Refused(_), Err(_)) => (Verdict::Pass, None),
        (Reference::Refused(why), Ok(_)) => (
            Verdict::Fail(format!("pyfuzzylite 8 refuses it ({why}), fcl loads it")),
            None,
        ),
        (Reference::Outputs(_), Err(diagnostics)) => {
            (Verdict::Unsupported(first_error(&diagnostics)), None)
        }
        (Reference::Outputs(table), Ok(system)) => match compare_fld(system, table, TOLERANCE) {
            Ok(c) if c.passed() => (Verdict::Pass, Some(c.max_error)),
            Ok(c) => (
                Verdict::Fail(format!(
                    "{} of {} values differ; worst: {:?}",
                    c.failures, c.compared, c.worst
                )),
                Some(c.max_error),
            ),
            Err(e) => (Verdict::Fail(e.to_string()), None),
        },
    };
    Outcome { verdict, max_error }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: &str = "\
Engine: e
InputVariable: x
  range: 0 1
  term: low Triangle 0 0 1
OutputVariable: y
  range: 0 1
  defuzzifier: WeightedAverage
  default: nan
  term: a Constant 0.2
  term: a Constant 0.7
RuleBlock: r
  activation: General
  rule: if x is low then y is a
";

    fn table(rows: Vec<Vec<f64>>) -> Table {
        Table {
            header: vec!["x".into(), "y".into()],
            rows,
        }
    }

    #[test]
    fn corpus_models_map_to_their_reference() {
        assert_eq!(
            reference_stem("fuzzylite/mamdani/SimpleDimmer.fll").as_deref(),
            Some("corpus/mamdani/SimpleDimmer")
        );
        assert_eq!(reference_stem("fuzzylite/mamdani/SimpleDimmer.fcl"), None);
        assert_eq!(reference_stem("jfuzzylogic/fcl/z.fcl"), None);
    }

    #[test]
    fn the_last_repeated_term_gives_fuzzylite_8_numbers() {
        let eight = judge("m", MODEL, &Reference::Outputs(table(vec![vec![0.5, 0.7]])));
        assert_eq!(eight.verdict, Verdict::Pass);
        let six = judge("m", MODEL, &Reference::Outputs(table(vec![vec![0.5, 0.2]])));
        assert!(matches!(six.verdict, Verdict::Fail(_)), "{six:?}");
    }

    #[test]
    fn a_refusal_matches_only_a_refusal() {
        let refused = Reference::Refused("ValueError: expected an activation method".into());
        let none = MODEL.replace("activation: General", "activation: none");
        assert_eq!(judge("m", &none, &refused).verdict, Verdict::Pass);
        assert!(matches!(
            judge("m", MODEL, &refused).verdict,
            Verdict::Fail(_)
        ));
    }
}
