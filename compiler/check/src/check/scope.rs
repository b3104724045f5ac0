//! Name resolution within one function block: its variables and their terms.
//!
//! Names are resolved per `FUNCTION_BLOCK`, case-sensitively (keywords are not names).
//! A variable's terms are its `TERM` items plus the names a `PARTITION` setting lists, so
//! that rules can use partition terms before desugaring has generated their shapes.

use fcl_lang::ast::{
    Expr, FbMember, FunctionBlock, Ident, Span, Term, Value, VarDecl, VarItem, VarKind, VarSection,
};
use fcl_lang::diagnostic::{Code, Diagnostic};
use std::collections::HashMap;

use super::suggest::did_you_mean;

/// One variable of a block.
pub struct Var<'a> {
    /// Its declaration.
    pub decl: &'a VarDecl,
    /// Input, output or local.
    pub kind: VarKind,
    /// Its `FUZZIFY`/`DEFUZZIFY` section, if it has one.
    pub section: Option<&'a VarSection>,
    /// Its terms in definition order, duplicates removed.
    pub terms: Vec<TermName<'a>>,
    /// The index in `terms` of each name: a lookup per rule clause and per term must not
    /// scan every term (that made checking quadratic in the number of terms).
    index: HashMap<&'a str, usize>,
}

/// A term name and where it was defined.
pub struct TermName<'a> {
    /// The name.
    pub name: &'a str,
    /// The defining identifier.
    pub span: Span,
    /// The `TERM` item, or `None` for a name listed in a `PARTITION`.
    pub term: Option<&'a Term>,
}

/// The variables of one function block, in declaration order.
pub struct Scope<'a> {
    /// The variables.
    pub vars: Vec<Var<'a>>,
}

impl<'a> Var<'a> {
    /// The variable's name.
    pub fn name(&self) -> &'a str {
        &self.decl.name.name
    }

    /// Index of the term called `name`.
    pub fn term(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }
}

impl<'a> Scope<'a> {
    /// Collects the block's variables and terms, reporting duplicates, sections for
    /// undeclared variables and sections of the wrong kind.
    pub fn build(block: &'a FunctionBlock, diags: &mut Vec<Diagnostic>) -> Self {
        let mut scope = Scope { vars: Vec::new() };
        for member in &block.members {
            if let FbMember::Vars(vars) = member {
                for decl in &vars.decls {
                    if let Some(first) = scope.var(&decl.name.name) {
                        let first = scope.vars[first].decl.name.span;
                        diags.push(
                            Diagnostic::error(
                                Code::DuplicateVariable,
                                format!("variable `{}` is declared twice", decl.name.name),
                                decl.name.span,
                            )
                            .with_label("declared again here")
                            .with_secondary(first, "first declared here"),
                        );
                        continue;
                    }
                    scope.vars.push(Var {
                        decl,
                        kind: vars.kind,
                        section: None,
                        terms: Vec::new(),
                        index: HashMap::new(),
                    });
                }
            }
        }
        for member in &block.members {
            let (section, fuzzify) = match member {
                FbMember::Fuzzify(s) => (s, true),
                FbMember::Defuzzify(s) => (s, false),
                _ => continue,
            };
            scope.attach(section, fuzzify, diags);
        }
        scope
    }

