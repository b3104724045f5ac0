//! `fcl convert`: translate a model between .fcl, .fll (fuzzylite) and .fis (MATLAB).
//!
//! The path is always through the AST: import (or parse) the input, check it, desugar it
//! when the target cannot express our shorthands (rule tables, partitions), export. An
//! `.fcl` target keeps the shorthands. The output is written atomically, so a failure at
//! any step leaves an existing OUT as it was.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_compiler::model::{self, ModelFormat};
use fcl_lang::ast::File;
use fcl_lang::diagnostic::Diagnostic;

use crate::common::diagnostics::{Color, render_for_stderr};
use crate::common::files::{model_format, read_text};
use crate::common::output::Outputs;
use crate::common::stderr::{Failure, Stderr};

/// What `fcl convert` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("convert");

/// Arguments of `fcl convert`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl convert tipper.fll tipper.fcl
  fcl convert tipper.fcl tipper.fis

The formats come from the extensions (.fcl, .fll, .fis). OUT is written atomically: if
anything fails, an existing OUT is left as it was.")]
pub struct Args {
    /// The model to read: .fcl, .fll or .fis.
    input: PathBuf,
    /// Where to write it: .fcl, .fll or .fis.
    output: PathBuf,
}

/// Runs `fcl convert`.
pub fn run(args: Args) -> ExitCode {
    match convert(&args.input, &args.output) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => STDERR.fail(&failure),
    }
}

fn convert(input: &Path, output: &Path) -> Result<(), Failure> {
    let from = model_format(input)?;
    let to = model_format(output)?;
    let destination = Outputs::reading(&[input]).plan(output)?;
    let source = read_text(input)?;
    let (file, diagnostics) = model::check_model(&source, from);
    let errors: Vec<Diagnostic> = diagnostics.into_iter().filter(|d| d.is_error()).collect();
    // Both the input's errors and the exporter's refusals are about the input text.
    let not_written = |diagnostics: &[Diagnostic]| Failure::Diagnostics {
        rendered: render_for_stderr(input, &source, diagnostics, Color::Auto),
        message: format!("{} was not written", output.display()),
    };
    let file = match file {
        Some(file) if errors.is_empty() => file,
        _ => return Err(not_written(&errors)),
    };
    let text = export(&file, to).map_err(|d| not_written(&d))?;
    Ok(destination.write(text.as_bytes())?)
}

/// The tree as text in `format`: FLL and FIS get the desugared tree (they have no rule
/// tables or partitions); FCL keeps the shorthands and the comments.
fn export(file: &File, format: ModelFormat) -> Result<String, Vec<Diagnostic>> {
    match format {
        ModelFormat::Fcl => Ok(fcl_lang::format_file(file)),
        ModelFormat::Fll => {
            fcl_lang::interop::fll::export(&fcl_lang::desugar::desugar(file)).map_err(|d| vec![d])
        }
        ModelFormat::Fis => {
            fcl_lang::interop::fis::export(&fcl_lang::desugar::desugar(file)).map_err(|d| vec![d])
        }
    }
}
