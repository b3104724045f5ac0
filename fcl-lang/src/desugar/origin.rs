//! Where each rule of a desugared RULEBLOCK was written: a plain `RULE`, or a RULETABLE
//! cell (its row and column terms and position), with the rule's text. The lowering
//! keeps the desugared rules in order, so the `r`-th source of a block is the `r`-th
//! rule of the lowered block; `fcl eval --explain` shows it beside the rule's degree.

use super::table_cells;
use crate::ast::{RuleBlock, RuleBlockItem, Span};
use crate::format::format_rule;

/// One desugared rule: where it came from and how it reads.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleSource {
    /// Where it was written.
    pub origin: RuleOrigin,
    /// The rule as `fcl fmt` writes it, without the `;`.
    pub text: String,
}

/// Where a desugared rule was written.
#[derive(Clone, Debug, PartialEq)]
pub enum RuleOrigin {
    /// A plain `RULE` (or rule) statement.
    Written {
        /// Its position among the block's written rules, from 1.
        number: usize,
        /// Its label as written (`RULE 7 :`), if any.
        label: Option<String>,
        /// The rule's span.
        span: Span,
    },
    /// A cell of a `RULETABLE`.
    TableCell {
        /// The table's position among the block's tables, from 1.
        table: usize,
        /// The outputs the table assigns.
        outputs: Vec<String>,
        /// The row variable and the cell's row term.
        row_var: String,
        /// The cell's row term.
        row_term: String,
        /// The column variable.
        column_var: String,
        /// The cell's column term.
        column_term: String,
        /// The row's position in the table, from 1.
        row: usize,
        /// The column's position in the table, from 1.
        column: usize,
        /// The cell's span.
        span: Span,
    },
}

/// The sources of a rule block's rules after desugaring, in the order the desugared block
/// holds them. A table whose shape is inconsistent (which the checker rejects) adds none.
pub fn rule_sources(block: &RuleBlock) -> Vec<RuleSource> {
    let (mut written, mut tables) = (0, 0);
    let mut sources = Vec::new();
    for item in &block.items {
        match item {
            RuleBlockItem::Setting(_) => {}
            RuleBlockItem::Rule(rule) => {
                written += 1;
                sources.push(RuleSource {
                    origin: RuleOrigin::Written {
                        number: written,
                        label: rule.label.as_ref().map(|l| l.name.clone()),
                        span: rule.span,
                    },
                    text: format_rule(rule),
                });
            }
            RuleBlockItem::RuleTable(table) => {
                tables += 1;
                for cell in table_cells(table).into_iter().flatten() {
                    let row = &table.rows[cell.row];
                    sources.push(RuleSource {
                        origin: RuleOrigin::TableCell {
                            table: tables,
                            outputs: table.outputs.iter().map(|o| o.name.clone()).collect(),
                            row_var: table.row_var.name.clone(),
                            row_term: row.term.name.clone(),
                            column_var: table.col_var.name.clone(),
                            column_term: table.columns[cell.column].name.clone(),
                            row: cell.row + 1,
                            column: cell.column + 1,
                            span: row.cells[cell.column].span,
                        },
                        text: format_rule(&cell.rule),
                    });
                }
            }
        }
    }
    sources
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::{FbMember, Item};

    #[test]
    fn tables_and_written_rules_in_block_order() {
        let file = crate::parse(
            "FUNCTION_BLOCK f
             VAR_INPUT a : REAL; b : REAL; END_VAR
             VAR_OUTPUT y : REAL; END_VAR
             RULEBLOCK r
               RULE 7 : IF a IS lo THEN y IS lo;
               RULETABLE y (a \\ b)
                    lo  hi
                 lo: lo  -;
                 hi: hi  hi;
               END_RULETABLE
               IF b IS hi THEN y IS hi;
             END_RULEBLOCK
             END_FUNCTION_BLOCK",
        )
        .unwrap();
        let Item::FunctionBlock(fb) = &file.items[0] else {
            unreachable!()
        };
        let Some(FbMember::RuleBlock(rb)) = fb
            .members
            .iter()
            .find(|m| matches!(m, FbMember::RuleBlock(_)))
        else {
            unreachable!()
        };
        let sources = rule_sources(rb);
        let texts: Vec<&str> = sources.iter().map(|s| s.text.as_str()).collect();
        assert_eq!(
            texts,
            [
                "RULE 7 : IF a IS lo THEN y IS lo",
                "IF a IS lo AND b IS lo THEN y IS lo",
                "IF a IS hi AND b IS lo THEN y IS hi",
                "IF a IS hi AND b IS hi THEN y IS hi",
                "IF b IS hi THEN y IS hi",
            ]
        );
        assert!(matches!(
            &sources[0].origin,
            RuleOrigin::Written { number: 1, label: Some(l), .. } if l == "7"
        ));
        assert!(matches!(
            &sources[2].origin,
            RuleOrigin::TableCell { table: 1, row: 2, column: 1, row_term, column_term, .. }
                if row_term == "hi" && column_term == "lo"
        ));
        assert!(matches!(
            &sources[4].origin,
            RuleOrigin::Written {
                number: 2,
                label: None,
                ..
            }
        ));
        // The same rules, in the same order, as the desugared block.
        let desugared = crate::desugar::desugar(&file);
        let Item::FunctionBlock(fb) = &desugared.items[0] else {
            unreachable!()
        };
        let Some(FbMember::RuleBlock(rb)) = fb
            .members
            .iter()
            .find(|m| matches!(m, FbMember::RuleBlock(_)))
        else {
            unreachable!()
        };
        let expanded: Vec<String> = rb
            .items
            .iter()
            .filter_map(|i| match i {
                RuleBlockItem::Rule(r) => Some(format_rule(r)),
                _ => None,
            })
            .collect();
        assert_eq!(expanded, texts);
    }
}
