//! Comparing our outputs with another engine's recorded ones, and reporting the result.
//!
//! The conformance suite (the tests, and `fcl conformance`, which writes
//! `docs/conformance.md`) evaluates models from fuzzylite and jFuzzyLogic on their own
//! datasets and compares. The rules live here once, so the tests and the report cannot
//! disagree about what "matches" means:
//!
//! - fuzzylite (`.fld`): every value within an absolute tolerance; `nan` only where `nan`
//!   is expected, and an infinity only where the same infinity is expected.
//! - jFuzzyLogic (`junit_*.txt`): values are stored ×100 and rounded with Java's
//!   `Math.round` (half up); ours must round to the same integer.
//!
//! Nothing here reads files: the caller passes text or tables in.

use fcl_lang::ast::{File, Span};
use fcl_lang::diagnostic::Diagnostic;
use fcl_runtime::evaluator::Evaluator;

use crate::lower::{Compiled, lower_file};
use fcl_runtime::fuzzy::{Engine, FuzzySystem, NamedTerm, TermContext};

use crate::data::Table;

/// The model formats the tools read, told apart by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelFormat {
    /// Our language (a superset of IEC 61131-7 FCL, so also fuzzylite's and
    /// jFuzzyLogic's `.fcl`).
    Fcl,
    /// fuzzylite's FuzzyLite Language.
    Fll,
    /// MATLAB's Fuzzy Logic Toolbox format.
    Fis,
}

impl ModelFormat {
    /// The format of a file with extension `ext` (case-insensitive), if it is a model.
    pub fn from_extension(ext: &str) -> Option<ModelFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "fcl" => Some(ModelFormat::Fcl),
            "fll" => Some(ModelFormat::Fll),
            "fis" => Some(ModelFormat::Fis),
            _ => None,
        }
    }

    /// The usual extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            ModelFormat::Fcl => "fcl",
            ModelFormat::Fll => "fll",
            ModelFormat::Fis => "fis",
        }
    }
}

/// Reads model text of any format into the AST: parses `.fcl`, imports `.fll` and `.fis`.
/// The diagnostics' spans point into `text`.
pub fn read_model(text: &str, format: ModelFormat) -> Result<File, Vec<Diagnostic>> {
    match format {
        ModelFormat::Fcl => fcl_lang::parse(text).map_err(|d| vec![d]),
        ModelFormat::Fll => fcl_lang::interop::fll::import(text),
        ModelFormat::Fis => fcl_lang::interop::fis::import(text),
    }
}

/// Reads, checks and lowers model text, for `fcl check`: the tree (when it could be read)
/// and every diagnostic of the parse or import, the checker and the lowering, errors and
/// warnings in source order.
pub fn check_model(text: &str, format: ModelFormat) -> (Option<File>, Vec<Diagnostic>) {
    match read_model(text, format) {
        Ok(file) => {
            let diagnostics = match lower_file(&file) {
                Ok(compiled) => compiled.warnings,
                Err(diagnostics) => diagnostics,
            };
            (Some(file), diagnostics)
        }
        Err(diagnostics) => (None, diagnostics),
    }
}

/// Reads, checks and lowers model text to one system per function block, in source
/// order, with the warnings. Errors are the parse/import, checker or lowering
/// diagnostics, with spans into `text`.
pub fn load_systems(text: &str, format: ModelFormat) -> Result<Compiled, Vec<Diagnostic>> {
    lower_file(&read_model(text, format)?)
}

