//! Resolving `VARY fb.output.TABLE [IN (terms)]` and `VARY fb.output.CELL (row, column)
//! [IN (terms)]` to the cell entries they vary and the terms each may take.

use fcl_lang::ast::{
    Expr, FbMember, FunctionBlock, Ident, Path, RuleBlockItem, RuleTable, Span, Value, VarItem,
    VarKind,
};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::suggest::closest;

use super::TunedCell;
use crate::term::path::function_block;
use crate::term::{partition_names, setting};

/// Which entries a path names.
#[derive(Clone, Copy)]
pub enum Form<'a> {
    /// Every entry of the output in its rule tables (`.TABLE`).
    Table,
    /// The entry of one cell (`.CELL (row, column)`).
    Cell {
        /// The row's term of the row variable.
        row: &'a Ident,
        /// The column's term of the column variable.
        column: &'a Ident,
    },
}

/// Whether `path` is a rule-table path: three segments ending in `TABLE` or `CELL`.
pub fn is_table_path(path: &Path) -> bool {
    path.segments.len() == 3
        && ["TABLE", "CELL"]
            .iter()
            .any(|k| path.segments[2].name.eq_ignore_ascii_case(k))
}

/// The cell entries `path` (in `form`) names in the function blocks of this file, each
/// with `choices` (the output's terms when `None`, checked against them otherwise, at
/// `choices_at`). `None` when it names none (reported).
pub fn locate(
    blocks: &[&FunctionBlock],
    path: &Path,
    form: Form<'_>,
    choices: Option<(&[&Ident], Span)>,
    diags: &mut Vec<Diagnostic>,
) -> Option<(String, Vec<TunedCell>)> {
    let [fb, output, _] = path.segments.as_slice() else {
        return None;
    };
    let before = diags.len();
    let why_here = "`fcl tune` writes the tuned table into this file: the FUNCTION_BLOCK must \
                    be defined here (copy an imported one under a new name)";
    let block = function_block(blocks, &[], fb, Code::TuneTable, why_here, diags)?;
    let terms = output_terms(block, fb, output, diags)?;
    let choices = match choices {
        None => terms.clone(),
        Some((listed, at)) => checked_choices(listed, &terms, output, at, diags)?,
    };
    let tables: Vec<&RuleTable> = tables_of(block)
        .filter(|t| t.outputs.iter().any(|o| o.name == output.name))
        .collect();
    if tables.is_empty() {
        diags.push(
            Diagnostic::error(
                Code::TuneTable,
                format!("no RULETABLE of `{}` assigns `{}`", fb.name, output.name),
                output.span,
            )
            .with_label("no rule table for this output")
            .with_note(
                "VARY ... .TABLE and .CELL vary the cells of a RULETABLE; rules written as RULE lines are not varied",
            ),
        );
        return None;
    }
    let prefix = format!("{}.{}", fb.name, output.name);
    let entries = match form {
        Form::Table => table_entries(&tables, output, &prefix),
        Form::Cell { row, column } => {
            vec![cell_entry(&tables, output, row, column, &prefix, diags)?]
        }
    };
    let mut cells = Vec::new();
    for (path, term) in entries {
        let Some(start) = choices.iter().position(|c| *c == term.name) else {
            diags.push(
                Diagnostic::error(
                    Code::TuneTerm,
                    format!(
                        "`{path}` is written `{}`, which is not among its choices",
                        term.name
                    ),
                    term.span,
                )
                .with_label("the start of the search")
                .with_note(format!(
                    "add `{}` to the IN list: the search starts from the table as written",
                    term.name
                )),
            );
            continue;
        };
        cells.push(TunedCell {
            path,
            span: term.span,
            choices: choices.clone(),
            start,
        });
    }
    (diags.len() == before).then(|| (fb.name.clone(), cells))
}

