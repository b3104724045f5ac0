//! fuzzylite's FuzzyLite Language (FLL): `Engine:`, `InputVariable:`, `OutputVariable:` and
//! `RuleBlock:` sections of `key: value` lines, rules as text.
//!
//! Import accepts everything fuzzylite 6 writes (and fuzzylite 5's `accumulation` and
//! implication-as-`activation`), or reads as pyfuzzylite 8 does ([`Compat`]); export
//! writes what fuzzylite 6 reads. The mapping to our
//! FCL is in docs/interop.md.

mod export;
mod import;

pub use export::export;
pub use import::{import, import_as, import_with_compat, import_with_warnings};

use crate::ast::Span;

/// Which fuzzylite an FLL file is read as: the two differ on files both accept.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Compat {
    /// fuzzylite 6 (the Debian package, and the corpus's reference outputs): the first of
    /// repeated term names wins, `activation: none` and fuzzylite 5's `accumulation:` are
    /// read, an integral defuzzifier without a resolution takes 100.
    #[default]
    Fuzzylite6,
    /// pyfuzzylite 8 (the current fuzzylite): the last of repeated term names wins,
    /// `activation: none` and `accumulation:` are refused (`compat-refused`), and an
    /// integral defuzzifier without a resolution takes 1000.
    Fuzzylite8,
}

impl Compat {
    /// pyfuzzylite 8's default resolution of integral defuzzifiers.
    pub const FUZZYLITE8_RESOLUTION: f64 = 1000.0;

    /// The names `--compat` and the `# fcl: compat` line take.
    pub const NAMES: [&'static str; 2] = ["fuzzylite6", "fuzzylite8"];

    /// The version named `name` (one of [`Compat::NAMES`], case-insensitive).
    pub fn lookup(name: &str) -> Option<Compat> {
        match name.to_ascii_lowercase().as_str() {
            "fuzzylite6" => Some(Compat::Fuzzylite6),
            "fuzzylite8" => Some(Compat::Fuzzylite8),
            _ => None,
        }
    }

    /// The version a file asks for with a comment line `# fcl: compat NAME` before its
    /// `Engine:` line, so that a file carries how it is meant to be read.
    pub fn declared_in(source: &str) -> Option<Compat> {
        Declared::find(source).map(|d| d.compat)
    }

    /// The name `--compat` and the `# fcl: compat` line spell this version with.
    pub fn name(self) -> &'static str {
        match self {
            Compat::Fuzzylite6 => Compat::NAMES[0],
            Compat::Fuzzylite8 => Compat::NAMES[1],
        }
    }

    /// Whether a repeated term name keeps its last definition (else its first).
    pub fn last_term_wins(self) -> bool {
        self == Compat::Fuzzylite8
    }
}

impl std::fmt::Display for Compat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Compat::Fuzzylite6 => "fuzzylite 6",
            Compat::Fuzzylite8 => "fuzzylite 8",
        })
    }
}

/// A file's own `# fcl: compat NAME` line: the version it names and where, so that a
/// command-line choice that differs can point at it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Declared {
    /// The version the line names.
    pub compat: Compat,
    /// The line's span (without its line break).
    pub span: Span,
}

impl Declared {
    /// The first `# fcl: compat NAME` line before `Engine:` naming a known version.
    pub fn find(source: &str) -> Option<Declared> {
        let mut start = 0;
        for raw in source.split_inclusive('\n') {
            let line = raw.trim_end_matches(['\n', '\r']);
            let at = start;
            start += raw.len();
            let trimmed = line.trim();
            if trimmed.starts_with("Engine:") {
                return None;
            }
            let compat = trimmed
                .strip_prefix('#')
                .and_then(|l| l.trim().strip_prefix("fcl:"))
                .and_then(|l| l.trim().strip_prefix("compat"))
                .and_then(|l| Compat::lookup(l.trim()));
            if let Some(compat) = compat {
                return Some(Declared {
                    compat,
                    span: Span::new(at, at + line.len()),
                });
            }
        }
        None
    }
}
