//! The closed-loop simulation: vehicle + road + four corner controllers, at a fixed step.
//!
//! Each plant step (`settings.step`): if a control update is due (every
//! `control_period`), the controllers read the state and set new forces, which are then
//! held until the next update; the metrics sample the outputs; the plant advances with the
//! forces, the road noise and any exogenous road heights held over the step (see
//! [`Integrator`]). Runs are deterministic for a given seed (`rand_pcg::Pcg64Mcg`).
//!
//! A run stops with [`SimError::Diverged`] as soon as a vehicle state is non-finite or
//! exceeds `settings.divergence_bound` in magnitude (metres, radians, m/s, rad/s), so no
//! metric is ever NaN.

mod plant;

pub use plant::Integrator;
pub(crate) use plant::discretise;

use nalgebra::{SMatrix, SVector};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_pcg::Pcg64Mcg;

use crate::control::{ControllerSpec, CornerControllers};
use crate::metrics::{Metrics, MetricsAccumulator, Sample};
use crate::road::{DelayLine, DeterministicRoad, RoadFilter, RoadSpec};
use crate::vehicle::{FullCarModel, N_STATES, STATE_NAMES, VehicleParams};
use plant::Plant;

/// Everything one run depends on.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The car.
    pub vehicle: VehicleParams,
    /// The road.
    pub road: RoadSpec,
    /// Forward speed `v` (m/s), constant.
    pub speed: f64,
    /// The law every corner runs.
    pub controller: ControllerSpec,
    /// Step sizes, duration, seed and output options.
    pub settings: SimSettings,
}

/// Numerical settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSettings {
    /// Simulated time including the discarded transient (s).
    pub duration: f64,
    /// Plant step (s), at which the metrics sample too. The default 0.5 ms is half the
    /// control period: the held force makes the accelerations ripple between control
    /// updates, and a plant step equal to the control period would sample only the update
    /// instants (PID roll acceleration RMS 1 % low). Halving 0.5 ms changes RMS values by
    /// less than 0.5 % (tested).
    pub step: f64,
    /// Control period (s): an integer multiple of `step` (rounded to the nearest one).
    pub control_period: f64,
    /// Initial time excluded from the metrics (s), to let the road filter and the
    /// car leave their zero initial state.
    pub discard: f64,
    /// Seed of the road noise.
    pub seed: u64,
    /// Plant integrator.
    pub integrator: Integrator,
    /// Record every `n`-th plant sample into [`SimResult::history`]; `None` records nothing.
    pub history_decimation: Option<usize>,
    /// Largest magnitude a vehicle state may reach before the run counts as diverged.
    pub divergence_bound: f64,
}

impl Default for SimSettings {
    /// 200 s, 0.5 ms plant step, 1 ms control period, 5 s discarded, seed 2018, exact ZOH, no
    /// history, divergence at 100 (m, rad, m/s, rad/s).
    fn default() -> Self {
        SimSettings {
            duration: 200.0,
            step: 0.5e-3,
            control_period: 1e-3,
            discard: 5.0,
            seed: 2018,
            integrator: Integrator::ExactZoh,
            history_decimation: None,
            divergence_bound: 100.0,
        }
    }
}

/// Where a run is, for progress bars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time reached (s).
    pub time: f64,
    /// Fraction of the run done, in [0, 1].
    pub fraction: f64,
}

/// Decimated time histories for plots.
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
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimResult {
    /// Metrics after the discarded transient.
    pub metrics: Metrics,
    /// Time histories, if requested.
    pub history: Option<History>,
}

