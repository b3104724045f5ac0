//! fuzzylite's FuzzyLite Language (FLL): `Engine:`, `InputVariable:`, `OutputVariable:` and
//! `RuleBlock:` sections of `key: value` lines, rules as text.
//!
//! Import accepts everything fuzzylite 6 writes (and fuzzylite 5's `accumulation` and
//! implication-as-`activation`); export writes what fuzzylite 6 reads. The mapping to our
//! FCL is in docs/interop.md.

mod export;
mod import;

pub use export::export;
pub use import::{import, import_with_warnings};
