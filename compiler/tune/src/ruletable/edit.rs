//! Candidate tables as edited source text: each varied cell entry's term replaced by span,
//! the block re-lowered, and the tuned file written with only those spans changed.

use fcl_lang::ast::{DataBlock, FunctionBlock};
use fcl_lang::diagnostic::Diagnostic;
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::fuzzy::FuzzySystem;

use super::TunedCell;
use crate::term::{EditError, lower_system, relower};

/// The function block holding the varied cells, re-lowered for each candidate table.
#[derive(Clone, Debug)]
pub struct TableEdit {
    /// The function block's name.
    pub block: String,
    /// The varied cell entries, in VARY order (the order of a candidate's choices).
    pub cells: Vec<TunedCell>,
    /// The block's source text.
    text: String,
    /// Where the text starts in the file.
    offset: usize,
    /// The tuned CONTROLLER block, lowered against the edited block.
    controller: DataBlock,
}

impl TableEdit {
    /// The edit of `block` (defined in `source`) for the varied `cells`, run by
    /// `controller`.
    pub fn new(
        source: &str,
        block: &FunctionBlock,
        cells: Vec<TunedCell>,
        controller: &DataBlock,
    ) -> Self {
        TableEdit {
            block: block
                .name
                .as_ref()
                .map_or_else(String::new, |n| n.name.clone()),
            cells,
            text: source[block.span.start..block.span.end].to_string(),
            offset: block.span.start,
            controller: controller.clone(),
        }
    }

    /// The table as written: every cell's start choice.
    pub fn start(&self) -> Vec<usize> {
        self.cells.iter().map(|c| c.start).collect()
    }

    /// The tuned controller running the table `choice` (one index per cell into its
    /// choices).
    pub fn controller(&self, choice: &[usize]) -> Result<ControllerSpec, EditError> {
        let text = self.edited_text(choice)?;
        relower(&self.block, &text, &self.controller, &|| {
            self.changed(choice)
        })
    }

    /// The function block lowered with the table `choice`, for evaluating it directly.
    pub fn system(&self, choice: &[usize]) -> Result<FuzzySystem, EditError> {
        let text = self.edited_text(choice)?;
        lower_system(&self.block, &text, &|| self.changed(choice))
    }

    /// The cells `choice` changes, as "`path` = TERM, ..." ("the written table" when none).
    pub fn changed(&self, choice: &[usize]) -> String {
        let changed: Vec<String> = (self.cells.iter().zip(choice))
            .filter(|(c, i)| c.start != **i)
            .map(|(c, i)| format!("`{}` = {}", c.path, c.choices[*i]))
            .collect();
        if changed.is_empty() {
            "the written table".into()
        } else {
            changed.join(", ")
        }
    }

    /// The block's text with each cell entry's term replaced by its choice.
    fn edited_text(&self, choice: &[usize]) -> Result<String, EditError> {
        check_choice(&self.cells, choice)?;
        Ok(replaced(&self.text, self.offset, &self.cells, choice))
    }
}

/// `Err` unless `choice` has one valid index per cell (a tuner bug, not the user's).
fn check_choice(cells: &[TunedCell], choice: &[usize]) -> Result<(), EditError> {
    if choice.len() != cells.len() || cells.iter().zip(choice).any(|(c, i)| *i >= c.choices.len()) {
        return Err(EditError::ValueCount {
            expected: cells.len(),
            got: choice.len(),
        });
    }
    Ok(())
}

/// `text` (which starts at file offset `offset`) with each cell's span replaced by its
/// chosen term, from the last span back so the earlier offsets stay valid.
fn replaced(text: &str, offset: usize, cells: &[TunedCell], choice: &[usize]) -> String {
    let mut edits: Vec<(&TunedCell, usize)> = cells.iter().zip(choice.iter().copied()).collect();
    edits.sort_by_key(|(c, _)| std::cmp::Reverse(c.span.start));
    let mut out = text.to_string();
    for (c, i) in edits {
        out.replace_range(c.span.start - offset..c.span.end - offset, &c.choices[i]);
    }
    out
}

/// `source` with each varied cell's term replaced by its entry of `choice`, and every
/// other byte kept. The result is parsed once more, so that an edit that broke the file is
/// an error here rather than a file that no longer loads.
#[allow(
    clippy::result_large_err,
    reason = "the parser returns a plain Diagnostic"
)]
pub fn tuned_source(
    source: &str,
    cells: &[TunedCell],
    choice: &[usize],
) -> Result<String, Diagnostic> {
    let out = replaced(source, 0, cells, choice);
    fcl_lang::parse(&out)?;
    Ok(out)
}
