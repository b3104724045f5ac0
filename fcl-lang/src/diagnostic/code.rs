//! The stable class codes of every diagnostic in the workspace.
//!
//! Users and tests select diagnostics by these kebab-case strings (they are printed as
//! `error[code]`), so a code never changes meaning or spelling once published; a new kind
//! of problem gets a new variant. One enum for all stages (parser, importers, checker,
//! lowering, model loading, data blocks, tuning) means a typo in a code is a compile
//! error and `docs/diagnostics.md` can be generated from [`Code::ALL`].

use std::fmt;

use super::Severity;

/// Declares [`Code`] with its string, severity class and doc text from one list, so that
/// [`Code::ALL`], [`Code::as_str`], [`Code::severity`] and [`Code::description`] are
/// complete by construction.
macro_rules! codes {
    ($($(#[doc = $doc:literal])+ $variant:ident = $text:literal, $severity:ident;)+) => {
        /// The class of a [`Diagnostic`](super::Diagnostic): what kind of problem it
        /// reports, independent of the message wording.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Code {
            $($(#[doc = $doc])+ $variant,)+
        }

        impl Code {
            /// Every code, in the order `docs/diagnostics.md` lists them (by stage).
            pub const ALL: &'static [Code] = &[$(Code::$variant),+];

            /// The kebab-case name users see in `error[name]` and select classes by.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Code::$variant => $text,)+
                }
            }

            /// Whether diagnostics of this class are errors or warnings: every stage
            /// reports a class with one severity, so the docs can list it per class.
            pub fn severity(self) -> Severity {
                match self {
                    $(Code::$variant => Severity::$severity,)+
                }
            }

            /// The variant's doc comment, one source line per line (each with rustdoc's
            /// leading blank), for generating the documentation table.
            pub fn description(self) -> &'static str {
                match self {
                    $(Code::$variant => concat!($($doc, "\n"),+),)+
                }
            }
        }
    };
}

