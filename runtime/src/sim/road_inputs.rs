//! What the road feeds a run at each plant step: the heights under the wheels (for the
//! tyre loads) and the plant's road inputs (noise, exogenous heights), generated as the run
//! goes ([`LiveRoad`]) or read back from a [`RoadRecord`] made once for a scenario.
//!
//! The road does not depend on the controller: its filter rows of the discrete plant are
//! exact zeros in the vehicle-state and force columns (checked by
//! [`Plant::road_is_autonomous`], not assumed), so the filter states, the noise and the
//! delayed rear heights are the same bits whatever the car does. A tuner that runs many
//! controllers on one scenario (common random numbers) records the road once and replays
//! it in every run instead of drawing the same noise and interpolating the same delay line
//! again each time.

use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_pcg::Pcg64Mcg;

use super::delay::TwinDelay;
use super::plant::{MAX_STATES, Plant};
use super::{Scenario, SimError, n_steps};
use crate::road::{DeterministicRoad, RoadFilter, RoadSpec};
use crate::vehicle::{FullCarModel, N_STATES, VehicleParams};

/// The road of one scenario, step by step, recorded by [`RoadRecord::new`] and replayed by
/// [`super::simulate_recorded`]: the same bits as the live road, for every controller.
#[derive(Debug, Clone)]
pub struct RoadRecord {
    key: RecordKey,
    /// Plant road inputs per step (noise, then exogenous heights).
    stride: usize,
    /// Road heights under wheels 1..4 at each step's start.
    heights: Vec<[f64; 4]>,
    /// `stride` plant inputs per step, back to back.
    inputs: Vec<f64>,
}

/// What a road record depends on; a run replays a record only if its scenario has the same.
#[derive(Debug, Clone, PartialEq)]
struct RecordKey {
    vehicle: VehicleParams,
    road: RoadSpec,
    speed: f64,
    step: f64,
    steps: usize,
    seed: u64,
    integrator: super::Integrator,
}

impl RecordKey {
    fn of(scenario: &Scenario) -> Self {
        let s = &scenario.settings;
        RecordKey {
            vehicle: scenario.vehicle.clone(),
            road: scenario.road.clone(),
            speed: scenario.speed,
            step: s.step,
            steps: n_steps(s),
            seed: s.seed,
            integrator: s.integrator,
        }
    }
}

impl RoadRecord {
    /// Records the road of `scenario` (its controller is not used), or `None` when the
    /// plant's road rows depend on the car, so that no record could replay the road exactly.
    /// `Err` for an invalid scenario.
    pub fn new(scenario: &Scenario) -> Result<Option<Self>, SimError> {
        scenario.validate()?;
        let model = FullCarModel::new(&scenario.vehicle);
        let (mut plant, mut road) = setup(scenario, &model);
        if !plant.road_is_autonomous() {
            return Ok(None);
        }
        let key = RecordKey::of(scenario);
        let dt = scenario.settings.step;
        let stride = road.n_inputs();
        let mut heights = Vec::with_capacity(key.steps);
        let mut inputs = Vec::with_capacity(key.steps * stride);
        // The car runs without forces: its states do not reach the road rows.
        plant.u[..4].fill(0.0);
        for k in 0..key.steps {
            let t = k as f64 * dt;
            heights.push(road.heights(t));
            road.inputs(t, dt, &mut plant.u[4..4 + stride]);
            inputs.extend_from_slice(&plant.u[4..4 + stride]);
            plant.advance();
            road.advanced(&plant.x);
        }
        Ok(Some(RoadRecord {
            key,
            stride,
            heights,
            inputs,
        }))
    }

    /// `Err` unless this record was made for `scenario`'s road, car, speed, steps and seed.
    pub(super) fn check(&self, scenario: &Scenario) -> Result<(), SimError> {
        if self.key == RecordKey::of(scenario) {
            Ok(())
        } else {
            Err(SimError::InvalidConfig(
                "the road record was made for another road, car, speed, step, duration or seed"
                    .into(),
            ))
        }
    }

    /// Heights under the wheels at step `k`.
    #[inline]
    pub(super) fn heights(&self, k: usize) -> [f64; 4] {
        self.heights[k]
    }

    /// The plant's road inputs over step `k`.
    #[inline]
    pub(super) fn inputs(&self, k: usize) -> &[f64] {
        &self.inputs[k * self.stride..(k + 1) * self.stride]
    }
}

