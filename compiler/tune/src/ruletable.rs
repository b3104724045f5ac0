//! Rule-table consequents as a discrete tuning space.
//!
//! ```text
//! VARY gains.dKp.TABLE;                              (* every cell of dKp's RULETABLE *)
//! VARY gains.dKd.TABLE IN (NM, NS, ZE, PS, PM);      (* ... choosing among these terms *)
//! VARY gains.dKi.CELL (NB, PS) IN (NB, NM, NS);      (* one cell: row NB, column PS *)
//! ```
//!
//! Each varied cell entry is a choice among the output's terms (by default all of them, in
//! the order they are written). The search ([`search`]) is coordinate descent over the
//! cells: each cell tries its neighbouring terms in that order, and a move is accepted
//! when it improves the candidate "feasibility first" (a smaller constraint violation
//! wins, then a smaller objective). It is seeded (the order the cells are visited in) and
//! bounded in evaluations. Every candidate table is written into the function block's
//! source text and lowered as `fcl simulate` would lower the tuned file ([`edit`]), and
//! simulated on the same scenarios with the same road seeds (common random numbers), so
//! that two tables are compared on the same roads ([`problem`]).
//!
//! [`locate`] resolves the VARY paths against the file's function blocks.

pub mod edit;
pub mod locate;
pub mod problem;
pub mod search;

use fcl_lang::ast::Span;

pub use edit::TableEdit;

/// The default bound on evaluated tables (`EVALUATIONS`): one sweep of the paper's
/// 49-cell table for one output, both neighbours of every cell, with room to spare.
pub const DEFAULT_EVALUATIONS: usize = 200;

/// The largest `EVALUATIONS` a TUNE block may ask for.
pub const MAX_EVALUATIONS: usize = 100_000;

/// The default `SEARCH_SEED`, which orders the cells in each sweep.
pub const DEFAULT_SEED: u64 = 1;

/// One varied entry of a rule-table cell: the output term written there, and the terms
/// it may become.
#[derive(Clone, Debug, PartialEq)]
pub struct TunedCell {
    /// `gains.dKp.CELL(NB, PS)`, for reports.
    pub path: String,
    /// The span of the written term, replaced when writing the tuned file.
    pub span: Span,
    /// The terms the entry may take, in neighbour order (the output's terms as written, or
    /// the VARY's `IN` list).
    pub choices: Vec<String>,
    /// The index in `choices` of the term written in the file.
    pub start: usize,
}

/// A TUNE block over rule-table cells: what is varied and the search's budget and seed.
#[derive(Clone, Debug)]
pub struct TableTune {
    /// The varied cells and the function block they are written back into.
    pub edit: TableEdit,
    /// The bound on evaluated tables (`EVALUATIONS`), the start included.
    pub evaluations: usize,
    /// The seed of the cell order (`SEARCH_SEED`).
    pub seed: u64,
}
