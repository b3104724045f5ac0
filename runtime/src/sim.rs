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

mod delay;
mod history;
mod plant;
mod road_inputs;

pub use history::{History, HistoryPlan, MAX_HISTORY_SAMPLES, SAMPLE_BYTES};

pub use plant::Integrator;
pub(crate) use plant::discretise;
pub use road_inputs::RoadRecord;

use nalgebra::SVector;

use crate::control::{ControllerSpec, CornerControllers};
use crate::metrics::{Metrics, MetricsAccumulator, Sample};
use crate::road::{RoadFilter, RoadSpec};
use crate::vehicle::{FullCarModel, N_STATES, STATE_NAMES, VehicleParams};
use history::Recorder;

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
    /// What to record into [`SimResult::history`] (a bounded window and batch means);
    /// `None` records nothing.
    pub history: Option<HistoryPlan>,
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
            history: None,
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
        self.road.validate().map_err(|e| bad(e.to_string()))?;
        self.controller.validate().map_err(|e| bad(e.to_string()))?;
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
            lq.check_road_states(road_states)
                .map_err(|e| bad(e.to_string()))?;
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
        if let Some(problem) = s.history.and_then(|h| h.problem(n_steps(s), s.step)) {
            return Err(bad(problem));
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

/// The number of plant steps of a run with settings `s`.
fn n_steps(s: &SimSettings) -> usize {
    (s.duration / s.step).round() as usize
}

/// Runs `scenario`, calling `progress` about a hundred times along the way.
pub fn simulate(
    scenario: &Scenario,
    progress: &mut dyn FnMut(Progress),
) -> Result<SimResult, SimError> {
    run(scenario, None, progress)
}

/// [`simulate`] on the road recorded in `road` (see [`RoadRecord`]) instead of generating
/// it again: the same result, bit for bit. `Err` if `road` was recorded for another road,
/// car, speed, step, duration or seed.
pub fn simulate_recorded(
    scenario: &Scenario,
    road: &RoadRecord,
    progress: &mut dyn FnMut(Progress),
) -> Result<SimResult, SimError> {
    road.check(scenario)?;
    run(scenario, Some(road), progress)
}

/// The run itself, on the live road or on `record`.
fn run(
    scenario: &Scenario,
    record: Option<&RoadRecord>,
    progress: &mut dyn FnMut(Progress),
) -> Result<SimResult, SimError> {
    let control_every = scenario.validate()?;
    let s = &scenario.settings;
    let vehicle = &scenario.vehicle;
    let model = FullCarModel::new(vehicle);
    let dt = s.step;
    let (mut plant, mut road) = road_inputs::setup(scenario, &model);
    let road_inputs = 4..4 + road.n_inputs();
    let nr = plant.n_states() - N_STATES;
    let mut controllers =
        CornerControllers::new(&scenario.controller, &model, vehicle.actuator_force_limit);
    let mut metrics = MetricsAccumulator::new(dt, vehicle.static_tyre_loads());
    let n_steps = n_steps(s);
    let first_counted = (s.discard / dt).ceil() as usize;
    let period = control_every as f64 * dt;
    let mut history = s
        .history
        .map(|plan| Recorder::new(plan, n_steps, dt, s.discard));
    let progress_every = (n_steps / 100).max(1);
    let mut forces = [0.0; 4];
    let outputs_matrix = OutputMatrix::new(&model);
    let bound = s.divergence_bound;
    // At most `f64::MAX`, so that an overflowing sum of squares always fails the test.
    let half_bound_sq = (0.5 * bound * (0.5 * bound)).min(f64::MAX);
    // Countdowns instead of `k % n`: an integer division per test cost more than the
    // metrics.
    let mut to_control = 0;
    let mut to_progress = progress_every;
    for k in 0..n_steps {
        let t = k as f64 * dt;
        if to_control == 0 {
            to_control = control_every;
            control(&mut controllers, &plant.x, nr, period, t, &mut forces)?;
        }
        to_control -= 1;
        // Outputs at t.
        let outputs = outputs_matrix.apply(&plant.x, &forces);
        let z_road = match record {
            Some(r) => r.heights(k),
            None => road.heights(t),
        };
        let sample = sample(&model, &outputs, z_road, &plant.x, forces);
        if k >= first_counted {
            metrics.push(&sample);
        } else {
            metrics.warm_up(&sample);
        }
        if let Some(h) = history.as_mut() {
            h.push(t, &sample, z_road);
        }
        // Inputs held over [t, t + dt).
        plant.u[..4].copy_from_slice(&forces);
        match record {
            Some(r) => plant.u[road_inputs.clone()].copy_from_slice(r.inputs(k)),
            None => road.inputs(t, dt, &mut plant.u[road_inputs.clone()]),
        }
        let norm = plant.advance();
        let t_next = t + dt;
        // One branch on the sum of squares: below (bound/2)² every state is within the
        // bound (each square is at most the sum), and NaN or infinities fail the test. Only
        // then are the states checked one by one, against the bound itself.
        if norm > half_bound_sq || norm.is_nan() {
            check_bound(&plant.x[..N_STATES], bound, t_next)?;
        }
        if record.is_none() {
            road.advanced(&plant.x);
        }
        to_progress -= 1;
        if to_progress == 0 {
            to_progress = progress_every;
            progress(Progress {
                time: t_next,
                fraction: (k + 1) as f64 / n_steps as f64,
            });
        }
    }
    Ok(SimResult {
        metrics: metrics.finish(),
        history: history.map(Recorder::finish),
    })
}

/// The control step at time `t`: the corner controllers' forces from the vehicle and road
/// states `x` (the previous forces as their input), held until the next control step.
/// `Err` for a singular loop or a force that is not finite.
#[inline]
fn control(
    controllers: &mut CornerControllers,
    x: &[f64],
    nr: usize,
    period: f64,
    t: f64,
    forces: &mut [f64; 4],
) -> Result<(), SimError> {
    let previous = *forces;
    let vehicle = SVector::<f64, N_STATES>::from_column_slice(&x[..N_STATES]);
    controllers
        .update(
            &vehicle,
            &x[N_STATES..N_STATES + nr],
            &previous,
            period,
            forces,
        )
        .map_err(|e| SimError::SingularControlLoop { time: t, kd: e.kd })?;
    match forces.iter().position(|f| !f.is_finite()) {
        Some(i) => Err(SimError::NonFiniteForce {
            time: t,
            wheel: i + 1,
        }),
        None => Ok(()),
    }
}

/// What the metrics and the history see at one step: the body accelerations and
/// deflections from the output matrix's `outputs`, the dynamic tyre loads from the road
/// heights `z_road` under the wheels (states 3..7 of `x`), and the held forces.
#[inline]
fn sample(
    model: &FullCarModel,
    outputs: &[f64; 8],
    z_road: [f64; 4],
    x: &[f64],
    forces: [f64; 4],
) -> Sample {
    Sample {
        body_accel: [outputs[0], outputs[1], outputs[2]],
        deflection: [outputs[4], outputs[5], outputs[6], outputs[7]],
        tyre_load: std::array::from_fn(|i| model.tyre_stiffness[i] * (z_road[i] - x[3 + i])),
        force: forces,
    }
}

/// The first of the vehicle's states `x` that is not finite or exceeds `bound` in
/// magnitude, as the divergence error at `time`; `Ok` when there is none.
#[cold]
fn check_bound(x: &[f64], bound: f64, time: f64) -> Result<(), SimError> {
    match x
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite() || v.abs() > bound)
    {
        Some((i, value)) => Err(SimError::Diverged {
            time,
            variable: STATE_NAMES[i],
            value: *value,
        }),
        None => Ok(()),
    }
}