/// The plant of `scenario` (augmented with its road filter) and its live road.
pub(super) fn setup(scenario: &Scenario, model: &FullCarModel) -> (Plant, LiveRoad) {
    let s = &scenario.settings;
    let vehicle = &scenario.vehicle;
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
    let exogenous: &'static [usize] = match (&filter, delay) {
        (None, _) => &[0, 1, 2, 3],
        (Some(_), Some(_)) => &[2, 3],
        (Some(_), None) => &[],
    };
    let plant = Plant::new(model, filter.as_ref(), exogenous, s.integrator, dt);
    // The rear tracks (channels 0 and 1: wheels 4 and 3) are the front ones delayed.
    let mut delay_line = delay.map(|d| TwinDelay::new(d + 2.0 * dt, dt));
    // Road outputs from filter states, z_q = C_r r. With a delay only the front rows are
    // read; the rear come from the delay.
    let outputs = filter
        .as_ref()
        .map(|f| RoadOutputs::new(f, if delay.is_some() { 2 } else { 4 }));
    // `C_r r` at the current plant state, computed once per step after the plant advance
    // (it feeds both the delay line and the next step's tyre loads).
    let now = match &outputs {
        Some(c) => c.apply(&plant.x),
        None => [0.0; 4],
    };
    if let Some(line) = delay_line.as_mut() {
        line.push([0.0; 2]);
    }
    let road = LiveRoad {
        deterministic,
        delay,
        delay_line,
        outputs,
        now,
        rng: Pcg64Mcg::seed_from_u64(s.seed),
        n_noise: filter.as_ref().map_or(0, RoadFilter::n_noise),
        noise_std: filter.as_ref().map_or(0.0, |f| (f.intensity / dt).sqrt()),
        exogenous,
    };
    (plant, road)
}

/// The road generated as the run goes: the noise drawn, the filter outputs read from the
/// plant state, the rear heights from a delay line of the front ones.
pub(super) struct LiveRoad {
    deterministic: Option<DeterministicRoad>,
    delay: Option<f64>,
    delay_line: Option<TwinDelay>,
    outputs: Option<RoadOutputs>,
    now: [f64; 4],
    rng: Pcg64Mcg,
    n_noise: usize,
    noise_std: f64,
    /// Wheels whose height is a plant input rather than a filter output.
    exogenous: &'static [usize],
}

impl LiveRoad {
    /// Plant inputs the road sets each step (noise channels, then exogenous heights).
    pub fn n_inputs(&self) -> usize {
        self.n_noise + self.exogenous.len()
    }

    /// Heights under the wheels at time `t`, the start of the current step.
    #[inline]
    pub fn heights(&self, t: f64) -> [f64; 4] {
        if let Some(det) = &self.deterministic {
            det.heights(t)
        } else {
            let mut z = self.now;
            if let (Some(line), Some(d)) = (&self.delay_line, self.delay) {
                let rear = line.at(t - d);
                z[3] = rear[0];
                z[2] = rear[1];
            }
            z
        }
    }

    /// Writes the road inputs held over `[t, t + dt)`: `n_noise` noise values, then the
    /// exogenous heights at the step's middle.
    #[inline]
    pub fn inputs(&mut self, t: f64, dt: f64, u: &mut [f64]) {
        for slot in &mut u[..self.n_noise] {
            let w: f64 = self.rng.sample(StandardNormal);
            *slot = self.noise_std * w;
        }
        if !self.exogenous.is_empty() {
            let mid = t + 0.5 * dt;
            let heights = match (&self.deterministic, &self.delay_line, self.delay) {
                (Some(det), _, _) => det.heights(mid),
                (None, Some(line), Some(d)) => {
                    let rear = line.at(mid - d);
                    [0.0, 0.0, rear[1], rear[0]]
                }
                _ => [0.0; 4],
            };
            for (slot, &wheel) in u[self.n_noise..].iter_mut().zip(self.exogenous) {
                *slot = heights[wheel];
            }
        }
    }

    /// Reads the filter outputs of the advanced plant state `x`.
    #[inline]
    pub fn advanced(&mut self, x: &[f64; MAX_STATES]) {
        if let Some(c) = &self.outputs {
            self.now = c.apply(x);
            if let Some(line) = self.delay_line.as_mut() {
                line.push([self.now[0], self.now[1]]);
            }
        }
    }
}

/// The road heights under the wheels as functions of the road-filter states, `C_r r`, by
/// columns padded to the most filter states the plant holds: a fixed-size product over the
/// padded state (whose padding is zero), without a loop bound that depends on the road.
struct RoadOutputs {
    columns: [[f64; 4]; MAX_STATES - N_STATES],
}

