//! The common shape every importer fills in, turned into an [`ast::File`] in one place so
//! that FLL and FIS imports of the same system give the same tree.
//!
//! Layout of the tree (also what the exporters expect): one `FUNCTION_BLOCK` holding an
//! optional `OPTION` block (engine description), `VAR_INPUT`, `VAR_OUTPUT`, one `FUZZIFY`
//! per input, one `DEFUZZIFY` per output, then the rule blocks; settings inside each
//! section in a fixed order.

use crate::ast::{
    self, FbMember, FunctionBlock, Ident, Item, OptionBlock, Rule, RuleBlock, RuleBlockItem,
    Setting, Span, Term, VarBlock, VarDecl, VarItem, VarKind, VarSection,
};

/// A variable being imported; `None` settings were not written.
#[derive(Debug, Default)]
pub(crate) struct VarDraft {
    pub name: Option<Ident>,
    pub span: Span,
    pub description: Option<Setting>,
    pub enabled: Option<Setting>,
    pub range: Option<Setting>,
    pub lock_range: Option<Setting>,
    pub terms: Vec<Term>,
    pub method: Option<Setting>,
    pub resolution: Option<Setting>,
    pub weighted: Option<Setting>,
    pub accu: Option<Setting>,
    pub default: Option<Setting>,
}

/// A rule block being imported.
#[derive(Debug, Default)]
pub(crate) struct BlockDraft {
    pub name: Option<Ident>,
    pub span: Span,
    pub description: Option<Setting>,
    pub enabled: Option<Setting>,
    pub and: Option<Setting>,
    pub or: Option<Setting>,
    pub act: Option<Setting>,
    pub activation: Option<Setting>,
    pub rules: Vec<Rule>,
}

/// A whole engine being imported.
#[derive(Debug, Default)]
pub(crate) struct EngineDraft {
    pub name: Option<Ident>,
    pub span: Span,
    pub description: Option<Setting>,
    pub inputs: Vec<VarDraft>,
    pub outputs: Vec<VarDraft>,
    pub blocks: Vec<BlockDraft>,
}

impl EngineDraft {
    /// The tree, in the layout described in the module documentation.
    pub fn into_file(self) -> ast::File {
        let mut members = Vec::new();
        if let Some(d) = self.description {
            let span = d.span;
            members.push(FbMember::Options(OptionBlock {
                settings: vec![d],
                span,
            }));
        }
        for (kind, vars) in [
            (VarKind::Input, &self.inputs),
            (VarKind::Output, &self.outputs),
        ] {
            let decls: Vec<VarDecl> = vars
                .iter()
                .filter_map(|v| {
                    let name = v.name.clone()?;
                    Some(VarDecl {
                        ty: Ident {
                            name: "REAL".to_string(),
                            span: name.span,
                        },
                        span: name.span,
                        name,
                        range: None,
                    })
                })
                .collect();
            if let (Some(first), Some(last)) = (decls.first(), decls.last()) {
                let span = first.span.join(last.span);
                members.push(FbMember::Vars(VarBlock { kind, decls, span }));
            }
        }
        for v in self.inputs {
            if let Some(section) = v.into_section(false) {
                members.push(FbMember::Fuzzify(section));
            }
        }
        for v in self.outputs {
            if let Some(section) = v.into_section(true) {
                members.push(FbMember::Defuzzify(section));
            }
        }
        for b in self.blocks {
            members.push(FbMember::RuleBlock(b.into_block()));
        }
        ast::File {
            items: vec![Item::FunctionBlock(FunctionBlock {
                name: self.name,
                members,
                span: self.span,
            })],
            comments: Vec::new(),
        }
    }
}

impl VarDraft {
    fn into_section(self, output: bool) -> Option<VarSection> {
        let var = self.name?;
        let mut items: Vec<VarItem> = [self.description, self.enabled, self.range, self.lock_range]
            .into_iter()
            .flatten()
            .map(VarItem::Setting)
            .collect();
        items.extend(self.terms.into_iter().map(VarItem::Term));
        if output {
            items.extend(
                [
                    self.method,
                    self.resolution,
                    self.weighted,
                    self.accu,
                    self.default,
                ]
                .into_iter()
                .flatten()
                .map(VarItem::Setting),
            );
        }
        Some(VarSection {
            var,
            items,
            span: self.span,
        })
    }
}

impl BlockDraft {
    fn into_block(self) -> RuleBlock {
        let mut items: Vec<RuleBlockItem> = [
            self.description,
            self.enabled,
            self.and,
            self.or,
            self.act,
            self.activation,
        ]
        .into_iter()
        .flatten()
        .map(RuleBlockItem::Setting)
        .collect();
        items.extend(self.rules.into_iter().map(RuleBlockItem::Rule));
        RuleBlock {
            name: self.name,
            items,
            span: self.span,
        }
    }
}
