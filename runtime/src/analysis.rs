//! Exact stationary statistics of linear closed loops on random roads.
//!
//! For the passive, skyhook, PID and LQ laws on a random road with Padé rear wheels, the
//! closed loop is a linear system `ẋ = A x + B w` driven by white noise of intensity `W`.
//! Its stationary covariance solves the continuous Lyapunov equation
//! `A P + P Aᵀ + B W Bᵀ = 0` ([`solve_lyapunov`]), and every metric's RMS follows as
//! `sqrt(c P cᵀ)` for the metric's output row `c`. This checks the simulation (which must
//! agree within its sampling error) and is thousands of times faster than a long run.
//!
//! The control law is the simulation's, in continuous time: the PID's derivative loop is
//! solved exactly (see [`crate::control`]), and its integral `∫ ż_si dt` equals the corner
//! displacement `z_si` from the zero initial state, so `K_i` acts as a stiffness. (Keeping
//! the integrators as states would add an unobservable conserved quantity `ξ − z_s,corner`
//! and make the Lyapunov operator singular.) The simulation's 1 kHz sample-and-hold
//! is not modelled; it changes the RMS values by well under 1 %.

mod lyapunov;

pub use lyapunov::{lyapunov_residual, solve_lyapunov};

use nalgebra::{DMatrix, DVector, Matrix4, SMatrix};

use crate::control::ControllerSpec;
use crate::metrics::WkStateSpace;
use crate::road::{RandomRoad, RearModel, RoadFilter, RoadSpec};
use crate::sim::Scenario;
use crate::vehicle::{FullCarModel, N_STATES};

/// Stationary RMS values of a linear closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct StationaryRms {
    /// Body vertical acceleration (m/s²).
    pub vertical_accel: f64,
    /// Pitch angular acceleration (rad/s²).
    pub pitch_accel: f64,
    /// Roll angular acceleration (rad/s²).
    pub roll_accel: f64,
    /// ISO 2631-1 Wk-weighted body vertical acceleration (m/s²), from the analog Wk
    /// filter appended to the closed loop.
    pub weighted_vertical_accel: f64,
    /// Suspension deflection per corner (m).
    pub deflection: [f64; 4],
    /// Dynamic tyre load per corner (N).
    pub tyre_load: [f64; 4],
    /// Actuator force per corner (N).
    pub force: [f64; 4],
}

/// Why a scenario has no exact stationary analysis.
#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisError {
    /// The scenario is not a linear system driven by white noise; the message says why.
    NotLinear(&'static str),
    /// A parameter is out of range.
    InvalidConfig(String),
    /// The closed loop is not asymptotically stable: there is no stationary state.
    Unstable,
}

impl std::fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AnalysisError::NotLinear(why) => write!(f, "no exact analysis: {why}"),
            AnalysisError::InvalidConfig(m) => write!(f, "invalid set-up: {m}"),
            AnalysisError::Unstable => write!(f, "the closed loop is unstable"),
        }
    }
}

impl std::error::Error for AnalysisError {}

/// The linear state feedback `f = K x` (over the 14 vehicle states) of a linear law.
fn feedback_gain(
    spec: &ControllerSpec,
    model: &FullCarModel,
) -> Result<SMatrix<f64, 4, N_STATES>, AnalysisError> {
    let corner_displacement = {
        let mut d = SMatrix::<f64, 4, N_STATES>::zeros();
        for i in 0..4 {
            for j in 0..3 {
                d[(i, j)] = model.deflection[(i, j)];
            }
        }
        d
    };
    match spec {
        ControllerSpec::Passive => Ok(SMatrix::zeros()),
        ControllerSpec::Skyhook { c_sky } => Ok(-model.corner_velocity * *c_sky),
        ControllerSpec::Pid(g) => {
            let inverse = (Matrix4::identity() + model.corner_accel_force * g.kd)
                .try_inverse()
                .ok_or(AnalysisError::InvalidConfig("I + K_d H is singular".into()))?;
            Ok(-(inverse
                * (model.corner_velocity * g.kp
                    + corner_displacement * g.ki
                    + model.corner_accel_state * g.kd)))
        }
        ControllerSpec::Lq(c) => {
            c.gain
                .as_ref()
                .map(|g| g.vehicle)
                .ok_or(AnalysisError::InvalidConfig(
                    "the LQ gain is not synthesised".into(),
                ))
        }
        ControllerSpec::Fuzzy(_) | ControllerSpec::FuzzyPid(_) => {
            Err(AnalysisError::NotLinear("fuzzy controllers are nonlinear"))
        }
    }
}

