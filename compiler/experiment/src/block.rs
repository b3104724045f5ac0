//! The keys of one data block: lookup, duplicates, unknown keys, required keys.
//!
//! Each block lowering declares the keys it understands; [`Keys`] hands out their values
//! and, at the end, reports every key written in the block that nobody asked for, with
//! the closest known key as a hint. That is what turns `SPRUNG_MAS := 770 kg;` into
//! "unknown key, did you mean `SPRUNG_MASS`?" rather than a silently ignored line.

use fcl_lang::ast::{DataBlock, DataItem, Ident, Setting, Statement, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};

use fcl_lang::suggest::closest;

/// The settings and statements of one data block, by key.
pub struct Keys<'a> {
    block: &'a DataBlock,
    settings: Vec<&'a Setting>,
    statements: Vec<&'a Statement>,
    known: &'static [&'static str],
}

impl<'a> Keys<'a> {
    /// Indexes `block`, whose valid setting keys and statement keywords are `known`.
    /// Duplicate and dotted keys are reported into `diags` straight away.
    pub fn new(
        block: &'a DataBlock,
        known: &'static [&'static str],
        diags: &mut Vec<Diagnostic>,
    ) -> Self {
        let mut settings: Vec<&Setting> = Vec::new();
        let mut statements = Vec::new();
        for item in &block.items {
            match item {
                DataItem::Setting(s) => {
                    if s.key.segments.len() != 1 {
                        diags.push(
                            Diagnostic::error(
                                Code::UnknownKey,
                                "dotted keys are not allowed here",
                                s.key.span,
                            )
                            .with_label("expected a single key")
                            .with_note(dotted_key_hint(block)),
                        );
                        continue;
                    }
                    let key = &s.key.segments[0];
                    if let Some(first) = settings
                        .iter()
                        .find(|f| f.key.segments[0].name.eq_ignore_ascii_case(&key.name))
                    {
                        diags.push(
                            Diagnostic::error(
                                Code::DuplicateKey,
                                format!("`{}` is set twice", key.name),
                                key.span,
                            )
                            .with_label("set again here")
                            .with_secondary(first.key.span, "first set here"),
                        );
                        continue;
                    }
                    settings.push(s);
                }
                DataItem::Statement(s) => statements.push(s),
            }
        }
        Keys {
            block,
            settings,
            statements,
            known,
        }
    }

    /// The block being read.
    pub fn block(&self) -> &'a DataBlock {
        self.block
    }

    /// The value of setting `key`, if written.
    pub fn get(&self, key: &str) -> Option<&'a Value> {
        self.setting(key).map(|s| &s.value)
    }

    /// The whole setting `key` (for its span), if written.
    pub fn setting(&self, key: &str) -> Option<&'a Setting> {
        debug_assert!(self.known.contains(&key), "undeclared key {key}");
        self.settings
            .iter()
            .find(|s| s.key.segments[0].name.eq_ignore_ascii_case(key))
            .copied()
    }

    /// The value of a required setting; a missing one is reported at the block name.
    pub fn require(&self, key: &str, what: &str, diags: &mut Vec<Diagnostic>) -> Option<&'a Value> {
        let v = self.get(key);
        if v.is_none() {
            diags.push(self.missing(key, what));
        }
        v
    }

    /// A "missing key" diagnostic for this block.
    pub fn missing(&self, key: &str, what: &str) -> Diagnostic {
        Diagnostic::error(
            Code::MissingKey,
            format!(
                "{} `{}` has no `{key}`",
                self.block.kind.name, self.block.name.name
            ),
            self.block.name.span,
        )
        .with_label(format!("`{key}` ({what}) is required here"))
        .with_note(format!("add `{key} := ...;` to the block"))
    }

    /// The statements of the block (`PID;`, `FUZZY_PID USING fb;`).
    pub fn statements(&self) -> &[&'a Statement] {
        &self.statements
    }

    /// Reports every setting and statement keyword that is not in the known list.
    pub fn report_unknown(&self, diags: &mut Vec<Diagnostic>) {
        let names = self
            .settings
            .iter()
            .map(|s| &s.key.segments[0])
            .chain(self.statements.iter().map(|s| &s.keyword));
        for key in names {
            if !self.known.iter().any(|k| k.eq_ignore_ascii_case(&key.name)) {
                diags.push(unknown_key(key, self.block, self.known));
            }
        }
    }
}

/// Where a dotted path belongs: a TUNE block varies `controller.KEY` with a VARY statement,
/// never by assigning to it.
fn dotted_key_hint(block: &DataBlock) -> &'static str {
    if block.kind.name.eq_ignore_ascii_case("TUNE") {
        "a TUNE block varies a setting with a statement: `VARY controller.KEY IN (low .. high);`"
    } else {
        "keys are single names; dotted paths appear only in the VARY statements of TUNE blocks"
    }
}

fn unknown_key(key: &Ident, block: &DataBlock, known: &[&'static str]) -> Diagnostic {
    let d = Diagnostic::error(
        Code::UnknownKey,
        format!("unknown key `{}` in {}", key.name, block.kind.name),
        key.span,
    )
    .with_label("unknown key");
    match closest(&key.name, known.iter().copied()) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d.with_note(format!("{} keys: {}", block.kind.name, known.join(", "))),
    }
}

/// Pushes the error of `result` into `diags` and returns its value, if any.
pub fn ok<T>(result: Result<T, Diagnostic>, diags: &mut Vec<Diagnostic>) -> Option<T> {
    result.map_err(|d| diags.push(d)).ok()
}
