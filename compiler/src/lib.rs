//! The fcl compiler: checking, lowering to runtime types, backends and the tuner.
//!
//! The library does no I/O (files, terminal, plots): only the `fcl` binary does. That keeps
//! every stage testable on strings and lets other front ends (an editor, a notebook) reuse it.

pub mod backend;
pub mod check;
pub mod conformance;
pub mod data;
pub mod expr;
pub mod lower;
pub mod lq;
pub mod plot;
pub mod render;
pub mod tune;
pub mod units;
