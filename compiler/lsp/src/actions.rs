//! Code actions: the checker's "did you mean `x`?" hints as quick fixes.

use std::collections::HashMap;

use lsp_types::{CodeAction, CodeActionKind, Range, TextEdit, Uri, WorkspaceEdit};

use crate::diagnostics::{suggestion, to_lsp};
use crate::lines::Lines;
use crate::workspace::Document;

/// A quick fix for every diagnostic of `doc` overlapping `range` whose notes propose a
/// replacement name, when the text under the diagnostic is still the misspelt name.
pub fn quick_fixes(doc: &Document, uri: &Uri, range: Range) -> Vec<CodeAction> {
    if doc.checked_text != doc.text {
        // The diagnostics are for an older text: their spans may point anywhere now.
        return Vec::new();
    }
    let lines = Lines::new(&doc.text);
    doc.diagnostics
        .iter()
        .filter_map(|d| {
            let replacement = suggestion(d)?;
            let written = doc.text.get(d.span.range())?;
            if written.is_empty() || !written.chars().all(|c| c.is_alphanumeric() || c == '_') {
                return None;
            }
            let at = lines.range(d.span);
            if at.end < range.start || range.end < at.start {
                return None;
            }
            let edit = TextEdit::new(at, replacement.to_string());
            Some(CodeAction {
                title: format!("Replace `{written}` with `{replacement}`"),
                kind: Some(CodeActionKind::QUICKFIX),
                diagnostics: Some(vec![to_lsp(d, &lines, uri)]),
                edit: Some(WorkspaceEdit {
                    changes: Some(HashMap::from([(uri.clone(), vec![edit])])),
                    ..WorkspaceEdit::default()
                }),
                is_preferred: Some(true),
                ..CodeAction::default()
            })
        })
        .collect()
}
