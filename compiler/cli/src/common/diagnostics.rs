//! Diagnostics on stderr: rendered as a compiler prints them (`error[code]: ...`, the
//! file:line:col, the source line and a caret), coloured on a terminal or on request.

use std::io::IsTerminal;
use std::path::Path;

use fcl_compiler::render;
use fcl_experiment::program::FileDiagnostics;
use fcl_lang::diagnostic::Diagnostic;

/// When a command colours the diagnostics it renders (`--color`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Color {
    /// Colour when stderr is a terminal.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

/// Renders `diagnostics` about `source` (the text of `path`) for stderr.
pub fn render_for_stderr(
    path: &Path,
    source: &str,
    diagnostics: &[Diagnostic],
    color: Color,
) -> String {
    let colour = match color {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => std::io::stderr().is_terminal(),
    };
    let name = path.display().to_string();
    if colour {
        render::render_coloured(&name, source, diagnostics)
    } else {
        render::render_plain(&name, source, diagnostics)
    }
}

/// Renders the diagnostics of a file and its imports on stderr, each under its own name.
pub fn print_diagnostics(main: &Path, files: &[FileDiagnostics], color: Color) {
    let dir = main.parent().unwrap_or(Path::new(""));
    for f in files {
        // Imported files are named relative to the main file; show them as found.
        let shown = if f.name == main.display().to_string() {
            main.to_path_buf()
        } else {
            dir.join(&f.name)
        };
        eprint!(
            "{}",
            render_for_stderr(&shown, &f.source, &f.diagnostics, color)
        );
    }
}
