//! Checking and lowering: fcl model text in, checked runtime fuzzy systems out.
//!
//! The bottom of the compiler side. It reads `.fcl`, `.fll` and `.fis` models
//! ([`model`]), checks them with precise diagnostics ([`check`]), converts written units to
//! SI ([`units`]), lowers expressions and function blocks to the runtime's types
//! ([`expr`], [`lower`]), reads data tables ([`data`]), renders diagnostics ([`render`])
//! and holds the conformance suite's comparison rules ([`conformance`]).
//!
//! Everything above it (code generation, experiments, LQ, the tuner, the CLI) starts from
//! what this crate lowers. The library does no I/O (files, terminal, plots): callers pass
//! text in, which keeps every stage testable on strings and lets other front ends (an
//! editor, a notebook) reuse it.

pub mod check;
pub mod conformance;
pub mod data;
pub mod explicit;
pub mod expr;
pub mod lower;
pub mod model;
pub mod render;
pub mod sources;
pub mod units;
