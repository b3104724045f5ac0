//! Lowering checked ASTs to runtime types.

pub mod experiment;
pub mod fuzzy;

pub use fuzzy::{Compiled, compile_source, lower_file};
