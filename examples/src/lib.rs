//! Library half of the examples crate: shared helpers for the runnable examples.
