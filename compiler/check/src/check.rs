//! The checker: every problem in a parsed file that the parser cannot see, reported with
//! a precise span, a stable class code and, where it helps, a "did you mean" hint.
//!
//! [`check`] runs over every `FUNCTION_BLOCK` of a file; names resolve per block. It never
//! stops at the first problem and never panics on a parsed file. Errors mean the block
//! cannot be lowered as written; warnings point at likely mistakes that still lower.
//!
//! # Diagnostic classes
//!
//! | code | severity | what |
//! |---|---|---|
//! | `syntax` | error | the parser could not read the file (reported by `fcl_lang::parse`) |
//! | `unresolved-variable` | error | a name that should be a variable of the block is not |
//! | `unresolved-term` | error | a name that should be a term of the variable is not |
//! | `unresolved-hedge` | error | an unknown hedge in a rule |
//! | `unresolved-operator` | error | `AND`/`OR`/`ACT`/`ACCU` names no known norm |
//! | `unresolved-method` | error | `METHOD`/`WEIGHTED`/`ACTIVATION` names no known method |
//! | `unresolved-term-kind` | error | a term's shape names no known membership function |
//! | `unknown-setting` | error | a setting key that has no meaning in its section |
//! | `invalid-setting` | error | a setting value of the wrong form (`RANGE := 3;`) |
//! | `duplicate-variable` | error | a variable declared twice |
//! | `duplicate-term` | error | a term defined twice for one variable |
//! | `duplicate-section` | error | two `FUZZIFY`/`DEFUZZIFY` sections for one variable |
//! | `wrong-section` | error | `FUZZIFY` of an output, `DEFUZZIFY` of an input |
//! | `empty-range` | error | `RANGE := (a .. a)` |
//! | `reversed-range` | error | `RANGE := (hi .. lo)` |
//! | `missing-range` | error | `PARTITION` without a `RANGE` |
//! | `unordered-points` | error | a point list whose x values go backwards |
//! | `shape-arity` | error | a named shape with the wrong number of parameters |
//! | `rule-reads-output` | error | a condition reads an output no earlier rule has written |
//! | `rule-writes-input` | error | a conclusion assigns an input |
//! | `ruletable-row-length` | error | a rule-table row with more or fewer cells than columns |
//! | `ruletable-cell-arity` | error | a rule-table cell with more or fewer terms than outputs |
//! | `unwritten-output` | error | an output that no rule writes (in a block with rules) |
//! | `invalid-number` | error | NaN/inf, a unit or a name where a finite number is needed; weights outside [0, 1]; degrees outside [0, 1] |
//! | `invalid-function` | error | a Function term with an unknown function or a non-arithmetic operator |
//! | `term-outside-range` | warning | a term's defining points lie outside its variable's range |
//! | `unused-term` | warning | a term no rule uses (in a block with rules) |
//! | `coverage-gap` | warning | a combination of two inputs' terms no rule covers ([`coverage`]) |
//!
//! Reading an output in a condition is legal *chaining* (fuzzylite reads the output's
//! fuzzy value so far) once an earlier rule has written it; before that it is an error.
//! A block without any rule only defines terms (as jFuzzyLogic's membership-function
//! demos do): it gets neither `unwritten-output` nor `unused-term`.
//! Non-finite numbers: a `DEFAULT` may be `nan` or infinite (that is what an engine
//! returns when no rule fires); Triangle and Trapezoid feet and Binary's direction may be
//! infinite (shoulders, fuzzylite's convention); everything else must be finite.

pub mod activation;
pub mod codes;
pub mod coverage;
pub mod number;
mod rules;
pub mod scope;
mod section;
mod suggest;

pub use section::{defuzzifier, disabled, scope_ref};

use fcl_lang::ast::{FbMember, File, Item, RuleBlockItem};
use fcl_lang::diagnostic::Diagnostic;

/// Checks every function block of `file`; errors and warnings in source order.
pub fn check(file: &File) -> Vec<Diagnostic> {
    let mut diags = Vec::new();
    for item in &file.items {
        let Item::FunctionBlock(block) = item else {
            continue;
        };
        let scope = scope::Scope::build(block, &mut diags);
        section::check_sections(&scope, &mut diags);
        for member in &block.members {
            if let FbMember::RuleBlock(rb) = member {
                for item in &rb.items {
                    if let RuleBlockItem::Setting(setting) = item {
                        section::check_ruleblock_setting(setting, &mut diags);
                    }
                }
            }
        }
        let usage = rules::check_rules(block, &scope, &mut diags);
        rules::check_usage(&scope, &usage, &mut diags);
        coverage::check_coverage(block, &scope, &mut diags);
    }
    diags.sort_by_key(|d| (d.span.start, !d.is_error(), d.span.end));
    diags
}

/// Whether any diagnostic is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}

#[cfg(test)]
mod tests;
