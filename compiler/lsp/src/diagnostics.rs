//! Checking a document as `fcl check` does, and the result in LSP's terms.

use std::path::Path;

use fcl_compiler::model::{self, ModelFormat};
use fcl_lang::ast::Item;
use fcl_lang::diagnostic::{Diagnostic, Severity};
use lsp_types::{DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Uri};

use crate::host::{FileReport, Host, ReadFn};
use crate::lines::Lines;

/// The model format of `path` by extension; `.fcl` for anything else (an editor may call
/// an fcl buffer anything).
pub fn format_of(path: &Path) -> ModelFormat {
    path.extension()
        .and_then(|e| ModelFormat::from_extension(&e.to_string_lossy()))
        .unwrap_or(ModelFormat::Fcl)
}

/// Every diagnostic of the document at `path` with text `text`, per file reached: an
/// `.fcl` file with IMPORTs or data blocks is checked as a program (through the host,
/// imports included), any other model alone, as `fcl check` does.
pub fn check(path: &Path, text: &str, host: &dyn Host, read: ReadFn<'_>) -> Vec<FileReport> {
    let format = format_of(path);
    if format == ModelFormat::Fcl && is_program(text) {
        let mut reports = host.check_program(path, text, read);
        // The main file gets a report even when the loader said nothing about it, so that
        // its old diagnostics are cleared.
        if !reports.iter().any(|r| r.path == path) {
            reports.insert(
                0,
                FileReport {
                    path: path.to_path_buf(),
                    source: text.to_string(),
                    diagnostics: Vec::new(),
                },
            );
        }
        return reports;
    }
    let (_, diagnostics) = model::check_model(text, format);
    vec![FileReport {
        path: path.to_path_buf(),
        source: text.to_string(),
        diagnostics,
    }]
}

/// Whether an `.fcl` text has IMPORTs or data blocks, which only the experiment loader
/// resolves and checks (the same test as `fcl check`'s).
fn is_program(text: &str) -> bool {
    fcl_lang::parse(text).is_ok_and(|file| {
        file.items
            .iter()
            .any(|item| matches!(item, Item::Import(_) | Item::Data(_)))
    })
}

/// One diagnostic in LSP's terms: the code as its kebab-case name, the message followed by
/// the label and the notes (as `fcl check` prints them under the snippet), and the
/// secondary locations as related information.
pub fn to_lsp(diagnostic: &Diagnostic, lines: &Lines<'_>, uri: &Uri) -> lsp_types::Diagnostic {
    let mut message = diagnostic.message.clone();
    if !diagnostic.label.is_empty() {
        message.push_str(&format!(" ({})", diagnostic.label));
    }
    for note in &diagnostic.notes {
        message.push('\n');
        message.push_str(note);
    }
    let related = diagnostic
        .secondary
        .iter()
        .map(|label| DiagnosticRelatedInformation {
            location: Location::new(uri.clone(), lines.range(label.span)),
            message: label.message.clone(),
        })
        .collect::<Vec<_>>();
    lsp_types::Diagnostic {
        range: lines.range(diagnostic.span),
        severity: Some(match diagnostic.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(diagnostic.code.to_string())),
        source: Some("fcl".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..lsp_types::Diagnostic::default()
    }
}

/// The replacement a "did you mean `x`?" note proposes, if the diagnostic has one.
pub fn suggestion(diagnostic: &Diagnostic) -> Option<&str> {
    diagnostic.notes.iter().find_map(|note| {
        note.strip_prefix("did you mean `")?
            .split_once("`?")
            .map(|(name, _)| name)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_lang::ast::Span;
    use fcl_lang::diagnostic::Code;

    #[test]
    fn a_did_you_mean_note_gives_the_replacement() {
        let d = Diagnostic::error(Code::UnresolvedTerm, "no term `NX`", Span::new(0, 2))
            .with_note("did you mean `NB`?");
        assert_eq!(suggestion(&d), Some("NB"));
        let plain = Diagnostic::error(Code::UnresolvedTerm, "no term", Span::new(0, 2));
        assert_eq!(suggestion(&plain), None);
    }
}
