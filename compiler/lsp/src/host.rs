//! What the server asks of its front end: the file system, and the experiment loader.
//!
//! The language server is a library without I/O of its own (the connection is handed in):
//! files it does not have open (IMPORT targets) are read through [`Host::read`], and a file
//! with IMPORTs or data blocks is checked through [`Host::check_program`], exactly as
//! `fcl check` checks it (that loader lives in packages above this one).

use std::path::{Path, PathBuf};

use fcl_lang::diagnostic::Diagnostic;

/// Reads a file's text: open documents first, then the disk.
pub type ReadFn<'a> = &'a dyn Fn(&Path) -> std::io::Result<String>;

/// The diagnostics of one file of a checked program.
#[derive(Clone, Debug)]
pub struct FileReport {
    /// The file's path.
    pub path: PathBuf,
    /// Its text (the spans point into it).
    pub source: String,
    /// Errors and warnings in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

/// The front end's services.
pub trait Host {
    /// The text of a file the editor has not opened.
    fn read(&self, path: &Path) -> std::io::Result<String>;

    /// Checks `text` (the file at `path`, which has IMPORTs or data blocks) with its
    /// imports, reading other files through `read`, and returns one report per file that
    /// was reached (the main file first), as `fcl check` would print them.
    fn check_program(&self, path: &Path, text: &str, read: ReadFn<'_>) -> Vec<FileReport>;
}
