//! Time histories with bounded storage, and batch means that need no history at all.
//!
//! A run of `DURATION := 1e9 s` has 2·10¹² plant steps; storing every tenth sample would
//! take 32 TB. So a run stores only the samples in a stated time window (what a plot
//! shows), and the batch-means statistics that used to be computed from the whole stored
//! history are accumulated as the run goes: `batches` running sums of squares, whatever
//! the run length. The storage of a [`History`] is therefore bounded by its window, not by
//! the run: at most [`HistoryPlan::samples_for`] samples of [`SAMPLE_BYTES`] each, and a
//! plan whose window would hold more than [`MAX_HISTORY_SAMPLES`] is refused before the run.

use crate::metrics::Sample;

/// The most samples a [`History`] may hold: 2²⁰ (128 MiB of samples, about 87 minutes of
/// simulated time at the 5 ms spacing `fcl reproduce` uses).
pub const MAX_HISTORY_SAMPLES: usize = 1 << 20;

/// Bytes one stored sample takes: its time and 15 further `f64` values.
pub const SAMPLE_BYTES: usize = 16 * std::mem::size_of::<f64>();

/// What a run records besides its metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryPlan {
    /// Record every `every`-th plant sample (at least 1).
    pub every: usize,
    /// Recorded samples at times in `[start, end]` (s) are stored; others only feed the
    /// batch means. `end` may be infinite when the run is short enough for its whole
    /// length to fit in [`MAX_HISTORY_SAMPLES`].
    pub start: f64,
    /// End of the stored window (s).
    pub end: f64,
    /// Number of batches for the batch means of the body accelerations' mean squares over
    /// the recorded samples after the discarded transient; 0 for none.
    pub batches: usize,
}

impl HistoryPlan {
    /// Every `every`-th sample of the whole run, no batch means (for short runs and tests).
    pub fn whole_run(every: usize) -> Self {
        HistoryPlan {
            every,
            start: 0.0,
            end: f64::INFINITY,
            batches: 0,
        }
    }

    /// An upper bound on the samples stored for a run of `n_steps` plant steps of `dt`
    /// seconds: the recorded samples that fall in the window, plus one for rounding.
    pub fn samples_for(&self, n_steps: usize, dt: f64) -> usize {
        let every = self.every.max(1);
        let in_run = n_steps.div_ceil(every);
        let width = self.end.min(n_steps as f64 * dt) - self.start.max(0.0);
        if width.is_nan() || width < 0.0 {
            return 0;
        }
        let in_window = (width / (every as f64 * dt)).floor() + 2.0;
        if in_window >= in_run as f64 {
            in_run
        } else {
            in_window as usize
        }
    }

    /// Why this plan cannot be run for `n_steps` steps of `dt` seconds, if it cannot.
    pub(crate) fn problem(&self, n_steps: usize, dt: f64) -> Option<String> {
        if self.every == 0 {
            return Some("history decimation must be at least 1".into());
        }
        if self.start.is_nan() || self.end.is_nan() || self.start > self.end {
            return Some(format!(
                "history window [{}, {}] s is empty or not a number",
                self.start, self.end
            ));
        }
        let samples = self.samples_for(n_steps, dt);
        (samples > MAX_HISTORY_SAMPLES).then(|| {
            format!(
                "the history window [{}, {}] s holds {samples} samples, more than the \
                 {MAX_HISTORY_SAMPLES} a run may store; narrow it or record fewer samples",
                self.start, self.end
            )
        })
    }
}

/// Recorded time histories (the plan's window) and batch mean squares (the whole run).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// `(z̈_s, θ̈, φ̈)`.
    pub body_accel: Vec<[f64; 3]>,
    /// Actuator forces (N).
    pub force: Vec<[f64; 4]>,
    /// Suspension deflections (m).
    pub deflection: Vec<[f64; 4]>,
    /// Road heights under the wheels (m).
    pub road: Vec<[f64; 4]>,
    /// Mean squares of `(z̈_s, θ̈, φ̈)` over each of the plan's consecutive batches of
    /// recorded samples after the transient (the remainder after equal batches is left
    /// out); empty when no batches were asked for or there are fewer than two samples per
    /// batch.
    pub batch_mean_squares: Vec<[f64; 3]>,
}

