//! Rendering [`Diagnostic`]s as text, the way a compiler prints them.
//!
//! Libraries report problems as renderer-agnostic [`Diagnostic`]s; this module turns them
//! into `file:line:col` headers, the offending source line and a caret under the span,
//! with secondary labels and notes, using codespan-reporting. [`render_plain`] gives
//! colourless text (stable, for snapshots and logs); [`render_coloured`] gives the same
//! text with ANSI colour codes for a terminal. Neither touches the terminal itself: the
//! caller decides where the text goes. Over-long source lines are cut around the caret
//! ([`excerpt`]).

mod excerpt;

use codespan_reporting::diagnostic::{
    Diagnostic as CsDiagnostic, Label as CsLabel, Severity as CsSeverity,
};
use codespan_reporting::term::termcolor::Buffer;
use codespan_reporting::term::{self, Config, Styles, StylesWriter};
use fcl_lang::ast::Span;
use fcl_lang::diagnostic::{Diagnostic, Severity};

use excerpt::Excerpt;

/// Renders `diagnostics` for the file `name` holding `source` as plain text, one after the
/// other, each followed by a blank line.
///
/// Spans that reach past the end of `source` (a stale or foreign diagnostic) are clamped
/// to the source, so rendering never fails.
pub fn render_plain(name: &str, source: &str, diagnostics: &[Diagnostic]) -> String {
    let file = excerpt_of(name, source, diagnostics);
    let config = Config::default();
    let mut out = String::new();
    for diagnostic in diagnostics {
        let converted = to_codespan(&file, source, diagnostic);
        // Rendering into a String can only fail on spans outside the file, which
        // `to_codespan` has clamped away; fall back to the bare message just in case.
        if term::emit_to_string(&mut out, &config, &file, &converted).is_err() {
            out.push_str(&fallback(name, diagnostic));
        }
    }
    out
}

/// Renders `diagnostics` like [`render_plain`], with ANSI colour escapes for a terminal.
pub fn render_coloured(name: &str, source: &str, diagnostics: &[Diagnostic]) -> String {
    let file = excerpt_of(name, source, diagnostics);
    let config = Config::default();
    let styles = Styles::default();
    let mut buffer = Buffer::ansi();
    let mut fallbacks = String::new();
    for diagnostic in diagnostics {
        let converted = to_codespan(&file, source, diagnostic);
        let mut writer = StylesWriter::new(&mut buffer, &styles);
        if term::emit_to_write_style(&mut writer, &config, &file, &converted).is_err() {
            fallbacks.push_str(&fallback(name, diagnostic));
        }
    }
    let mut out = String::from_utf8_lossy(buffer.as_slice()).into_owned();
    out.push_str(&fallbacks);
    out
}

/// The line-free rendering used when codespan-reporting refuses a diagnostic.
fn fallback(name: &str, diagnostic: &Diagnostic) -> String {
    let severity = match diagnostic.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    format!(
        "{severity}[{}]: {}\n  --> {name}\n\n",
        diagnostic.code, diagnostic.message
    )
}

/// The shown text of `source`, keeping every span of `diagnostics` in view.
fn excerpt_of<'a>(name: &'a str, source: &'a str, diagnostics: &[Diagnostic]) -> Excerpt<'a> {
    let points: Vec<usize> = diagnostics
        .iter()
        .flat_map(|d| std::iter::once(d.span).chain(d.secondary.iter().map(|l| l.span)))
        .flat_map(|s| {
            let r = clamp(source, s);
            [r.start, r.end]
        })
        .collect();
    Excerpt::new(name, source, &points)
}

/// Converts one diagnostic into codespan-reporting's form, its spans moved into the shown
/// text of `file`.
fn to_codespan(file: &Excerpt<'_>, source: &str, diagnostic: &Diagnostic) -> CsDiagnostic<()> {
    let severity = match diagnostic.severity {
        Severity::Error => CsSeverity::Error,
        Severity::Warning => CsSeverity::Warning,
    };
    let shown = |span: Span| {
        let r = clamp(source, span);
        file.shown_offset(r.start)..file.shown_offset(r.end)
    };
    let mut labels =
        vec![CsLabel::primary((), shown(diagnostic.span)).with_message(&diagnostic.label)];
    labels.extend(
        diagnostic
            .secondary
            .iter()
            .map(|label| CsLabel::secondary((), shown(label.span)).with_message(&label.message)),
    );
    CsDiagnostic::new(severity)
        .with_code(diagnostic.code.as_str())
        .with_message(&diagnostic.message)
        .with_labels(labels)
        .with_notes(diagnostic.notes.clone())
}

