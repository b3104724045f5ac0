//! Text-level helpers shared by the importers and exporters: lines and words with byte
//! spans, fuzzylite's number syntax, and small AST constructors.

use crate::ast::{Expr, Ident, Path, Setting, Span, Value};
use crate::diagnostic::{Code, Diagnostic};

/// A piece of the source text with its absolute byte span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Word<'a> {
    /// The text.
    pub text: &'a str,
    /// Where it is in the whole source.
    pub span: Span,
}

impl<'a> Word<'a> {
    /// `text` found at absolute byte `offset`.
    pub fn new(text: &'a str, offset: usize) -> Self {
        Word {
            text,
            span: Span::new(offset, offset + text.len()),
        }
    }

    /// The word with surrounding whitespace removed, span adjusted.
    pub fn trim(self) -> Self {
        let start = self.text.len() - self.text.trim_start().len();
        let trimmed = self.text.trim();
        Word::new(trimmed, self.span.start + start)
    }

    /// Splits at the first `sep`, returning the parts before and after it.
    pub fn split_once(self, sep: char) -> Option<(Word<'a>, Word<'a>)> {
        let at = self.text.find(sep)?;
        let before = Word::new(&self.text[..at], self.span.start);
        let rest = at + sep.len_utf8();
        let after = Word::new(&self.text[rest..], self.span.start + rest);
        Some((before, after))
    }

    /// The whitespace-separated words inside this one.
    pub fn words(self) -> Vec<Word<'a>> {
        let mut out = Vec::new();
        let mut start = None;
        for (i, c) in self.text.char_indices() {
            match (c.is_whitespace(), start) {
                (true, Some(s)) => {
                    out.push(Word::new(&self.text[s..i], self.span.start + s));
                    start = None;
                }
                (false, None) => start = Some(i),
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push(Word::new(&self.text[s..], self.span.start + s));
        }
        out
    }
}

/// The lines of `text` (without terminators and without a leading byte-order mark), each
/// with its offset.
pub(crate) fn lines(text: &str) -> Vec<Word<'_>> {
    let mut out = Vec::new();
    let bom = '\u{feff}';
    let (text, mut offset) = match text.strip_prefix(bom) {
        Some(rest) => (rest, bom.len_utf8()),
        None => (text, 0),
    };
    for line in text.split('\n') {
        let content = line.strip_suffix('\r').unwrap_or(line);
        out.push(Word::new(content, offset));
        offset += line.len() + 1;
    }
    out
}

/// Parses a number as fuzzylite writes them: decimals, exponents, `nan`, `inf`, `-inf`.
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let lower = text.to_ascii_lowercase();
    match lower.as_str() {
        "nan" | "+nan" | "-nan" => return Some(f64::NAN),
        "inf" | "+inf" | "infinity" => return Some(f64::INFINITY),
        "-inf" | "-infinity" => return Some(f64::NEG_INFINITY),
        _ => {}
    }
    let ok = !lower.is_empty()
        && lower
            .chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | '+' | '-'))
        && lower.chars().any(|c| c.is_ascii_digit());
    if ok { lower.parse().ok() } else { None }
}

/// An [`Code::ImportSyntax`] error with its label: the one shape of error both importers
/// give for text they cannot read, so that FIS and FLL input read alike.
pub(crate) fn syntax(message: impl Into<String>, span: Span, label: &str) -> Diagnostic {
    Diagnostic::error(Code::ImportSyntax, message, span).with_label(label)
}

/// The word as a numeric literal ([`parse_number`]'s syntax), or an error saying it is not
/// a number.
pub(crate) fn number_literal(word: Word<'_>) -> Result<Expr, Diagnostic> {
    parse_number(word.text)
        .map(|v| number(v, word.span))
        .ok_or_else(|| {
            syntax(
                format!("`{}` is not a number", word.text),
                word.span,
                "expected a number",
            )
        })
}

/// Writes a number so that [`parse_number`] reads back exactly the same value: the
/// shortest round-tripping decimal, `nan`, `inf`, `-inf`.
pub(crate) fn format_number(value: f64) -> String {
    if value.is_nan() {
        "nan".to_string()
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{value}")
    }
}

