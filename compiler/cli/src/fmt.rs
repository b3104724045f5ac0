//! `fcl fmt`: rewrite .fcl files in canonical form, atomically.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_compiler::model::ModelFormat;

use crate::common::diagnostics::{Color, render_for_stderr};
use crate::common::files::{model_format, read_text};
use crate::common::output::Outputs;
use crate::common::stderr::{Failure, Stderr};

/// What `fcl fmt` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("fmt");

/// Arguments of `fcl fmt`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl fmt models/paper2018.fcl           # rewrites the file in place
  fcl fmt --check models/paper2018.fcl   # exit 1 if it is not formatted

Only .fcl files are formatted; `fcl convert X.fll X.fcl` turns an .fll or .fis model
into formatted .fcl. A file that does not parse is reported and left untouched.")]
pub struct Args {
    /// The .fcl files to format.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Do not write; exit with 1 if any file would change.
    #[arg(long)]
    check: bool,
}

/// What happened to one file.
enum Outcome {
    Unchanged,
    Reformatted,
    WouldReformat,
}

/// Runs `fcl fmt`.
pub fn run(args: Args) -> ExitCode {
    let mut failed = false;
    for path in &args.files {
        match format_one(path, args.check) {
            Ok(Outcome::Unchanged) => {}
            Ok(Outcome::Reformatted) => STDERR.say(&format!("formatted {}", path.display())),
            Ok(Outcome::WouldReformat) => {
                STDERR.say(&format!("{} is not formatted", path.display()));
                failed = true;
            }
            Err(failure) => {
                STDERR.report(&failure);
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn format_one(path: &Path, check_only: bool) -> Result<Outcome, Failure> {
    let format = model_format(path)?;
    if format != ModelFormat::Fcl {
        return Err(Failure::Message(format!(
            "{}: fcl fmt formats .fcl files only; to get formatted fcl from a .{} model, run \
             `fcl convert {} OUT.fcl`",
            path.display(),
            format.extension(),
            path.display()
        )));
    }
    let source = read_text(path)?;
    let formatted =
        fcl_lang::format_source(&source).map_err(|diagnostic| Failure::Diagnostics {
            rendered: render_for_stderr(path, &source, &[diagnostic], Color::Auto),
            message: format!("{} was not formatted", path.display()),
        })?;
    if formatted == source {
        Ok(Outcome::Unchanged)
    } else if check_only {
        Ok(Outcome::WouldReformat)
    } else {
        Outputs::reading(&[path])
            .plan_in_place(path)?
            .write(formatted.as_bytes())?;
        Ok(Outcome::Reformatted)
    }
}