/// Why a run could not be completed.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A parameter is out of range; the message names it.
    InvalidConfig(String),
    /// A state became non-finite or absurdly large.
    Diverged {
        /// Simulated time (s).
        time: f64,
        /// The state's name (see [`STATE_NAMES`]).
        variable: &'static str,
        /// Its value.
        value: f64,
    },
    /// The fuzzy-PID loop `I + K_d' H` became singular (strongly negative `K_d'`).
    SingularControlLoop {
        /// Simulated time (s).
        time: f64,
        /// The effective derivative gains.
        kd: [f64; 4],
    },
    /// A controller produced a non-finite force.
    NonFiniteForce {
        /// Simulated time (s).
        time: f64,
        /// Wheel 1..4.
        wheel: usize,
    },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::InvalidConfig(m) => write!(f, "invalid simulation set-up: {m}"),
            SimError::Diverged {
                time,
                variable,
                value,
            } => write!(
                f,
                "simulation diverged at t = {time:.4} s: {variable} = {value:e}"
            ),
            SimError::SingularControlLoop { time, kd } => write!(
                f,
                "fuzzy-PID derivative loop singular at t = {time:.4} s (effective K_d = {kd:?})"
            ),
            SimError::NonFiniteForce { time, wheel } => {
                write!(
                    f,
                    "controller force at wheel {wheel} not finite at t = {time:.4} s"
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

impl Scenario {
    /// Checks every parameter; returns the number of plant steps per control step.
    fn validate(&self) -> Result<usize, SimError> {
        let bad = SimError::InvalidConfig;
        self.vehicle.validate().map_err(|e| bad(e.to_string()))?;
        self.road.validate().map_err(bad)?;
        self.controller.validate().map_err(bad)?;
        if let ControllerSpec::Lq(lq) = &self.controller {
            let road_states = match &self.road {
                RoadSpec::Random(r) => RoadFilter::new(
                    r,
                    self.speed,
                    self.vehicle.wheelbase(),
                    self.vehicle.front_track,
                )
                .n_states(),
                _ => 0,
            };
            lq.check_road_states(road_states).map_err(bad)?;
        }
        let s = &self.settings;
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(bad(format!("{name} = {x} must be finite and positive")))
            }
        };
        positive("speed", self.speed)?;
        positive("duration", s.duration)?;
        positive("step", s.step)?;
        positive("control period", s.control_period)?;
        positive("divergence bound", s.divergence_bound)?;
        if !(s.discard.is_finite() && s.discard >= 0.0 && s.discard < s.duration) {
            return Err(bad(format!(
                "discard = {} s must lie in [0, duration = {} s)",
                s.discard, s.duration
            )));
        }
        if s.history_decimation == Some(0) {
            return Err(bad("history decimation must be at least 1".into()));
        }
        let ratio = (s.control_period / s.step).round();
        if ratio < 1.0 {
            return Err(bad(format!(
                "control period {} s is shorter than the step {} s",
                s.control_period, s.step
            )));
        }
        Ok(ratio as usize)
    }
}

