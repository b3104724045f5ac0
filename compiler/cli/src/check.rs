//! `fcl check`: parse and check models, printing diagnostics with file:line:col and a caret.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_compiler::model::{self, ModelFormat};
use fcl_lang::ast::Item;

use crate::common::compat::CompatArg;
use crate::common::diagnostics::{Color, print_diagnostics, render_for_stderr};
use crate::common::files::read_text;
use crate::common::loader::FsLoader;
use crate::common::stderr::Stderr;

/// What `fcl check` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("check");

/// Arguments of `fcl check`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl check models/paper2018.fcl
  fcl check tipper.fll tipper.fis      # imported, then checked like .fcl
  fcl check --list-inputs tune.fcl     # and print every file it reads

Files with IMPORTs or data blocks are checked as `fcl simulate` and `fcl tune` load them
(imported files, VEHICLE ... EXPERIMENT and TUNE blocks). Exits with 1 if any file has an
error (warnings do not fail). Diagnostics go to stderr, coloured on a terminal and plain
otherwise; --color overrides.")]
pub struct Args {
    /// The files to check: .fcl, .fll (fuzzylite) or .fis (MATLAB).
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// Print every file each FILE reads (itself, its IMPORTs, CSV road profiles), one a
    /// line on stdout: the dependency list a build system needs.
    #[arg(long)]
    list_inputs: bool,
    #[command(flatten)]
    compat: CompatArg,
}

/// Whether an .fcl text has IMPORTs or data blocks (VEHICLE, ROAD, EXPERIMENT, ...), which
/// only the experiment loader resolves and checks.
fn has_program(source: &str) -> bool {
    fcl_lang::parse(source).is_ok_and(|file| {
        file.items
            .iter()
            .any(|item| matches!(item, Item::Import(_) | Item::Data(_)))
    })
}

/// Checks an experiment file as `fcl tune` loads it (imports, fuzzy and data blocks, TUNE
/// blocks), renders its diagnostics, and returns the numbers of errors and warnings. The
/// files it read besides `path` go into `inputs`.
fn check_program(
    path: &Path,
    source: &str,
    color: Color,
    inputs: &mut Vec<PathBuf>,
) -> (usize, usize) {
    let name = path.display().to_string();
    let loader = FsLoader::beside(path);
    let files = match fcl_tune::load(&name, source, &loader) {
        Ok((p, _)) => p.warnings,
        Err(files) => files,
    };
    inputs.extend(loader.paths());
    print_diagnostics(path, &files, color);
    let all = files.iter().flat_map(|f| &f.diagnostics);
    let errors = all.clone().filter(|d| d.is_error()).count();
    (errors, all.count() - errors)
}

/// Runs `fcl check`.
pub fn run(args: Args) -> ExitCode {
    let mut failed = false;
    let (mut errors, mut warnings, mut unread) = (0, 0, 0);
    for path in &args.files {
        let (source, format) =
            match read_text(path).and_then(|s| Ok((s, args.compat.format(path)?))) {
                Ok(pair) => pair,
                Err(message) => {
                    STDERR.say(&message);
                    failed = true;
                    unread += 1;
                    // A file that cannot be read is an error, not a clean file.
                    errors += 1;
                    continue;
                }
            };
        let mut inputs = vec![path.clone()];
        let (file_errors, file_warnings) = if format == ModelFormat::Fcl && has_program(&source) {
            check_program(path, &source, args.color, &mut inputs)
        } else {
            let (_, diagnostics) = model::check_model(&source, format);
            eprint!(
                "{}",
                render_for_stderr(path, &source, &diagnostics, args.color)
            );
            let file_errors = diagnostics.iter().filter(|d| d.is_error()).count();
            (file_errors, diagnostics.len() - file_errors)
        };
        if args.list_inputs {
            for input in inputs {
                println!("{}", input.display());
            }
        }
        errors += file_errors;
        warnings += file_warnings;
        failed |= file_errors > 0;
    }
    let files = args.files.len();
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    // A file that could not be read was not checked: the summary says so instead of
    // counting it as a clean file.
    let checked = if unread > 0 {
        format!(
            "{} of {} ({unread} could not be read)",
            files - unread,
            plural(files, "file")
        )
    } else {
        plural(files, "file")
    };
    STDERR.say(&format!(
        "checked {checked}: {}, {}",
        plural(errors, "error"),
        plural(warnings, "warning")
    ));
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
