//! Keeps only the prelude helpers a module uses, so that generated code carries no
//! unused function or type (the C backend does the same with its helper table).
//!
//! A prelude (`prelude_float.rs`, `prelude_fixed.rs`) is a sequence of top-level items,
//! each with its doc comments and attributes before it and ending at a line that is `}`
//! at column 0 or, for a one-line item, `;`. A free function (`fn NAME` / `pub fn NAME`
//! at column 0) is kept when the module's code calls `rt::NAME` or a kept item calls
//! `NAME(`; a type (`struct NAME` / `enum NAME`) when the code names `rt::NAME` or a kept
//! item names `NAME`, and an `impl` block with its type; every other item (constants)
//! is kept as it is.

use std::collections::BTreeSet;

/// What a top-level item of a prelude declares, for deciding whether it is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Declares<'a> {
    /// A free function of this name.
    Function(&'a str),
    /// A struct or enum of this name.
    Type(&'a str),
    /// The methods or trait impl of this type.
    ImplOf(&'a str),
    /// Anything else (a constant): always kept.
    Other,
}

/// One top-level item of a prelude: its text and what it declares.
struct Item<'a> {
    text: String,
    declares: Declares<'a>,
}

/// The identifier at the start of `rest`.
fn leading_ident(rest: &str) -> &str {
    let end = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    &rest[..end]
}

/// What a line at column 0 declares, if it starts an item.
fn declares(line: &str) -> Option<Declares<'_>> {
    let public = line.strip_prefix("pub ").unwrap_or(line);
    if let Some(rest) = public.strip_prefix("fn ") {
        return Some(Declares::Function(leading_ident(rest)));
    }
    if let Some(rest) = public
        .strip_prefix("struct ")
        .or_else(|| public.strip_prefix("enum "))
    {
        return Some(Declares::Type(leading_ident(rest)));
    }
    let rest = line.strip_prefix("impl")?;
    // `impl Name {`, `impl<'a> Name<'a> {` or `impl Trait for Name {`.
    let rest = match rest.strip_prefix('<') {
        Some(generics) => &generics[generics.find('>')? + 1..],
        None => rest,
    };
    let rest = rest.split(" for ").nth(1).unwrap_or(rest).trim_start();
    Some(Declares::ImplOf(leading_ident(rest)))
}

fn items(prelude: &str) -> Vec<Item<'_>> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut declared = None;
    for line in prelude.lines() {
        text.push_str(line);
        text.push('\n');
        declared = declared.or_else(|| declares(line));
        let at_top = !line.starts_with([' ', '\t', '/', '#']) && !line.is_empty();
        if line == "}" || (at_top && line.ends_with(';')) {
            out.push(Item {
                text: std::mem::take(&mut text),
                declares: declared.take().unwrap_or(Declares::Other),
            });
        }
    }
    if !text.trim().is_empty() {
        out.push(Item {
            text,
            declares: Declares::Other,
        });
    }
    out
}

/// Whether `text` names `name` as a whole identifier, followed by `(` (a call) when
/// `call` is set.
fn names(text: &str, name: &str, call: bool) -> bool {
    text.match_indices(name).any(|(at, _)| {
        let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
        let before = text[..at].chars().next_back();
        let after = text[at + name.len()..].chars().next();
        !before.is_some_and(ident)
            && if call {
                after == Some('(')
            } else {
                !after.is_some_and(ident)
            }
    })
}

/// Whether `item` is used by the module's `code` directly (through `rt::`).
fn used_by_code(item: &Item<'_>, code: &str) -> bool {
    match item.declares {
        Declares::Function(n) => names(code, &format!("rt::{n}"), true),
        Declares::Type(n) => names(code, &format!("rt::{n}"), false),
        Declares::ImplOf(_) => false,
        Declares::Other => true,
    }
}

/// Whether `item` is used by `other`, a kept item: called, named, or (an impl) of it.
fn used_by(item: &Item<'_>, other: &Item<'_>) -> bool {
    match (item.declares, other.declares) {
        (Declares::ImplOf(t), Declares::Type(u)) => t == u,
        (Declares::Function(n), _) => names(&other.text, n, true),
        (Declares::Type(n), _) => names(&other.text, n, false),
        _ => false,
    }
}

/// `prelude` without the free functions and types that neither `code` (through
/// `rt::NAME`) nor a kept item uses.
pub fn prune(prelude: &str, code: &str) -> String {
    let items = items(prelude);
    let mut kept: BTreeSet<usize> = (0..items.len())
        .filter(|&k| used_by_code(&items[k], code))
        .collect();
    loop {
        let added: Vec<usize> = (0..items.len())
            .filter(|k| !kept.contains(k) && kept.iter().any(|&j| used_by(&items[*k], &items[j])))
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

    #[test]
    fn types_stay_with_their_users_and_impls_with_their_types() {
        let prelude = "/// P.\npub struct P<'a> {\n    x: &'a [f64],\n}\n\nimpl<'a> P<'a> {\n    fn new() {}\n}\n\n/// Q.\n#[derive(Clone, Copy)]\npub struct Q {\n    y: f64,\n}\n\nimpl Default for Q {\n    fn default() -> Q {\n        Q { y: 0.0 }\n    }\n}\n\n/// Reads a Q.\npub fn read(q: Q) -> f64 {\n    q.y\n}\n";
        let none = prune(prelude, "let y = 1.0;");
        assert!(!none.contains("struct") && !none.contains("impl"), "{none}");
        let p = prune(prelude, "static S: rt::P = rt::P { x: &[] };");
        assert!(
            p.contains("pub struct P") && p.contains("impl<'a> P<'a>"),
            "{p}"
        );
        assert!(!p.contains("struct Q") && !p.contains("for Q"), "{p}");
        let q = prune(prelude, "rt::read(z)");
        assert!(
            q.contains("pub struct Q") && q.contains("impl Default for Q"),
            "{q}"
        );
        assert!(!q.contains("struct P<"), "{q}");
        assert!(!prune(prelude, "rt::PQ").contains("struct P<"));
    }
}
