//! Rule-base coverage over pairs of inputs: the cells of the term grid that no rule fires
//! for, which leave the output at its default there.
//!
//! A pair of inputs is examined when a `RULETABLE` spans it, or when the block's plain
//! rules over those two inputs cover at least half of their grid (the author evidently
//! meant a complete rule set). A rule counts for a cell when its condition is a
//! combination of `var IS term` clauses over those inputs under `AND` and `OR` (a subset
//! is enough: `e IS PB` alone covers the whole `PB` row; `e IS NOT PB` covers every other
//! row). Rules with hedges, `NOT (...)` or other variables are not counted, so a gap they
//! fill is still reported: that errs towards a warning.

use fcl_lang::ast::{Condition, FbMember, FunctionBlock, RuleBlockItem, Span, VarKind};
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::scope::Scope;

/// At most this many gaps are reported per pair of inputs and output.
const MAX_GAPS: usize = 10;

/// One rule as coverage sees it.
struct Cover {
    /// The condition as a disjunction of conjunctions of `(variable, term)` clauses;
    /// `None` if it has a form coverage does not read.
    pattern: Option<Vec<Vec<(usize, usize)>>>,
    /// The outputs it assigns.
    outputs: Vec<usize>,
}

/// A pair of inputs to examine and where to point when a cell is missing.
struct Grid {
    rows: usize,
    cols: usize,
    outputs: Vec<usize>,
    /// Where to point for cell `(i, j)`.
    locate: Vec<Span>,
}

/// Warns about every uncovered cell of each examined pair of inputs.
pub fn check_coverage(block: &FunctionBlock, scope: &Scope, diags: &mut Vec<Diagnostic>) {
    let mut covers = Vec::new();
    let mut grids: Vec<Grid> = Vec::new();
    let mut plain_at = None;
    for member in &block.members {
        let FbMember::RuleBlock(rule_block) = member else {
            continue;
        };
        for item in &rule_block.items {
            match item {
                RuleBlockItem::Rule(rule) => {
                    plain_at.get_or_insert(rule_block.name.as_ref().map_or(rule.span, |n| n.span));
                    covers.push(Cover {
                        pattern: dnf(&rule.condition, scope),
                        outputs: rule
                            .conclusions
                            .iter()
                            .filter_map(|c| scope.var(&c.var.name))
                            .collect(),
                    });
                }
                RuleBlockItem::RuleTable(table) => {
                    let (Some(r), Some(c)) = (
                        input(scope, &table.row_var.name),
                        input(scope, &table.col_var.name),
                    ) else {
                        continue;
                    };
                    let outputs: Vec<Option<usize>> =
                        table.outputs.iter().map(|o| scope.var(&o.name)).collect();
                    let (nr, nc) = (scope.vars[r].terms.len(), scope.vars[c].terms.len());
                    let mut locate = vec![table.row_var.span; nr * nc];
                    let cols: Vec<Option<usize>> = table
                        .columns
                        .iter()
                        .map(|h| scope.vars[c].term(&h.name))
                        .collect();
                    for row in &table.rows {
                        let Some(i) = scope.vars[r].term(&row.term.name) else {
                            continue;
                        };
                        for cell_at in locate[i * nc..(i + 1) * nc].iter_mut() {
                            *cell_at = row.term.span;
                        }
                        for (cell, col) in row.cells.iter().zip(&cols) {
                            let Some(j) = *col else { continue };
                            locate[i * nc + j] = cell.span;
                            if cell.terms.len() != outputs.len() {
                                // A malformed cell is reported as such; count it as
                                // covering every output rather than report it twice.
                                covers.push(Cover {
                                    pattern: Some(vec![vec![(r, i), (c, j)]]),
                                    outputs: outputs.iter().flatten().copied().collect(),
                                });
                                continue;
                            }
                            let written = cell
                                .terms
                                .iter()
                                .zip(&outputs)
                                .filter_map(|(t, o)| t.as_ref().and(*o))
                                .collect();
                            covers.push(Cover {
                                pattern: Some(vec![vec![(r, i), (c, j)]]),
                                outputs: written,
                            });
                        }
                    }
                    grids.push(Grid {
                        rows: r,
                        cols: c,
                        outputs: outputs.into_iter().flatten().collect(),
                        locate,
                    });
                }
                RuleBlockItem::Setting(_) => {}
            }
        }
    }
    if let Some(at) = plain_at {
        add_plain_grids(scope, &covers, at, &mut grids);
    }
    for grid in &grids {
        report(scope, grid, &covers, diags);
    }
}

fn input(scope: &Scope, name: &str) -> Option<usize> {
    scope
        .var(name)
        .filter(|&v| scope.vars[v].kind == VarKind::Input)
}

