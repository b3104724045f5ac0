//! The fcl language server: LSP over an `lsp_server::Connection` (`fcl lsp` runs it on
//! stdio). Diagnostics as you type (debounced; the same codes, spans and messages as
//! `fcl check`, IMPORTed files included), hover, go to definition and find references,
//! document symbols, formatting (exactly `fcl fmt`), completion, and quick fixes for the
//! checker's did-you-mean hints.
//!
//! The server does no file I/O of its own: the [`Host`] reads files and checks programs
//! (files with IMPORTs or data blocks, whose loader lives in packages above this one), so
//! every part is testable in memory.

// `lsp_types::Uri` holds a lazily filled cell, which clippy takes for interior mutability of
// a map key; its order and hash are those of its text, which never changes (rust-analyzer
// allows the lint for the same reason).
#![allow(clippy::mutable_key_type)]

mod actions;
mod analysis;
mod completion;
mod diagnostics;
mod host;
mod hover;
mod index;
mod lines;
mod navigate;
mod server;
mod symbols;
mod uri;
mod workspace;

pub use host::{FileReport, Host, ReadFn};
pub use lsp_server::Connection;
pub use server::{DEBOUNCE, ServeError, serve};
