//! The tuner: SQP with a trust region over a [`problem::Problem`], each subproblem a QP
//! solved by clarabel, and the experiment problem behind `fcl tune`.
//!
//! - [`problem`]: the interface the optimiser sees (bounded parameters, objective and
//!   constraint values), so the algorithm is tested on analytic functions;
//! - [`qp`]: the clarabel subproblem;
//! - [`sqp`]: the trust-region SQP loop and its stopping tests;
//! - [`block`]: lowering a `TUNE` block against the file's experiments;
//! - [`experiment`]: a TUNE block as a [`problem::Problem`] (simulations with common
//!   random numbers, in parallel);
//! - [`edit`]: writing tuned values back into the source text.
//!
//! Like the rest of the library, nothing here does I/O; `fcl tune` does. docs/tuning.md is
//! the user's guide.

pub mod problem;
pub mod qp;
pub mod sqp;
