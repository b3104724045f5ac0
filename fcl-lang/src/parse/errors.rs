//! pest's first syntax error → a [`Diagnostic`] in plain words.
//!
//! pest reports the rules it tried at the furthest position it reached; each is described
//! here as a reader would say it ("`END_FUZZIFY`", "a TERM", "a setting"), never by its rule
//! name. The caret covers the offending token, or the end of the file; a forgotten `;`
//! is shown just after the statement it ends, an unterminated comment or string at its
//! start, and a misspelt keyword gets a "did you mean".

use pest::error::{Error, ErrorVariant, InputLocation};

use super::Rule;
use super::scan::{self, Piece};
use crate::ast::Span;
use crate::diagnostic::{Code, Diagnostic};

/// Converts a pest error on `source` into a `syntax` diagnostic.
pub(crate) fn to_diagnostic(err: &Error<Rule>, source: &str) -> Diagnostic {
    let pos = match err.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    }
    .min(source.len());
    if let Some(d) = unterminated(source, pos) {
        return d;
    }
    let span = token_at(source, pos);
    let found = if span.start >= source.len() {
        "end of file".to_string()
    } else {
        format!("`{}`", &source[span.range()])
    };
    let mut expected: Vec<&'static str> = Vec::new();
    let mut add = |d: &'static str| {
        if !expected.contains(&d) {
            expected.push(d);
        }
    };
    // Punctuation is not a rule, so pest names it only among the tokens it tried.
    if let Some(attempts) = err.parse_attempts()
        && attempts.max_position == pos
    {
        for token in attempts.expected_tokens() {
            if let Some(d) = describe_punctuation(&token.to_string()) {
                add(d);
            }
        }
    }
    if let ErrorVariant::ParsingError { positives, .. } = &err.variant {
        for r in positives {
            for implied in implied_by(*r) {
                add(implied);
            }
            if let Some(d) = describe(*r) {
                add(d);
            }
        }
    }
    // Block ends read best last: "expected a TERM, a setting or `END_FUZZIFY`".
    expected.sort_by_key(|d| d.starts_with("`END_"));
    let message = if expected.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {}", join_or(&expected))
    };
    if let Some(d) = misspelt_key_keyword(source, span, &expected) {
        return d;
    }
    let mut d = match missing_semicolon_at(source, span, &expected) {
        Some((end, next)) => Diagnostic::error(Code::Syntax, message, Span::new(end, end))
            .with_label(format!("`;` missing here? next comes `{next}`")),
        None => Diagnostic::error(Code::Syntax, message, span).with_label(format!("found {found}")),
    };
    if let Some(keyword) = misspelt_keyword(&source[span.range()]) {
        d = d.with_note(format!("did you mean `{keyword}`?"));
    }
    d
}

/// An unclosed comment or string at or before the error: pest reports where it gave up,
/// but the mistake is where the comment or string began.
fn unterminated(source: &str, pos: usize) -> Option<Diagnostic> {
    let (start, len, message, label) = match scan::unclosed_before(source, pos)? {
        Piece::UnclosedComment(s) => {
            let closer = if source[s..].starts_with("(*") {
                "*)"
            } else {
                "*/"
            };
            (
                s,
                2,
                "unterminated comment".to_string(),
                format!("this comment has no closing `{closer}`"),
            )
        }
        Piece::UnclosedStr(s) => (
            s,
            1,
            "unterminated string".to_string(),
            "this string has no closing `\"` on its line".to_string(),
        ),
        _ => return None,
    };
    Some(
        Diagnostic::error(Code::Unterminated, message, Span::new(start, start + len))
            .with_label(label),
    )
}

/// Where a forgotten `;` belongs, and the token that follows it: just after the last
/// token before the error, when pest expected a `;` and only met the next token on a
/// later line (the statement ended at the end of its line, the usual way to forget one).
/// When the next line is a setting (`METHOD : COG;`), pest has read its key as part of
/// the statement and stops at the `:`; the `;` then belongs before the key.
fn missing_semicolon_at<'s>(
    source: &'s str,
    span: Span,
    expected: &[&str],
) -> Option<(usize, &'s str)> {
    if !expected.contains(&"`;`") {
        return None;
    }
    let found = &source[span.range()];
    let next = if found == ":" || found == ":=" {
        word_before(source, span.start)?
    } else {
        span
    };
    let end = scan::last_token_end(source, next.start)?;
    source[end..next.start]
        .contains('\n')
        .then(|| (end, &source[next.range()]))
}

