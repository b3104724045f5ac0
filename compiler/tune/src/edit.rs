//! Writing tuned values back into the source text.
//!
//! Each varied setting's value is replaced by span in the original text, in the unit it
//! was written in, rounded to six significant digits. Nothing else changes: comments,
//! blank lines, spacing, keyword case and the order of items stay byte for byte as the
//! user wrote them (the file is not put through the formatter).

use fcl_lang::ast::{Item, Span};
use fcl_lang::diagnostic::Diagnostic;

use super::block::TunedParameter;

/// `value` rounded to `digits` significant digits, printed in its shortest exact form.
pub fn significant(value: f64, digits: usize) -> f64 {
    if value == 0.0 || !value.is_finite() {
        return value;
    }
    format!("{value:.*e}", digits.saturating_sub(1))
        .parse()
        .unwrap_or(value)
}

/// The value each parameter is written with: `values` rounded to six significant digits
/// in the unit written in the source. Re-simulating the written file uses exactly these.
pub fn written_values(params: &[TunedParameter], values: &[f64]) -> Vec<f64> {
    params
        .iter()
        .zip(values)
        .map(|(p, v)| {
            let factor = p.unit.map_or(1.0, |(_, f)| f);
            significant(v / factor, 6) * factor
        })
        .collect()
}

/// An `IMPORT` of the tuned file whose path is written anew, because the tuned file goes to
/// another folder than the file it was tuned from and relative paths would no longer
/// resolve.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportRewrite {
    /// The path's text between the quotes in the original source.
    pub span: Span,
    /// The path to write instead (it must not contain `"` or a line break).
    pub path: String,
}

/// Every `IMPORT` of `source`: the path as written and the span of its text, for the
/// caller to decide which to rewrite (the library does no file-system work).
#[allow(
    clippy::result_large_err,
    reason = "the parser returns a plain Diagnostic"
)]
pub fn imports(source: &str) -> Result<Vec<ImportRewrite>, Diagnostic> {
    let file = fcl_lang::parse(source)?;
    Ok(file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Import(i) => Some(ImportRewrite {
                span: i.path_span,
                path: i.path.clone(),
            }),
            _ => None,
        })
        .collect())
}

/// `source` with each parameter's value replaced by the matching entry of `values` (SI),
/// each import in `imports` given its new path, and every other byte kept. The result is
/// parsed once more, so that an edit that broke the file is an error here rather than a
/// file that no longer loads.
#[allow(
    clippy::result_large_err,
    reason = "the parser returns a plain Diagnostic"
)]
pub fn tuned_source(
    source: &str,
    params: &[TunedParameter],
    values: &[f64],
    imports: &[ImportRewrite],
) -> Result<String, Diagnostic> {
    tuned_source_with_terms(source, params, values, imports, &[])
}

/// [`tuned_source`] that also replaces each span of `terms` (rule-table cells' terms, in
/// the original text) by its term: a COMPARE block's tuned file holds numbers and tables.
#[allow(
    clippy::result_large_err,
    reason = "the parser returns a plain Diagnostic"
)]
pub fn tuned_source_with_terms(
    source: &str,
    params: &[TunedParameter],
    values: &[f64],
    imports: &[ImportRewrite],
    terms: &[(Span, String)],
) -> Result<String, Diagnostic> {
    let rewrites = imports
        .iter()
        .map(|i| (i.span.start, i.span.end, i.path.clone()))
        .chain(terms.iter().map(|(s, t)| (s.start, s.end, t.clone())));
    let mut edits: Vec<(usize, usize, String)> = params
        .iter()
        .zip(values)
        .map(|(p, v)| {
            let span = p.value_span;
            let text = match p.unit {
                Some((unit, factor)) => format!(
                    "{} {}",
                    significant(v / factor, 6),
                    &source[unit.start..unit.end]
                ),
                None => format!("{}", significant(*v, 6)),
            };
            (span.start, span.end, text)
        })
        .chain(rewrites)
        .collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = source.to_string();
    for (start, end, text) in edits {
        out.replace_range(start..end, &text);
    }
    fcl_lang::parse(&out)?;
    Ok(out)
}
