//! Experiment files for the commands that run them (`simulate`, `analyze`, `frontier`,
//! `reproduce`): loading a file with its imports, choosing experiments by name, and the
//! notice naming the seed of the random roads.

use std::path::{Path, PathBuf};

use fcl_experiment::Experiment;
use fcl_experiment::program::{self, Program};
use fcl_runtime::road::RoadSpec;

use super::diagnostics::{Color, print_diagnostics};
use super::files::read_text;
use super::loader::FsLoader;
use super::run_length::RunLimit;
use super::stderr::Stderr;

/// Loads `path` with its imports; prints its diagnostics (warnings too) to stderr, and
/// returns `None` if there were errors (said on `stderr` when there is no diagnostic).
/// With the program come the paths of every file it read, `path` first, which no output
/// of the command may replace.
pub fn load(path: &Path, color: Color, stderr: Stderr) -> Option<(Program, Vec<PathBuf>)> {
    if let Some(format) = fuzzy_only_format(path) {
        stderr.say(&format!(
            "{} is a {format} model: it holds one fuzzy system and no EXPERIMENT. \
             Experiments are written in .fcl; to use this system in one, run \
             `fcl convert {} SYSTEM.fcl` and IMPORT \"SYSTEM.fcl\" from the experiment file.",
            path.display(),
            path.display()
        ));
        return None;
    }
    let source = match read_text(path) {
        Ok(s) => s,
        Err(e) => {
            stderr.say(&e);
            return None;
        }
    };
    let name = path.display().to_string();
    let loader = FsLoader::beside(path);
    match program::load(&name, &source, &loader) {
        Ok(p) => {
            print_diagnostics(path, &p.warnings, color);
            let mut inputs = vec![path.to_path_buf()];
            inputs.extend(loader.paths());
            Some((p, inputs))
        }
        Err(files) => {
            print_diagnostics(path, &files, color);
            None
        }
    }
}

/// [`load`] then [`select`] and the step limit: the experiments of `path` named in `names`
/// (all when empty), or `None` once the reason is on stderr. What `simulate`, `analyze`
/// and `frontier` start with; with them, the paths of every file read (see [`load`]).
pub fn load_selected(
    path: &Path,
    names: &[String],
    color: Color,
    limit: RunLimit,
    stderr: Stderr,
) -> Option<(Vec<Experiment>, Vec<PathBuf>)> {
    let (program, inputs) = load(path, color, stderr)?;
    select(program.experiments, names)
        .and_then(|chosen| limit.check(&chosen, 1.0).map(|()| (chosen, inputs)))
        .map_err(|message| stderr.say(&message))
        .ok()
}

/// The name of the foreign format of `path` (.fll, .fis), which cannot hold experiments.
fn fuzzy_only_format(path: &Path) -> Option<&'static str> {
    let extension = path.extension()?.to_str()?.to_ascii_lowercase();
    match extension.as_str() {
        "fll" => Some("fuzzylite (.fll)"),
        "fis" => Some("MATLAB (.fis)"),
        _ => None,
    }
}

/// Keeps the experiments named in `names` (all when empty), in source order.
fn select(experiments: Vec<Experiment>, names: &[String]) -> Result<Vec<Experiment>, String> {
    if let Some(missing) = names
        .iter()
        .find(|n| !experiments.iter().any(|e| &e.name == *n))
    {
        let known: Vec<&str> = experiments.iter().map(|e| e.name.as_str()).collect();
        return Err(format!(
            "no EXPERIMENT named `{missing}`; the file has: {}",
            if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            }
        ));
    }
    let chosen: Vec<Experiment> = experiments
        .into_iter()
        .filter(|e| names.is_empty() || names.contains(&e.name))
        .collect();
    if chosen.is_empty() {
        return Err("the file has no EXPERIMENT block".to_string());
    }
    Ok(chosen)
}

/// One line per experiment with a random road, naming the seed its noise is drawn from:
/// a run is reproducible only if the reader can see (and set) the seed.
pub fn seed_notice(experiments: &[Experiment]) -> String {
    experiments
        .iter()
        .filter(|e| {
            e.roads
                .iter()
                .any(|r| matches!(r.value, RoadSpec::Random(_)))
        })
        .map(|e| {
            format!(
                "{}: random roads drawn from seed {} (SEED in its SIMULATION block, mixed with each cell's road and speed)\n",
                e.name, e.settings.seed
            )
        })
        .collect()
}
