//! Expands the two shorthand constructs of our FCL into plain IEC constructs, so that the
//! checker, the lowering and the exporters see only ordinary terms and rules:
//!
//! - `RULETABLE` → one `RULE` per non-empty cell:
//!   `IF row_var IS row_term AND col_var IS col_term THEN out_1 IS cell_1, ...`, spans on
//!   the cell (the condition and conclusion spans are the cell's; names keep their own).
//! - `PARTITION := (A, B, ...)` → `N` evenly spaced terms over the section's `RANGE`: for
//!   range `[lo, hi]` peaks `p_i = lo + i·h`, `h = (hi - lo) / (N - 1)` (the last peak is `hi`
//!   exactly); inner terms `Triangle p_(i-1) p_i p_(i+1)`; the two ends are IEC point lists
//!   `(lo, 1) (p_1, 0)` and `(p_(N-2), 0) (hi, 1)`. A point list holds its end values
//!   beyond its first and last points in IEC 61131-7, fuzzylite (`Discrete`) and
//!   jFuzzyLogic alike, so the ends are shoulders that stay at 1 outside the range, finite
//!   in every format (a `Trapezoid` shoulder would need an infinite vertex). Inside the
//!   range the memberships sum to 1: between two peaks exactly two terms are non-zero and
//!   they are complementary linear pieces on the same two points.
//!
//! This is the one place `fcl-lang` does arithmetic on literals. What cannot be expanded
//! (no or non-literal range, fewer than two names, a cell/column count mismatch) is left
//! as written for the checker to report; desugaring never fails and never panics.

mod origin;

pub use origin::{RuleOrigin, RuleSource, rule_sources};

use crate::ast::{
    Conclusion, Condition, Expr, FbMember, File, Ident, Item, Point, Rule, RuleBlockItem,
    RuleTable, Setting, Shape, Span, Term, Value, VarItem, VarSection,
};

/// The tree with every `RULETABLE` and `PARTITION` expanded; everything else unchanged.
pub fn desugar(file: &File) -> File {
    let mut out = file.clone();
    for item in &mut out.items {
        let Item::FunctionBlock(fb) = item else {
            continue;
        };
        let decl_ranges: Vec<(String, Expr, Expr)> = fb
            .members
            .iter()
            .filter_map(|m| match m {
                FbMember::Vars(vb) => Some(vb),
                _ => None,
            })
            .flat_map(|vb| &vb.decls)
            .filter_map(|d| {
                let (lo, hi) = d.range.clone()?;
                Some((d.name.name.clone(), lo, hi))
            })
            .collect();
        for member in &mut fb.members {
            match member {
                FbMember::Fuzzify(sec) | FbMember::Defuzzify(sec) => {
                    let decl = decl_ranges
                        .iter()
                        .find(|(name, _, _)| *name == sec.var.name)
                        .map(|(_, lo, hi)| (lo, hi));
                    expand_partitions(sec, decl);
                }
                FbMember::RuleBlock(rb) => {
                    let items = std::mem::take(&mut rb.items);
                    for item in items {
                        match item {
                            RuleBlockItem::RuleTable(table) => match expand_table(&table) {
                                Some(rules) => {
                                    rb.items.extend(rules.into_iter().map(RuleBlockItem::Rule))
                                }
                                None => rb.items.push(RuleBlockItem::RuleTable(table)),
                            },
                            other => rb.items.push(other),
                        }
                    }
                }
                FbMember::Vars(_) | FbMember::Options(_) => {}
            }
        }
    }
    out
}

fn literal(expr: &Expr) -> Option<f64> {
    crate::interop::literal_value(expr)
}

fn is_key(setting: &Setting, key: &str) -> bool {
    setting.key.segments.len() == 1 && setting.key.segments[0].name.eq_ignore_ascii_case(key)
}

/// The section's range: its `RANGE` setting, else the declaration's inline range.
fn section_range(sec: &VarSection, decl: Option<(&Expr, &Expr)>) -> Option<(f64, f64)> {
    let setting = sec.items.iter().find_map(|i| match i {
        VarItem::Setting(s) if is_key(s, "RANGE") => match &s.value {
            Value::Range { lo, hi, .. } => Some((lo, hi)),
            _ => None,
        },
        _ => None,
    });
    let (lo, hi) = setting.or(decl)?;
    let (lo, hi) = (literal(lo)?, literal(hi)?);
    (lo.is_finite() && hi.is_finite() && lo < hi).then_some((lo, hi))
}

fn partition_names(setting: &Setting) -> Option<Vec<Ident>> {
    let Value::List { items, .. } = &setting.value else {
        return None;
    };
    items
        .iter()
        .map(|v| match v {
            Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Some(p.segments[0].clone()),
            _ => None,
        })
        .collect()
}