/// The scenario's random road, once the scenario is checked to be one the stationary
/// analysis holds for: valid parts, a finite positive speed, no actuator saturation, and
/// a road with a finite state (random, with the Padé rear model or none).
fn linear_random_road(scenario: &Scenario) -> Result<&RandomRoad, AnalysisError> {
    let invalid = |e: &dyn std::fmt::Display| AnalysisError::InvalidConfig(e.to_string());
    scenario.vehicle.validate().map_err(|e| invalid(&e))?;
    scenario.controller.validate().map_err(|e| invalid(&e))?;
    if !(scenario.speed.is_finite() && scenario.speed > 0.0) {
        return Err(AnalysisError::InvalidConfig(format!(
            "speed = {} must be finite and positive",
            scenario.speed
        )));
    }
    if scenario.vehicle.actuator_force_limit.is_some() {
        return Err(AnalysisError::NotLinear("actuator saturation is nonlinear"));
    }
    let road = match &scenario.road {
        RoadSpec::Random(r) => r,
        _ => return Err(AnalysisError::NotLinear("the road is not random")),
    };
    if road.rear == RearModel::ExactDelay {
        return Err(AnalysisError::NotLinear(
            "an exact delay has no finite state; use the Padé rear model",
        ));
    }
    scenario.road.validate().map_err(|e| invalid(&e))?;
    Ok(road)
}

/// The gain on the road filter's `nr` states (`f = K x + K_r r`): an LQ law's, when it was
/// synthesised with them; zero for every other controller.
fn road_state_gain(controller: &ControllerSpec, nr: usize) -> Result<DMatrix<f64>, AnalysisError> {
    match controller {
        ControllerSpec::Lq(c) => {
            c.check_road_states(nr)
                .map_err(|e| AnalysisError::InvalidConfig(e.to_string()))?;
            Ok(match &c.gain {
                Some(g) if g.road.ncols() == nr => g.road.clone(),
                _ => DMatrix::zeros(4, nr),
            })
        }
        _ => Ok(DMatrix::zeros(4, nr)),
    }
}

/// The closed loop as a linear system over its states `[x; r]` (vehicle, road filter),
/// driven by the road filter's white noise, with the rows that give the body
/// accelerations and the actuator forces from those states.
struct ClosedLoop {
    /// State matrix, `n × n` with `n = N_STATES + nr`.
    a: DMatrix<f64>,
    /// Noise input matrix, `n × n_noise`.
    b: DMatrix<f64>,
    /// Body accelerations `(z̈_s, θ̈, φ̈)`, `3 × n`.
    body: DMatrix<f64>,
    /// Actuator forces, `4 × n`.
    force: DMatrix<f64>,
}

