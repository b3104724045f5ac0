//! `METHOD := STATIONARY;`: a scenario's metrics from the exact stationary (Lyapunov)
//! analysis of `fcl analyze` instead of a simulated run, so that the objective of a linear
//! controller on a random road has no sampling noise and costs a linear solve.

use fcl_runtime::analysis::{AnalysisError, stationary_rms};
use fcl_runtime::metrics::{CornerMetrics, Metrics};
use fcl_runtime::sim::Scenario;

/// The stationary metrics of `scenario` in the shape of a run's: every RMS and the tyre
/// load ratio (over the static loads, as the simulation divides). A stationary process has
/// no peak and no dose, so those fields are NaN; a block using `PEAK` is refused when
/// lowered.
pub fn metrics(scenario: &Scenario) -> Result<Metrics, AnalysisError> {
    let s = stationary_rms(scenario)?;
    let static_loads = scenario.vehicle.static_tyre_loads();
    Ok(Metrics {
        samples: 0,
        vertical_accel_rms: s.vertical_accel,
        pitch_accel_rms: s.pitch_accel,
        roll_accel_rms: s.roll_accel,
        weighted_vertical_accel_rms: s.weighted_vertical_accel,
        vdv: f64::NAN,
        corners: std::array::from_fn(|i| CornerMetrics {
            deflection_rms: s.deflection[i],
            deflection_peak: f64::NAN,
            tyre_load_rms: s.tyre_load[i],
            tyre_load_ratio: s.tyre_load[i] / static_loads[i],
            force_rms: s.force[i],
            force_peak: f64::NAN,
        }),
    })
}