/// The terms of output `output` of `block`, in the order they are written (TERM lines,
/// then a PARTITION's names).
fn output_terms(
    block: &FunctionBlock,
    fb: &Ident,
    output: &Ident,
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<String>> {
    let outputs: Vec<&Ident> = block
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::Vars(v) if v.kind == VarKind::Output => Some(v),
            _ => None,
        })
        .flat_map(|v| v.decls.iter().map(|d| &d.name))
        .collect();
    if !outputs.iter().any(|o| o.name == output.name) {
        let d = Diagnostic::error(
            Code::TuneTable,
            format!(
                "FUNCTION_BLOCK `{}` has no output `{}`",
                fb.name, output.name
            ),
            output.span,
        )
        .with_label("no such output")
        .with_secondary(fb.span, "in this function block");
        let names = || outputs.iter().map(|o| o.name.as_str());
        diags.push(match closest(&output.name, names()) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None => d.with_note(format!(
                "its outputs: {}",
                names().collect::<Vec<_>>().join(", ")
            )),
        });
        return None;
    }
    let section = block.members.iter().find_map(|m| match m {
        FbMember::Defuzzify(s) if s.var.name == output.name => Some(s),
        _ => None,
    })?;
    let mut terms: Vec<String> = section
        .items
        .iter()
        .filter_map(|i| match i {
            VarItem::Term(t) => Some(t.name.name.clone()),
            VarItem::Setting(_) => None,
        })
        .collect();
    if let Some(p) = setting(section, "PARTITION") {
        terms.extend(partition_names(&p.value).into_iter().map(String::from));
    }
    Some(terms)
}

/// `listed` (the IN list, at `at`) checked against the output's `terms`: known, distinct,
/// at least two.
fn checked_choices(
    listed: &[&Ident],
    terms: &[String],
    output: &Ident,
    at: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<String>> {
    let before = diags.len();
    for (k, t) in listed.iter().enumerate() {
        if !terms.contains(&t.name) {
            let d = Diagnostic::error(
                Code::TuneTerm,
                format!("output `{}` has no term `{}`", output.name, t.name),
                t.span,
            )
            .with_label("no such term");
            diags.push(match closest(&t.name, terms.iter().map(String::as_str)) {
                Some(s) => d.with_note(format!("did you mean `{s}`?")),
                None => d.with_note(format!("its terms: {}", terms.join(", "))),
            });
        } else if let Some(first) = listed[..k].iter().find(|f| f.name == t.name) {
            diags.push(
                Diagnostic::error(
                    Code::TuneTerm,
                    format!("`{}` is listed twice", t.name),
                    t.span,
                )
                .with_label("listed again here")
                .with_secondary(first.span, "first listed here"),
            );
        }
    }
    if listed.len() < 2 {
        diags.push(
            Diagnostic::error(
                Code::TuneTerm,
                "a cell needs at least two terms to choose from",
                at,
            )
            .with_label(format!("{} term", listed.len()))
            .with_note("list the terms the cell may take, e.g. `IN (NS, ZE, PS)`"),
        );
    }
    (diags.len() == before).then(|| listed.iter().map(|t| t.name.clone()).collect())
}

/// Every rule table of `block`.
fn tables_of(block: &FunctionBlock) -> impl Iterator<Item = &RuleTable> {
    block
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::RuleBlock(rb) => Some(rb),
            _ => None,
        })
        .flat_map(|rb| rb.items.iter())
        .filter_map(|i| match i {
            RuleBlockItem::RuleTable(t) => Some(t),
            _ => None,
        })
}

/// The entry of `output` in every non-empty cell of `tables`, row by row, with its path.
fn table_entries<'a>(
    tables: &[&'a RuleTable],
    output: &Ident,
    prefix: &str,
) -> Vec<(String, &'a Ident)> {
    let mut out = Vec::new();
    for t in tables {
        let Some(k) = t.outputs.iter().position(|o| o.name == output.name) else {
            continue;
        };
        for row in &t.rows {
            for (column, cell) in t.columns.iter().zip(&row.cells) {
                if let Some(Some(term)) = cell.terms.get(k) {
                    out.push((cell_path(prefix, &row.term, column), term));
                }
            }
        }
    }
    out
}

/// `gains.dKp.CELL(NB, PS)`.
fn cell_path(prefix: &str, row: &Ident, column: &Ident) -> String {
    format!("{prefix}.CELL({}, {})", row.name, column.name)
}

