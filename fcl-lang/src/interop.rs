//! Import from and export to other engines' formats, at the text level.
//!
//! - [`fll`]: fuzzylite's FuzzyLite Language.
//! - [`fis`]: MATLAB's Fuzzy Inference System format.
//! - [`jfuzzylogic`]: jFuzzyLogic's `.fcl` dialect, rewritten into our FCL after parsing.
//!
//! Importers build the same [`crate::ast::File`] the FCL parser does, with spans into the
//! imported text, so the checker's diagnostics point into the original file. Exporters take
//! a desugared tree ([`crate::desugar::desugar`]) and fail with a diagnostic on constructs
//! the target format cannot express. docs/interop.md lists how each construct maps.

// Importers and exporters return `Diagnostic` by value, as the rest of the pipeline does;
// errors are the cold path, so a large `Err` costs nothing that matters.
#![allow(clippy::result_large_err)]

mod draft;
pub mod fis;
pub mod fll;
mod formula;
pub mod jfuzzylogic;
mod read;
mod rules;
mod text;

pub(crate) use text::literal_value;

/// An imported tree with the warnings of its import: constructs the source format accepts
/// that our FCL would reject or read differently, resolved the way the source's engine does.
#[derive(Debug)]
pub struct Imported {
    /// The tree, in the layout every importer builds.
    pub file: crate::ast::File,
    /// Warnings, in source order, with spans into the imported text.
    pub warnings: Vec<crate::diagnostic::Diagnostic>,
}
