//! Ride and handling metrics of a run: RMS body accelerations, ISO 2631-1 weighted RMS and
//! VDV, suspension deflection, dynamic tyre load and actuator force per corner.
//!
//! Every metric is computed over the plant samples after the discarded transient, so a
//! run's numbers describe its steady state. All values are finite by construction: the
//! simulation stops with an error before a non-finite state could reach them.

mod iso2631;

pub use iso2631::{WkFilter, WkStateSpace, wk_magnitude};

use iso2631::{PIPELINE_DELAY, PipelinedWk};

/// Per-corner metrics (wheels 1..4 = front left, front right, rear right, rear left).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CornerMetrics {
    /// RMS of the suspension deflection `z_si − z_i` (m).
    pub deflection_rms: f64,
    /// Largest `|z_si − z_i|` (m).
    pub deflection_peak: f64,
    /// RMS of the dynamic tyre load `k_ti (z_qi − z_i)` (N).
    pub tyre_load_rms: f64,
    /// `tyre_load_rms` over the static tyre load: above about 1/3 the wheel often unloads.
    pub tyre_load_ratio: f64,
    /// RMS of the actuator force (N).
    pub force_rms: f64,
    /// Largest `|f_i|` (N).
    pub force_peak: f64,
}

/// The metrics of one run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Metrics {
    /// Number of plant samples the metrics average over.
    pub samples: usize,
    /// RMS body vertical acceleration `z̈_s` at the centre of mass (m/s²).
    pub vertical_accel_rms: f64,
    /// RMS pitch angular acceleration `θ̈` (rad/s²).
    pub pitch_accel_rms: f64,
    /// RMS roll angular acceleration `φ̈` (rad/s²).
    pub roll_accel_rms: f64,
    /// ISO 2631-1 Wk-weighted RMS of `z̈_s` (m/s²).
    pub weighted_vertical_accel_rms: f64,
    /// ISO 2631-1 vibration dose value of the Wk-weighted `z̈_s` (m/s^1.75).
    pub vdv: f64,
    /// Per-corner metrics.
    pub corners: [CornerMetrics; 4],
}

/// One plant sample of everything the metrics need.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// `(z̈_s, θ̈, φ̈)`.
    pub body_accel: [f64; 3],
    /// Suspension deflections (m).
    pub deflection: [f64; 4],
    /// Dynamic tyre loads (N).
    pub tyre_load: [f64; 4],
    /// Actuator forces (N).
    pub force: [f64; 4],
}

/// Running sums for [`Metrics`]; `push` is allocation-free.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    dt: f64,
    count: usize,
    body_sq: [f64; 3],
    weighted_sq: f64,
    weighted_fourth: f64,
    wk: PipelinedWk,
    /// Bit `k`: whether the sample `k` samples back counts (the Wk filter's output lags
    /// its input by [`PIPELINE_DELAY`] samples).
    counted: u8,
    deflection_sq: [f64; 4],
    deflection_peak: [f64; 4],
    tyre_sq: [f64; 4],
    force_sq: [f64; 4],
    force_peak: [f64; 4],
    static_loads: [f64; 4],
}

impl MetricsAccumulator {
    /// An empty accumulator for samples `dt` apart; `static_loads` are the static tyre loads.
    pub fn new(dt: f64, static_loads: [f64; 4]) -> Self {
        MetricsAccumulator {
            dt,
            count: 0,
            body_sq: [0.0; 3],
            weighted_sq: 0.0,
            weighted_fourth: 0.0,
            wk: PipelinedWk::new(dt),
            counted: 0,
            deflection_sq: [0.0; 4],
            deflection_peak: [0.0; 4],
            tyre_sq: [0.0; 4],
            force_sq: [0.0; 4],
            force_peak: [0.0; 4],
            static_loads,
        }
    }

    /// Runs the Wk filter on a sample without counting it (during the discarded transient,
    /// so the filter is settled when counting starts).
    #[inline]
    pub fn warm_up(&mut self, s: &Sample) {
        self.weigh(s.body_accel[0], false);
    }

    /// Counts one sample.
    #[inline]
    pub fn push(&mut self, s: &Sample) {
        self.count += 1;
        for j in 0..3 {
            self.body_sq[j] += s.body_accel[j] * s.body_accel[j];
        }
        self.weigh(s.body_accel[0], true);
        for i in 0..4 {
            self.deflection_sq[i] += s.deflection[i] * s.deflection[i];
            self.deflection_peak[i] = self.deflection_peak[i].max(s.deflection[i].abs());
            self.tyre_sq[i] += s.tyre_load[i] * s.tyre_load[i];
            self.force_sq[i] += s.force[i] * s.force[i];
            self.force_peak[i] = self.force_peak[i].max(s.force[i].abs());
        }
    }

    /// Feeds `z̈_s` to the Wk filter and sums the weighted sample that comes out, if that
    /// sample (fed [`PIPELINE_DELAY`] calls ago) counts.
    #[inline]
    fn weigh(&mut self, accel: f64, counts: bool) {
        self.counted = self.counted << 1 | u8::from(counts);
        let w = self.wk.step(accel);
        if self.counted >> PIPELINE_DELAY & 1 == 1 {
            let w2 = w * w;
            self.weighted_sq += w2;
            self.weighted_fourth += w2 * w2;
        }
    }

    /// The metrics so far (all zero before the first sample).
    pub fn finish(&self) -> Metrics {
        // The weighted samples still in the filter's pipeline: the newest fed samples.
        let mut tail = self.clone();
        for _ in 0..PIPELINE_DELAY {
            tail.weigh(0.0, false);
        }
        let n = self.count.max(1) as f64;
        let rms = |sum_sq: f64| (sum_sq / n).sqrt();
        Metrics {
            samples: self.count,
            vertical_accel_rms: rms(self.body_sq[0]),
            pitch_accel_rms: rms(self.body_sq[1]),
            roll_accel_rms: rms(self.body_sq[2]),
            weighted_vertical_accel_rms: rms(tail.weighted_sq),
            vdv: (tail.weighted_fourth * self.dt).powf(0.25),
            corners: std::array::from_fn(|i| CornerMetrics {
                deflection_rms: rms(self.deflection_sq[i]),
                deflection_peak: self.deflection_peak[i],
                tyre_load_rms: rms(self.tyre_sq[i]),
                tyre_load_ratio: rms(self.tyre_sq[i]) / self.static_loads[i],
                force_rms: rms(self.force_sq[i]),
                force_peak: self.force_peak[i],
            }),
        }
    }
}
