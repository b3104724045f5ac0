//! The tuner: SQP with a trust region over a [`problem::Problem`], each subproblem a QP
//! solved by clarabel, and the experiment problem behind `fcl tune`.
//!
//! - [`problem`]: the interface the optimiser sees (bounded parameters, objective and
//!   constraint values), so the algorithm is tested on analytic functions;
//! - [`qp`]: the clarabel subproblem;
//! - [`sqp`]: the trust-region SQP loop and its stopping tests;
//! - [`block`]: lowering a `TUNE` block against the file's experiments;
//! - [`term`]: VARY paths into a FUNCTION_BLOCK's numbers, re-lowered at each evaluation;
//! - [`experiment`]: a TUNE block as a [`problem::Problem`] (simulations with common
//!   random numbers, in parallel);
//! - [`stationary`]: `METHOD := STATIONARY`, a scenario's metrics from the exact
//!   stationary analysis instead of a run;
//! - [`edit`]: writing tuned values back into the source text;
//! - [`ruletable`]: VARY over a RULETABLE's consequents, a discrete space searched by
//!   seeded coordinate descent within an evaluation budget.
//! - [`compare`]: COMPARE blocks, several TUNE blocks tuned under one set of rules with
//!   multi-starts and nested starts, then validated on fresh roads.
//!
//! Like the rest of the library, nothing here does I/O; `fcl tune` does. docs/tuning.md is
//! the user's guide.

pub mod block;
pub mod compare;
pub mod edit;
pub mod experiment;
pub mod metric;
pub mod problem;
pub mod qp;
pub mod ruletable;
pub mod sqp;
pub mod stationary;
pub mod term;

use fcl_experiment::SourceLoader;
use fcl_experiment::program::{self, FileDiagnostics, Program};

/// A loaded TUNE file: its program, TUNE blocks and COMPARE blocks.
pub struct Loaded {
    /// The experiments and everything they use.
    pub program: Program,
    /// The lowered TUNE blocks, in file order.
    pub tunes: Vec<block::TuneSpec>,
    /// The lowered COMPARE blocks (indexing `tunes`), in file order.
    pub comparisons: Vec<compare::CompareSpec>,
}

/// Loads an experiment file and lowers its TUNE blocks against its experiments. When the
/// rest of the file has errors the TUNE blocks cannot be resolved, but their keys are still
/// checked (unknown, duplicate and dotted keys), so that one pass reports as much as it can.
pub fn load(
    name: &str,
    source: &str,
    loader: &dyn SourceLoader,
) -> Result<(Program, Vec<block::TuneSpec>), Vec<FileDiagnostics>> {
    load_all(name, source, loader).map(|l| (l.program, l.tunes))
}

/// [`load`], and the file's COMPARE blocks lowered against its TUNE blocks.
pub fn load_all(
    name: &str,
    source: &str,
    loader: &dyn SourceLoader,
) -> Result<Loaded, Vec<FileDiagnostics>> {
    let file_diagnostics = |diagnostics| FileDiagnostics {
        name: name.to_string(),
        source: source.to_string(),
        diagnostics,
    };
    let program = match program::load(name, source, loader) {
        Ok(p) => p,
        Err(mut files) => {
            let Ok(file) = fcl_compiler::model::parse_fcl(source) else {
                return Err(files);
            };
            let mut keys = block::check_keys(&file);
            keys.extend(compare::check_keys(&file));
            add_to_main(&mut files, name, source, keys);
            return Err(files);
        }
    };
    let file =
        fcl_compiler::model::parse_fcl(source).map_err(|d| vec![file_diagnostics(vec![d])])?;
    // A TUNE block may tune on an imported experiment (which `fcl simulate` does not run).
    let experiments: Vec<_> = (program.experiments.iter())
        .chain(&program.imported)
        .cloned()
        .collect();
    let lowered = block::lower(&file, source, &experiments)
        .map_err(|mut d| {
            d.extend(compare::check_names(&file));
            d
        })
        .and_then(|tunes| compare::lower(&file, &tunes).map(|c| (tunes, c)));
    match lowered {
        Ok((tunes, comparisons)) => Ok(Loaded {
            program,
            tunes,
            comparisons,
        }),
        Err(diagnostics) => {
            // Keep the warnings found on the way (e.g. rule-base coverage), as for any error.
            let mut files = program.warnings;
            add_to_main(&mut files, name, source, diagnostics);
            Err(files)
        }
    }
}

/// Appends `diagnostics` about the main file `name` to its entry in `files`.
fn add_to_main(
    files: &mut Vec<FileDiagnostics>,
    name: &str,
    source: &str,
    diagnostics: Vec<fcl_lang::diagnostic::Diagnostic>,
) {
    if diagnostics.is_empty() {
        return;
    }
    match files.iter_mut().find(|f| f.name == name) {
        Some(f) => f.diagnostics.extend(diagnostics),
        None => files.push(FileDiagnostics {
            name: name.to_string(),
            source: source.to_string(),
            diagnostics,
        }),
    }
}
