//! Running lowered experiments: every cell of every grid, in parallel with rayon.
//!
//! Each cell is an independent, seeded [`simulate`] call, so the results do not depend on
//! the number of threads or the order in which cells finish. Progress is reported through
//! a callback, so the caller chooses the display (the `fcl` binary draws a bar on stderr).

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use fcl_runtime::metrics::Metrics;
use fcl_runtime::sim::{History, HistoryPlan, Scenario, SimError, simulate};

use super::{Cell, Experiment, RoadKind};

/// What one cell of a grid names: which experiment, road, speed and controller.
#[derive(Clone, Debug, PartialEq)]
pub struct CellLabel {
    /// The experiment's name.
    pub experiment: String,
    /// The kind of road input (`white_noise`, `sinusoidal`, `pulse`, `profile`).
    pub input: RoadKind,
    /// The ROAD block's name.
    pub road: String,
    /// Speed (m/s).
    pub speed: f64,
    /// The CONTROLLER block's name (the "mode").
    pub mode: String,
}

/// The outcome of one cell.
#[derive(Clone, Debug)]
pub struct CellResult {
    /// What was run.
    pub label: CellLabel,
    /// Its metrics and, if asked for, time histories; or why the run failed.
    pub outcome: Result<(Metrics, Option<History>), SimError>,
}

/// What to record of each run besides its metrics: a window after the discarded
/// transient, and batch means over the whole run (so that memory does not grow with the
/// run's length; see [`HistoryPlan`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recording {
    /// Record every `every`-th plant sample.
    pub every: usize,
    /// Length of the stored window, from the end of the transient (s).
    pub window: f64,
    /// Batches for the batch means of the body accelerations' mean squares.
    pub batches: usize,
}

impl Recording {
    /// The plan of a run whose transient ends at `discard` seconds.
    pub fn plan(&self, discard: f64) -> HistoryPlan {
        HistoryPlan {
            every: self.every,
            start: discard,
            end: discard + self.window,
            batches: self.batches,
        }
    }
}

/// Runs every cell of `experiments` (in parallel), recording what `recording` asks for
/// when given. `progress(done, total)` is called from
/// worker threads whenever a cell advances, with the number of percent-steps done over all
/// cells, so that a bar can show the whole batch. Results come back in grid order
/// (experiments in order, then [`Experiment::cells`] order).
pub fn run_all(
    experiments: &[Experiment],
    recording: Option<Recording>,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Vec<CellResult> {
    // Scenarios own their evaluators (`Send` but not `Sync`), so they are built here and
    // moved into the workers.
    let jobs: Vec<(CellLabel, Scenario)> = experiments
        .iter()
        .flat_map(|e| {
            e.cells().into_iter().map(move |cell| {
                let mut scenario = e.scenario(cell);
                scenario.settings.history = recording.map(|r| r.plan(scenario.settings.discard));
                (label(e, cell), scenario)
            })
        })
        .collect();
    const STEPS_PER_CELL: u64 = 100;
    let total = jobs.len() as u64 * STEPS_PER_CELL;
    let done = AtomicU64::new(0);
    jobs.into_par_iter()
        .map(|(label, scenario)| {
            let mut reported = 0u64;
            let outcome = simulate(&scenario, &mut |p| {
                let now = (p.fraction.clamp(0.0, 1.0) * STEPS_PER_CELL as f64) as u64;
                if now > reported {
                    let delta = now - reported;
                    reported = now;
                    progress(done.fetch_add(delta, Ordering::Relaxed) + delta, total);
                }
            });
            // Count whatever the run did not report (a failed or a very short run).
            if reported < STEPS_PER_CELL {
                let delta = STEPS_PER_CELL - reported;
                progress(done.fetch_add(delta, Ordering::Relaxed) + delta, total);
            }
            CellResult {
                label,
                outcome: outcome.map(|r| (r.metrics, r.history)),
            }
        })
        .collect()
}

/// The label of one cell of `e`.
pub fn label(e: &Experiment, cell: Cell) -> CellLabel {
    let road = &e.roads[cell.road];
    CellLabel {
        experiment: e.name.clone(),
        input: RoadKind::of(&road.value),
        road: road.name.clone(),
        speed: e.speeds[cell.speed],
        mode: e.controllers[cell.controller].name.clone(),
    }
}