codes! {
    /// The parser could not read the file: an unexpected token, an unterminated block or
    /// string, or input nested too deeply (reported by `fcl_lang::parse`).
    Syntax = "syntax", Error;
    /// A `(*` or `/*` comment that is never closed, or a string with no closing `"` on its
    /// line; reported at its start, where the reader must look.
    Unterminated = "unterminated", Error;

    /// A name that should denote a variable of the function block does not (in a rule, a
    /// section header, a Function term's formula).
    UnresolvedVariable = "unresolved-variable", Error;
    /// A name that should denote a term of a variable does not (in a rule condition or
    /// conclusion, a rule-table cell).
    UnresolvedTerm = "unresolved-term", Error;
    /// A word in a hedge position of a rule is no known hedge.
    UnresolvedHedge = "unresolved-hedge", Error;
    /// `AND`, `OR`, `ACT` or `ACCU` names no known norm.
    UnresolvedOperator = "unresolved-operator", Error;
    /// `METHOD`, `WEIGHTED` or `ACTIVATION` names no known defuzzifier or activation method.
    UnresolvedMethod = "unresolved-method", Error;
    /// A term's shape names no known membership-function kind.
    UnresolvedTermKind = "unresolved-term-kind", Error;
    /// A setting key that has no meaning in its section.
    UnknownSetting = "unknown-setting", Error;
    /// A setting whose value has the wrong form (`RANGE := 3;`).
    InvalidSetting = "invalid-setting", Error;
    /// A variable declared twice in one function block.
    DuplicateVariable = "duplicate-variable", Error;
    /// A term defined twice for one variable.
    DuplicateTerm = "duplicate-term", Error;
    /// Two `FUZZIFY` or two `DEFUZZIFY` sections for one variable.
    DuplicateSection = "duplicate-section", Error;
    /// `FUZZIFY` of an output or `DEFUZZIFY` of an input.
    WrongSection = "wrong-section", Error;
    /// A range whose ends are equal: `RANGE := (a .. a)`.
    EmptyRange = "empty-range", Error;
    /// An empty range on an output whose defuzzifier never reads it (a weighted average
    /// or sum, with the range unlocked), as fuzzylite's MATLAB exports write
    /// `range: 0 0` for Takagi-Sugeno outputs: accepted, since it changes no value.
    UnusedEmptyRange = "unused-empty-range", Warning;
    /// `fcl convert` to FLL or FIS of a variable without a `RANGE` whose terms give no
    /// range of positive width (FLL and FIS state every range; ours would be read back
    /// differently or not at all).
    UnderivableRange = "underivable-range", Error;
    /// A range whose lower end is above its upper end: `RANGE := (hi .. lo)`.
    ReversedRange = "reversed-range", Error;
    /// A range with an end beyond ±1e150 (`RANGE := (-1e308 .. 1e308)`): defuzzification
    /// sums would overflow and every output would be nan.
    RangeTooWide = "range-too-wide", Error;
    /// An output term with no width (`TRIAN 1 1 1`, `GAUSS 5 0`) under a method that
    /// divides by the area (`COG`, `COA`, `COG_EXACT`): when it alone fires, the result is
    /// 0/0, and `DEFAULT` does not apply.
    ZeroWidthTerm = "zero-width-term", Error;
    /// `PARTITION` on a variable without a `RANGE` to partition.
    MissingRange = "missing-range", Error;
    /// A point list whose x values go backwards.
    UnorderedPoints = "unordered-points", Error;
    /// A named shape with the wrong number of parameters.
    ShapeArity = "shape-arity", Error;
    /// A rule condition that reads an output no earlier rule has written.
    RuleReadsOutput = "rule-reads-output", Error;
    /// A rule conclusion that assigns an input variable.
    RuleWritesInput = "rule-writes-input", Error;
    /// A rule-table row with a different number of cells than the table has columns.
    RuletableRowLength = "ruletable-row-length", Error;
    /// A rule-table cell with a different number of terms than the table has outputs.
    RuletableCellArity = "ruletable-cell-arity", Error;
    /// An output that no rule of the block writes (in a block with rules).
    UnwrittenOutput = "unwritten-output", Error;
    /// NaN, an infinity, a unit or a name where a plain finite number is required; a rule
    /// weight or degree outside [0, 1]; in data and TUNE blocks, a fraction where a whole
    /// number is required or an exponent that is not a small whole number.
    InvalidNumber = "invalid-number", Error;
    /// A membership-function parameter that names a variable where fcl cannot read one.
    /// jFuzzyLogic's on-line parameters (`TERM good := GAUSS mean sd;` with `mean` and
    /// `sd` inputs) take an input's current value at every evaluation; an output or a local
    /// variable has no value before the rules run, output terms are tabulated once, and
    /// point lists and coefficients take numbers.
    VariableParameter = "variable-parameter", Error;
    /// A term whose parameter names the variable the term belongs to (`FUZZIFY x ... TERM
    /// t := GAUSS x 1;`): its degree at `x` would move with `x`.
    VariableParameterCycle = "variable-parameter-cycle", Error;
    /// A Function term's formula uses an unknown function or an operator formulas lack.
    InvalidFunction = "invalid-function", Error;
    /// Something the checker accepts but the engine cannot represent (local variables,
    /// different weights on the conclusions of one rule); reported by lowering.
    Unsupported = "unsupported", Error;
    /// A term whose defining points lie (partly) outside its variable's range.
    TermOutsideRange = "term-outside-range", Warning;
    /// A term that no rule uses (in a block with rules).
    UnusedTerm = "unused-term", Warning;
    /// A combination of two inputs' terms that no rule covers.
    CoverageGap = "coverage-gap", Warning;

    /// FLL or FIS text that does not have the format's form: a malformed line, number,
    /// range or rule, or a key the format does not have.
    ImportSyntax = "import-syntax", Error;
    /// An FLL or FIS name (membership function, norm, defuzzifier, hedge) that the
    /// importer does not know.
    ImportUnknown = "import-unknown", Error;
    /// An FLL variable defining a term name twice, as fuzzylite's MATLAB exports do:
    /// the first definition is used (as fuzzylite does) and the later ones are dropped.
    RepeatedImportTerm = "repeated-import-term", Warning;
    /// An FLL construct that the fuzzylite version the file is read as refuses: under
    /// `--compat fuzzylite8` (or a `# fcl: compat fuzzylite8` line), `activation: none`
    /// and fuzzylite 5's `accumulation:`. fuzzylite 6, the default, reads both.
    CompatRefused = "compat-refused", Error;
    /// An FLL file's `# fcl: compat NAME` line naming another version than `--compat`:
    /// the command line wins (it is the user's choice for this run), and the line is
    /// pointed at so that the disagreement is seen.
    CompatOverridden = "compat-overridden", Warning;
    /// A model the target format (FLL or FIS) cannot express: a hedge, rule form, weight,
    /// defuzzifier, shorthand or setting without an equivalent there, or a rule naming a
    /// variable or term the model does not declare.
    ExportUnsupported = "export-unsupported", Error;
    /// A model file that defines no function block, where one is needed (loading a
    /// single fuzzy system, as the conformance runner does).
    NoFunctionBlock = "no-function-block", Error;

    /// A key a data block (`VEHICLE`, `ROAD`, `CONTROLLER`, `SIMULATION`, `EXPERIMENT`,
    /// `TUNE`) does not have.
    UnknownKey = "unknown-key", Error;
    /// A key a data block requires but does not set.
    MissingKey = "missing-key", Error;
    /// A key set twice in one data block.
    DuplicateKey = "duplicate-key", Error;
    /// Keys or statements of one data block that exclude each other (`TRACK` with
    /// `REAR_TRACK`, `CLASS` with `GQ`, two control laws, `TARGET` with `MINIMIZE`), or
    /// a key in a block it does not belong in (`EVALUATIONS` in a TUNE block over numbers
    /// or in a COMPARE block).
    ConflictingKeys = "conflicting-keys", Error;
    /// A quantity whose unit has the wrong dimension for its key (`SPRING 20.6 kg`).
    WrongUnit = "wrong-unit", Error;
    /// A unit symbol no unit table knows (`1.36 mtr`).
    UnknownUnit = "unknown-unit", Error;
    /// A value of the wrong form for its key: a name where a number is required, a list
    /// where a single value is, and so on.
    TypeMismatch = "type-mismatch", Error;
    /// A number outside the range its key allows (a negative mass, `DISCARD` beyond
    /// `DURATION`).
    OutOfRange = "out-of-range", Error;
    /// A word that is none of the options its key allows (`REAR := PADE2;`).
    UnknownName = "unknown-name", Error;
    /// A name that should denote a data block, a function block (in this file or an
    /// imported one) or a controller of an experiment does not.
    UnresolvedName = "unresolved-name", Error;
    /// A name that denotes a block of another kind than its key needs (`VEHICLE := rough;`
    /// where `rough` is a road).
    WrongKind = "wrong-kind", Error;
    /// Two blocks of one kind with the same name, in one file or across imports.
    DuplicateDefinition = "duplicate-definition", Error;
    /// An argument to something that takes none (`PASSIVE gains;`).
    UnexpectedArgument = "unexpected-argument", Error;
    /// A data block whose kind is none of the known ones; the grammar admits only known
    /// kinds, so only a syntax tree built by other means than the parser can have one.
    UnknownBlock = "unknown-block", Error;
    /// An `IMPORT` that cannot be used: the file cannot be read (missing, not a regular
    /// file, over the input size limit) or has errors, or imports nest too deeply.
    Import = "import", Error;
    /// An `IMPORT` of a file that is already being imported (a imports b imports a):
    /// reported once, at the import that closes the cycle, with the whole chain.
    ImportCycle = "import-cycle", Error;
    /// A file a data block refers to (a road profile CSV) that cannot be read.
    Io = "io", Error;
    /// A road profile CSV file whose contents are not a valid profile.
    InvalidProfile = "invalid-profile", Error;

    /// A `TUNE` block's `VARY` parameter that cannot be tuned: it names no controller
    /// setting or function-block term parameter of this file, the controller it tunes is
    /// ambiguous (two controllers, a function block used by two), or it has no effect.
    TuneParameter = "tune-parameter", Error;
    /// A `TUNE` block's target or constraint that is not a usable bound: not `<=` or
    /// `==`, not linear in `PASSIVE` and `LQ`, `LQ` of a metric other than
    /// `RMS(vertical)`, or a limit that is no number, `PASSIVE` or `LQ`.
    TuneBound = "tune-bound", Error;
    /// A constant divisor in a `TUNE` block's objective or bound that is zero (or so small
    /// that its reciprocal overflows): `MINIMIZE RMS(vertical) / 0`; the weight it gives
    /// would be infinite.
    DivisionByZero = "division-by-zero", Error;
    /// A `TUNE` block's metric that is none of the known statistics of a known signal.
    TuneMetric = "tune-metric", Error;
    /// A `TUNE` block's comparison with a reference controller that cannot be made: the
    /// experiment has no passive controller, or the reference is (or uses) what is tuned.
    TuneReference = "tune-reference", Error;
    /// A `TUNE` block's `VARY fb.output.TABLE` or `VARY fb.output.CELL (row, column)`
    /// that names no rule-table entry of this file: no RULETABLE assigns the output, the
    /// table has no such row or column, the cell is `-` for the output, or two tables hold
    /// the cell.
    TuneTable = "tune-table", Error;
    /// A `TUNE` block's choice of consequent terms for a rule-table cell that cannot be
    /// searched: a term the output does not define, a term listed twice, fewer than two
    /// choices, or a cell whose written term is not among its choices.
    TuneTerm = "tune-term", Error;
    /// A `TUNE` block's `METHOD := STATIONARY;` that the exact stationary analysis cannot
    /// serve: the tuned or reference controller is not linear (fuzzy, fuzzy-PID), a road is
    /// not a random road with the Padé rear model, the car's actuator force is limited, a
    /// metric has no stationary value (`PEAK`), or the block searches a rule table.
    TuneMethod = "tune-method", Error;
    /// A `COMPARE` block whose `TUNES` cannot be compared: a name that is no TUNE block,
    /// a TUNE block listed twice or in two comparisons, two TUNE blocks tuning the same
    /// controller, or validation seeds that are also tuning seeds.
    CompareTunes = "compare-tunes", Error;
    /// A `COMPARE` block's nested start `START tune FROM other;` that cannot be made: not
    /// of that form, a name not among the TUNES, a TUNE block that is not tuned before
    /// the one starting from it, two nested starts for one block, or a start from a
    /// rule-table search (which tunes no numbers to hand on).
    CompareStart = "compare-start", Error;
}

impl fmt::Display for Code {
    /// Prints the kebab-case name, exactly as [`Code::as_str`] gives it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_kebab_case() {
        let mut seen = std::collections::BTreeSet::new();
        for code in Code::ALL {
            let name = code.as_str();
            assert!(seen.insert(name), "`{name}` twice");
            assert!(
                name.split('-')
                    .all(|w| !w.is_empty() && w.bytes().all(|b| b.is_ascii_lowercase())),
                "`{name}` is not kebab-case"
            );
            assert_eq!(code.to_string(), name);
            assert!(!code.description().trim().is_empty(), "{name}");
        }
    }
}
