//! Renderer-agnostic diagnostics.
//!
//! Every stage (parser, checker, lowering, importers) reports problems as [`Diagnostic`]s
//! that point at byte spans. Only the `fcl` binary renders them (with codespan-reporting),
//! so libraries stay free of terminal concerns and tests can snapshot the rendered text.

mod code;

pub use code::Code;

use crate::ast::Span;

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// Worth knowing; never fails a command.
    Warning,
    /// The input cannot be used as written.
    Error,
}

/// A secondary location that explains the primary one ("first defined here").
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What this location has to do with the problem.
    pub message: String,
}

/// One problem found in a source file.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The class of the problem (printed as its stable kebab-case name, `syntax`,
    /// `unresolved-name`, ...), used by tests and by users who want to select a class.
    pub code: Code,
    /// One line saying what is wrong.
    pub message: String,
    /// The primary location; the caret goes here.
    pub span: Span,
    /// The text under the caret: usually what was expected ("expected a term name").
    pub label: String,
    /// Secondary locations.
    pub secondary: Vec<Label>,
    /// Hints and notes ("did you mean `NB`?"), rendered after the snippet.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// An error of class `code` at `span`.
    pub fn error(code: Code, message: impl Into<String>, span: Span) -> Self {
        Self::new(Severity::Error, code, message, span)
    }

    /// A warning of class `code` at `span`.
    pub fn warning(code: Code, message: impl Into<String>, span: Span) -> Self {
        Self::new(Severity::Warning, code, message, span)
    }

    fn new(severity: Severity, code: Code, message: impl Into<String>, span: Span) -> Self {
        debug_assert_eq!(severity, code.severity(), "`{code}` has one severity class");
        Diagnostic {
            severity,
            code,
            message: message.into(),
            span,
            label: String::new(),
            secondary: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Sets the text shown under the caret.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Adds a secondary location.
    pub fn with_secondary(mut self, span: Span, message: impl Into<String>) -> Self {
        self.secondary.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Adds a note or hint.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// Whether this diagnostic is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}
