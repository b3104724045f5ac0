//! The step limit of the commands that simulate (`simulate`, `analyze`, `frontier`,
//! `reproduce`, `tune`), checked before any work: `DURATION := 1e9 s` passes `check` (it
//! is a valid duration), but would run for months or exhaust memory storing its history,
//! so it is refused with the figures and the flag that lifts the limit.

use fcl_experiment::Experiment;

/// The most plant steps one run (one road, speed and controller) may take: two million,
/// 1000 s at the default 0.5 ms step (the paper's runs are 30 s).
pub const MAX_STEPS_PER_RUN: f64 = 2e6;

/// The most plant steps of all runs of one command together: a hundred million, a few
/// minutes of one core.
pub const MAX_STEPS_IN_ALL: f64 = 1e8;

/// The flag that lifts the limits, shared by every command that simulates.
#[derive(clap::Args, Clone, Copy, Debug)]
pub struct RunLimit {
    /// Run even above the step limits (2e6 plant steps per run, 1e8 in all); see
    /// docs/limits.md.
    #[arg(long)]
    pub no_step_limit: bool,
}

impl RunLimit {
    /// Refuses `experiments` (each run `repeats` times, e.g. once per seed and solver
    /// iteration) when a run or all of them together exceed the limits, unless lifted.
    pub fn check<'a>(
        self,
        experiments: impl IntoIterator<Item = &'a Experiment>,
        repeats: f64,
    ) -> Result<(), String> {
        if self.no_step_limit {
            return Ok(());
        }
        let mut total = 0.0;
        for e in experiments {
            let steps = (e.settings.duration / e.settings.step).ceil();
            if steps.is_nan() || steps > MAX_STEPS_PER_RUN {
                return Err(format!(
                    "EXPERIMENT {}: DURATION {} s at a {} s step is {steps:.3e} plant steps per \
                     run, above the limit of {MAX_STEPS_PER_RUN:.0e}; shorten DURATION, or pass \
                     --no-step-limit",
                    e.name, e.settings.duration, e.settings.step
                ));
            }
            total += steps * e.cells().len() as f64 * repeats;
        }
        if total > MAX_STEPS_IN_ALL {
            return Err(format!(
                "the runs take {total:.3e} plant steps in all, above the limit of \
                 {MAX_STEPS_IN_ALL:.0e}; run fewer roads, speeds or controllers, shorten \
                 DURATION, or pass --no-step-limit"
            ));
        }
        Ok(())
    }
}
