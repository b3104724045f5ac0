//! The message loop: document notifications update the workspace and schedule a check
//! (debounced: diagnostics are published once the text has been still for
//! [`DEBOUNCE`]), requests are answered from the current text.

mod requests;

use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use crossbeam_channel::RecvTimeoutError;
use lsp_server::{Connection, Message, Notification};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument,
    Notification as _, PublishDiagnostics,
};
use lsp_types::{
    DidChangeTextDocumentParams, DidCloseTextDocumentParams, DidOpenTextDocumentParams,
    DidSaveTextDocumentParams, PublishDiagnosticsParams, Uri,
};

use crate::diagnostics;
use crate::host::Host;
use crate::lines::Lines;
use crate::uri;
use crate::workspace::Workspace;

/// How long the text must be still before it is checked.
pub const DEBOUNCE: Duration = Duration::from_millis(200);

/// Why the server stopped other than by the client's `shutdown` and `exit`.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The client broke the protocol (no `initialize` first, for one).
    #[error("protocol error: {0}")]
    Protocol(#[from] lsp_server::ProtocolError),
    /// The connection closed while the server was writing to it.
    #[error("the client went away")]
    Disconnected,
    /// The server's capabilities could not be serialised (a bug).
    #[error("serialising the capabilities: {0}")]
    Json(#[from] serde_json::Error),
}

/// The server's state between messages.
pub struct Server<'h> {
    host: &'h dyn Host,
    workspace: Workspace,
    /// Documents changed since their last check.
    pending: BTreeSet<Uri>,
    /// When to check them.
    deadline: Option<Instant>,
    /// For each checked document, the other files its last check published diagnostics
    /// for (its imports): those a later check no longer reports on are cleared.
    reached: BTreeMap<Uri, BTreeSet<Uri>>,
}

/// Runs the server on `connection` until the client shuts it down: the initialize
/// handshake, then the message loop.
pub fn serve(connection: &Connection, host: &dyn Host) -> Result<(), ServeError> {
    let capabilities = serde_json::to_value(requests::capabilities())?;
    connection.initialize(capabilities)?;
    let mut server = Server {
        host,
        workspace: Workspace::default(),
        pending: BTreeSet::new(),
        deadline: None,
        reached: BTreeMap::new(),
    };
    server.run(connection)
}

impl Server<'_> {
    fn run(&mut self, connection: &Connection) -> Result<(), ServeError> {
        loop {
            let message = match self.deadline {
                Some(deadline) => {
                    let wait = deadline.saturating_duration_since(Instant::now());
                    match connection.receiver.recv_timeout(wait) {
                        Ok(message) => message,
                        Err(RecvTimeoutError::Timeout) => {
                            self.check_pending(connection)?;
                            continue;
                        }
                        Err(RecvTimeoutError::Disconnected) => return Ok(()),
                    }
                }
                None => match connection.receiver.recv() {
                    Ok(message) => message,
                    Err(_) => return Ok(()),
                },
            };
            match message {
                Message::Request(request) => {
                    if connection.handle_shutdown(&request)? {
                        return Ok(());
                    }
                    let response = requests::answer(self, request);
                    send(connection, response.into())?;
                }
                Message::Notification(notification) => self.notify(connection, notification)?,
                Message::Response(_) => {}
            }
        }
    }

    fn schedule(&mut self, uri: Uri) {
        self.pending.insert(uri);
        self.deadline = Some(Instant::now() + DEBOUNCE);
    }

    fn notify(&mut self, connection: &Connection, n: Notification) -> Result<(), ServeError> {
        match n.method.as_str() {
            DidOpenTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidOpenTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.workspace.open(uri.clone(), p.text_document.text);
                    self.schedule(uri);
                }
            }
            DidChangeTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidChangeTextDocumentParams>(n.params)
                    && let Some(change) = p.content_changes.into_iter().last()
                {
                    // Full synchronisation: the last change holds the whole text.
                    let uri = p.text_document.uri;
                    self.workspace.change(&uri, change.text);
                    self.schedule(uri);
                }
            }
            DidSaveTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidSaveTextDocumentParams>(n.params) {
                    // A save is a pause: check now, and every open file (one may import it).
                    self.pending.insert(p.text_document.uri);
                    self.pending.extend(self.workspace.open_documents());
                    self.check_pending(connection)?;
                }
            }
            DidCloseTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidCloseTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.workspace.close(&uri);
                    self.pending.remove(&uri);
                    publish(connection, uri, Vec::new())?;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Checks the changed documents and publishes their diagnostics and those of every
    /// file they import.
    fn check_pending(&mut self, connection: &Connection) -> Result<(), ServeError> {
        self.deadline = None;
        let pending = std::mem::take(&mut self.pending);
        for uri in pending {
            let Some(path) = uri::to_path(&uri) else {
                continue;
            };
            let Some(text) = self.workspace.get(&uri).map(|d| d.text.clone()) else {
                continue;
            };
            let workspace = &self.workspace;
            let host = self.host;
            let read = |p: &std::path::Path| workspace.read(p, host);
            let reports = diagnostics::check(&path, &text, host, &read);
            let mut reached = BTreeSet::new();
            for report in reports {
                let Some(file_uri) = uri::from_path(&report.path) else {
                    continue;
                };
                let lines = Lines::new(&report.source);
                let lsp = report
                    .diagnostics
                    .iter()
                    .map(|d| diagnostics::to_lsp(d, &lines, &file_uri))
                    .collect();
                if let Some(doc) = self.workspace.get(&file_uri) {
                    doc.diagnostics = report.diagnostics;
                    doc.checked_text = report.source;
                }
                if file_uri != uri {
                    reached.insert(file_uri.clone());
                }
                publish(connection, file_uri, lsp)?;
            }
            let before = self
                .reached
                .insert(uri, reached.clone())
                .unwrap_or_default();
            for stale in before.difference(&reached) {
                // Nothing reports on that file any more: it is clean as far as this check
                // knows (an open file gets its own check on its next change or save).
                publish(connection, stale.clone(), Vec::new())?;
            }
        }
        Ok(())
    }
}

fn send(connection: &Connection, message: Message) -> Result<(), ServeError> {
    connection
        .sender
        .send(message)
        .map_err(|_| ServeError::Disconnected)
}

fn publish(
    connection: &Connection,
    uri: Uri,
    diagnostics: Vec<lsp_types::Diagnostic>,
) -> Result<(), ServeError> {
    let params = PublishDiagnosticsParams::new(uri, diagnostics, None);
    send(
        connection,
        Notification::new(PublishDiagnostics::METHOD.to_string(), params).into(),
    )
}