/// The word (a name or keyword) that ends just before `pos`, blanks and comments between.
fn word_before(source: &str, pos: usize) -> Option<Span> {
    let end = scan::last_token_end(source, pos)?;
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let start = source[..end]
        .char_indices()
        .rev()
        .take_while(|&(_, c)| is_word(c))
        .last()
        .map(|(i, _)| i)?;
    Some(Span::new(start, end))
}

/// A misspelt keyword read as a setting key: `END_FUZIFY` is a name to the grammar, so
/// pest reports a missing `:=` on the next line. When the key is one edit or so from a
/// keyword, the mistake is the key: say so there.
fn misspelt_key_keyword(source: &str, span: Span, expected: &[&str]) -> Option<Diagnostic> {
    if !(expected.contains(&"`:=`") || expected.contains(&"`:`")) {
        return None;
    }
    let key = word_before(source, span.start)?;
    let word = &source[key.range()];
    let keyword = misspelt_keyword(word)?;
    Some(
        Diagnostic::error(Code::Syntax, format!("`{word}` is not a keyword"), key)
            .with_label("read as the key of a setting, but no `:=` follows")
            .with_note(format!("did you mean `{keyword}`?")),
    )
}

/// The keyword a word that is not one most likely misspells (`END_FUZIFY`). Words under
/// four letters are left alone: too many short names are one edit from `IS` or `OR`.
fn misspelt_keyword(word: &str) -> Option<&'static str> {
    let is_word = word.len() >= 4 && word.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !is_word
        || crate::vocab::KEYWORDS
            .iter()
            .any(|k| k.eq_ignore_ascii_case(word))
    {
        return None;
    }
    crate::suggest::closest(word, crate::vocab::KEYWORDS.iter().copied())
}

/// The punctuation worth naming in a message; the rest (`(`, `,`, operators) is implied
/// by a rule description or would only add noise.
fn describe_punctuation(token: &str) -> Option<&'static str> {
    Some(match token {
        ";" => "`;`",
        ":" => "`:`",
        ":=" => "`:=`",
        ".." => "`..`",
        "\\" => "`\\`",
        _ => return None,
    })
}

/// What else may stand where a block's end keyword may: pest names only the end keyword,
/// because the items are guarded by a lookahead that pest does not report.
fn implied_by(r: Rule) -> &'static [&'static str] {
    use Rule::*;
    match r {
        kw_END_FUZZIFY | kw_END_DEFUZZIFY => &["a TERM", "a setting (`KEY := value;`)"],
        kw_END_RULEBLOCK => &["a RULE", "a RULETABLE", "a setting (`KEY := value;`)"],
        kw_END_OPTION => &["a setting (`KEY := value;`)"],
        kw_END_VAR => &["a variable declaration (`name : REAL;`)"],
        kw_END_VEHICLE | kw_END_ROAD | kw_END_CONTROLLER | kw_END_SIMULATION
        | kw_END_EXPERIMENT | kw_END_TUNE | kw_END_COMPARE => {
            &["a setting (`KEY := value;`)", "a statement"]
        }
        // A failed top level reports only the whole file.
        file => &[
            "`FUNCTION_BLOCK`",
            "`IMPORT`",
            "a data block (`VEHICLE`, `ROAD`, `CONTROLLER`, ...)",
        ],
        _ => &[],
    }
}

