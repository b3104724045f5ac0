//! The fcl language: a superset of IEC 61131-7 FCL with vehicle, road, controller,
//! experiment and tuning blocks in the same lexical style.
//!
//! Pipeline: text → [`parse`] (pest grammar in `src/grammar/fcl.pest`) → [`ast::File`]
//! with byte spans → checked and lowered by `fcl-compiler`. Importers turn FLL and FIS
//! text into the same AST; exporters write it back out.

pub mod ast;
pub mod desugar;
pub mod diagnostic;
mod format;
pub mod interop;
mod parse;
mod spans;
pub mod suggest;
pub mod vocab;

pub use format::{format_file, format_rule, format_source};
pub use parse::parse;
