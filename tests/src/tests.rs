//! The workspace's one integration-test binary; one module per topic.

mod cells;
mod cgen;
mod cli;
mod codegen;
mod conformance_fuzzylite;
mod conformance_jfuzzylogic;
mod convert_corpus;
mod experiment;
mod explain;
mod file_safety;
mod fuzzylite_exports;
mod language_docs;
mod layout;
mod lq;
mod lsp;
mod paper;
mod paper_rules;
mod plot;
mod qemu;
mod roundtrip;
mod ruletune;
mod shared;
mod table_backend;
mod tune;
mod tune_compare;
mod tune_imports;