/// `a`, `a or b`, `a, b or c`.
fn join_or(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// The span of the token starting at `pos`: a word, or one character; empty at the end.
fn token_at(source: &str, pos: usize) -> Span {
    let mut pos = pos;
    while !source.is_char_boundary(pos) {
        pos -= 1;
    }
    let rest = &source[pos..];
    let Some(first) = rest.chars().next() else {
        return Span::new(pos, pos);
    };
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '.';
    let len = if is_word(first) {
        rest.find(|c: char| !is_word(c)).unwrap_or(rest.len())
    } else {
        first.len_utf8()
    };
    Span::new(pos, pos + len)
}

/// How a reader would name what a rule matches; `None` for rules that never show up alone.
fn describe(r: Rule) -> Option<&'static str> {
    use Rule::*;
    Some(match r {
        EOI => "end of file",
        ident | path => "a name",
        rule_label => "a rule label",
        number | quantity => "a number",
        string | string_text => "a string",
        kw_IMPORT => "`IMPORT`",
        kw_FUNCTION_BLOCK => "`FUNCTION_BLOCK`",
        kw_END_FUNCTION_BLOCK => "`END_FUNCTION_BLOCK`",
        kw_VAR_INPUT => "`VAR_INPUT`",
        kw_VAR_OUTPUT => "`VAR_OUTPUT`",
        kw_VAR => "`VAR`",
        kw_END_VAR => "`END_VAR`",
        kw_RANGE | decl_range => "`RANGE`",
        kw_FUZZIFY | fuzzify => "`FUZZIFY`",
        kw_END_FUZZIFY => "`END_FUZZIFY`",
        kw_DEFUZZIFY | defuzzify => "`DEFUZZIFY`",
        kw_END_DEFUZZIFY => "`END_DEFUZZIFY`",
        kw_TERM | term => "a TERM",
        kw_SINGLETONS | singletons => "`SINGLETONS`",
        kw_FUNCTION | function_shape => "`FUNCTION`",
        kw_RULEBLOCK | rule_block => "`RULEBLOCK`",
        kw_END_RULEBLOCK => "`END_RULEBLOCK`",
        kw_RULE | rule => "a RULE",
        kw_IF => "`IF`",
        kw_THEN => "`THEN`",
        kw_IS => "`IS`",
        kw_AND => "`AND`",
        kw_OR => "`OR`",
        kw_NOT => "`NOT`",
        kw_WITH => "`WITH`",
        kw_RULETABLE | rule_table => "a RULETABLE",
        kw_END_RULETABLE => "`END_RULETABLE`",
        kw_OPTION | option_block => "`OPTION`",
        kw_END_OPTION => "`END_OPTION`",
        kw_VEHICLE | kw_ROAD | kw_CONTROLLER | kw_SIMULATION | kw_EXPERIMENT | kw_TUNE
        | kw_COMPARE | data_block => "a data block (`VEHICLE`, `ROAD`, `CONTROLLER`, ...)",
        kw_END_VEHICLE => "`END_VEHICLE`",
        kw_END_ROAD => "`END_ROAD`",
        kw_END_CONTROLLER => "`END_CONTROLLER`",
        kw_END_SIMULATION => "`END_SIMULATION`",
        kw_END_EXPERIMENT => "`END_EXPERIMENT`",
        kw_END_TUNE => "`END_TUNE`",
        kw_END_COMPARE => "`END_COMPARE`",
        import => "`IMPORT`",
        function_block => "`FUNCTION_BLOCK`",
        var_block => "a VAR block",
        var_decl => "a variable declaration (`name : REAL;`)",
        points | point => "a point `(x, y)`",
        named_shape | singleton => "a membership function",
        setting => "a setting (`KEY := value;`)",
        assign => "`:=`",
        colon => "`:`",
        condition | cond_and | cond_not | is_clause => "a condition (`var IS term`)",
        conclusion => "a conclusion (`var IS term`)",
        rule_name => "a variable, hedge or term name",
        table_outputs => "the table's output variable",
        table_header => "the column terms",
        table_row => "a table row (`TERM: cell cell ...;`)",
        table_cell | table_entry | table_empty => "a cell (a term or `-`)",
        table_weight => "`WITH`",
        statement | statement_keyword => "a statement",
        expr_statement => "an expression",
        value | list | value_call | tagged => "a value",
        range => "a range `(lo .. hi)`",
        expr | sum | product | unary | power | call | call_name => "an expression",
        cmp_op => "a comparison",
        add_op | mul_op | pow_op => "an operator",
        prefix_op => "an expression",
        unit | unit_factor | unit_symbol | unit_one => "a unit",
        unit_op => "`*` or `/`",
        unit_power => "a unit power",
        // Silent helpers and whole-file rules never reach an error on their own.
        file | COMMENT | WHITESPACE | paren_comment | c_comment | line_comment | ident_char
        | block_end | rule_word | unit_word | fb_member_start | fb_member | shape | shape_arg
        | rule_name_term | data_item | statement_arg | value_single | value_end | atom => {
            return None;
        }
    })
}
