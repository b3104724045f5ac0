//! `fcl lsp`: the language server on stdio, for editors (docs/editor.md). The server is
//! the `fcl-lsp` library; this module gives it the file system and the experiment loader
//! that `fcl check` uses for files with IMPORTs and data blocks.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_experiment::SourceLoader;
use fcl_lsp::{Connection, FileReport, Host, ReadFn};

use crate::common::stderr::Stderr;

/// What `fcl lsp` says on stderr (stdout is the protocol's).
const STDERR: Stderr = Stderr::of("lsp");

/// Arguments of `fcl lsp`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl lsp          # started by the editor, which speaks LSP on its stdin and stdout

See docs/editor.md for VS Code, Neovim and Helix.")]
pub struct Args {}

/// The disk, and `fcl check`'s program loader.
struct Disk;

/// IMPORTs resolved beside the main file, read through the server (open buffers first).
struct Beside<'a> {
    dir: PathBuf,
    read: ReadFn<'a>,
}

impl SourceLoader for Beside<'_> {
    fn load(&self, path: &str) -> std::io::Result<String> {
        (self.read)(&self.dir.join(path))
    }
}

impl Host for Disk {
    fn read(&self, path: &Path) -> std::io::Result<String> {
        std::fs::read_to_string(path)
    }

    fn check_program(&self, path: &Path, text: &str, read: ReadFn<'_>) -> Vec<FileReport> {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let name = path.display().to_string();
        let loader = Beside {
            dir: dir.clone(),
            read,
        };
        let files = match fcl_tune::load(&name, text, &loader) {
            Ok((program, _)) => program.warnings,
            Err(files) => files,
        };
        files
            .into_iter()
            .map(|f| FileReport {
                path: if f.name == name {
                    path.to_path_buf()
                } else {
                    dir.join(&f.name)
                },
                source: f.source,
                diagnostics: f.diagnostics,
            })
            .collect()
    }
}

/// Runs `fcl lsp` until the editor shuts it down.
pub fn run(_args: Args) -> ExitCode {
    let (connection, threads) = Connection::stdio();
    let served = fcl_lsp::serve(&connection, &Disk);
    drop(connection);
    let joined = threads.join();
    match (served, joined) {
        (Ok(()), Ok(())) => ExitCode::SUCCESS,
        (Err(fcl_lsp::ServeError::Protocol(e)), _) if e.channel_is_disconnected() => {
            STDERR.say(
                "stdin closed before an LSP client said `initialize` \
                 (an editor starts `fcl lsp` and speaks LSP to it; see docs/editor.md)",
            );
            ExitCode::FAILURE
        }
        (Err(e), _) => {
            STDERR.say(&e.to_string());
            ExitCode::FAILURE
        }
        (_, Err(e)) => {
            STDERR.say(&format!("stdio: {e}"));
            ExitCode::FAILURE
        }
    }
}
