//! VARY statements over rule-table cells (`fb.output.TABLE`, `fb.output.CELL (row,
//! column)`, each with an optional `IN (terms)`), the `EVALUATIONS` and `SEARCH_SEED` keys
//! of the search, and the controller and edit they make ([`crate::ruletable`]).

use fcl_lang::ast::{Expr, Path, Span, Statement, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::InFile;
use super::controller::controller_block;
use super::function_block::running_controller;
use crate::ruletable::locate::{self, Form, cell_arguments, term_list};
use crate::ruletable::{
    DEFAULT_EVALUATIONS, DEFAULT_SEED, MAX_EVALUATIONS, TableEdit, TableTune, TunedCell,
};
use fcl_experiment::Experiment;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::values::whole_number;

/// The rule-table VARY statements read so far.
#[derive(Default)]
pub(super) struct Cells {
    /// The varied entries, in VARY order.
    cells: Vec<TunedCell>,
    /// The function block of the first, and where its VARY path is.
    block: Option<(String, Span)>,
}

impl Cells {
    /// Whether no rule-table VARY was read.
    pub(super) fn is_empty(&self) -> bool {
        self.block.is_none()
    }

    /// Where the first rule-table VARY path is.
    pub(super) fn first(&self) -> Option<Span> {
        self.block.as_ref().map(|(_, at)| *at)
    }

    /// Reads `VARY fb.output.TABLE|CELL ...` (`s`, whose path is `path`).
    pub(super) fn read(
        &mut self,
        s: &Statement,
        path: &Path,
        file: &InFile<'_>,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<()> {
        let mut args = s.args[1..].iter().peekable();
        let form = if path.segments[2].name.eq_ignore_ascii_case("CELL") {
            let (row, column) = ok(cell_arguments(args.next(), path.span), diags)?;
            Form::Cell { row, column }
        } else {
            Form::Table
        };
        let mut listed = None;
        while let Some(a) = args.next() {
            match a {
                Value::Expr(Expr::Path(p))
                    if p.segments.len() == 1 && p.segments[0].name.eq_ignore_ascii_case("IN") =>
                {
                    listed = Some(ok(term_list(args.next(), p.span), diags)?);
                }
                other => {
                    diags.push(
                        Diagnostic::error(
                            Code::UnexpectedArgument,
                            "unexpected argument",
                            other.span(),
                        )
                        .with_label(
                            "expected `IN (term, term, ...)`: the terms the cells may take",
                        ),
                    );
                    return None;
                }
            }
        }
        let choices = listed.as_ref().map(|(l, at)| (l.as_slice(), *at));
        let (block, cells) = locate::locate(file.function_blocks, path, form, choices, diags)?;
        match &self.block {
            Some((first, at)) if *first != block => {
                diags.push(
                    Diagnostic::error(
                        Code::TuneParameter,
                        "a TUNE block tunes one controller and its one function block",
                        path.segments[0].span,
                    )
                    .with_label(format!("a table of `{block}`"))
                    .with_secondary(*at, format!("a table of `{first}`")),
                );
                return None;
            }
            Some(_) => {}
            None => self.block = Some((block, path.span)),
        }
        for c in cells {
            if let Some(first) = self.cells.iter().find(|o| o.span == c.span) {
                diags.push(
                    Diagnostic::error(
                        Code::DuplicateKey,
                        format!("`{}` is varied twice", c.path),
                        path.span,
                    )
                    .with_label("varied again here")
                    .with_secondary(first.span, "the cell"),
                );
                return None;
            }
            self.cells.push(c);
        }
        Some(())
    }

    /// The search over the cells read: the controller that runs their block, its edit, and
    /// the `EVALUATIONS` and `SEARCH_SEED` keys. Index, error sign and search.
    pub(super) fn finish(
        self,
        keys: &Keys<'_>,
        file: &InFile<'_>,
        experiment: &Experiment,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<(usize, f64, TableTune)> {
        let (block_name, at) = self.block?;
        let (evaluations, seed) = search_keys(keys, diags);
        let (index, sign) = running_controller(file, experiment, &block_name, at, None, diags)?;
        let fb = file
            .function_blocks
            .iter()
            .find(|b| b.name.as_ref().is_some_and(|n| n.name == block_name))?;
        let controller = controller_block(file.blocks, &experiment.controllers[index].name)?;
        let edit = TableEdit::new(file.source, fb, self.cells, controller);
        Some((
            index,
            sign,
            TableTune {
                edit,
                evaluations: evaluations?,
                seed: seed?,
            },
        ))
    }
}

/// `EVALUATIONS` (default [`DEFAULT_EVALUATIONS`], at most [`MAX_EVALUATIONS`]) and
/// `SEARCH_SEED` (default [`DEFAULT_SEED`]); each `None` when invalid (reported).
fn search_keys(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> (Option<usize>, Option<u64>) {
    let evaluations = match keys.get("EVALUATIONS") {
        None => Some(DEFAULT_EVALUATIONS),
        Some(v) => ok(whole_number(v), diags).and_then(|n| {
            if (1..=MAX_EVALUATIONS as u64).contains(&n) {
                Some(n as usize)
            } else {
                diags.push(
                    Diagnostic::error(
                        Code::OutOfRange,
                        format!("`EVALUATIONS` must be between 1 and {MAX_EVALUATIONS}"),
                        v.span(),
                    )
                    .with_label(format!("{n} evaluations")),
                );
                None
            }
        }),
    };
    let seed = match keys.get("SEARCH_SEED") {
        None => Some(DEFAULT_SEED),
        Some(v) => ok(whole_number(v), diags),
    };
    (evaluations, seed)
}

/// `EVALUATIONS` or `SEARCH_SEED` in a TUNE block that varies no rule-table cell: an error
/// naming the key (they bound and seed the rule-table search only).
pub(super) fn check_unused_search_keys(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) {
    for key in ["EVALUATIONS", "SEARCH_SEED"] {
        if let Some(s) = keys.setting(key) {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    format!("`{key}` applies to a rule-table search"),
                    s.span,
                )
                .with_label("this block varies no rule-table cell")
                .with_note(
                    "`EVALUATIONS` and `SEARCH_SEED` go with `VARY fb.output.TABLE` or `.CELL`; \
                     the SQP over numbers stops at `MAX_ITERATIONS`",
                ),
            );
        }
    }
}