/// Whether `text` is a name every dialect accepts: `[A-Za-z_][A-Za-z0-9_]*`.
pub(crate) fn is_name(text: &str) -> bool {
    let mut chars = text.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// An identifier.
pub(crate) fn ident(name: &str, span: Span) -> Ident {
    Ident {
        name: name.to_string(),
        span,
    }
}

/// A numeric literal without a unit.
pub(crate) fn number(value: f64, span: Span) -> Expr {
    Expr::Number {
        value,
        unit: None,
        span,
    }
}

/// A one-segment path.
pub(crate) fn path(name: &str, span: Span) -> Path {
    Path {
        segments: vec![ident(name, span)],
        span,
    }
}

/// A bare word as a setting value (`MAX`, `RANGE`, `FALSE`).
pub(crate) fn word_value(name: &str, span: Span) -> Value {
    Value::Expr(Expr::Path(path(name, span)))
}

/// `KEY := value;` (or `KEY : value;` when `colon`).
pub(crate) fn setting(key: &str, key_span: Span, colon: bool, value: Value, span: Span) -> Setting {
    Setting {
        key: path(key, key_span),
        colon,
        value,
        span,
    }
}

/// The `RANGE` setting of a variable from the two numbers its `Range=[min max]` (FIS) or
/// `range: minimum maximum` (FLL) value holds, or an error saying `expected`, the form
/// the importer reads.
pub(crate) fn range_from_words(
    words: &[Word<'_>],
    expected: &str,
    key_span: Span,
    value_span: Span,
    span: Span,
) -> Result<Setting, Diagnostic> {
    let [lo, hi] = words[..] else {
        return Err(syntax(expected, value_span, "expected two numbers"));
    };
    Ok(range_setting(
        number_literal(lo)?,
        number_literal(hi)?,
        key_span,
        value_span,
        span,
    ))
}

/// `RANGE := lo .. hi;`, a variable's range as both importers write it, the range
/// spanning the value's text.
pub(crate) fn range_setting(
    lo: Expr,
    hi: Expr,
    key_span: Span,
    value_span: Span,
    span: Span,
) -> Setting {
    let value = Value::Range {
        lo,
        hi,
        span: value_span,
    };
    setting("RANGE", key_span, false, value, span)
}

/// `LOCK : RANGE;`, a locked range as both importers write it.
pub(crate) fn lock_range_setting(key_span: Span, value_span: Span, span: Span) -> Setting {
    setting(
        "LOCK",
        key_span,
        true,
        word_value("RANGE", value_span),
        span,
    )
}

/// The numeric value of a literal expression: a number without unit, possibly signed,
/// or the words `nan` / `inf`. `None` for anything else.
pub(crate) fn literal_value(expr: &Expr) -> Option<f64> {
    match expr {
        Expr::Number {
            value, unit: None, ..
        } => Some(*value),
        Expr::Unary { op, expr, .. } => {
            let v = literal_value(expr)?;
            match op {
                crate::ast::UnaryOp::Neg => Some(-v),
                crate::ast::UnaryOp::Plus => Some(v),
                crate::ast::UnaryOp::Not => None,
            }
        }
        Expr::Path(p) if p.segments.len() == 1 => {
            let name = p.segments[0].name.to_ascii_lowercase();
            match name.as_str() {
                "nan" => Some(f64::NAN),
                "inf" => Some(f64::INFINITY),
                _ => None,
            }
        }
        _ => None,
    }
}

/// An `import-unknown` error for `word`, which is not one of `known` (the `what`s of
/// `engine`), with a "did you mean" hint when one is close.
pub(crate) fn unknown_name<'k>(
    what: &str,
    engine: &str,
    word: Word<'_>,
    known: impl IntoIterator<Item = &'k str>,
) -> crate::diagnostic::Diagnostic {
    let known: Vec<&str> = known.into_iter().collect();
    let d = crate::diagnostic::Diagnostic::error(
        crate::diagnostic::Code::ImportUnknown,
        format!("unknown {what} `{}`", word.text),
        word.span,
    )
    .with_label(format!("not a {engine} {what}"));
    match crate::suggest::closest(word.text, known.iter().copied()) {
        Some(best) => d.with_note(format!("did you mean `{best}`?")),
        None => d.with_note(format!("known: {}", known.join(", "))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_through_text() {
        for v in [
            0.5,
            -20.0,
            1e-7,
            1e300,
            0.1 + 0.2,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(parse_number(&format_number(v)), Some(v));
        }
        assert!(parse_number("nan").unwrap().is_nan());
        assert_eq!(parse_number("0.500"), Some(0.5));
        assert_eq!(parse_number("abc"), None);
        assert_eq!(parse_number("-"), None);
    }

    #[test]
    fn words_carry_absolute_spans() {
        let w = Word::new("  ab  cd", 10).words();
        assert_eq!(w[0].text, "ab");
        assert_eq!(w[0].span, Span::new(12, 14));
        assert_eq!(w[1].span, Span::new(16, 18));
        let l = lines("a\r\nbc\n");
        assert_eq!(l[1].text, "bc");
        assert_eq!(l[1].span.start, 3);
        let l = lines("\u{feff}ab");
        assert_eq!(l[0].text, "ab");
        assert_eq!(l[0].span, Span::new(3, 5));
    }
}
