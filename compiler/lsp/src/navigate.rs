//! Go to definition and find references, across a file and the files its IMPORTs reach
//! (and, for references, every open document).

use lsp_types::{Location, Position, Range, Uri};

use crate::host::Host;
use crate::index::Key;
use crate::lines::Lines;
use crate::workspace::Workspace;

/// The name at `position` of `uri`, if there is one.
fn key_at(ws: &mut Workspace, uri: &Uri, position: Position) -> Option<Key> {
    let doc = ws.get(uri)?;
    let offset = Lines::new(&doc.text).offset(position);
    let key = doc.analysis().index.at(offset)?.key.clone();
    Some(key)
}

/// Every occurrence of `key` in `uris`, definitions only when `definitions` is set.
fn find(ws: &mut Workspace, uris: &[Uri], key: &Key, definitions: bool) -> Vec<Location> {
    let mut out = Vec::new();
    for uri in uris {
        let Some(doc) = ws.get(uri) else { continue };
        let text = doc.text.clone();
        let lines = Lines::new(&text);
        let analysis = doc.analysis();
        out.extend(
            analysis
                .index
                .uses(key)
                .filter(|o| o.definition || !definitions)
                .map(|o| Location::new(uri.clone(), lines.range(o.span))),
        );
    }
    out
}

/// Where the name at `position` is defined: in the file itself first, then in the files
/// its IMPORTs reach; an IMPORT goes to the top of the imported file.
pub fn definition(
    ws: &mut Workspace,
    host: &dyn Host,
    uri: &Uri,
    position: Position,
) -> Vec<Location> {
    let Some(key) = key_at(ws, uri, position) else {
        return Vec::new();
    };
    if let Key::Import(path) = &key {
        let target = crate::uri::to_path(uri)
            .and_then(|p| p.parent().map(|d| d.join(path)))
            .and_then(|p| crate::uri::from_path(&p));
        return target
            .map(|t| vec![Location::new(t, Range::default())])
            .unwrap_or_default();
    }
    let reached = ws.reach(uri, host);
    find(ws, &reached, &key, true)
}

/// Every use of the name at `position` in the file, the files its IMPORTs reach and every
/// open document (an importing file uses the names of the file it imports).
pub fn references(
    ws: &mut Workspace,
    host: &dyn Host,
    uri: &Uri,
    position: Position,
    include_declaration: bool,
) -> Vec<Location> {
    let Some(key) = key_at(ws, uri, position) else {
        return Vec::new();
    };
    let mut uris = ws.reach(uri, host);
    for open in ws.open_documents() {
        if !uris.contains(&open) {
            uris.push(open);
        }
    }
    let mut found = find(ws, &uris, &key, false);
    if !include_declaration {
        let definitions = find(ws, &uris, &key, true);
        found.retain(|l| !definitions.contains(l));
    }
    found
}
