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
pub use import::{import, import_as, import_with_warnings};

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
        source
            .lines()
            .map(str::trim)
            .take_while(|l| !l.starts_with("Engine:"))
            .filter_map(|l| l.strip_prefix('#'))
            .filter_map(|l| l.trim().strip_prefix("fcl:"))
            .filter_map(|l| l.trim().strip_prefix("compat"))
            .find_map(|l| Compat::lookup(l.trim()))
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
