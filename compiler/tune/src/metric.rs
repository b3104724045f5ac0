//! The metrics a TUNE block may target or constrain: `RMS(vertical)`, `PEAK(force)`,
//! `RATIO(tyre_load)`, ... and how each is read from a run's [`Metrics`].

use fcl_runtime::metrics::{CornerMetrics, Metrics};

use fcl_compiler::units::Dimension;

/// The statistic: `RMS`, `PEAK` or `RATIO`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Statistic {
    /// Root mean square.
    Rms,
    /// Largest magnitude (deflection and force only).
    Peak,
    /// Dynamic tyre load RMS over the static load (tyre load only).
    Ratio,
}

/// The signal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// Body vertical acceleration at the centre of mass (m/s²).
    Vertical,
    /// Pitch angular acceleration (rad/s²).
    Pitch,
    /// Roll angular acceleration (rad/s²).
    Roll,
    /// ISO 2631-1 Wk-weighted vertical acceleration (m/s²).
    Weighted,
    /// Suspension deflection per corner (m).
    Deflection,
    /// Dynamic tyre load per corner (N).
    TyreLoad,
    /// Actuator force per corner (N).
    Force,
}

/// The function names, as written.
pub const STATISTICS: &[&str] = &["RMS", "PEAK", "RATIO"];

/// The signal names, as written.
pub const SIGNALS: &[&str] = &[
    "vertical",
    "pitch",
    "roll",
    "weighted",
    "deflection",
    "tyre_load",
    "force",
];

/// One metric, e.g. `RMS(deflection)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Metric {
    /// The statistic.
    pub statistic: Statistic,
    /// The signal.
    pub signal: Signal,
}

impl Metric {
    /// From the indices into [`STATISTICS`] and [`SIGNALS`]; `Err` says which pairs exist.
    pub fn new(statistic: usize, signal: usize) -> Result<Metric, &'static str> {
        let statistic = [Statistic::Rms, Statistic::Peak, Statistic::Ratio][statistic];
        let signal = [
            Signal::Vertical,
            Signal::Pitch,
            Signal::Roll,
            Signal::Weighted,
            Signal::Deflection,
            Signal::TyreLoad,
            Signal::Force,
        ][signal];
        match (statistic, signal) {
            (Statistic::Rms, _)
            | (Statistic::Peak, Signal::Deflection | Signal::Force)
            | (Statistic::Ratio, Signal::TyreLoad) => Ok(Metric { statistic, signal }),
            (Statistic::Peak, _) => Err("PEAK applies to deflection and force"),
            (Statistic::Ratio, _) => Err("RATIO applies to tyre_load"),
        }
    }

    /// The metric's SI dimension (a ratio is dimensionless).
    pub fn dimension(self) -> Dimension {
        match (self.statistic, self.signal) {
            (Statistic::Ratio, _) => Dimension::NONE,
            (_, Signal::Vertical | Signal::Weighted) => Dimension::new(0, 1, -2),
            (_, Signal::Pitch | Signal::Roll) => Dimension::new(0, 0, -2),
            (_, Signal::Deflection) => Dimension::LENGTH,
            (_, Signal::TyreLoad | Signal::Force) => Dimension::FORCE,
        }
    }

    /// `RMS(vertical)`, for reports.
    pub fn label(self) -> String {
        let s = match self.statistic {
            Statistic::Rms => "RMS",
            Statistic::Peak => "PEAK",
            Statistic::Ratio => "RATIO",
        };
        let g = SIGNALS[self.signal as usize];
        format!("{s}({g})")
    }

    /// Whether the signal is measured per corner.
    pub fn per_corner(self) -> bool {
        matches!(
            self.signal,
            Signal::Deflection | Signal::TyreLoad | Signal::Force
        )
    }

    /// The value at each corner (per-corner signals) or the one body value.
    pub fn values(self, m: &Metrics) -> Vec<f64> {
        let corner = |f: fn(&CornerMetrics) -> f64| m.corners.iter().map(f).collect();
        match (self.statistic, self.signal) {
            (_, Signal::Vertical) => vec![m.vertical_accel_rms],
            (_, Signal::Pitch) => vec![m.pitch_accel_rms],
            (_, Signal::Roll) => vec![m.roll_accel_rms],
            (_, Signal::Weighted) => vec![m.weighted_vertical_accel_rms],
            (Statistic::Peak, Signal::Deflection) => corner(|c| c.deflection_peak),
            (_, Signal::Deflection) => corner(|c| c.deflection_rms),
            (Statistic::Ratio, Signal::TyreLoad) => corner(|c| c.tyre_load_ratio),
            (_, Signal::TyreLoad) => corner(|c| c.tyre_load_rms),
            (Statistic::Peak, Signal::Force) => corner(|c| c.force_peak),
            (_, Signal::Force) => corner(|c| c.force_rms),
        }
    }

    /// One number for objectives: the body value, or over the corners the quadratic mean
    /// (RMS, RATIO) or the largest (PEAK).
    pub fn value(self, m: &Metrics) -> f64 {
        let v = self.values(m);
        match self.statistic {
            Statistic::Peak => v.iter().fold(0.0, |a: f64, b| a.max(*b)),
            _ => (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt(),
        }
    }
}
