//! The checker: every problem in a parsed file that the parser cannot see, reported with
//! a precise span, a stable class code and, where it helps, a "did you mean" hint.
//!
//! [`check`] runs over every `FUNCTION_BLOCK` of a file; names resolve per block. It never
//! stops at the first problem and never panics on a parsed file. Errors mean the block
//! cannot be lowered as written; warnings point at likely mistakes that still lower.
//!
//! # Diagnostic classes
//!
//! Every class the checker reports is a variant of [`fcl_lang::diagnostic::Code`], from
//! `unresolved-variable` to `coverage-gap`; `docs/diagnostics.md` lists them all with
//! their meaning and severity (it is generated from the type).
//!
//! Reading an output in a condition is legal *chaining* (fuzzylite reads the output's
//! fuzzy value so far) once an earlier rule has written it; before that it is an error.
//! A block without any rule only defines terms (as jFuzzyLogic's membership-function
//! demos do): it gets neither `unwritten-output` nor `unused-term`.
//! Non-finite numbers: a `DEFAULT` may be `nan` or infinite (that is what an engine
//! returns when no rule fires); Triangle and Trapezoid feet and Binary's direction may be
//! infinite (shoulders, fuzzylite's convention); everything else must be finite.

pub mod activation;
pub mod coverage;
mod degenerate;
pub mod number;
pub(crate) mod online;
mod rules;
pub mod scope;
mod section;
mod suggest;

pub use section::{DEFUZZIFY_KEYS, FUZZIFY_KEYS, RULEBLOCK_KEYS, defuzzifier, disabled, scope_ref};

use fcl_lang::ast::{FbMember, File, RuleBlockItem};
use fcl_lang::diagnostic::Diagnostic;

/// Checks every function block of `file`; errors and warnings in source order.
pub fn check(file: &File) -> Vec<Diagnostic> {
    let mut diags = Vec::new();
    for block in file.function_blocks() {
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
