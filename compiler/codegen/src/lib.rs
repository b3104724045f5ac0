//! Code generation: what a checked, lowered fuzzy system becomes when it should not be
//! interpreted at run time — a lookup table ([`table`]) or a self-contained `no_std` Rust
//! module ([`rust`]) or a C99 header and source ([`c`], printing the Rust backend's plan), each with its error bound measured against the engine.
//!
//! It depends on the runtime and the fuzzy-system lowering only (no solver, no plotting,
//! no command line), so a firmware project that generates its controller in `build.rs`
//! compiles nothing else.

pub mod c;
pub mod rust;
pub mod table;
