//! `fcl convert`: translate a model between .fcl, .fll (fuzzylite) and .fis (MATLAB).
//!
//! The path is always through the AST: import (or parse) the input, check it, desugar it
//! when the target cannot express our shorthands (rule tables, partitions), write out the
//! ranges, resolutions and accumulations the lowering derived (FLL and FIS state them;
//! [`fcl_compiler::explicit`]), export. An `.fcl` target keeps the shorthands. The text is
//! read back before it is written: a file fcl itself could not load is never written. The
//! output is written atomically, so a failure at any step leaves an existing OUT as it was.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_compiler::lower::{Compiled, FUZZYLITE_RESOLUTION};
use fcl_compiler::model::{self, ModelFormat};
use fcl_lang::diagnostic::Diagnostic;

use crate::common::compat::CompatArg;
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
    #[command(flatten)]
    compat: CompatArg,
}

/// Runs `fcl convert`.
pub fn run(args: Args) -> ExitCode {
    match convert(&args.input, &args.output, args.compat) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => STDERR.fail(&failure),
    }
}

/// Converts `input` (an `.fll` read as `compat` says) to `output`. The FLL written is what
/// fuzzylite 6 reads, every resolution stated, so it is read back as the file says.
fn convert(input: &Path, output: &Path, compat: CompatArg) -> Result<(), Failure> {
    let from = compat.format(input)?;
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
    let compiled = model::load_systems(&source, from).map_err(|d| not_written(&d))?;
    let text = model::export(&file, &compiled, to).map_err(|d| not_written(&d))?;
    if let Err(diagnostics) = model::load_systems(&text, to) {
        return Err(Failure::Diagnostics {
            rendered: render_for_stderr(output, &text, &diagnostics, Color::Auto),
            message: format!(
                "{} was not written: fcl could not read the converted text back (a bug in \
                 convert; the errors above are about that text)",
                output.display()
            ),
        });
    }
    if to == ModelFormat::Fis {
        warn_resolutions(&compiled);
    }
    Ok(destination.write(text.as_bytes())?)
}

/// FIS has no place for an integral defuzzifier's resolution: it is read back as
/// fuzzylite's default, 100. Says so for every output that had another.
fn warn_resolutions(compiled: &Compiled) {
    for output in compiled.systems.iter().flat_map(|s| &s.outputs) {
        if let Some(r) = output.defuzzifier.resolution()
            && r != FUZZYLITE_RESOLUTION
        {
            STDERR.say(&format!(
                "warning: FIS cannot state resolutions: output `{}` is sampled at {r} points, \
                 the .fis will be read with {FUZZYLITE_RESOLUTION}",
                output.name
            ));
        }
    }
}