/// The system of function block `block` (by name), or of the first one when `block` is
/// `None`; `Err` with a message when the file has no function block or none of that name.
pub fn pick_system(compiled: &Compiled, block: Option<&str>) -> Result<FuzzySystem, String> {
    let names = || {
        compiled
            .systems
            .iter()
            .map(|s| format!("`{}`", s.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match block {
        Some(name) => compiled
            .system(name)
            .cloned()
            .ok_or_else(|| format!("no FUNCTION_BLOCK `{name}` (the file has: {})", names())),
        None => compiled
            .systems
            .first()
            .cloned()
            .ok_or_else(|| "the file has no FUNCTION_BLOCK".to_string()),
    }
}

/// [`load_systems`] then the first function block's system, as the corpus needs it.
pub fn load_system(text: &str, format: ModelFormat) -> Result<FuzzySystem, Vec<Diagnostic>> {
    let compiled = load_systems(text, format)?;
    pick_system(&compiled, None).map_err(|message| {
        vec![Diagnostic::error(
            "no-function-block",
            message,
            Span::default(),
        )]
    })
}

/// The absolute bound a fuzzylite corpus model (path relative to the corpus root, e.g.
/// `fuzzylite/mamdani/SimpleDimmer.fis`) is held to against its `.fld`.
///
/// `.fll` files carry fuzzylite's defuzzifier resolutions, so we must match to 1e-6 (the
/// `.fld` has 9 decimals). The `.fcl` and `.fis` exports drop the resolution and our
/// importer's default resolution applies instead; each such file's bound is set just
/// above the error we measured for it, listed in [`EXPORT_BOUNDS`].
pub fn fuzzylite_bound(relative: &str) -> f64 {
    EXPORT_BOUNDS
        .iter()
        .find(|(path, _)| *path == relative)
        .map_or(FLD_TOLERANCE, |&(_, bound)| bound)
}

/// The tolerance for models that state their own resolution: the `.fld` rounding.
pub const FLD_TOLERANCE: f64 = 1e-6;

/// Measured bounds for `.fcl`/`.fis` exports whose error exceeds [`FLD_TOLERANCE`]
/// because the export dropped the `.fll`'s resolution (we then sample 100 points, the
/// FCL default). The comment gives the `.fll` resolution and the measured maximum error;
/// every other `.fcl`/`.fis` of the corpus matches within 1e-6.
pub const EXPORT_BOUNDS: &[(&str, f64)] = &[
    // Centroid 200: measured 4.703e-3.
    ("fuzzylite/mamdani/AllTerms.fcl", 4.8e-3),
    ("fuzzylite/mamdani/AllTerms.fis", 4.8e-3),
    // MeanOfMaximum 500 on both outputs: measured 3.200e-1.
    ("fuzzylite/mamdani/Laundry.fcl", 0.33),
    // Centroid 200: measured 4.363e-5.
    ("fuzzylite/mamdani/SimpleDimmer.fcl", 4.4e-5),
    ("fuzzylite/mamdani/SimpleDimmer.fis", 4.4e-5),
    // Centroid 200 and Centroid 500: measured 3.885e-4.
    ("fuzzylite/mamdani/SimpleDimmerChained.fcl", 3.9e-4),
    ("fuzzylite/mamdani/SimpleDimmerInverse.fcl", 3.9e-4),
    // Centroid 200: measured 9.094e-4.
    ("fuzzylite/mamdani/octave/investment_portfolio.fcl", 9.2e-4),
    ("fuzzylite/mamdani/octave/investment_portfolio.fis", 9.2e-4),
    // Centroid 200: measured 2.741e-3.
    (
        "fuzzylite/mamdani/octave/mamdani_tip_calculator.fcl",
        2.8e-3,
    ),
    (
        "fuzzylite/mamdani/octave/mamdani_tip_calculator.fis",
        2.8e-3,
    ),
];

/// Corpus files that are known not to match, with the reason. The tests hold every other
/// file to its bound and list these in the report with the reason; a listed file that
/// starts matching is reported by the tests so that it can be removed from here.
pub const KNOWN_DIVERGENCES: &[(&str, &str)] = &[
    ("fuzzylite/tsukamoto/tsukamoto.fll", TSUKAMOTO_7),
    ("fuzzylite/tsukamoto/tsukamoto.fcl", TSUKAMOTO_7),
    ("fuzzylite/tsukamoto/tsukamoto.fis", TSUKAMOTO_7),
    ("fuzzylite/hybrid/tipper.fis", FIS_ONE_DEFUZZIFIER),
    (
        "fuzzylite/hybrid/ObstacleAvoidance.fis",
        FIS_ONE_DEFUZZIFIER,
    ),
    (
        "fuzzylite/takagi-sugeno/approximation.fis",
        "FIS cannot express lock-previous: where no rule fires (x = 10) we give nan, fuzzylite \
         kept the previous value",
    ),
    ("fuzzylite/mamdani/Laundry.fis", FIS_NO_CHAINING),
    ("fuzzylite/mamdani/SimpleDimmerChained.fis", FIS_NO_CHAINING),
    ("fuzzylite/mamdani/SimpleDimmerInverse.fis", FIS_NO_CHAINING),
];

const TSUKAMOTO_7: &str = "this .fld was regenerated by fuzzylite 7.0 after its Tsukamoto fix \
     (it holds inf); our engine follows fuzzylite 6.0, and tsukamoto-v6.0/ (the 6.0 output of \
     the same .fll) matches";
const FIS_ONE_DEFUZZIFIER: &str = "FIS states one DefuzzMethod for every output, so the \
     hybrid's Takagi-Sugeno output loses its weighted average";
const FIS_NO_CHAINING: &str = "FIS cannot express rules that read an output (chaining): \
     fuzzylite writes them with an empty antecedent";

/// Why `relative` (a corpus path) is known not to match, if it is.
pub fn known_divergence(relative: &str) -> Option<&'static str> {
    KNOWN_DIVERGENCES
        .iter()
        .find(|(path, _)| *path == relative)
        .map(|&(_, why)| why)
}

/// The absolute error between an expected and an actual value, with `nan` and infinities
/// compared by identity: `nan` vs `nan` and `inf` vs `inf` are exact (0); any other
/// pairing involving a non-finite value is an infinite error.
pub fn value_error(expected: f64, actual: f64) -> f64 {
    if expected.is_nan() || actual.is_nan() {
        return if expected.is_nan() && actual.is_nan() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    if expected.is_infinite() || actual.is_infinite() {
        return if expected == actual {
            0.0
        } else {
            f64::INFINITY
        };
    }
    (expected - actual).abs()
}

/// Java's `Math.round(x * 100)` as jFuzzyLogic's tests use it: half rounds up.
/// `None` for `nan` and infinities, which Java would silently turn into 0 or a saturated
/// integer; we treat them as a mismatch instead.
pub fn round_times_100(x: f64) -> Option<i64> {
    let scaled = (x * 100.0 + 0.5).floor();
    // `as` saturates; anything this large is a mismatch against a table of percentages.
    scaled.is_finite().then_some(scaled as i64)
}

/// One value that did not match.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// 0-based data row (not counting the header).
    pub row: usize,
    /// The column's name.
    pub column: String,
    /// What the other engine wrote.
    pub expected: f64,
    /// What we computed.
    pub actual: f64,
}

/// The outcome of comparing a whole table.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The largest [`value_error`] over every compared value (0 for an empty table).
    pub max_error: f64,
    /// Where the largest error occurred, if any value differs at all.
    pub worst: Option<Mismatch>,
    /// How many values were compared.
    pub compared: usize,
    /// How many values were outside the tolerance.
    pub failures: usize,
    /// The first few failures, in row order, for the message.
    pub first_failures: Vec<Mismatch>,
}

impl Comparison {
    /// Whether every value matched.
    pub fn passed(&self) -> bool {
        self.failures == 0
    }
}

/// How many failures [`Comparison::first_failures`] keeps.
const KEPT_FAILURES: usize = 5;

/// Compares `actual[row][k]` with `expected.rows[row][columns[k]]` for every row, within
/// `tolerance` (absolute). `actual` must have one row per expected row.
pub fn compare_columns(
    expected: &Table,
    columns: &[usize],
    actual: &[Vec<f64>],
    tolerance: f64,
) -> Comparison {
    compare_with(expected, columns, actual, |e, a| {
        let error = value_error(e, a);
        (error, error <= tolerance)
    })
}

/// Compares like jFuzzyLogic's JUnit tests: `expected` holds values ×100, rounded; a value
/// matches when [`round_times_100`] of ours equals it. The reported error is in the
/// original units (`|actual − expected/100|`).
pub fn compare_columns_rounded_100(
    expected: &Table,
    columns: &[usize],
    actual: &[Vec<f64>],
) -> Comparison {
    compare_with(expected, columns, actual, |e, a| {
        let error = value_error(e / 100.0, a);
        let matches = e.is_finite() && round_times_100(a) == Some(e as i64) && e.fract() == 0.0;
        (error, matches)
    })
}

fn compare_with(
    expected: &Table,
    columns: &[usize],
    actual: &[Vec<f64>],
    judge: impl Fn(f64, f64) -> (f64, bool),
) -> Comparison {
    let mut result = Comparison {
        max_error: 0.0,
        worst: None,
        compared: 0,
        failures: 0,
        first_failures: Vec::new(),
    };
    for (row, (want, got)) in expected.rows.iter().zip(actual).enumerate() {
        for (&column, &a) in columns.iter().zip(got) {
            let e = want[column];
            let (error, ok) = judge(e, a);
            result.compared += 1;
            let mismatch = || Mismatch {
                row,
                column: expected.header[column].clone(),
                expected: e,
                actual: a,
            };
            if error > result.max_error {
                result.max_error = error;
                result.worst = Some(mismatch());
            }
            if !ok {
                result.failures += 1;
                if result.first_failures.len() < KEPT_FAILURES {
                    result.first_failures.push(mismatch());
                }
            }
        }
    }
    // A length mismatch is a failure of every missing row, not a silent pass.
    let missing = expected.rows.len().abs_diff(actual.len()) * columns.len();
    result.failures += missing;
    result
}

/// Evaluates `inputs` row by row on one evaluator, in order and without resetting it (so
/// that fuzzylite's lock-previous sees the previous row), reading the evaluator's inputs
/// from the table's columns `input_columns`. Returns one output row per input row.
pub fn evaluate_rows(
    evaluator: &mut dyn Evaluator,
    inputs: &Table,
    input_columns: &[usize],
) -> Vec<Vec<f64>> {
    let mut x = vec![0.0; evaluator.n_inputs()];
    let mut rows = Vec::with_capacity(inputs.rows.len());
    for row in &inputs.rows {
        for (slot, &column) in x.iter_mut().zip(input_columns) {
            *slot = row[column];
        }
        let mut y = vec![0.0; evaluator.n_outputs()];
        evaluator.evaluate(&x, &mut y);
        rows.push(y);
    }
    rows
}

/// Checks `system` against a fuzzylite `.fld` dataset: the table's columns named after the
/// system's inputs are fed row by row to one engine (in order, never reset, as fuzzylite
/// writes them, so lock-previous carries over), and the columns named after its outputs
/// are compared within `tolerance`. Every input and output must have a column.
pub fn compare_fld(
    system: FuzzySystem,
    dataset: &Table,
    tolerance: f64,
) -> Result<Comparison, String> {
    let inputs = columns_of(dataset, system.inputs.iter().map(|v| v.name.as_str()))?;
    let outputs = columns_of(dataset, system.outputs.iter().map(|v| v.name.as_str()))?;
    let mut engine = Engine::try_new(system)?;
    let actual = evaluate_rows(&mut engine, dataset, &inputs);
    Ok(compare_columns(dataset, &outputs, &actual, tolerance))
}

/// Checks `system` against one of jFuzzyLogic's JUnit tables (`junit_*.txt`), exactly as
/// its `TestCaseJfuzzy`/`TestCaseTipper` do: every value in the table is ×100 and
/// rounded, the first data row is skipped, inputs are the table's values / 100.
///
/// Two shapes of table exist. If every column after the first names a term of the input
/// named by the first column, it is a membership table (`inVar poor good excellent`): the
/// terms' membership degrees at the input are compared, without evaluating rules.
/// Otherwise the columns are the system's inputs and outputs (`service food tip`), and
/// the outputs of one engine evaluating the rows in order are compared.
pub fn compare_junit(system: FuzzySystem, table: &Table) -> Result<Comparison, String> {
    let rows = table.rows.iter().skip(1).cloned().collect();
    let expected = Table {
        header: table.header.clone(),
        rows,
    };
    let scaled = Table {
        header: expected.header.clone(),
        rows: expected
            .rows
            .iter()
            .map(|r| r.iter().map(|v| v / 100.0).collect())
            .collect(),
    };
    let Some((first, rest)) = table.header.split_first() else {
        return Err("the table has no columns".to_string());
    };
    let membership_input = system
        .inputs
        .iter()
        .find(|v| &v.name == first && rest.iter().all(|t| v.terms.iter().any(|nt| &nt.name == t)));
    if let Some(input) = membership_input.filter(|_| !rest.is_empty()) {
        let terms: Vec<&NamedTerm> = rest
            .iter()
            .map(|t| {
                input
                    .terms
                    .iter()
                    .find(|nt| &nt.name == t)
                    .expect("found above")
            })
            .collect();
        let actual: Vec<Vec<f64>> = scaled
            .rows
            .iter()
            .map(|r| {
                terms
                    .iter()
                    .map(|t| t.membership(r[0], TermContext::EMPTY))
                    .collect()
            })
            .collect();
        let columns: Vec<usize> = (1..table.header.len()).collect();
        return Ok(compare_columns_rounded_100(&expected, &columns, &actual));
    }
    let inputs = columns_of(table, system.inputs.iter().map(|v| v.name.as_str()))?;
    let outputs = columns_of(table, system.outputs.iter().map(|v| v.name.as_str()))?;
    let mut engine = Engine::try_new(system)?;
    let actual = evaluate_rows(&mut engine, &scaled, &inputs);
    Ok(compare_columns_rounded_100(&expected, &outputs, &actual))
}

/// The column of each name, or an error naming the first one missing.
fn columns_of<'a>(
    table: &Table,
    names: impl Iterator<Item = &'a str>,
) -> Result<Vec<usize>, String> {
    names
        .map(|name| {
            table.column(name).ok_or_else(|| {
                format!(
                    "the dataset has no column `{name}` (it has: {})",
                    table.header.join(" ")
                )
            })
        })
        .collect()
}

