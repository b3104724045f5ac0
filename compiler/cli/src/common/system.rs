//! One fuzzy system from a model file of any format: the front half of every command that
//! works on a single FUNCTION_BLOCK (`fcl eval`, `fcl compile`) or on all of them
//! (`fcl plot`).

use std::path::Path;

use fcl_compiler::lower::Compiled;
use fcl_compiler::model;
use fcl_runtime::fuzzy::FuzzySystem;

use fcl_lang::diagnostic::Code;

use super::compat::CompatArg;
use super::diagnostics::{Color, render_for_stderr};
use super::files::read_text;
use super::stderr::{Failure, Stderr};

/// Reads any model format at `path` (`.fll` as `compat` says), compiles it and picks
/// `block` (or the first function block, saying so on `stderr` when there are several).
/// Returns the source text with the system; a model with errors gives its rendered
/// diagnostics.
pub fn load_system(
    path: &Path,
    compat: CompatArg,
    block: Option<&str>,
    stderr: Stderr,
) -> Result<(String, FuzzySystem), Failure> {
    let (source, compiled) = load_systems(path, compat)?;
    let system =
        model::pick_system(&compiled, block).map_err(|e| format!("{}: {e}", path.display()))?;
    if block.is_none() && compiled.systems.len() > 1 {
        let names: Vec<&str> = compiled.systems.iter().map(|s| s.name.as_str()).collect();
        stderr.say(&format!(
            "evaluating FUNCTION_BLOCK `{}`, the first of {} ({}); choose with --block",
            system.name,
            names.len(),
            names.join(", ")
        ));
    }
    Ok((source, system))
}

/// Reads any model format at `path` (`.fll` as `compat` says) and compiles every function
/// block; returns the source text with them, or the model's rendered errors. A
/// `compat-overridden` warning (`--compat` against the file's own line) is shown on
/// stderr: the run reads the model otherwise than its file says.
pub fn load_systems(path: &Path, compat: CompatArg) -> Result<(String, Compiled), Failure> {
    let format = compat.format(path)?;
    let source = read_text(path)?;
    let compiled = model::load_systems(&source, format).map_err(|diagnostics| {
        let errors: Vec<_> = diagnostics.into_iter().filter(|d| d.is_error()).collect();
        Failure::Diagnostics {
            rendered: render_for_stderr(path, &source, &errors, Color::Auto),
            message: format!("{} does not compile", path.display()),
        }
    })?;
    let overridden: Vec<_> = compiled
        .warnings
        .iter()
        .filter(|d| d.code == Code::CompatOverridden)
        .cloned()
        .collect();
    eprint!(
        "{}",
        render_for_stderr(path, &source, &overridden, Color::Auto)
    );
    Ok((source, compiled))
}
