//! Rules and rule tables: name resolution, direction (inputs are read, outputs written),
//! table shapes, weights, and which terms and outputs the rules use.

use fcl_lang::ast::{
    Conclusion, Condition, Expr, FbMember, FunctionBlock, Ident, RuleBlockItem, RuleTable,
    RuleTableCell, RuleTableRow, Span, VarKind,
};
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::number;
use super::scope::Scope;
use super::suggest::did_you_mean;
use fcl_lang::vocab::Hedge;

/// What the rules of a block use, for the unused-term and unwritten-output checks.
pub struct Usage {
    /// `used[v][t]`: whether some rule mentions term `t` of variable `v`.
    pub used: Vec<Vec<bool>>,
    /// `written[v]`: whether some rule assigns variable `v`.
    pub written: Vec<bool>,
    /// Whether the block has any rule or rule table at all.
    pub any_rule: bool,
}

/// Checks every rule and rule table of `block`, in evaluation order.
pub fn check_rules(block: &FunctionBlock, scope: &Scope, diags: &mut Vec<Diagnostic>) -> Usage {
    let mut usage = Usage {
        used: scope
            .vars
            .iter()
            .map(|v| vec![false; v.terms.len()])
            .collect(),
        written: vec![false; scope.vars.len()],
        any_rule: false,
    };
    for member in &block.members {
        let FbMember::RuleBlock(rule_block) = member else {
            continue;
        };
        for item in &rule_block.items {
            match item {
                RuleBlockItem::Setting(_) => {}
                RuleBlockItem::Rule(rule) => {
                    usage.any_rule = true;
                    check_condition(&rule.condition, scope, &mut usage, diags);
                    for conclusion in &rule.conclusions {
                        check_conclusion(conclusion, scope, &mut usage, diags);
                    }
                    // Outputs become readable (chained) only after the rule has run.
                    for conclusion in &rule.conclusions {
                        if let Some(v) = scope.var(&conclusion.var.name) {
                            usage.written[v] = true;
                        }
                    }
                    if let Some(w) = &rule.weight {
                        check_weight(w, diags);
                    }
                }
                RuleBlockItem::RuleTable(table) => {
                    usage.any_rule = true;
                    check_table(table, scope, &mut usage, diags);
                }
            }
        }
    }
    usage
}

/// Resolves `ident` to a variable, or reports it.
fn resolve_var(
    ident: &Ident,
    scope: &Scope,
    expected: &str,
    diags: &mut Vec<Diagnostic>,
) -> Option<usize> {
    let found = scope.var(&ident.name);
    if found.is_none() {
        diags.push(scope.unresolved_variable(ident, expected));
    }
    found
}

/// Resolves `term` as a term of variable `var`, marking it used, or reports it.
fn resolve_term(
    var: usize,
    term: &Ident,
    scope: &Scope,
    usage: &mut Usage,
    diags: &mut Vec<Diagnostic>,
) {
    match scope.vars[var].term(&term.name) {
        Some(t) => usage.used[var][t] = true,
        None => diags.push(scope.unresolved_term(var, term)),
    }
}

fn check_hedges(hedges: &[Ident], diags: &mut Vec<Diagnostic>) {
    for hedge in hedges {
        if Hedge::lookup(&hedge.name).is_none() {
            let known: Vec<&str> = Hedge::ALL.iter().map(|h| h.name()).collect();
            let d = Diagnostic::error(
                Code::UnresolvedHedge,
                format!("unknown hedge `{}`", hedge.name),
                hedge.span,
            )
            .with_label("expected a hedge");
            let d = did_you_mean(d, &hedge.name, known.iter().copied());
            diags.push(d.with_note(format!("known hedges: {}", known.join(", "))));
        }
    }
}

