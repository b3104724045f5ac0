//! The stable class codes of the checker's diagnostics (see the table in [`super`]).
//!
//! Users silence classes and tests select them by these strings, so a code never changes
//! meaning once published; a new kind of problem gets a new code.

/// A name that should denote a variable of this block does not.
pub const UNRESOLVED_VARIABLE: &str = "unresolved-variable";
/// A name that should denote a term of a variable does not.
pub const UNRESOLVED_TERM: &str = "unresolved-term";
/// A word in a hedge position is no known hedge.
pub const UNRESOLVED_HEDGE: &str = "unresolved-hedge";
/// `AND`/`OR`/`ACT`/`ACCU` name no known norm.
pub const UNRESOLVED_OPERATOR: &str = "unresolved-operator";
/// `METHOD` names no known defuzzifier.
pub const UNRESOLVED_METHOD: &str = "unresolved-method";
/// A term's shape names no known membership-function kind.
pub const UNRESOLVED_TERM_KIND: &str = "unresolved-term-kind";
/// A setting key that has no meaning in this section.
pub const UNKNOWN_SETTING: &str = "unknown-setting";
/// A setting whose value has the wrong form (`RANGE := 3;`).
pub const INVALID_SETTING: &str = "invalid-setting";
/// A variable declared twice in one block.
pub const DUPLICATE_VARIABLE: &str = "duplicate-variable";
/// A term defined twice for one variable.
pub const DUPLICATE_TERM: &str = "duplicate-term";
/// Two `FUZZIFY`/`DEFUZZIFY` sections for one variable.
pub const DUPLICATE_SECTION: &str = "duplicate-section";
/// `FUZZIFY` of an output or `DEFUZZIFY` of an input.
pub const WRONG_SECTION: &str = "wrong-section";
/// A range whose ends are equal.
pub const EMPTY_RANGE: &str = "empty-range";
/// A range whose lower end is above its upper end.
pub const REVERSED_RANGE: &str = "reversed-range";
/// `PARTITION` on a variable without a `RANGE` to partition.
pub const MISSING_RANGE: &str = "missing-range";
/// A point list whose x values go backwards.
pub const UNORDERED_POINTS: &str = "unordered-points";
/// A named shape with the wrong number of parameters.
pub const SHAPE_ARITY: &str = "shape-arity";
/// A rule condition that reads an output variable.
pub const RULE_READS_OUTPUT: &str = "rule-reads-output";
/// A rule conclusion that assigns an input variable.
pub const RULE_WRITES_INPUT: &str = "rule-writes-input";
/// A rule-table row with a different number of cells than there are columns.
pub const RULETABLE_ROW_LENGTH: &str = "ruletable-row-length";
/// A rule-table cell with a different number of entries than the table has outputs.
pub const RULETABLE_CELL_ARITY: &str = "ruletable-cell-arity";
/// An output that no rule of the block writes.
pub const UNWRITTEN_OUTPUT: &str = "unwritten-output";
/// NaN, an infinity, a unit or a name where a plain finite number is required.
pub const INVALID_NUMBER: &str = "invalid-number";
/// Warning: a term whose support lies (partly) outside its variable's range.
pub const TERM_OUTSIDE_RANGE: &str = "term-outside-range";
/// Warning: a term that no rule uses.
pub const UNUSED_TERM: &str = "unused-term";
/// Warning: a combination of input terms that no rule covers.
pub const COVERAGE_GAP: &str = "coverage-gap";
/// A Function term's formula uses an unknown function or an operator formulas lack.
pub const INVALID_FUNCTION: &str = "invalid-function";
/// Something the checker accepts but the engine cannot represent (local variables,
/// different weights on the conclusions of one rule). Reported by lowering.
pub const UNSUPPORTED: &str = "unsupported";
