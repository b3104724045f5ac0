//! The fcl compiler: checking, lowering to runtime types, backends and the tuner.
//!
//! The library does no I/O (files, terminal, plots): only the `fcl` binary does. That keeps
//! every stage testable on strings and lets other front ends (an editor, a notebook) reuse it.

pub mod check;
pub mod expr;
pub mod render;
pub mod lower;
pub mod units;
pub mod data;
pub mod conformance;
pub mod plot;
