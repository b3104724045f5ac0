//! Lowering checked ASTs to runtime types.

pub mod experiment;
