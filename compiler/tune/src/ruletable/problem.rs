//! A TUNE block over rule-table cells as a [`DiscreteProblem`]: each candidate table is
//! re-lowered once and simulated on every scenario with the same seeds, by the same
//! [`ExperimentProblem`] the SQP tuner uses.

use rayon::prelude::*;

use super::TableEdit;
use super::search::DiscreteProblem;
use crate::experiment::ExperimentProblem;
use crate::problem::{Evaluation, EvaluationError};

/// Candidate tables of `edit`, evaluated on `experiment`'s scenarios.
pub struct TableProblem<'a> {
    /// The scenarios, the reference runs, the objective and the constraints.
    pub experiment: &'a ExperimentProblem,
    /// The varied cells and the block they are written into.
    pub edit: &'a TableEdit,
    /// The values of `experiment`'s varied CONTROLLER settings every table runs at (empty
    /// for a TUNE block alone; a COMPARE's nested start gives the gains of another block).
    pub at: &'a [f64],
}

impl DiscreteProblem for TableProblem<'_> {
    fn choices(&self) -> Vec<usize> {
        self.edit.cells.iter().map(|c| c.choices.len()).collect()
    }

    fn start(&self) -> Vec<usize> {
        self.edit.start()
    }

    fn evaluate_many(&self, candidates: &[Vec<usize>]) -> Vec<Result<Evaluation, EvaluationError>> {
        let controllers = candidates
            .par_iter()
            .map(|c| self.edit.controller(c))
            .collect();
        self.experiment.evaluate_controllers(self.at, controllers)
    }
}
