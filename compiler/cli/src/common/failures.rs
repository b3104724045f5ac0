//! The failed cells of a run (a diverging simulation, say), one `fcl <command>:` line
//! each, for every command that runs experiment grids.

use fcl_experiment::run::CellResult;

use super::stderr::Stderr;

/// Prints every failed cell to `stderr`; true if there was one.
pub fn report_failures(results: &[CellResult], stderr: Stderr) -> bool {
    let mut failed = false;
    for r in results {
        if let Err(e) = &r.outcome {
            failed = true;
            let l = &r.label;
            stderr.say(&format!(
                "{} / {} at {} m/s / {}: {e}",
                l.experiment, l.road, l.speed, l.mode
            ));
        }
    }
    failed
}
