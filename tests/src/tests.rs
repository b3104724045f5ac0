//! The workspace's one integration-test binary; one module per topic.

mod shared;
mod cli;
mod paper_rules;
mod conformance_fuzzylite;
mod conformance_jfuzzylogic;
mod roundtrip;
mod experiment;
mod paper;