    fn attach(&mut self, section: &'a VarSection, fuzzify: bool, diags: &mut Vec<Diagnostic>) {
        let keyword = if fuzzify { "FUZZIFY" } else { "DEFUZZIFY" };
        let Some(index) = self.var(&section.var.name) else {
            diags.push(self.unresolved_variable(
                &section.var,
                &format!("a declared variable after {keyword}"),
            ));
            return;
        };
        let var = &mut self.vars[index];
        let fits = match var.kind {
            VarKind::Input => fuzzify,
            VarKind::Output => !fuzzify,
            VarKind::Local => true,
        };
        if !fits {
            let (is, wants) = if fuzzify {
                ("an output", "DEFUZZIFY")
            } else {
                ("an input", "FUZZIFY")
            };
            diags.push(
                Diagnostic::error(
                    Code::WrongSection,
                    format!(
                        "`{}` is {is}, so it is described by {wants}, not {keyword}",
                        section.var.name
                    ),
                    section.var.span,
                )
                .with_label(format!("{is} in a {keyword} section"))
                .with_secondary(var.decl.name.span, "declared here"),
            );
            // Its terms still count, so that rules using them are not reported again.
        }
        if let Some(first) = var.section {
            diags.push(
                Diagnostic::error(
                    Code::DuplicateSection,
                    format!("`{}` has two {keyword} sections", section.var.name),
                    section.var.span,
                )
                .with_label("second section")
                .with_secondary(first.var.span, "first section"),
            );
            return;
        }
        var.section = Some(section);
        for item in &section.items {
            match item {
                VarItem::Term(term) => add_term(var, &term.name, Some(term), diags),
                VarItem::Setting(setting) if is_key(&setting.key.segments, "PARTITION") => {
                    for name in partition_names(&setting.value) {
                        add_term(var, name, None, diags);
                    }
                }
                VarItem::Setting(_) => {}
            }
        }
    }

    /// Index of the variable called `name`.
    pub fn var(&self, name: &str) -> Option<usize> {
        self.vars.iter().position(|v| v.name() == name)
    }

    /// "unknown variable" at `ident`, with a hint at the closest declared name.
    pub fn unresolved_variable(&self, ident: &Ident, expected: &str) -> Diagnostic {
        let d = Diagnostic::error(
            Code::UnresolvedVariable,
            format!("no variable `{}` in this function block", ident.name),
            ident.span,
        )
        .with_label(format!("expected {expected}"));
        did_you_mean(d, &ident.name, self.vars.iter().map(|v| v.name()))
    }

    /// "unknown term" at `ident` for variable `var`, with a hint at the closest term.
    pub fn unresolved_term(&self, var: usize, ident: &Ident) -> Diagnostic {
        let var = &self.vars[var];
        let mut d = Diagnostic::error(
            Code::UnresolvedTerm,
            format!("`{}` has no term `{}`", var.name(), ident.name),
            ident.span,
        )
        .with_label(format!("expected a term of `{}`", var.name()));
        if let Some(section) = var.section {
            d = d.with_secondary(
                section.var.span,
                format!("terms of `{}` are defined here", var.name()),
            );
        }
        let d = did_you_mean(d, &ident.name, var.terms.iter().map(|t| t.name));
        if var.terms.is_empty() {
            d.with_note(format!("`{}` defines no terms", var.name()))
        } else if d.notes.is_empty() {
            let all: Vec<&str> = var.terms.iter().map(|t| t.name).collect();
            d.with_note(format!("its terms are {}", all.join(", ")))
        } else {
            d
        }
    }
}

fn add_term<'a>(
    var: &mut Var<'a>,
    ident: &'a Ident,
    term: Option<&'a Term>,
    diags: &mut Vec<Diagnostic>,
) {
    if let Some(first) = var.term(&ident.name) {
        diags.push(
            Diagnostic::error(
                Code::DuplicateTerm,
                format!("`{}` defines term `{}` twice", var.name(), ident.name),
                ident.span,
            )
            .with_label("defined again here")
            .with_secondary(var.terms[first].span, "first defined here"),
        );
        return;
    }
    var.index.insert(&ident.name, var.terms.len());
    var.terms.push(TermName {
        name: &ident.name,
        span: ident.span,
        term,
    });
}

/// Whether a setting key is the single segment `key` (case-insensitive, as keywords are).
pub fn is_key(segments: &[Ident], key: &str) -> bool {
    segments.len() == 1 && segments[0].name.eq_ignore_ascii_case(key)
}

/// The term names a `PARTITION := (A, B, C)` lists; other forms are reported elsewhere.
pub fn partition_names(value: &Value) -> Vec<&Ident> {
    let Value::List { items, .. } = value else {
        return Vec::new();
    };
    items
        .iter()
        .filter_map(|item| match item {
            Value::Expr(Expr::Path(path)) if path.segments.len() == 1 => Some(&path.segments[0]),
            _ => None,
        })
        .collect()
}