fn check_condition(
    condition: &Condition,
    scope: &Scope,
    usage: &mut Usage,
    diags: &mut Vec<Diagnostic>,
) {
    match condition {
        Condition::Is {
            var, hedges, term, ..
        } => {
            check_hedges(hedges, diags);
            let Some(v) = resolve_var(var, scope, "an input variable", diags) else {
                return;
            };
            let info = &scope.vars[v];
            if info.kind == VarKind::Output && !usage.written[v] {
                diags.push(
                    Diagnostic::error(
                        Code::RuleReadsOutput,
                        format!("this rule reads output `{}` before any rule has written it", var.name),
                        var.span,
                    )
                    .with_label("an output, read here")
                    .with_secondary(info.decl.name.span, "declared as an output here")
                    .with_note("a condition reads inputs; an output may be read only by a later rule (chaining), after a rule has written it"),
                );
            }
            // `x IS any` is the `any` hedge unless the variable defines a term `any`.
            if hedges.is_empty()
                && term.name.eq_ignore_ascii_case("any")
                && info.term(&term.name).is_none()
            {
                return;
            }
            resolve_term(v, term, scope, usage, diags);
        }
        Condition::And(a, b, _) | Condition::Or(a, b, _) => {
            check_condition(a, scope, usage, diags);
            check_condition(b, scope, usage, diags);
        }
        Condition::Not(inner, _) => check_condition(inner, scope, usage, diags),
    }
}

fn check_conclusion(
    conclusion: &Conclusion,
    scope: &Scope,
    usage: &mut Usage,
    diags: &mut Vec<Diagnostic>,
) {
    check_hedges(&conclusion.hedges, diags);
    if let Some(w) = &conclusion.weight {
        check_weight(w, diags);
    }
    let Some(v) = resolve_var(&conclusion.var, scope, "an output variable", diags) else {
        return;
    };
    check_written_var(v, conclusion.var.span, scope, diags);
    resolve_term(v, &conclusion.term, scope, usage, diags);
}

/// Reports an assignment to an input.
fn check_written_var(v: usize, at: Span, scope: &Scope, diags: &mut Vec<Diagnostic>) {
    let info = &scope.vars[v];
    if info.kind == VarKind::Input {
        diags.push(
            Diagnostic::error(
                Code::RuleWritesInput,
                format!("a rule assigns input `{}`", info.name()),
                at,
            )
            .with_label("an input, assigned here")
            .with_secondary(info.decl.name.span, "declared as an input here")
            .with_note("conclusions assign output variables; inputs are set from outside"),
        );
    }
}

/// Rule weights must be finite and in [0, 1].
fn check_weight(weight: &Expr, diags: &mut Vec<Diagnostic>) {
    match number::require_finite(weight, "a rule weight") {
        Ok(w) if !(0.0..=1.0).contains(&w) => diags.push(
            Diagnostic::error(
                Code::InvalidNumber,
                format!("rule weight {w} is outside [0, 1]"),
                weight.span(),
            )
            .with_label("expected a weight between 0 and 1"),
        ),
        Ok(_) => {}
        Err(d) => diags.push(*d),
    }
}

fn check_table(table: &RuleTable, scope: &Scope, usage: &mut Usage, diags: &mut Vec<Diagnostic>) {
    if let Some(w) = &table.weight {
        check_weight(w, diags);
    }
    let row_var = resolve_var(
        &table.row_var,
        scope,
        "an input variable for the rows",
        diags,
    );
    let col_var = resolve_var(
        &table.col_var,
        scope,
        "an input variable for the columns",
        diags,
    );
    for (axis, ident) in [(row_var, &table.row_var), (col_var, &table.col_var)] {
        if let Some(v) = axis {
            check_axis_is_input(v, ident, scope, diags);
        }
    }
    let outputs: Vec<Option<usize>> = table
        .outputs
        .iter()
        .map(|out| {
            let v = resolve_var(out, scope, "an output variable", diags)?;
            check_written_var(v, out.span, scope, diags);
            usage.written[v] = true;
            Some(v)
        })
        .collect();
    if let Some(c) = col_var {
        for column in &table.columns {
            resolve_term(c, column, scope, usage, diags);
        }
    }
    let outputs_span = match (table.outputs.first(), table.outputs.last()) {
        (Some(first), Some(last)) => first.span.join(last.span),
        _ => table.span,
    };
    for row in &table.rows {
        if let Some(r) = row_var {
            resolve_term(r, &row.term, scope, usage, diags);
        }
        check_row_length(table, row, diags);
        for cell in &row.cells {
            check_cell(table, cell, &outputs, outputs_span, scope, usage, diags);
        }
    }
}