fn expand_partitions(sec: &mut VarSection, decl: Option<(&Expr, &Expr)>) {
    let Some((lo, hi)) = section_range(sec, decl) else {
        return;
    };
    let items = std::mem::take(&mut sec.items);
    for item in items {
        let expanded = match &item {
            VarItem::Setting(s) if is_key(s, "PARTITION") => {
                partition_names(s).and_then(|names| partition_terms(&names, lo, hi))
            }
            _ => None,
        };
        match expanded {
            Some(terms) => sec.items.extend(terms.into_iter().map(VarItem::Term)),
            None => sec.items.push(item),
        }
    }
}

fn num(value: f64, span: Span) -> Expr {
    Expr::Number {
        value,
        unit: None,
        span,
    }
}

/// The terms of an `N`-name partition of `[lo, hi]`, or `None` for fewer than two names.
pub fn partition_terms(names: &[Ident], lo: f64, hi: f64) -> Option<Vec<Term>> {
    let n = names.len();
    if n < 2 {
        return None;
    }
    let h = (hi - lo) / (n - 1) as f64;
    let peak = |i: usize| if i == n - 1 { hi } else { lo + i as f64 * h };
    let terms = names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let span = name.span;
            let point = |x: f64, y: f64| Point {
                x: num(x, span),
                y: num(y, span),
                span,
            };
            let shape = if i == 0 {
                Shape::Points(vec![point(lo, 1.0), point(peak(1), 0.0)])
            } else if i == n - 1 {
                Shape::Points(vec![point(peak(n - 2), 0.0), point(hi, 1.0)])
            } else {
                Shape::Named {
                    kind: Ident {
                        name: "Triangle".to_string(),
                        span,
                    },
                    args: vec![
                        num(peak(i - 1), span),
                        num(peak(i), span),
                        num(peak(i + 1), span),
                    ],
                }
            };
            Term {
                name: name.clone(),
                shape,
                span,
            }
        })
        .collect();
    Some(terms)
}

/// The rules of a table, or `None` when its shape is inconsistent (left to the checker).
fn expand_table(table: &RuleTable) -> Option<Vec<Rule>> {
    table_cells(table).map(|cells| cells.into_iter().map(|c| c.rule).collect())
}

/// The rule of one non-empty RULETABLE cell, with the cell's position.
struct CellRule {
    /// Row index (0-based) in the table.
    row: usize,
    /// Column index (0-based).
    column: usize,
    /// The rule the cell expands into.
    rule: Rule,
}

