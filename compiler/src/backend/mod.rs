//! Compiler backends: what a checked, lowered fuzzy system becomes when it should not be
//! interpreted at run time.

pub mod rust;
pub mod table;
