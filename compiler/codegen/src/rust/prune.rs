//! Keeps only the prelude helpers a module calls, so that generated code carries no
//! unused function (the C backend does the same with its helper table).
//!
//! A prelude (`prelude_float.rs`, `prelude_fixed.rs`) is a sequence of top-level items,
//! each with its doc comments and attributes before it and ending at a line that is `}`
//! at column 0 or, for a one-line item, `;`. Free functions (`fn NAME` / `pub fn NAME`
//! at column 0) are kept when the module's code calls `rt::NAME` or a kept item calls
//! `NAME(`; every other item (constants, types, impls) is kept as it is.

use std::collections::BTreeSet;

/// One top-level item of a prelude: its text and, for a free function, its name.
struct Item<'a> {
    text: String,
    name: Option<&'a str>,
}

/// The free function a line declares at column 0, if any.
fn fn_name(line: &str) -> Option<&str> {
    let rest = line
        .strip_prefix("pub fn ")
        .or_else(|| line.strip_prefix("fn "))?;
    let end = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    Some(&rest[..end])
}

fn items(prelude: &str) -> Vec<Item<'_>> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut name = None;
    for line in prelude.lines() {
        text.push_str(line);
        text.push('\n');
        name = name.or_else(|| fn_name(line));
        let at_top = !line.starts_with([' ', '\t', '/', '#']) && !line.is_empty();
        if line == "}" || (at_top && line.ends_with(';')) {
            out.push(Item {
                text: std::mem::take(&mut text),
                name: name.take(),
            });
        }
    }
    if !text.trim().is_empty() {
        out.push(Item { text, name: None });
    }
    out
}

/// Whether `text` names `name` as a whole identifier followed by `(` (a call).
fn calls(text: &str, name: &str) -> bool {
    text.match_indices(name).any(|(at, _)| {
        let before = text[..at].chars().next_back();
        let after = text[at + name.len()..].chars().next();
        !before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') && after == Some('(')
    })
}

/// `prelude` without the free functions that neither `code` (through `rt::NAME(`) nor a
/// kept item calls.
pub fn prune(prelude: &str, code: &str) -> String {
    let items = items(prelude);
    let mut kept: BTreeSet<usize> = items
        .iter()
        .enumerate()
        .filter(|(_, it)| it.name.is_none_or(|n| calls(code, &format!("rt::{n}"))))
        .map(|(k, _)| k)
        .collect();
    loop {
        let added: Vec<usize> = items
            .iter()
            .enumerate()
            .filter(|(k, it)| {
                !kept.contains(k)
                    && it
                        .name
                        .is_some_and(|n| kept.iter().any(|&j| calls(&items[j].text, n)))
            })
            .map(|(k, _)| k)
            .collect();
        if added.is_empty() {
            break;
        }
        kept.extend(added);
    }
    kept.iter().map(|&k| items[k].text.as_str()).collect()
}

#[cfg(test)]
mod tests {
    use super::prune;

    #[test]
    fn uncalled_functions_go_and_callees_of_kept_ones_stay() {
        let prelude = "/// One.\npub const ONE: i32 = 1;\n\n/// A.\n#[inline(always)]\npub fn a(x: i32) -> i32 {\n    b(x)\n}\n\n/// B.\nfn b(x: i32) -> i32 {\n    x\n}\n\n/// Unused.\npub fn unused() {\n}\n";
        let kept = prune(prelude, "let y = rt::a(1);");
        assert!(kept.contains("pub const ONE"), "{kept}");
        assert!(
            kept.contains("pub fn a(") && kept.contains("fn b("),
            "{kept}"
        );
        assert!(!kept.contains("unused"), "{kept}");
        assert!(!prune(prelude, "rt::ab(1)").contains("pub fn a("));
    }
}