/// Runs `scenario`, calling `progress` about a hundred times along the way.
pub fn simulate(
    scenario: &Scenario,
    progress: &mut dyn FnMut(Progress),
) -> Result<SimResult, SimError> {
    let control_every = scenario.validate()?;
    let s = &scenario.settings;
    let vehicle = &scenario.vehicle;
    let model = FullCarModel::new(vehicle);
    let v = scenario.speed;
    let dt = s.step;
    let (filter, deterministic) = match &scenario.road {
        RoadSpec::Random(r) => (
            Some(RoadFilter::new(
                r,
                v,
                vehicle.wheelbase(),
                vehicle.front_track,
            )),
            None,
        ),
        other => (None, DeterministicRoad::new(other, v, vehicle.wheelbase())),
    };
    let delay = filter.as_ref().and_then(|f| f.delay);
    let exogenous: &[usize] = match (&filter, delay) {
        (None, _) => &[0, 1, 2, 3],
        (Some(_), Some(_)) => &[2, 3],
        (Some(_), None) => &[],
    };
    let mut plant = Plant::new(&model, filter.as_ref(), exogenous, s.integrator, dt);
    let n_noise = filter.as_ref().map_or(0, RoadFilter::n_noise);
    let nr = filter.as_ref().map_or(0, RoadFilter::n_states);
    let noise_std = filter.as_ref().map_or(0.0, |f| (f.intensity / dt).sqrt());
    // Road outputs from filter states, z_q = C_r r, as a row-major 4×nr array.
    let road_c: Option<Vec<f64>> = filter.as_ref().map(|f| {
        (0..4)
            .flat_map(|i| f.c.row(i).iter().copied().collect::<Vec<_>>())
            .collect()
    });
    let mut delay_lines = delay.map(|d| {
        [
            DelayLine::new(d + 2.0 * dt, dt),
            DelayLine::new(d + 2.0 * dt, dt),
        ]
    });
    let mut controllers =
        CornerControllers::new(&scenario.controller, &model, vehicle.actuator_force_limit);
    let mut rng = Pcg64Mcg::seed_from_u64(s.seed);
    let mut metrics = MetricsAccumulator::new(dt, vehicle.static_tyre_loads());
    let n_steps = (s.duration / dt).round() as usize;
    let first_counted = (s.discard / dt).ceil() as usize;
    let period = control_every as f64 * dt;
    let mut history = s.history_decimation.map(|d| {
        let cap = n_steps / d + 1;
        History {
            time: Vec::with_capacity(cap),
            body_accel: Vec::with_capacity(cap),
            force: Vec::with_capacity(cap),
            deflection: Vec::with_capacity(cap),
            road: Vec::with_capacity(cap),
        }
    });
    let progress_every = (n_steps / 100).max(1);
    let mut forces = [0.0; 4];
    let mut x = SVector::<f64, N_STATES>::zeros();
    let road_at = |plant: &Plant, lines: &Option<[DelayLine; 2]>, t: f64| -> [f64; 4] {
        let mut z = [0.0; 4];
        if let Some(det) = &deterministic {
            return det.heights(t);
        }
        if let Some(c) = &road_c {
            z = road_outputs(c, &plant.x[N_STATES..N_STATES + nr]);
        }
        if let (Some(lines), Some(d)) = (lines, delay) {
            z[3] = lines[0].at(t - d);
            z[2] = lines[1].at(t - d);
        }
        z
    };
    if let Some(lines) = delay_lines.as_mut() {
        lines[0].push(0.0);
        lines[1].push(0.0);
    }
    // Body accelerations (rows 0..3) and deflections (rows 3..7) in one product.
    let mut output_state = SMatrix::<f64, 7, N_STATES>::zeros();
    output_state
        .fixed_rows_mut::<3>(0)
        .copy_from(&model.body_accel_state);
    output_state
        .fixed_rows_mut::<4>(3)
        .copy_from(&model.deflection);
    let mut output_force = SMatrix::<f64, 7, 4>::zeros();
    output_force
        .fixed_rows_mut::<3>(0)
        .copy_from(&model.body_accel_force);
    let mut outputs = SVector::<f64, 7>::zeros();
    for k in 0..n_steps {
        let t = k as f64 * dt;
        x.copy_from_slice(&plant.x[..N_STATES]);
        if k % control_every == 0 {
            let previous = forces;
            controllers
                .update(
                    &x,
                    &plant.x[N_STATES..N_STATES + nr],
                    &previous,
                    period,
                    &mut forces,
                )
                .map_err(|e| SimError::SingularControlLoop { time: t, kd: e.kd })?;
            if let Some(i) = forces.iter().position(|f| !f.is_finite()) {
                return Err(SimError::NonFiniteForce {
                    time: t,
                    wheel: i + 1,
                });
            }
        }
        // Outputs at t.
        outputs.gemv(1.0, &output_state, &x, 0.0);
        outputs.gemv(1.0, &output_force, &nalgebra::Vector4::from(forces), 1.0);
        let z_road = road_at(&plant, &delay_lines, t);
        let sample = Sample {
            body_accel: [outputs[0], outputs[1], outputs[2]],
            deflection: [outputs[3], outputs[4], outputs[5], outputs[6]],
            tyre_load: std::array::from_fn(|i| model.tyre_stiffness[i] * (z_road[i] - x[3 + i])),
            force: forces,
        };
        if k >= first_counted {
            metrics.push(&sample);
        } else {
            metrics.warm_up(&sample);
        }
        if let (Some(h), Some(d)) = (history.as_mut(), s.history_decimation)
            && k % d == 0
        {
            h.time.push(t);
            h.body_accel.push(sample.body_accel);
            h.force.push(forces);
            h.deflection.push(sample.deflection);
            h.road.push(z_road);
        }
        // Inputs held over [t, t + dt).
        for (i, f) in forces.iter().enumerate() {
            plant.u[i] = *f;
        }
        for j in 0..n_noise {
            let w: f64 = rng.sample(StandardNormal);
            plant.u[4 + j] = noise_std * w;
        }
        if !exogenous.is_empty() {
            let mid = t + 0.5 * dt;
            let heights = match (&deterministic, &delay_lines, delay) {
                (Some(det), _, _) => det.heights(mid),
                (None, Some(lines), Some(d)) => {
                    let mut z = [0.0; 4];
                    z[3] = lines[0].at(mid - d);
                    z[2] = lines[1].at(mid - d);
                    z
                }
                _ => [0.0; 4],
            };
            for (j, &wheel) in exogenous.iter().enumerate() {
                plant.u[4 + n_noise + j] = heights[wheel];
            }
        }
        plant.advance();
        let t_next = t + dt;
        for (i, value) in plant.x.iter().take(N_STATES).enumerate() {
            if !value.is_finite() || value.abs() > s.divergence_bound {
                return Err(SimError::Diverged {
                    time: t_next,
                    variable: STATE_NAMES[i],
                    value: *value,
                });
            }
        }
        if let (Some(lines), Some(c)) = (delay_lines.as_mut(), &road_c) {
            let z = road_outputs(c, &plant.x[N_STATES..N_STATES + nr]);
            lines[0].push(z[0]);
            lines[1].push(z[1]);
        }
        if (k + 1) % progress_every == 0 {
            progress(Progress {
                time: t_next,
                fraction: (k + 1) as f64 / n_steps as f64,
            });
        }
    }
    Ok(SimResult {
        metrics: metrics.finish(),
        history,
    })
}

/// `C_r r` for a row-major 4×nr `c`.
fn road_outputs(c: &[f64], r: &[f64]) -> [f64; 4] {
    let nr = r.len();
    std::array::from_fn(|i| {
        c[i * nr..(i + 1) * nr]
            .iter()
            .zip(r)
            .map(|(a, b)| a * b)
            .sum()
    })
}