/// `span` limited to `source` and moved onto character boundaries.
fn clamp(source: &str, span: Span) -> std::ops::Range<usize> {
    let mut end = span.end.min(source.len());
    let mut start = span.start.min(end);
    while !source.is_char_boundary(start) {
        start -= 1;
    }
    while !source.is_char_boundary(end) {
        end += 1;
    }
    start..end
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_lang::diagnostic::Code;

    fn sample() -> (String, Vec<Diagnostic>) {
        let source = "VAR_INPUT e : REAL;\nRULE 1 : IF e IS NX THEN u IS PB;\n".to_string();
        let at = source.find("NX").unwrap();
        let def = source.find('e').unwrap();
        let d = Diagnostic::error(
            Code::UnresolvedName,
            "unknown term `NX`",
            Span::new(at, at + 2),
        )
        .with_label("expected a term of `e`")
        .with_secondary(Span::new(def, def + 1), "`e` is declared here")
        .with_note("did you mean `NB`?");
        (source, vec![d])
    }

    #[test]
    fn plain_rendering_has_location_caret_labels_and_notes() {
        let (source, diags) = sample();
        let text = render_plain("m.fcl", &source, &diags);
        assert!(
            text.contains("error[unresolved-name]: unknown term `NX`"),
            "{text}"
        );
        assert!(text.contains("m.fcl:2:18"), "{text}");
        assert!(text.contains("^^ expected a term of `e`"), "{text}");
        assert!(text.contains("`e` is declared here"), "{text}");
        assert!(text.contains("did you mean `NB`?"), "{text}");
        assert!(!text.contains('\u{1b}'), "plain text has no escapes");
    }

    #[test]
    fn coloured_rendering_has_escapes_and_the_same_words() {
        let (source, diags) = sample();
        let text = render_coloured("m.fcl", &source, &diags);
        assert!(text.contains('\u{1b}'));
        assert!(text.contains("unknown term `NX`"));
    }

    #[test]
    fn a_200_kb_line_is_cut_around_the_caret_with_the_true_column() {
        let mut source = "VEHICLE v\n  X := ".to_string();
        source.push_str(&"1 + ".repeat(50_000));
        let at = source.len();
        source.push_str("oops;\nEND_VEHICLE\n");
        let d = Diagnostic::error(Code::Syntax, "bad", Span::new(at, at + 4)).with_label("here");
        let text = render_plain("m.fcl", &source, &[d]);
        assert!(text.len() < 2_000, "{} bytes rendered", text.len());
        assert!(text.contains(&format!("m.fcl:2:{}", at - 10 + 1)), "{text}");
        assert!(text.contains("…1 + 1 + "), "{text}");
        assert!(text.contains("oops;"), "{text}");
        let caret_line = text.lines().find(|l| l.contains("^^^^")).expect("a caret");
        let code_line = text
            .lines()
            .find(|l| l.contains("oops;"))
            .expect("the line");
        assert_eq!(
            caret_line.chars().position(|c| c == '^'),
            code_line
                .find("oops")
                .map(|p| code_line[..p].chars().count()),
            "the caret sits under the span:\n{text}"
        );
    }

    #[test]
    fn short_lines_are_shown_whole() {
        let (source, diags) = sample();
        let text = render_plain("m.fcl", &source, &diags);
        assert!(text.contains("RULE 1 : IF e IS NX THEN u IS PB;"), "{text}");
        assert!(!text.contains('…'), "{text}");
    }

    #[test]
    fn spans_past_the_end_are_clamped_not_fatal() {
        let source = "é";
        let d = Diagnostic::warning(Code::UnusedTerm, "late", Span::new(1, 99));
        let text = render_plain("m.fcl", source, &[d]);
        assert!(text.contains("warning[unused-term]: late"), "{text}");
    }
}
