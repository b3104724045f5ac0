//! What the server knows about one document's text: the tree (when it parses), its index
//! of names and the lowered systems
//! (when the file checks clean). Computed once per version of the text, then shared by
//! hover, navigation, symbols and completion.

use fcl_compiler::lower::lower_file;
use fcl_lang::ast::File;
use fcl_runtime::fuzzy::FuzzySystem;

use crate::index::Index;

/// One analysed text.
pub struct Analysis {
    /// The tree, or `None` while the text does not parse (a half-typed file).
    pub file: Option<File>,
    /// The names of the tree; empty while the text does not parse.
    pub index: Index,
    /// The lowered systems, when the whole file checks without errors.
    pub systems: Vec<FuzzySystem>,
}

impl Analysis {
    /// Analyses `.fcl` text. Never panics, whatever the text (the parser and checker
    /// guarantee it; ARCHITECTURE.md invariant 7).
    pub fn of(text: &str) -> Analysis {
        let file = fcl_lang::parse(text).ok();
        let index = file.as_ref().map(Index::of).unwrap_or_default();
        let systems = file
            .as_ref()
            .and_then(|f| lower_file(f).ok())
            .map(|c| c.systems)
            .unwrap_or_default();
        Analysis {
            file,
            index,
            systems,
        }
    }

    /// The lowered system of the function block called `name`.
    pub fn system(&self, name: &str) -> Option<&FuzzySystem> {
        self.systems.iter().find(|s| s.name == name)
    }
}