/// Body accelerations (rows 0..3) and suspension deflections (rows 4..8) as linear
/// functions of the state and the held forces, stored by columns of 8 rows so that the
/// product is two 4-wide vector updates per column. Row 3 is zero padding: each group is
/// then read back from inside the one 4-wide store that wrote it, which the CPU forwards
/// from its store buffer (with the deflections in rows 3..7, their reads spanned both
/// stores and waited for them to reach the cache, ≈ 5 % of the fuzzy-PID table loop).
struct OutputMatrix {
    state: [[f64; 8]; N_STATES],
    force: [[f64; 8]; 4],
    /// Whether the CPU has AVX and FMA.
    fma: bool,
}

impl OutputMatrix {
    fn new(model: &FullCarModel) -> Self {
        let mut m = OutputMatrix {
            state: [[0.0; 8]; N_STATES],
            force: [[0.0; 8]; 4],
            fma: plant::has_fma(),
        };
        for (j, col) in m.state.iter_mut().enumerate() {
            let accel = model.body_accel_state.column(j);
            let deflection = model.deflection.column(j);
            for (c, v) in col.iter_mut().zip(accel.iter()) {
                *c = *v;
            }
            for (c, v) in col[4..].iter_mut().zip(deflection.iter()) {
                *c = *v;
            }
        }
        for (j, col) in m.force.iter_mut().enumerate() {
            for (c, v) in col.iter_mut().zip(model.body_accel_force.column(j).iter()) {
                *c = *v;
            }
        }
        m
    }