/// The entry of `output` in the cell (`row`, `column`) of the one table holding it.
fn cell_entry<'a>(
    tables: &[&'a RuleTable],
    output: &Ident,
    row: &Ident,
    column: &Ident,
    prefix: &str,
    diags: &mut Vec<Diagnostic>,
) -> Option<(String, &'a Ident)> {
    let path = cell_path(prefix, row, column);
    let mut found = Vec::new();
    for t in tables {
        let k = t.outputs.iter().position(|o| o.name == output.name)?;
        let c = t.columns.iter().position(|c| c.name == column.name);
        let r = t.rows.iter().find(|r| r.term.name == row.name);
        if let (Some(c), Some(r)) = (c, r) {
            found.push((t, r.cells.get(c).and_then(|cell| cell.terms.get(k))));
        }
    }
    match found.as_slice() {
        [(_, Some(Some(term)))] => Some((path, term)),
        [(t, _)] => {
            diags.push(
                Diagnostic::error(
                    Code::TuneTable,
                    format!("`{path}` has no rule for `{}`", output.name),
                    row.span.join(column.span),
                )
                .with_label("`-` in the table")
                .with_secondary(t.span, "this table")
                .with_note("a `-` cell has no consequent to choose: write a term there to tune it"),
            );
            None
        }
        [] => {
            diags.push(unknown_cell(tables[0], row, column));
            None
        }
        [(a, _), (b, _), ..] => {
            diags.push(
                Diagnostic::error(
                    Code::TuneTable,
                    format!("two rule tables hold `{path}`"),
                    row.span.join(column.span),
                )
                .with_label("which table's cell?")
                .with_secondary(a.span, "one table")
                .with_secondary(b.span, "another")
                .with_note("merge the tables, or vary `.TABLE`"),
            );
            None
        }
    }
}

/// No row `row` or no column `column` in `table`.
fn unknown_cell(table: &RuleTable, row: &Ident, column: &Ident) -> Diagnostic {
    let rows: Vec<&str> = table.rows.iter().map(|r| r.term.name.as_str()).collect();
    let columns: Vec<&str> = table.columns.iter().map(|c| c.name.as_str()).collect();
    let (what, name, names, var) = if rows.contains(&row.name.as_str()) {
        ("column", column, columns, &table.col_var)
    } else {
        ("row", row, rows, &table.row_var)
    };
    let d = Diagnostic::error(
        Code::TuneTable,
        format!("the rule table has no {what} `{}`", name.name),
        name.span,
    )
    .with_label(format!("not a {what} of `{}`", var.name))
    .with_secondary(table.span, "the table");
    match closest(&name.name, names.iter().copied()) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d.with_note(format!("its {what}s: {}", names.join(", "))),
    }
}

/// The `(row, column)` idents of a CELL's argument list, or an error at `at`.
#[allow(clippy::result_large_err, reason = "diagnostics are the cold path")]
pub fn cell_arguments(value: Option<&Value>, at: Span) -> Result<(&Ident, &Ident), Diagnostic> {
    if let Some(Value::List { items, .. }) = value
        && let [a, b] = items.as_slice()
        && let (Some(a), Some(b)) = (name(a), name(b))
    {
        return Ok((a, b));
    }
    Err(
        Diagnostic::error(Code::TypeMismatch, "expected the cell's row and column", at)
            .with_label("write `CELL (row_term, column_term)`, e.g. `CELL (NB, PS)`"),
    )
}

/// The idents of an `IN (T1, T2, ...)` list, or an error at the value.
#[allow(clippy::result_large_err, reason = "diagnostics are the cold path")]
pub fn term_list(value: Option<&Value>, at: Span) -> Result<(Vec<&Ident>, Span), Diagnostic> {
    if let Some(Value::List { items, span }) = value
        && let Some(names) = items.iter().map(name).collect::<Option<Vec<_>>>()
    {
        return Ok((names, *span));
    }
    // `IN (PS)` parses as a parenthesised name: a list of one, which the caller rejects.
    if let Some(v @ Value::Expr(Expr::Path(_))) = value
        && let Some(n) = name(v)
    {
        return Ok((vec![n], n.span));
    }
    Err(
        Diagnostic::error(Code::TypeMismatch, "expected a list of terms after IN", at)
            .with_label("write `IN (NS, ZE, PS)`: the terms the cells may take"),
    )
}

/// A bare name.
fn name(v: &Value) -> Option<&Ident> {
    match v {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Some(&p.segments[0]),
        _ => None,
    }
}