impl History {
    /// Bytes the stored samples occupy (allocated capacity, not only length).
    pub fn storage_bytes(&self) -> usize {
        use std::mem::size_of;
        self.time.capacity() * size_of::<f64>()
            + self.body_accel.capacity() * size_of::<[f64; 3]>()
            + self.force.capacity() * size_of::<[f64; 4]>()
            + self.deflection.capacity() * size_of::<[f64; 4]>()
            + self.road.capacity() * size_of::<[f64; 4]>()
            + self.batch_mean_squares.capacity() * size_of::<[f64; 3]>()
    }
}

/// Fills a [`History`] from a run's samples, one call per plant step.
#[derive(Debug)]
pub(crate) struct Recorder {
    plan: HistoryPlan,
    /// Plant steps until the next recorded sample.
    countdown: usize,
    /// Recorded samples at or after this time count for the batch means.
    batch_from: f64,
    /// Recorded samples per batch (0: no batch means).
    per_batch: usize,
    /// Recorded samples counted for the batch means so far.
    counted: usize,
    sums: Vec<[f64; 3]>,
    history: History,
}

impl Recorder {
    /// A recorder for a run of `n_steps` steps of `dt` seconds whose transient ends at
    /// `discard` seconds; storage for the whole window is reserved here, once.
    pub(crate) fn new(plan: HistoryPlan, n_steps: usize, dt: f64, discard: f64) -> Self {
        let cap = plan.samples_for(n_steps, dt);
        let counted = counted_after(plan.every, n_steps, dt, discard);
        let per_batch = match plan.batches {
            0 => 0,
            b if counted < 2 * b => 0,
            b => counted / b,
        };
        let batches = if per_batch == 0 { 0 } else { plan.batches };
        Recorder {
            plan,
            countdown: 0,
            batch_from: discard,
            per_batch,
            counted: 0,
            sums: vec![[0.0; 3]; batches],
            history: History {
                time: Vec::with_capacity(cap),
                body_accel: Vec::with_capacity(cap),
                force: Vec::with_capacity(cap),
                deflection: Vec::with_capacity(cap),
                road: Vec::with_capacity(cap),
                batch_mean_squares: Vec::new(),
            },
        }
    }

    /// The plant sample at time `t`, with the road heights under the wheels.
    #[inline]
    pub(crate) fn push(&mut self, t: f64, sample: &Sample, road: [f64; 4]) {
        if self.countdown == 0 {
            self.countdown = self.plan.every;
            self.record(t, sample, road);
        }
        self.countdown -= 1;
    }

    fn record(&mut self, t: f64, sample: &Sample, road: [f64; 4]) {
        let h = &mut self.history;
        if t >= self.plan.start && t <= self.plan.end {
            h.time.push(t);
            h.body_accel.push(sample.body_accel);
            h.force.push(sample.force);
            h.deflection.push(sample.deflection);
            h.road.push(road);
        }
        if self.per_batch > 0 && t >= self.batch_from {
            if let Some(sum) = self.sums.get_mut(self.counted / self.per_batch) {
                for (s, a) in sum.iter_mut().zip(sample.body_accel) {
                    *s += a * a;
                }
            }
            self.counted += 1;
        }
    }

    /// The history, with the batch sums turned into mean squares.
    pub(crate) fn finish(mut self) -> History {
        let per = self.per_batch as f64;
        self.history.batch_mean_squares = self
            .sums
            .iter()
            .map(|s| [s[0] / per, s[1] / per, s[2] / per])
            .collect();
        self.history
    }
}

/// How many of the samples recorded every `every` plant steps (of `dt` seconds, `n_steps`
/// in all, the first at step 0) fall at or after `discard`, with the same floating-point
/// test as [`Recorder::record`] applies.
fn counted_after(every: usize, n_steps: usize, dt: f64, discard: f64) -> usize {
    let every = every.max(1);
    let time = |m: usize| (m * every) as f64 * dt;
    let total = n_steps.div_ceil(every);
    let guess = (discard / (every as f64 * dt)).ceil();
    let mut first = if guess.is_finite() && guess > 0.0 {
        (guess as usize).min(total)
    } else {
        0
    };
    while first > 0 && time(first - 1) >= discard {
        first -= 1;
    }
    while first < total && time(first) < discard {
        first += 1;
    }
    total - first
}

#[cfg(test)]
mod tests;
