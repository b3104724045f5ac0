//! The outline: function blocks with their variables (and each variable's terms) and rule
//! blocks, data blocks by kind, IMPORTs.

use fcl_lang::ast::{FbMember, File, Item, Span};
use lsp_types::{DocumentSymbol, SymbolKind};

use crate::index::{Index, Key};
use crate::lines::Lines;

/// The document's symbols, in source order.
pub fn outline(file: &File, index: &Index, lines: &Lines<'_>) -> Vec<DocumentSymbol> {
    file.items
        .iter()
        .map(|item| match item {
            Item::Import(import) => symbol(
                format!("IMPORT {}", import.path),
                SymbolKind::FILE,
                import.span,
                import.span,
                lines,
                Vec::new(),
            ),
            Item::FunctionBlock(block) => {
                let name = block.name.as_ref().map_or("", |n| n.name.as_str());
                let children = block
                    .members
                    .iter()
                    .flat_map(|member| members(name, member, index, lines))
                    .collect();
                let selection = block.name.as_ref().map_or(block.span, |n| n.span);
                symbol(
                    format!("FUNCTION_BLOCK {name}"),
                    SymbolKind::MODULE,
                    block.span,
                    selection,
                    lines,
                    children,
                )
            }
            Item::Data(block) => symbol(
                format!("{} {}", block.kind.name, block.name.name),
                SymbolKind::STRUCT,
                block.span,
                block.name.span,
                lines,
                Vec::new(),
            ),
        })
        .collect()
}

fn members(
    block: &str,
    member: &FbMember,
    index: &Index,
    lines: &Lines<'_>,
) -> Vec<DocumentSymbol> {
    match member {
        FbMember::Vars(vars) => vars
            .decls
            .iter()
            .map(|decl| {
                let terms = index
                    .occurrences
                    .iter()
                    .filter_map(|o| match &o.key {
                        Key::Term {
                            block: b,
                            var,
                            term,
                        } if o.definition && b == block && *var == decl.name.name => {
                            let kind = SymbolKind::ENUM_MEMBER;
                            Some(symbol(
                                term.clone(),
                                kind,
                                o.span,
                                o.span,
                                lines,
                                Vec::new(),
                            ))
                        }
                        _ => None,
                    })
                    .collect();
                symbol(
                    decl.name.name.clone(),
                    SymbolKind::VARIABLE,
                    decl.span,
                    decl.name.span,
                    lines,
                    terms,
                )
            })
            .collect(),
        FbMember::RuleBlock(rules) => {
            let name = rules.name.as_ref().map_or("", |n| n.name.as_str());
            let selection = rules.name.as_ref().map_or(rules.span, |n| n.span);
            vec![symbol(
                format!("RULEBLOCK {name}"),
                SymbolKind::NAMESPACE,
                rules.span,
                selection,
                lines,
                Vec::new(),
            )]
        }
        FbMember::Fuzzify(_) | FbMember::Defuzzify(_) | FbMember::Options(_) => Vec::new(),
    }
}

fn symbol(
    name: String,
    kind: SymbolKind,
    span: Span,
    selection: Span,
    lines: &Lines<'_>,
    children: Vec<DocumentSymbol>,
) -> DocumentSymbol {
    #[allow(deprecated)] // `deprecated` is a required field of the struct.
    DocumentSymbol {
        name,
        detail: None,
        kind,
        tags: None,
        deprecated: None,
        range: lines.range(span),
        selection_range: lines.range(selection),
        children: (!children.is_empty()).then_some(children),
    }
}
