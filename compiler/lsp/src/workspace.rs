//! The open documents and the files their IMPORTs reach: texts, analyses and the last
//! diagnostics, keyed by URI.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use fcl_lang::ast::Item;
use fcl_lang::diagnostic::Diagnostic;
use lsp_types::Uri;

use crate::analysis::Analysis;
use crate::host::Host;
use crate::uri;

/// One document's text and what was computed from it.
pub struct Document {
    /// The current text.
    pub text: String,
    /// Its analysis, computed when first asked for after a change.
    analysis: Option<Analysis>,
    /// The diagnostics last published for it (for code actions), with the text their
    /// spans point into.
    pub diagnostics: Vec<Diagnostic>,
    /// The text `diagnostics` were computed on.
    pub checked_text: String,
}

impl Document {
    fn new(text: String) -> Self {
        Document {
            text,
            analysis: None,
            diagnostics: Vec::new(),
            checked_text: String::new(),
        }
    }

    /// The analysis of the current text.
    pub fn analysis(&mut self) -> &Analysis {
        self.analysis
            .get_or_insert_with(|| Analysis::of(&self.text))
    }
}

/// Every document the server holds: the open ones and the IMPORT targets read from disk.
#[derive(Default)]
pub struct Workspace {
    docs: BTreeMap<Uri, Document>,
    open: BTreeSet<Uri>,
}

impl Workspace {
    /// Opens (or replaces) a document with `text`.
    pub fn open(&mut self, uri: Uri, text: String) {
        self.forget_unopened();
        self.open.insert(uri.clone());
        self.docs.insert(uri, Document::new(text));
    }

    /// Replaces an open document's text.
    pub fn change(&mut self, uri: &Uri, text: String) {
        self.forget_unopened();
        let doc = self
            .docs
            .entry(uri.clone())
            .or_insert_with(|| Document::new(String::new()));
        doc.text = text;
        doc.analysis = None;
    }

    /// Closes a document: imported files are read from disk again from now on.
    pub fn close(&mut self, uri: &Uri) {
        self.open.remove(uri);
        self.docs.remove(uri);
    }

    /// Drops the IMPORT targets read from disk, so that they are read afresh.
    fn forget_unopened(&mut self) {
        let open = &self.open;
        self.docs.retain(|uri, _| open.contains(uri));
    }

    /// The document at `uri`, if the server holds it.
    pub fn get(&mut self, uri: &Uri) -> Option<&mut Document> {
        self.docs.get_mut(uri)
    }

    /// The text of `path`: the open document's, else the disk's through the host.
    pub fn read(&self, path: &Path, host: &dyn Host) -> std::io::Result<String> {
        let open =
            uri::from_path(path).and_then(|u| self.docs.get(&u).filter(|_| self.open.contains(&u)));
        match open {
            Some(doc) => Ok(doc.text.clone()),
            None => host.read(path),
        }
    }

    /// `uri` and every file its IMPORTs reach (transitively, each once), loaded into the
    /// workspace; files that cannot be read are left out (their diagnostics say why).
    pub fn reach(&mut self, start: &Uri, host: &dyn Host) -> Vec<Uri> {
        let mut order = vec![start.clone()];
        let mut i = 0;
        while i < order.len() {
            let current = order[i].clone();
            i += 1;
            for target in self.imports_of(&current) {
                if order.contains(&target) {
                    continue;
                }
                if !self.docs.contains_key(&target) {
                    let Some(text) = uri::to_path(&target).and_then(|p| self.read(&p, host).ok())
                    else {
                        continue;
                    };
                    self.docs.insert(target.clone(), Document::new(text));
                }
                order.push(target);
            }
        }
        order
    }

    /// The files `uri`'s IMPORTs name, resolved beside it.
    pub fn imports_of(&mut self, uri: &Uri) -> Vec<Uri> {
        let Some(dir) = uri::to_path(uri).and_then(|p| p.parent().map(Path::to_path_buf)) else {
            return Vec::new();
        };
        let Some(doc) = self.docs.get_mut(uri) else {
            return Vec::new();
        };
        let Some(file) = &doc.analysis().file else {
            return Vec::new();
        };
        file.items
            .iter()
            .filter_map(|item| match item {
                Item::Import(import) => uri::from_path(&dir.join(&import.path)),
                _ => None,
            })
            .collect()
    }

    /// The open documents.
    pub fn open_documents(&self) -> Vec<Uri> {
        self.open.iter().cloned().collect()
    }
}