/// The verdict on one corpus file, as the report lists it.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Every value within the bound.
    Pass,
    /// Some value outside the bound; the text says which.
    Fail(String),
    /// Could not be checked because we do not support something it uses; the text says
    /// what.
    Unsupported(String),
    /// Nothing to compare against (a model without a dataset): it was only loaded and
    /// checked.
    LoadedOnly,
    /// Fails or does not load for a reason listed in [`KNOWN_DIVERGENCES`]; the text gives
    /// the reason and what was measured.
    KnownFailure(String),
}

/// One line of the conformance report.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportEntry {
    /// The file's path relative to the corpus root.
    pub file: String,
    /// What it was compared against (e.g. "fuzzylite 6.0 .fld", "jFuzzyLogic JUnit").
    pub reference: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The largest error measured, when values were compared.
    pub max_error: Option<f64>,
    /// The bound the values were held to, when values were compared.
    pub bound: Option<f64>,
}

/// Renders the report as Markdown: a summary, then one table row per entry, in the order
/// given (callers sort by path so that the output is deterministic).
pub fn render_report(title: &str, preamble: &str, entries: &[ReportEntry]) -> String {
    let count = |f: fn(&Verdict) -> bool| entries.iter().filter(|e| f(&e.verdict)).count();
    let passed = count(|v| matches!(v, Verdict::Pass));
    let failed = count(|v| matches!(v, Verdict::Fail(_)));
    let unsupported = count(|v| matches!(v, Verdict::Unsupported(_)));
    let loaded = count(|v| matches!(v, Verdict::LoadedOnly));
    let known = count(|v| matches!(v, Verdict::KnownFailure(_)));
    let mut out = format!("# {title}\n\n");
    if !preamble.is_empty() {
        out.push_str(preamble.trim_end());
        out.push_str("\n\n");
    }
    out.push_str(&format!(
        "{} files: {passed} pass, {failed} fail, {known} known failures (reason given), {unsupported} unsupported, {loaded} loaded and checked only (no reference values).\n\n",
        entries.len()
    ));
    out.push_str("| file | reference | result | max error | bound | notes |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for e in entries {
        let (result, note) = match &e.verdict {
            Verdict::Pass => ("pass", String::new()),
            Verdict::Fail(why) => ("FAIL", why.clone()),
            Verdict::Unsupported(why) => ("unsupported", why.clone()),
            Verdict::LoadedOnly => ("loaded", String::new()),
            Verdict::KnownFailure(why) => ("known failure", why.clone()),
        };
        let number = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3e}"));
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            e.file,
            e.reference,
            result,
            number(e.max_error),
            number(e.bound),
            note.replace('|', "\\|").replace('\n', " ")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(header: &[&str], rows: Vec<Vec<f64>>) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows,
        }
    }

    #[test]
    fn non_finite_values_match_only_themselves() {
        assert_eq!(value_error(f64::NAN, f64::NAN), 0.0);
        assert_eq!(value_error(f64::INFINITY, f64::INFINITY), 0.0);
        assert_eq!(value_error(f64::NAN, 0.0), f64::INFINITY);
        assert_eq!(value_error(0.5, f64::NAN), f64::INFINITY);
        assert_eq!(value_error(f64::INFINITY, f64::NEG_INFINITY), f64::INFINITY);
        assert_eq!(value_error(f64::INFINITY, 1e300), f64::INFINITY);
        assert!((value_error(0.25, 0.2500001) - 1e-7).abs() < 1e-15);
    }

    #[test]
    fn java_rounding_is_half_up() {
        assert_eq!(round_times_100(0.125), Some(13));
        assert_eq!(round_times_100(-0.125), Some(-12));
        assert_eq!(round_times_100(0.6149), Some(61));
        assert_eq!(round_times_100(f64::NAN), None);
    }

    #[test]
    fn compares_selected_columns_and_finds_the_worst() {
        let expected = table(&["x", "y"], vec![vec![0.0, 1.0], vec![1.0, f64::NAN]]);
        let good = compare_columns(&expected, &[1], &[vec![1.0 + 5e-7], vec![f64::NAN]], 1e-6);
        assert!(good.passed());
        assert_eq!(good.compared, 2);
        assert!((good.max_error - 5e-7).abs() < 1e-12);
        let bad = compare_columns(&expected, &[1], &[vec![1.0], vec![0.0]], 1e-6);
        assert_eq!(bad.failures, 1);
        assert_eq!(bad.max_error, f64::INFINITY);
        let worst = bad.worst.unwrap();
        assert_eq!((worst.row, worst.column.as_str()), (1, "y"));
        let short = compare_columns(&expected, &[1], &[vec![1.0]], 1e-6);
        assert!(!short.passed(), "a missing row must fail");
    }

    #[test]
    fn rounded_comparison_uses_percent_integers() {
        let expected = table(&["x", "m"], vec![vec![0.0, 61.0]]);
        assert!(compare_columns_rounded_100(&expected, &[1], &[vec![0.6149]]).passed());
        assert!(!compare_columns_rounded_100(&expected, &[1], &[vec![0.6151]]).passed());
        assert!(!compare_columns_rounded_100(&expected, &[1], &[vec![f64::NAN]]).passed());
    }

    struct Accumulator(f64);

    impl Evaluator for Accumulator {
        fn n_inputs(&self) -> usize {
            1
        }
        fn n_outputs(&self) -> usize {
            1
        }
        fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
            self.0 += inputs[0];
            outputs[0] = self.0;
        }
        fn boxed_clone(&self) -> Box<dyn Evaluator> {
            Box::new(Accumulator(self.0))
        }
    }

    #[test]
    fn rows_run_in_order_on_one_evaluator() {
        let inputs = table(&["out", "in"], vec![vec![9.0, 1.0], vec![9.0, 2.0]]);
        let rows = evaluate_rows(&mut Accumulator(0.0), &inputs, &[1]);
        assert_eq!(rows, [[1.0], [3.0]]);
    }

    /// `y = 0.2` where `x` is `low`, `0.8` where `high`, weighted average.
    fn two_rule_system() -> FuzzySystem {
        use fcl_runtime::fuzzy::{
            Activation, Antecedent, Consequent, Defuzzifier, InputVariable, OutputVariable,
            Proposition, Rule, RuleBlock, Term, VariableRef, WeightedKind,
        };
        let tri = |name: &str, a, b, c| NamedTerm::new(name, Term::Triangle { a, b, c });
        let constant = |name: &str, value| NamedTerm::new(name, Term::Constant { value });
        let rule = |term, out| Rule {
            antecedent: Antecedent::Proposition(Proposition {
                variable: VariableRef::Input(0),
                term: Some(term),
                hedges: vec![],
            }),
            consequents: vec![Consequent {
                output: 0,
                term: out,
                hedges: vec![],
            }],
            weight: 1.0,
            enabled: true,
        };
        FuzzySystem {
            name: "two".into(),
            inputs: vec![InputVariable {
                name: "x".into(),
                min: 0.0,
                max: 1.0,
                enabled: true,
                lock_range: false,
                terms: vec![tri("low", -1.0, 0.0, 1.0), tri("high", 0.0, 1.0, 2.0)],
            }],
            outputs: vec![OutputVariable {
                name: "y".into(),
                min: 0.0,
                max: 1.0,
                enabled: true,
                lock_range: false,
                terms: vec![constant("a", 0.2), constant("b", 0.8)],
                aggregation: None,
                defuzzifier: Defuzzifier::WeightedAverage {
                    kind: WeightedKind::TakagiSugeno,
                },
                default: f64::NAN,
                lock_previous: false,
            }],
            rule_blocks: vec![RuleBlock {
                name: String::new(),
                enabled: true,
                conjunction: None,
                disjunction: None,
                implication: None,
                activation: Activation::General,
                rules: vec![rule(0, 0), rule(1, 1)],
            }],
        }
    }

    #[test]
    fn fld_comparison_maps_columns_by_name() {
        // Outputs first, inputs last: columns are found by name, not position.
        let dataset = table(&["y", "x"], vec![vec![0.2, 0.0], vec![0.5, 0.5]]);
        let ok = compare_fld(two_rule_system(), &dataset, 1e-9).unwrap();
        assert!(ok.passed(), "{ok:?}");
        assert_eq!(ok.compared, 2);
        let wrong = table(&["x", "y"], vec![vec![0.5, 0.6]]);
        let bad = compare_fld(two_rule_system(), &wrong, 1e-6).unwrap();
        assert_eq!(bad.failures, 1);
        assert!((bad.max_error - 0.1).abs() < 1e-12);
        let missing = compare_fld(two_rule_system(), &table(&["x"], vec![]), 1e-6);
        assert!(missing.unwrap_err().contains("no column `y`"));
    }

    #[test]
    fn junit_tables_skip_the_first_row_and_scale_by_100() {
        // Membership table: x = 25/100; low = 0.75, high = 0.25. The first row is
        // skipped as jFuzzyLogic skips it (it would fail here).
        let memberships = table(
            &["x", "low", "high"],
            vec![vec![0.0, 0.0, 0.0], vec![25.0, 75.0, 25.0]],
        );
        let ok = compare_junit(two_rule_system(), &memberships).unwrap();
        assert!(ok.passed(), "{ok:?}");
        assert_eq!(ok.compared, 2);
        // Output table: y(0.5) = 0.5 → 50.
        let outputs = table(&["x", "y"], vec![vec![999.0, 999.0], vec![50.0, 50.0]]);
        assert!(compare_junit(two_rule_system(), &outputs).unwrap().passed());
        let off = table(&["x", "y"], vec![vec![0.0, 0.0], vec![50.0, 51.0]]);
        assert!(!compare_junit(two_rule_system(), &off).unwrap().passed());
    }

    #[test]
    fn report_lists_every_verdict() {
        let entries = [
            ReportEntry {
                file: "a.fll".into(),
                reference: "fuzzylite".into(),
                verdict: Verdict::Pass,
                max_error: Some(0.0),
                bound: Some(1e-6),
            },
            ReportEntry {
                file: "b.fcl".into(),
                reference: "jFuzzyLogic".into(),
                verdict: Verdict::Unsupported("uses a | b".into()),
                max_error: None,
                bound: None,
            },
        ];
        let text = render_report("Conformance", "", &entries);
        assert!(
            text.contains(
                "2 files: 1 pass, 0 fail, 0 known failures (reason given), 1 unsupported"
            )
        );
        assert!(text.contains("| `a.fll` | fuzzylite | pass | 0.000e0 | 1.000e-6 |  |"));
        assert!(text.contains("| `b.fcl` | jFuzzyLogic | unsupported | – | – | uses a \\| b |"));
    }
}
