//! The fcl runtime: everything that runs, and nothing that parses.
//!
//! It holds the lowered fuzzy system and its exact inference engine, the 7-DOF full-car
//! model, road inputs, controllers, integrators, metrics and the simulation loop. It never
//! depends on the language front end, the solver or the command line, so that generated
//! code and simulation users link only what they run.

pub mod analysis;
pub mod control;
pub mod evaluator;
pub mod fuzzy;
pub mod metrics;
pub mod road;
pub mod sim;
pub mod table;
pub mod vehicle;
