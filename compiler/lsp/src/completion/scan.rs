//! Names read from the text itself rather than the tree, so that completion works on a
//! half-typed file that does not parse: the words of the text (comments blanked out),
//! the declared variables and each variable's terms.

use std::collections::BTreeMap;

/// A word of the text and where it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Word<'a> {
    /// The word.
    pub text: &'a str,
    /// Its byte offset.
    pub start: usize,
}

/// The text with every comment's bytes replaced by spaces (offsets unchanged).
pub fn blank_comments(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = bytes.to_vec();
    let mut i = 0;
    while i < bytes.len() {
        let close: Option<&[u8]> = match &bytes[i..] {
            [b'(', b'*', ..] => Some(b"*)"),
            [b'/', b'*', ..] => Some(b"*/"),
            [b'/', b'/', ..] => Some(b"\n"),
            _ => None,
        };
        let Some(close) = close else {
            i += 1;
            continue;
        };
        let end = bytes[i + 2..]
            .windows(close.len())
            .position(|w| w == close)
            .map_or(bytes.len(), |p| i + 2 + p + close.len());
        for b in &mut out[i..end] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
        i = end;
    }
    // Only ASCII bytes were replaced, by ASCII, at whole-character positions except inside
    // comments, where multi-byte characters were blanked byte by byte: still valid UTF-8.
    String::from_utf8(out).unwrap_or_else(|_| " ".repeat(text.len()))
}

/// Whether `c` may be part of a name.
pub fn is_name_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The words of (comment-free) `text` in order.
pub fn words(text: &str) -> Vec<Word<'_>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text
        .char_indices()
        .chain(std::iter::once((text.len(), ' ')))
    {
        match (start, is_name_char(c)) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                out.push(Word {
                    text: &text[s..i],
                    start: s,
                });
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// Variables and their terms, as far as the text declares them.
#[derive(Debug, Default)]
pub struct Names {
    /// Declared variables (VAR_INPUT / VAR_OUTPUT / FUZZIFY / DEFUZZIFY), in order.
    pub vars: Vec<String>,
    /// Each variable's terms (TERM and PARTITION entries), in order.
    pub terms: BTreeMap<String, Vec<String>>,
}

impl Names {
    /// Reads the names from a comment-free text and its words.
    pub fn scan(text: &str, words: &[Word<'_>]) -> Names {
        let mut names = Names::default();
        let mut section: Option<&str> = None;
        let mut in_vars = false;
        let mut partition = false;
        for (i, word) in words.iter().enumerate() {
            let upper = word.text.to_ascii_uppercase();
            let next = words.get(i + 1).map(|w| w.text);
            match upper.as_str() {
                "VAR_INPUT" | "VAR_OUTPUT" | "VAR" => in_vars = true,
                "END_VAR" => in_vars = false,
                "FUZZIFY" | "DEFUZZIFY" => {
                    section = next;
                    if let Some(v) = next {
                        names.add_var(v);
                    }
                }
                "END_FUZZIFY" | "END_DEFUZZIFY" => section = None,
                "TERM" => {
                    if let (Some(var), Some(term)) = (section, next) {
                        names.add_term(var, term);
                    }
                }
                "PARTITION" => partition = true,
                "REAL" if in_vars => {
                    // `name : REAL`: the word before the type.
                    if let Some(prev) = i.checked_sub(1).map(|p| words[p].text) {
                        names.add_var(prev);
                    }
                }
                _ if partition => {
                    if let Some(var) = section {
                        names.add_term(var, word.text);
                    }
                }
                _ => {}
            }
            // A PARTITION's list ends at its closing parenthesis, the first `)` after
            // the word.
            let gap_end = words.get(i + 1).map_or(text.len(), |w| w.start);
            if partition && upper != "PARTITION" && text[word.start..gap_end].contains(')') {
                partition = false;
            }
        }
        names
    }

    fn add_var(&mut self, var: &str) {
        if !self.vars.iter().any(|v| v == var) {
            self.vars.push(var.to_string());
        }
    }

    fn add_term(&mut self, var: &str, term: &str) {
        let terms = self.terms.entry(var.to_string()).or_default();
        if !terms.iter().any(|t| t == term) {
            terms.push(term.to_string());
        }
    }

    /// The terms of `var`, empty when it declares none.
    pub fn terms_of(&self, var: &str) -> &[String] {
        self.terms.get(var).map_or(&[], Vec::as_slice)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_come_from_a_text_that_does_not_parse() {
        let text = blank_comments(
            "FUNCTION_BLOCK f VAR_INPUT e : REAL; (* x : REAL *) END_VAR\n\
             FUZZIFY e PARTITION := (NB, ZE, PB); TERM far := 1; END_FUZZIFY\n\
             RULEBLOCK r RULE 1 : IF e IS ",
        );
        let words = words(&text);
        let names = Names::scan(&text, &words);
        assert_eq!(names.vars, ["e"]);
        assert_eq!(names.terms_of("e"), ["NB", "ZE", "PB", "far"]);
        assert!(names.terms_of("x").is_empty());
    }
}