/// The rules of a table with their cells, row by row, or `None` when its shape is
/// inconsistent (left to the checker).
fn table_cells(table: &RuleTable) -> Option<Vec<CellRule>> {
    if table.outputs.is_empty()
        || table.rows.iter().any(|r| {
            r.cells.len() != table.columns.len()
                || r.cells.iter().any(|c| c.terms.len() != table.outputs.len())
        })
    {
        return None;
    }
    let mut rules = Vec::new();
    for (r, row) in table.rows.iter().enumerate() {
        for (c, (col, cell)) in table.columns.iter().zip(&row.cells).enumerate() {
            let conclusions: Vec<Conclusion> = table
                .outputs
                .iter()
                .zip(&cell.terms)
                .filter_map(|(out, term)| {
                    Some(Conclusion {
                        var: out.clone(),
                        hedges: Vec::new(),
                        term: term.clone()?,
                        weight: None,
                        span: cell.span,
                    })
                })
                .collect();
            if conclusions.is_empty() {
                continue;
            }
            let is = |var: &Ident, term: &Ident| Condition::Is {
                var: var.clone(),
                negated: false,
                hedges: Vec::new(),
                term: term.clone(),
                span: cell.span,
            };
            let condition = Condition::And(
                Box::new(is(&table.row_var, &row.term)),
                Box::new(is(&table.col_var, col)),
                cell.span,
            );
            rules.push(CellRule {
                row: r,
                column: c,
                rule: Rule {
                    label: None,
                    condition,
                    conclusions,
                    weight: table.weight.clone(),
                    span: cell.span,
                },
            });
        }
    }
    Some(rules)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::{FunctionBlock, RuleBlock, RuleTableCell, RuleTableRow};

    fn id(name: &str, at: usize) -> Ident {
        Ident {
            name: name.to_string(),
            span: Span::new(at, at + name.len()),
        }
    }

    fn membership(shape: &Shape, x: f64) -> f64 {
        let v = |e: &Expr| literal(e).unwrap();
        match shape {
            Shape::Points(p) => {
                let (x0, y0, x1, y1) = (v(&p[0].x), v(&p[0].y), v(&p[1].x), v(&p[1].y));
                if x <= x0 {
                    y0
                } else if x >= x1 {
                    y1
                } else {
                    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
                }
            }
            Shape::Named { args, .. } => {
                let (a, b, c) = (v(&args[0]), v(&args[1]), v(&args[2]));
                if x <= a || x >= c {
                    0.0
                } else if x <= b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
            _ => unreachable!("partitions make points and triangles"),
        }
    }

    #[test]
    fn partitions_are_shouldered_triangles_that_sum_to_one() {
        let names: Vec<Ident> = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
            .iter()
            .enumerate()
            .map(|(i, n)| id(n, 10 * i))
            .collect();
        let terms = partition_terms(&names, -3.0, 3.0).unwrap();
        assert_eq!(terms.len(), 7);
        assert_eq!(terms[3].name.name, "ZE");
        assert_eq!(terms[3].span, names[3].span);
        for k in 0..=600 {
            let x = -3.0 + k as f64 * 0.01;
            let sum: f64 = terms.iter().map(|t| membership(&t.shape, x)).sum();
            assert!((sum - 1.0).abs() < 1e-12, "sum {sum} at {x}");
        }
        // Shoulders stay at 1 outside the range; inner terms peak at their centre.
        assert_eq!(membership(&terms[0].shape, -10.0), 1.0);
        assert_eq!(membership(&terms[6].shape, 10.0), 1.0);
        assert_eq!(membership(&terms[1].shape, -2.0), 1.0);
        assert_eq!(membership(&terms[6].shape, 2.0), 0.0);
        assert!(partition_terms(&names[..1], 0.0, 1.0).is_none());
    }

    fn block(items: Vec<RuleBlockItem>) -> File {
        File {
            items: vec![Item::FunctionBlock(FunctionBlock {
                name: None,
                members: vec![FbMember::RuleBlock(RuleBlock {
                    name: None,
                    items,
                    span: Span::default(),
                })],
                span: Span::default(),
            })],
            comments: Vec::new(),
        }
    }

    fn table(cells: Vec<Vec<Option<&str>>>) -> RuleTable {
        let mut at = 100;
        let rows = ["NB", "ZE"]
            .iter()
            .zip(cells.chunks(2))
            .map(|(row, cells)| RuleTableRow {
                term: id(row, 0),
                cells: cells
                    .iter()
                    .map(|terms| {
                        at += 10;
                        RuleTableCell {
                            terms: terms.iter().map(|t| t.map(|t| id(t, at))).collect(),
                            span: Span::new(at, at + 5),
                        }
                    })
                    .collect(),
                span: Span::default(),
            })
            .collect();
        RuleTable {
            outputs: vec![id("dKp", 1), id("dKi", 2)],
            row_var: id("e", 3),
            col_var: id("ec", 4),
            columns: vec![id("NB", 5), id("ZE", 6)],
            rows,
            weight: None,
            span: Span::default(),
        }
    }

    fn rules(file: &File) -> Vec<&Rule> {
        let Item::FunctionBlock(fb) = &file.items[0] else {
            unreachable!()
        };
        let FbMember::RuleBlock(rb) = &fb.members[0] else {
            unreachable!()
        };
        rb.items
            .iter()
            .filter_map(|i| match i {
                RuleBlockItem::Rule(r) => Some(r),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn rule_tables_become_one_rule_per_non_empty_cell() {
        let t = table(vec![
            vec![Some("PB"), Some("NB")],
            vec![None, None],
            vec![Some("ZE"), None],
            vec![None, Some("PS")],
        ]);
        let out = desugar(&block(vec![RuleBlockItem::RuleTable(t)]));
        let rs = rules(&out);
        assert_eq!(rs.len(), 3);
        // Cell (ZE, NB): only dKp.
        let r = rs[1];
        let Condition::And(a, b, span) = &r.condition else {
            panic!("expected row AND column");
        };
        assert_eq!(*span, Span::new(130, 135));
        assert!(
            matches!(a.as_ref(), Condition::Is { var, term, .. } if var.name == "e" && term.name == "ZE")
        );
        assert!(
            matches!(b.as_ref(), Condition::Is { var, term, .. } if var.name == "ec" && term.name == "NB")
        );
        assert_eq!(r.conclusions.len(), 1);
        assert_eq!(r.conclusions[0].var.name, "dKp");
        assert_eq!(r.conclusions[0].term.span, Span::new(130, 132));
        assert_eq!(rs[0].conclusions.len(), 2);
        assert_eq!(rs[2].conclusions[0].var.name, "dKi");
    }

    #[test]
    fn inconsistent_tables_are_left_for_the_checker() {
        let mut t = table(vec![vec![Some("PB"), Some("NB")]; 4]);
        t.rows[1].cells.pop();
        let out = desugar(&block(vec![RuleBlockItem::RuleTable(t.clone())]));
        let Item::FunctionBlock(fb) = &out.items[0] else {
            unreachable!()
        };
        assert_eq!(
            fb.members[0],
            FbMember::RuleBlock(RuleBlock {
                name: None,
                items: vec![RuleBlockItem::RuleTable(t)],
                span: Span::default()
            })
        );
    }
}