impl RoadOutputs {
    /// `C_r` of `filter`, keeping only its first `rows` rows (the others read as zero).
    fn new(filter: &RoadFilter, rows: usize) -> Self {
        let c = &filter.c;
        RoadOutputs {
            columns: std::array::from_fn(|j| {
                std::array::from_fn(|i| {
                    if i < rows && j < c.ncols() {
                        c[(i, j)]
                    } else {
                        0.0
                    }
                })
            }),
        }
    }

    /// `C_r r` for the plant state `x` (its filter states follow the vehicle's), each row
    /// summed over the filter states in order.
    #[inline]
    fn apply(&self, x: &[f64; MAX_STATES]) -> [f64; 4] {
        let r = &x[N_STATES..];
        self.columns.iter().zip(r).fold([0.0; 4], |y, (col, &rj)| {
            std::array::from_fn(|i| y[i] + col[i] * rj)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Integrator, SimSettings, simulate, simulate_recorded};
    use super::*;
    use crate::control::{ControllerSpec, PidGains};
    use crate::road::{LateralModel, RandomRoad, RearModel, SinePeriod, SineRoad, TrackRelation};

    fn scenario(road: RoadSpec, controller: ControllerSpec, integrator: Integrator) -> Scenario {
        Scenario {
            vehicle: VehicleParams::paper2018(),
            road,
            speed: 20.0,
            controller,
            settings: SimSettings {
                duration: 3.0,
                discard: 0.5,
                seed: 7,
                integrator,
                ..SimSettings::default()
            },
        }
    }

    fn roads() -> Vec<RoadSpec> {
        let paper = RandomRoad::paper2018();
        let delayed = RandomRoad {
            rear: RearModel::ExactDelay,
            ..paper
        };
        let independent = RandomRoad {
            lateral: LateralModel::Independent,
            rear: RearModel::ExactDelay,
            ..paper
        };
        let sine = SineRoad {
            amplitude: 0.01,
            period: SinePeriod::Frequency(1.5),
            tracks: TrackRelation::LeftOnly,
        };
        vec![
            RoadSpec::Random(paper),
            RoadSpec::Random(delayed),
            RoadSpec::Random(independent),
            RoadSpec::Sine(sine),
        ]
    }

    #[test]
    fn a_replayed_road_gives_the_live_runs_bits_for_active_controllers() {
        let controllers = [
            ControllerSpec::Pid(PidGains::paper2018()),
            ControllerSpec::Skyhook { c_sky: 2500.0 },
            ControllerSpec::Passive,
        ];
        for integrator in [Integrator::ExactZoh, Integrator::Rk4] {
            for road in roads() {
                // Recorded with one controller, replayed under others: the road is the
                // car's input, not its output.
                let base = scenario(road.clone(), ControllerSpec::Passive, integrator);
                let record = RoadRecord::new(&base)
                    .expect("a valid scenario")
                    .expect("the road rows do not depend on the car");
                for controller in &controllers {
                    let s = scenario(road.clone(), controller.clone(), integrator);
                    let live = simulate(&s, &mut |_| {}).expect("live run");
                    let replayed = simulate_recorded(&s, &record, &mut |_| {}).expect("replay");
                    assert_eq!(
                        format!("{:?}", live.metrics),
                        format!("{:?}", replayed.metrics),
                        "{road:?}, {controller:?}, {integrator:?}"
                    );
                    assert_eq!(live, replayed);
                }
            }
        }
    }

    #[test]
    fn a_record_is_refused_for_another_seed_speed_or_duration() {
        let road = roads().remove(1);
        let base = scenario(road, ControllerSpec::Passive, Integrator::ExactZoh);
        let record = RoadRecord::new(&base).unwrap().unwrap();
        let mut seed = base.clone();
        seed.settings.seed += 1;
        let mut speed = base.clone();
        speed.speed = 30.0;
        let mut duration = base.clone();
        duration.settings.duration = 4.0;
        for other in [seed, speed, duration] {
            assert!(matches!(
                simulate_recorded(&other, &record, &mut |_| {}),
                Err(SimError::InvalidConfig(_))
            ));
        }
        // The discard and the controller are not the road's: the record still fits.
        let mut discard = base.clone();
        discard.settings.discard = 1.0;
        assert!(simulate_recorded(&discard, &record, &mut |_| {}).is_ok());
    }
}
