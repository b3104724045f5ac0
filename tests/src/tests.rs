//! The workspace's one integration-test binary; one module per topic.

mod cli;
mod codegen;
mod conformance_fuzzylite;
mod conformance_jfuzzylogic;
mod experiment;
mod language_docs;
mod layout;
mod lq;
mod paper;
mod paper_rules;
mod roundtrip;
mod shared;
mod table_backend;
mod tune;
