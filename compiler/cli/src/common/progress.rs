//! Progress bars on stderr (drawn only on a terminal, so logs and pipes stay clean), and
//! running experiment grids under one.

use fcl_experiment::Experiment;
use fcl_experiment::run::{CellResult, Recording, run_all};
use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `length` steps drawn with the indicatif `template`.
pub fn bar(length: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::new(length);
    bar.set_style(
        ProgressStyle::with_template(template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar
}

/// Runs every cell of `experiments` with a progress bar on stderr.
pub fn run_with_progress(
    experiments: &[Experiment],
    recording: Option<Recording>,
) -> Vec<CellResult> {
    let cells: usize = experiments.iter().map(|e| e.cells().len()).sum();
    let bar = bar(100, "{msg} [{bar:40}] {percent:>3}% {elapsed_precise}");
    bar.set_message(format!("simulating {cells} runs"));
    let results = run_all(experiments, recording, &|done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    results
}