impl ClosedLoop {
    /// The loop of `model` under the state feedback `k` (and `road_gain` on the road
    /// filter's states, for laws that read the road) on `filter`'s road.
    fn new(
        model: &FullCarModel,
        k: &SMatrix<f64, 4, N_STATES>,
        filter: &RoadFilter,
        road_gain: &DMatrix<f64>,
    ) -> ClosedLoop {
        let nr = filter.n_states();
        let n = N_STATES + nr;
        let closed = model.a + model.b_force * *k;
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (N_STATES, N_STATES)).copy_from(&closed);
        let b_road = DMatrix::from_fn(N_STATES, 4, |r, c| model.b_road[(r, c)]);
        let b_force_dyn = DMatrix::from_fn(N_STATES, 4, |r, c| model.b_force[(r, c)]);
        a.view_mut((0, N_STATES), (N_STATES, nr))
            .copy_from(&(b_road * &filter.c + b_force_dyn * road_gain));
        a.view_mut((N_STATES, N_STATES), (nr, nr))
            .copy_from(&filter.a);
        let mut b = DMatrix::zeros(n, filter.n_noise());
        b.view_mut((N_STATES, 0), (nr, filter.n_noise()))
            .copy_from(&filter.b_noise);
        let body_vehicle = model.body_accel_state + model.body_accel_force * *k;
        let body_force_dyn = DMatrix::from_fn(3, 4, |r, c| model.body_accel_force[(r, c)]);
        let body_road = body_force_dyn * road_gain;
        let body = DMatrix::from_fn(3, n, |r, c| {
            if c < N_STATES {
                body_vehicle[(r, c)]
            } else {
                body_road[(r, c - N_STATES)]
            }
        });
        let force = DMatrix::from_fn(4, n, |r, c| {
            if c < N_STATES {
                k[(r, c)]
            } else {
                road_gain[(r, c - N_STATES)]
            }
        });
        ClosedLoop { a, b, body, force }
    }

    /// The state and noise input matrices with the ISO 2631 Wk filter's 8 states
    /// appended, driven by the body vertical acceleration, so that the covariance also
    /// gives the weighted acceleration.
    fn with_wk_filter(&self, wk: &WkStateSpace) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.a.nrows();
        let total = n + 8;
        let mut a = DMatrix::zeros(total, total);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        for r in 0..8 {
            for c in 0..n {
                a[(n + r, c)] = wk.b[r] * self.body[(0, c)];
            }
            for c in 0..8 {
                a[(n + r, n + c)] = wk.a[(r, c)];
            }
        }
        let mut b = DMatrix::zeros(total, self.b.ncols());
        b.view_mut((0, 0), (n, self.b.ncols())).copy_from(&self.b);
        (a, b)
    }
}

/// The stationary RMS of every metric of `scenario`, exactly, from the Lyapunov equation.
/// Only the vehicle, road, speed and controller are used (not the numerical settings).
pub fn stationary_rms(scenario: &Scenario) -> Result<StationaryRms, AnalysisError> {
    let road = linear_random_road(scenario)?;
    let p = &scenario.vehicle;
    let model = FullCarModel::new(p);
    let k = feedback_gain(&scenario.controller, &model)?;
    let filter = RoadFilter::new(road, scenario.speed, p.wheelbase(), p.front_track);
    let nr = filter.n_states();
    let n = N_STATES + nr;
    let road_gain = road_state_gain(&scenario.controller, nr)?;
    let closed = ClosedLoop::new(&model, &k, &filter, &road_gain);
    let body = &closed.body;
    let force_gain = &closed.force;
    // Append the analog Wk filter driven by the body vertical acceleration.
    let wk = WkStateSpace::new();
    let total = n + 8;
    let (a_big, b_big) = closed.with_wk_filter(&wk);
    let q = &b_big * b_big.transpose() * filter.intensity;
    let cov = solve_lyapunov(&a_big, &q).ok_or(AnalysisError::Unstable)?;
    let rms = |row: &DVector<f64>| (row.dot(&(&cov * row))).max(0.0).sqrt();
    let vehicle_row =
        |m: &dyn Fn(usize) -> f64| DVector::from_fn(total, |j, _| if j < n { m(j) } else { 0.0 });
    let weighted = DVector::from_fn(total, |j, _| {
        if j < n {
            wk.d * body[(0, j)]
        } else {
            wk.c[(0, j - n)]
        }
    });
    let body_rms: [f64; 3] = std::array::from_fn(|i| rms(&vehicle_row(&|j| body[(i, j)])));
    Ok(StationaryRms {
        vertical_accel: body_rms[0],
        pitch_accel: body_rms[1],
        roll_accel: body_rms[2],
        weighted_vertical_accel: rms(&weighted),
        deflection: std::array::from_fn(|i| {
            rms(&vehicle_row(&|j| {
                if j < N_STATES {
                    model.deflection[(i, j)]
                } else {
                    0.0
                }
            }))
        }),
        tyre_load: std::array::from_fn(|i| {
            let kt = model.tyre_stiffness[i];
            let row = DVector::from_fn(total, |j, _| {
                if j < N_STATES {
                    if j == 3 + i { -kt } else { 0.0 }
                } else if j < n {
                    kt * filter.c[(i, j - N_STATES)]
                } else {
                    0.0
                }
            });
            rms(&row)
        }),
        force: std::array::from_fn(|i| rms(&vehicle_row(&|j| force_gain[(i, j)]))),
    })
}
