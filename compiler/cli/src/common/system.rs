//! One fuzzy system from a model file of any format: the front half of every command that
//! works on a single FUNCTION_BLOCK (`fcl eval`, `fcl compile`) or on all of them
//! (`fcl plot`).

use std::path::Path;

use fcl_compiler::lower::Compiled;
use fcl_compiler::model;
use fcl_runtime::fuzzy::FuzzySystem;

use super::diagnostics::{Color, render_for_stderr};
use super::files::{model_format, read_text};
use super::stderr::{Failure, Stderr};

/// Reads any model format at `path`, compiles it and picks `block` (or the first function
/// block, saying so on `stderr` when there are several). Returns the source text with the
/// system; a model with errors gives its rendered diagnostics.
pub fn load_system(
    path: &Path,
    block: Option<&str>,
    stderr: Stderr,
) -> Result<(String, FuzzySystem), Failure> {
    let (source, compiled) = load_systems(path)?;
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

/// Reads any model format at `path` and compiles every function block; returns the source
/// text with them, or the model's rendered errors.
pub fn load_systems(path: &Path) -> Result<(String, Compiled), Failure> {
    let format = model_format(path)?;
    let source = read_text(path)?;
    let compiled = model::load_systems(&source, format).map_err(|diagnostics| {
        let errors: Vec<_> = diagnostics.into_iter().filter(|d| d.is_error()).collect();
        Failure::Diagnostics {
            rendered: render_for_stderr(path, &source, &errors, Color::Auto),
            message: format!("{} does not compile", path.display()),
        }
    })?;
    Ok((source, compiled))
}