/// A rule table's row or column variable `v` (named by `ident`) must be an input.
fn check_axis_is_input(v: usize, ident: &Ident, scope: &Scope, diags: &mut Vec<Diagnostic>) {
    if scope.vars[v].kind == VarKind::Output {
        diags.push(
            Diagnostic::error(
                Code::RuleReadsOutput,
                format!(
                    "a rule table's rows and columns are inputs, but `{}` is an output",
                    ident.name
                ),
                ident.span,
            )
            .with_label("an output, read here")
            .with_secondary(scope.vars[v].decl.name.span, "declared as an output here"),
        );
    }
}

/// A rule table's row must have one cell per column.
fn check_row_length(table: &RuleTable, row: &RuleTableRow, diags: &mut Vec<Diagnostic>) {
    if row.cells.len() == table.columns.len() {
        return;
    }
    let header = table.columns.first().map(|c| c.span).unwrap_or(table.span);
    let header = table.columns.last().map_or(header, |c| header.join(c.span));
    diags.push(
        Diagnostic::error(
            Code::RuletableRowLength,
            format!(
                "row `{}` has {} cells, but the table has {} columns",
                row.term.name,
                row.cells.len(),
                table.columns.len()
            ),
            row.span,
        )
        .with_label(format!("expected {} cells", table.columns.len()))
        .with_secondary(header, "the columns"),
    );
}

/// A rule table's cell: one term (or `-`) per output of the table (`outputs`, resolved;
/// `outputs_span` for the message), each a term of its output.
fn check_cell(
    table: &RuleTable,
    cell: &RuleTableCell,
    outputs: &[Option<usize>],
    outputs_span: Span,
    scope: &Scope,
    usage: &mut Usage,
    diags: &mut Vec<Diagnostic>,
) {
    if cell.terms.len() != table.outputs.len() {
        let names: Vec<&str> = table.outputs.iter().map(|o| o.name.as_str()).collect();
        diags.push(
            Diagnostic::error(
                Code::RuletableCellArity,
                format!(
                    "a cell of this table holds {} terms, but the table assigns {} outputs",
                    cell.terms.len(),
                    table.outputs.len()
                ),
                cell.span,
            )
            .with_label(format!(
                "expected one term (or `-`) for each of {}",
                names.join(", ")
            ))
            .with_secondary(outputs_span, "the outputs"),
        );
        return;
    }
    for (term, out) in cell.terms.iter().zip(outputs) {
        if let (Some(term), Some(v)) = (term, out) {
            resolve_term(*v, term, scope, usage, diags);
        }
    }
}

/// Reports outputs that no rule writes and (as warnings) terms that no rule uses. A block
/// without any rule only defines terms (as jFuzzyLogic's membership-function demos do), so
/// it gets neither report.
pub fn check_usage(scope: &Scope, usage: &Usage, diags: &mut Vec<Diagnostic>) {
    if !usage.any_rule {
        return;
    }
    for (v, var) in scope.vars.iter().enumerate() {
        if var.kind == VarKind::Output && !usage.written[v] {
            diags.push(
                Diagnostic::error(
                    Code::UnwrittenOutput,
                    format!("no rule writes output `{}`", var.name()),
                    var.decl.name.span,
                )
                .with_label("declared here, never assigned")
                .with_note(format!(
                    "add a rule `... THEN {} IS <term>`, or remove the output",
                    var.name()
                )),
            );
        }
        if var.kind == VarKind::Local {
            continue;
        }
        for (t, term) in var.terms.iter().enumerate() {
            if !usage.used[v][t] {
                diags.push(
                    Diagnostic::warning(
                        Code::UnusedTerm,
                        format!(
                            "term `{}` of `{}` is not used by any rule",
                            term.name,
                            var.name()
                        ),
                        term.span,
                    )
                    .with_label("defined here"),
                );
            }
        }
    }
}
