//! "Did you mean" hints for data-block keys and names: fcl-lang's one rule.

pub use fcl_lang::suggest::closest;
