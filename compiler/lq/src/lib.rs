//! The linear-quadratic reference: LQ gains for the car, and the ride-comfort limit of
//! every linear full-information controller under equal constraints.
//!
//! A package of its own because both the experiment lowering (which fills in the gains of
//! `CONTROLLER ... LQ`) and the tuner (which states targets as a fraction of the LQ
//! reduction) need it, and neither needs the other's dependencies: this one depends on the
//! runtime, nalgebra and rayon only.
//!
//! # Pipeline
//!
//! * [`plant::LqPlant`]: the 7-DOF car augmented with the road filter (eqs. 9–13), with
//!   the outputs the cost is made of. The body accelerations feed the force through
//!   directly, so a cost `zᵀQ_z z` on `z = C x + D f` has `Q = CᵀQ_zC`, a cross term
//!   `N = CᵀQ_zD` and `R = DᵀQ_zD + R_f` ([`synthesis::cost_matrices`]).
//! * [`riccati::solve_care`]: the Riccati equation by Newton–Kleinman, each step one
//!   Lyapunov solve ([`fcl_runtime::analysis::solve_lyapunov`], the workspace's one solver,
//!   by the matrix sign function).
//! * [`synthesis::synthesise`]: fills in the gain of a `CONTROLLER ... LQ` for a car, road
//!   and speed ([`fcl_runtime::control::LqController`] documents the information sets).
//! * [`constrained::constrained_optimum`]: the smallest body vertical RMS subject to RMS
//!   limits on everything else, by dual ascent on the LQ weights; exact to a stated
//!   tolerance (duality gap and constraint violation).
//! * [`frontier`]: the `fcl frontier` report: the equal-constraints headline, each
//!   controller's frontier value by dominance, and the trade-off curve.
//!
//! # For the tuner: targets as a fraction of the LQ reduction
//!
//! ```text
//! pub fn equal_constraints(vehicle: &VehicleParams, road: &RandomRoad, speed: f64,
//!                          force_rms: f64) -> Result<EqualConstraints, LqError>
//! ```
//!
//! returns the passive RMS values and the equal-constraints optimum; a target "a fraction
//! `φ` of the LQ reduction" is the body vertical RMS
//! [`EqualConstraints::target_vertical`]`(φ) = passive − φ (passive − optimum)`. One call
//! takes well under a second (BENCHMARKS.md, "LQ frontier"). Only random roads with the
//! Padé rear delay have a covariance (and so an LQ) meaning.

pub mod constrained;
pub mod frontier;
pub mod plant;
pub mod riccati;
pub mod synthesis;

use nalgebra::DMatrix;

use fcl_runtime::road::RandomRoad;
use fcl_runtime::vehicle::VehicleParams;

pub use constrained::{DEFAULT_TOLERANCE, Limits, Optimum, constrained_optimum};
pub use plant::LqPlant;
pub use synthesis::{LoopRms, OutputWeights, closed_loop_rms, synthesise};

/// Why an LQ computation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum LqError {
    /// A closed loop (or the open plant a Newton–Kleinman start assumes) is not
    /// asymptotically stable, so no stationary covariance or finite cost exists.
    Unstable,
    /// An iteration did not converge; names which.
    NoConvergence(&'static str),
    /// The constraints admit no linear controller (the multipliers grew without bound).
    Infeasible,
    /// A parameter is out of range; the message names it.
    InvalidInput(String),
    /// No gain could be computed for these weights: the solver failed (`cause`), which for
    /// weights that are each valid means they lie too far apart for double precision
    /// (the cost matrices overflow or lose the force weight to rounding).
    Weights {
        /// The weights, as the language writes them.
        weights: String,
        /// What the solver reported.
        cause: Box<LqError>,
    },
}

impl std::fmt::Display for LqError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LqError::Unstable => write!(f, "the closed loop is not stable"),
            LqError::NoConvergence(what) => write!(f, "{what} did not converge"),
            LqError::Infeasible => write!(
                f,
                "no linear full-information controller meets these RMS limits"
            ),
            LqError::InvalidInput(m) => write!(f, "{m}"),
            LqError::Weights { weights, cause } => write!(
                f,
                "no LQ gain for the weights ({weights}): {cause}; weights this far apart \
                 (or this large or small) are beyond double precision, so bring them closer \
                 together, e.g. by rescaling all of them by one factor (see docs/numbers.md)"
            ),
        }
    }
}

impl std::error::Error for LqError {}

/// The equal-constraints optimum of one road and speed, with the passive reference.
#[derive(Debug, Clone)]
pub struct EqualConstraints {
    /// The passive car's RMS values.
    pub passive: LoopRms,
    /// The optimum: pitch, roll, every travel and tyre load at most passive, every force
    /// at most `force_rms`.
    pub optimum: Optimum,
    /// The force RMS allowance (N).
    pub force_rms: f64,
}

impl EqualConstraints {
    /// `1 − optimum/passive` body vertical RMS: the attainable reduction as a fraction.
    pub fn vertical_reduction(&self) -> f64 {
        1.0 - self.optimum.vertical() / self.passive.body[0]
    }

    /// The body vertical RMS (m/s²) that achieves `fraction` of the attainable reduction.
    pub fn target_vertical(&self, fraction: f64) -> f64 {
        let p = self.passive.body[0];
        p - fraction * (p - self.optimum.vertical())
    }
}

/// The equal-constraints optimum for `vehicle` on `road` at `speed` with every force RMS
/// at most `force_rms` (N), to [`DEFAULT_TOLERANCE`].
pub fn equal_constraints(
    vehicle: &VehicleParams,
    road: &RandomRoad,
    speed: f64,
    force_rms: f64,
) -> Result<EqualConstraints, LqError> {
    let plant = LqPlant::on_road(vehicle, road, speed)?;
    equal_constraints_on(&plant, force_rms)
}

/// [`equal_constraints`] on a plant already built.
pub fn equal_constraints_on(plant: &LqPlant, force_rms: f64) -> Result<EqualConstraints, LqError> {
    let passive = closed_loop_rms(plant, &DMatrix::zeros(4, plant.n_states()))?;
    let limits = Limits::equal_to_passive(&passive, force_rms);
    let optimum = constrained_optimum(plant, &limits, DEFAULT_TOLERANCE, None)?;
    Ok(EqualConstraints {
        passive,
        optimum,
        force_rms,
    })
}

/// Synthesises the gain of an LQ controller in `scenario` for its car, road and speed;
/// other controllers are left alone. If synthesis fails (only for set-ups without a
/// stationary meaning, such as an exact rear delay with full information) the gain stays
/// unset and running the scenario reports that, rather than running a wrong gain.
pub fn prepare_scenario(scenario: &mut fcl_runtime::sim::Scenario) {
    if let fcl_runtime::control::ControllerSpec::Lq(c) = &mut scenario.controller {
        let road = match &scenario.road {
            fcl_runtime::road::RoadSpec::Random(r) => Some((r, scenario.speed)),
            _ => None,
        };
        if synthesise(c, &scenario.vehicle, road).is_err() {
            c.gain = None;
        }
    }
}
