//! MATLAB's Fuzzy Inference System (FIS) format, as fuzzylite reads and writes it:
//! `[System]`, `[InputN]`, `[OutputN]` and `[Rules]` sections of `key=value` lines, rules as
//! term indices (`1 2, 3 (0.5) : 1`).
//!
//! FIS has one set of operators for the whole system, no rule-block names, no resolution,
//! and hedges only as fuzzylite's fractional codes on term indices (`.01` seldom, `.05`
//! somewhat, `.2` very, `.3` extremely, `.4` very very, `0.99` any; negative for not).
//! The mapping to our FCL is in docs/interop.md.

mod export;
mod import;

pub use export::export;
pub use import::import;

use crate::vocab::Hedge;

/// The fractional codes fuzzylite uses for hedge combinations in FIS rules.
const HEDGE_CODES: &[(&[Hedge], &str)] = &[
    (&[Hedge::Seldom], ".01"),
    (&[Hedge::Somewhat], ".05"),
    (&[Hedge::Very], ".2"),
    (&[Hedge::Extremely], ".3"),
    (&[Hedge::Very, Hedge::Very], ".4"),
];