/// The condition in disjunctive normal form over plain input clauses, if it has one.
fn dnf(condition: &Condition, scope: &Scope) -> Option<Vec<Vec<(usize, usize)>>> {
    match condition {
        Condition::Is {
            var,
            negated,
            hedges,
            term,
            ..
        } if hedges.is_empty() => {
            let v = input(scope, &var.name)?;
            let t = scope.vars[v].term(&term.name)?;
            if *negated {
                let others = (0..scope.vars[v].terms.len()).filter(|&o| o != t);
                Some(others.map(|o| vec![(v, o)]).collect())
            } else {
                Some(vec![vec![(v, t)]])
            }
        }
        Condition::And(a, b, _) => {
            let (a, b) = (dnf(a, scope)?, dnf(b, scope)?);
            Some(
                a.iter()
                    .flat_map(|x| b.iter().map(move |y| x.iter().chain(y).copied().collect()))
                    .collect(),
            )
        }
        Condition::Or(a, b, _) => {
            let mut a = dnf(a, scope)?;
            a.extend(dnf(b, scope)?);
            Some(a)
        }
        _ => None,
    }
}

/// Whether `cover` fires for row term `i` of `r` and column term `j` of `c` alone.
fn covers_cell(cover: &Cover, r: usize, i: usize, c: usize, j: usize) -> bool {
    let Some(pattern) = &cover.pattern else {
        return false;
    };
    pattern.iter().any(|conjunction| {
        !conjunction.is_empty()
            && conjunction
                .iter()
                .all(|&(v, t)| (v == r && t == i) || (v == c && t == j))
    })
}

/// Adds the pairs of inputs that plain rules evidently mean to cover completely.
fn add_plain_grids(scope: &Scope, covers: &[Cover], at: Span, grids: &mut Vec<Grid>) {
    let inputs: Vec<usize> = (0..scope.vars.len())
        .filter(|&v| scope.vars[v].kind == VarKind::Input)
        .collect();
    for (k, &r) in inputs.iter().enumerate() {
        for &c in &inputs[k + 1..] {
            if grids
                .iter()
                .any(|g| (g.rows, g.cols) == (r, c) || (g.rows, g.cols) == (c, r))
            {
                continue;
            }
            let (nr, nc) = (scope.vars[r].terms.len(), scope.vars[c].terms.len());
            if nr == 0 || nc == 0 {
                continue;
            }
            let pair_rules: Vec<&Cover> = covers
                .iter()
                .filter(|cv| {
                    cv.pattern.as_ref().is_some_and(|p| {
                        p.iter().any(|conj| {
                            conj.iter().any(|&(v, _)| v == r) && conj.iter().any(|&(v, _)| v == c)
                        })
                    })
                })
                .collect();
            if pair_rules.is_empty() {
                continue;
            }
            let covered = (0..nr * nc)
                .filter(|&cell| {
                    covers
                        .iter()
                        .any(|cv| covers_cell(cv, r, cell / nc, c, cell % nc))
                })
                .count();
            if 2 * covered < nr * nc {
                continue;
            }
            let mut outputs: Vec<usize> = pair_rules
                .iter()
                .flat_map(|cv| cv.outputs.iter().copied())
                .collect();
            outputs.sort_unstable();
            outputs.dedup();
            grids.push(Grid {
                rows: r,
                cols: c,
                outputs,
                locate: vec![at; nr * nc],
            });
        }
    }
}

fn report(scope: &Scope, grid: &Grid, covers: &[Cover], diags: &mut Vec<Diagnostic>) {
    let (rv, cv) = (&scope.vars[grid.rows], &scope.vars[grid.cols]);
    let nc = cv.terms.len();
    for &out in &grid.outputs {
        let gaps: Vec<(usize, usize)> = (0..rv.terms.len())
            .flat_map(|i| (0..nc).map(move |j| (i, j)))
            .filter(|&(i, j)| {
                !covers.iter().any(|cover| {
                    cover.outputs.contains(&out) && covers_cell(cover, grid.rows, i, grid.cols, j)
                })
            })
            .collect();
        let subject = if grid.outputs.len() > 1 {
            format!("no rule for `{}` covers", scope.vars[out].name())
        } else {
            "no rule covers".to_string()
        };
        for (n, &(i, j)) in gaps.iter().enumerate().take(MAX_GAPS) {
            let mut d = Diagnostic::warning(
                Code::CoverageGap,
                format!(
                    "{subject} {} IS {} AND {} IS {}",
                    rv.name(),
                    rv.terms[i].name,
                    cv.name(),
                    cv.terms[j].name
                ),
                grid.locate[i * nc + j],
            )
            .with_label("uncovered combination")
            .with_note(format!(
                "where only this combination fires, `{}` falls back to its DEFAULT",
                scope.vars[out].name()
            ));
            if n + 1 == MAX_GAPS && gaps.len() > MAX_GAPS {
                d = d.with_note(format!(
                    "{} more gaps like this are not listed",
                    gaps.len() - MAX_GAPS
                ));
            }
            diags.push(d);
        }
    }
}
