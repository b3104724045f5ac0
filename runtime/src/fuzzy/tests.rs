//! Unit tests of the fuzzy engine: terms, norms, hedges, defuzzifiers, engine semantics,
//! the exact centroid and the agreement of fast and reference paths.

mod agree;
mod allocation;
mod build;
mod cells;
mod conformance;
mod defuzzifiers;
mod exactness;
mod explain;
mod fuzzylite8;
mod operators;
mod pairwise;
mod semantics;
mod terms;
