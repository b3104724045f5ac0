//! Completion: keywords, setting keys, and variable and term names in rules and rule
//! tables. Read from the text (not the tree), so that it works while the file is half
//! typed, which is when completion is asked for.

mod scan;

use fcl_compiler::check::{DEFUZZIFY_KEYS, FUZZIFY_KEYS, RULEBLOCK_KEYS};
use lsp_types::{CompletionItem, CompletionItemKind};

use scan::{Names, Word, blank_comments, is_name_char, words};

/// Hedges, which may stand between `IS` and the term.
const HEDGES: &[&str] = &["very", "somewhat", "extremely", "seldom", "not", "any"];

/// The completions at byte `offset` of `text`.
pub fn complete(text: &str, offset: usize) -> Vec<CompletionItem> {
    let text = blank_comments(text);
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let all = words(&text);
    let names = Names::scan(&text, &all);
    // The word being typed is left out of the context.
    let prefix_start = text[..offset]
        .char_indices()
        .rev()
        .take_while(|(_, c)| is_name_char(*c))
        .last()
        .map_or(offset, |(i, _)| i);
    let before: Vec<Word<'_>> = all.into_iter().filter(|w| w.start < prefix_start).collect();
    if let Some(terms) = after_is(&before, &names) {
        return items(
            terms.iter().map(String::as_str),
            CompletionItemKind::ENUM_MEMBER,
        );
    }
    if let Some(terms) = in_rule_table(&text, &before, prefix_start, &names) {
        return items(
            terms.iter().map(String::as_str),
            CompletionItemKind::ENUM_MEMBER,
        );
    }
    let last = before.last().map(|w| w.text.to_ascii_uppercase());
    if matches!(last.as_deref(), Some("IF" | "AND" | "OR" | "THEN")) {
        return items(
            names.vars.iter().map(String::as_str),
            CompletionItemKind::VARIABLE,
        );
    }
    let mut out = items(
        section_keys(&before).iter().copied(),
        CompletionItemKind::PROPERTY,
    );
    out.extend(items(
        fcl_lang::vocab::KEYWORDS.iter().copied(),
        CompletionItemKind::KEYWORD,
    ));
    out.extend(items(
        names.vars.iter().map(String::as_str),
        CompletionItemKind::VARIABLE,
    ));
    out
}

fn items<'a>(
    labels: impl Iterator<Item = &'a str>,
    kind: CompletionItemKind,
) -> Vec<CompletionItem> {
    labels
        .map(|label| CompletionItem {
            label: label.to_string(),
            kind: Some(kind),
            ..CompletionItem::default()
        })
        .collect()
}

/// After `var IS [NOT] [hedges]`: the terms of `var`.
fn after_is<'n>(before: &[Word<'_>], names: &'n Names) -> Option<&'n [String]> {
    let mut i = before.len().checked_sub(1)?;
    while HEDGES
        .iter()
        .any(|h| h.eq_ignore_ascii_case(before[i].text))
    {
        i = i.checked_sub(1)?;
    }
    if !before[i].text.eq_ignore_ascii_case("IS") {
        return None;
    }
    Some(names.terms_of(before[i.checked_sub(1)?].text))
}

/// Inside a `RULETABLE outs (row \ col)`: the column variable's terms on the header line,
/// the row variable's before a row's `:`, the outputs' terms after it.
fn in_rule_table(text: &str, before: &[Word<'_>], at: usize, names: &Names) -> Option<Vec<String>> {
    let open = before
        .iter()
        .rposition(|w| w.text.eq_ignore_ascii_case("RULETABLE"))?;
    if before[open..]
        .iter()
        .any(|w| w.text.eq_ignore_ascii_case("END_RULETABLE"))
    {
        return None;
    }
    let paren = before[open].start + text[before[open].start..].find('(')?;
    let header_end = before[open].start + text[before[open].start..].find(')')?;
    if at <= header_end {
        return None;
    }
    let header: Vec<&str> = before[open + 1..]
        .iter()
        .filter(|w| w.start < header_end)
        .map(|w| w.text)
        .collect();
    let outputs_end = before[open + 1..]
        .iter()
        .take_while(|w| w.start < paren)
        .count();
    let (outputs, vars) = header.split_at(outputs_end.min(header.len()));
    let [row_var, col_var] = vars else {
        return None;
    };
    let body = &text[header_end + 1..at];
    let line = &text[text[..at].rfind('\n').map_or(0, |n| n + 1)..at];
    // The column headers are the first non-blank line after the table's header.
    let earlier = &body[..body.len() - line.len().min(body.len())];
    let past_columns = earlier.lines().any(|l| !l.trim().is_empty());
    let terms = if line.contains(':') {
        outputs
            .iter()
            .flat_map(|o| names.terms_of(o).to_vec())
            .collect()
    } else if !past_columns {
        names.terms_of(col_var).to_vec()
    } else {
        names.terms_of(row_var).to_vec()
    };
    Some(terms)
}

/// The setting keys of the section the cursor is in (FUZZIFY, DEFUZZIFY, RULEBLOCK).
fn section_keys(before: &[Word<'_>]) -> &'static [&'static str] {
    for word in before.iter().rev() {
        match word.text.to_ascii_uppercase().as_str() {
            "FUZZIFY" => return FUZZIFY_KEYS,
            "DEFUZZIFY" => return DEFUZZIFY_KEYS,
            "RULEBLOCK" => return RULEBLOCK_KEYS,
            s if s.starts_with("END_") => return &[],
            _ => {}
        }
    }
    &[]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(text: &str) -> Vec<String> {
        complete(text, text.len())
            .into_iter()
            .map(|i| i.label)
            .collect()
    }

    const HEAD: &str = "FUNCTION_BLOCK f VAR_INPUT e : REAL; ec : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY e PARTITION := (N, Z, P); END_FUZZIFY
FUZZIFY ec PARTITION := (n, z, p); END_FUZZIFY
DEFUZZIFY u TERM lo := -1; TERM hi := 1; END_DEFUZZIFY
RULEBLOCK r
";

    #[test]
    fn terms_of_the_variable_after_is() {
        assert_eq!(
            labels(&format!("{HEAD}RULE 1 : IF ec IS ")),
            ["n", "z", "p"]
        );
        assert_eq!(
            labels(&format!("{HEAD}RULE 1 : IF e IS very Z")),
            ["N", "Z", "P"]
        );
        assert_eq!(
            labels(&format!("{HEAD}RULE 1 : IF e IS N THEN u IS ")),
            ["lo", "hi"]
        );
    }

    #[test]
    fn variables_after_if_and_keys_in_sections() {
        assert_eq!(labels(&format!("{HEAD}RULE 1 : IF ")), ["e", "ec", "u"]);
        let keys = labels("FUNCTION_BLOCK f DEFUZZIFY u TERM a := 1; ");
        assert!(keys.contains(&"METHOD".to_string()) && keys.contains(&"DEFAULT".to_string()));
        assert!(keys.contains(&"END_DEFUZZIFY".to_string()));
    }

    #[test]
    fn rule_table_cells_columns_and_rows() {
        let table = format!("{HEAD}RULETABLE u (e \\ ec)\n  n ");
        assert_eq!(labels(&table), ["n", "z", "p"]);
        let row = format!("{HEAD}RULETABLE u (e \\ ec)\n  n z p\n  ");
        assert_eq!(labels(&row), ["N", "Z", "P"]);
        let cell = format!("{HEAD}RULETABLE u (e \\ ec)\n  n z p\n  N: lo ");
        assert_eq!(labels(&cell), ["lo", "hi"]);
    }
}