    /// `S x + F f`, each output summed over the state columns in order and then the forces
    /// in order by fused multiply-adds: with AVX and FMA one instruction per column and
    /// four rows, and the same bits without (see [`plant`]'s product).
    #[inline]
    fn apply(&self, x: &[f64], f: &[f64; 4]) -> [f64; 8] {
        let x: &[f64; N_STATES] = x[..N_STATES].try_into().expect("a full state");
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is true only if the CPU reported AVX and FMA.
            return unsafe { self.apply_fma(x, f) };
        }
        self.apply_any(x, f)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    fn apply_fma(&self, x: &[f64; N_STATES], f: &[f64; 4]) -> [f64; 8] {
        self.apply_any(x, f)
    }

    #[inline(always)]
    fn apply_any(&self, x: &[f64; N_STATES], f: &[f64; 4]) -> [f64; 8] {
        // Arrays passed by value through the folds stay in registers.
        let y = self.state.iter().zip(x).fold([0.0; 8], |y, (col, &xj)| {
            std::array::from_fn(|i| col[i].mul_add(xj, y[i]))
        });
        self.force.iter().zip(f).fold(y, |y, (col, &fj)| {
            std::array::from_fn(|i| col[i].mul_add(fj, y[i]))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fused_output_product_has_the_same_bits_with_and_without_fma_hardware() {
        let model = FullCarModel::new(&VehicleParams::paper2018());
        let outputs = OutputMatrix::new(&model);
        for case in 0..50 {
            let x: [f64; N_STATES] =
                std::array::from_fn(|i| ((i * 7 + case * 13) as f64 * 0.37).sin() * 0.05);
            let f: [f64; 4] = std::array::from_fn(|i| ((i + case) as f64 * 1.3).cos() * 900.0);
            let generic = outputs.apply_any(&x, &f);
            #[cfg(target_arch = "x86_64")]
            if plant::has_fma() {
                // SAFETY: AVX and FMA support were just checked.
                let fast = unsafe { outputs.apply_fma(&x, &f) };
                assert_eq!(generic.map(f64::to_bits), fast.map(f64::to_bits));
            }
            let xv = SVector::<f64, N_STATES>::from(x);
            let fv = nalgebra::Vector4::from(f);
            let accel = model.body_accel_state * xv + model.body_accel_force * fv;
            let deflection = model.deflection * xv;
            let rows = (0..3).chain(4..8);
            for (i, want) in rows.zip(accel.iter().chain(deflection.iter())) {
                assert!(
                    (generic[i] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                    "row {i}"
                );
            }
            assert_eq!(generic[3], 0.0, "the padding row");
        }
    }
}
