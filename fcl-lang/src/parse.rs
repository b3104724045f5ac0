//! Text → [`ast::File`]: the pest grammar in `src/grammar/fcl.pest`, a bound on nesting
//! checked before pest runs, and the tree builder.
//!
//! pest stops at the first syntax error; [`errors`] turns it into a [`Diagnostic`] in
//! plain words. Semantic problems (unknown keys, unresolved names) are the checker's.

mod build;
mod errors;
mod nesting;
mod scan;

use pest::Parser as _;

use crate::ast;
use crate::diagnostic::Diagnostic;

/// The pest parser generated from the grammar.
#[derive(pest_derive::Parser)]
#[grammar = "grammar/fcl.pest"]
pub(crate) struct FclParser;

/// Parses a whole source file.
///
/// Returns the tree with byte spans and every comment, or the first syntax error as a
/// [`Diagnostic`] with code `syntax`. Never panics: inputs nested more deeply than the
/// language allows (see [`nesting`]) are rejected with a diagnostic instead of exhausting
/// the stack.
#[allow(
    clippy::result_large_err,
    reason = "the public contract returns a plain Diagnostic"
)]
pub fn parse(source: &str) -> Result<ast::File, Diagnostic> {
    nesting::check(source).map_err(|d| *d)?;
    // Detailed attempts let the error name expected punctuation (`;`, `:=`).
    pest::set_error_detail(true);
    let mut pairs =
        FclParser::parse(Rule::file, source).map_err(|e| errors::to_diagnostic(&e, source))?;
    let file = pairs.next().expect("the file rule always yields one pair");
    build::file(file).map_err(|d| *d)
}
