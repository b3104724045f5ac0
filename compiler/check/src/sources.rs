//! Where the rules of each lowered system were written: for every function block, per
//! rule block, one [`RuleSource`] per lowered rule, in the lowered order (a plain rule,
//! or the RULETABLE cell it expands from, with its text). The lowering keeps desugared
//! rules in order, one runtime rule block per `RULEBLOCK`, so `blocks[b][r]` is rule `r`
//! of block `b` of the system the function block lowers to.

use fcl_lang::ast::{FbMember, File};
pub use fcl_lang::desugar::{RuleOrigin, RuleSource};

/// The rule sources of one function block.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemRules {
    /// The function block's name as [`crate::lower::lower_file`] names its system (empty
    /// when unnamed).
    pub name: String,
    /// Per rule block, its rules' sources.
    pub blocks: Vec<Vec<RuleSource>>,
}

/// The rule sources of every function block of a checked (not desugared) file, in source
/// order.
pub fn rule_sources(file: &File) -> Vec<SystemRules> {
    file.function_blocks()
        .map(|fb| SystemRules {
            name: fb
                .name
                .as_ref()
                .map_or_else(String::new, |n| n.name.clone()),
            blocks: fb
                .members
                .iter()
                .filter_map(|m| match m {
                    FbMember::RuleBlock(rb) => Some(fcl_lang::desugar::rule_sources(rb)),
                    _ => None,
                })
                .collect(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_source_per_lowered_rule_of_the_paper_system() {
        let text = include_str!("../../../models/paper-fuzzy-pid.fcl");
        let file = fcl_lang::parse(text).unwrap();
        let compiled = crate::lower::lower_file(&file).unwrap();
        let sources = rule_sources(&file);
        assert_eq!(sources.len(), compiled.systems.len());
        for (rules, system) in sources.iter().zip(&compiled.systems) {
            assert_eq!(rules.name, system.name);
            let lowered: Vec<usize> = system.rule_blocks.iter().map(|b| b.rules.len()).collect();
            let listed: Vec<usize> = rules.blocks.iter().map(Vec::len).collect();
            assert_eq!(listed, lowered);
        }
        let first = &sources[0].blocks[0][0];
        assert_eq!(first.text, "IF e IS NB AND ec IS NB THEN dKp IS PB");
        let last = &sources[0].blocks[0][3 * 49 - 1];
        assert!(matches!(
            &last.origin,
            RuleOrigin::TableCell { table: 3, row: 7, column: 7, outputs, .. } if outputs == &["dKd"]
        ));
    }
}
