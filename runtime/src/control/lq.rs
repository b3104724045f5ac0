//! Linear-quadratic (LQ) state feedback: the reference that says what any linear
//! controller could do on the same car and road.
//!
//! The runtime only applies a gain; it never computes one (the Riccati solver lives in the
//! compiler, `fcl_lq`, so that the runtime stays free of dense solvers). The law
//! is `f = G_x x + G_r r` at all four corners at once, with `x` the 14 vehicle states and
//! `r` the road-filter states of a random road ([`crate::road::RoadFilter`]), followed by
//! the same actuator saturation as every other law.
//!
//! # Information sets
//!
//! * [`Information::Full`]: vehicle and road-filter states. The road gain `G_r` is only
//!   meaningful for the road filter it was designed for (one road at one speed), so the
//!   compiler synthesises one gain per road and speed. On a deterministic road (sine,
//!   bump, profile) there is no road model, `G_r` is empty and the law runs on the vehicle
//!   states alone.
//! * [`Information::Vehicle`]: vehicle states only, `G_r = 0`. The gain is the LQ gain of
//!   the vehicle with the road as an unmodelled disturbance, the tyre-deflection weight
//!   acting on the wheel displacement. For a road filter that the car cannot influence
//!   this equals the vehicle block `G_x` of the full-information gain exactly (the
//!   Riccati equation of a cascade decouples), so it is road- and speed-independent and
//!   the optimal static feedback of the vehicle states among those that ignore the road.
//!   (The optimal static *output* feedback over a partial state is a nonconvex problem;
//!   this is the honest, reproducible choice.)

use nalgebra::{DMatrix, SMatrix, Vector4};

use crate::vehicle::N_STATES;

/// Which states an LQ controller measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Information {
    /// Vehicle and road-filter states (the road ahead is known exactly).
    Full,
    /// The 14 vehicle states only.
    Vehicle,
}

/// The weights of the LQ cost `E[q_v z̈_s² + q_θ θ̈² + q_φ φ̈² + q_d Σ d_i² + q_t Σ t_i² +
/// r Σ f_i²]`, in SI units of the squared quantities (m/s², rad/s², m, m, N). `t_i` is the
/// tyre deflection `z_qi − z_i` (m); `d_i` the suspension deflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqWeights {
    /// Body vertical acceleration, per (m/s²)².
    pub vertical: f64,
    /// Pitch angular acceleration, per (rad/s²)².
    pub pitch: f64,
    /// Roll angular acceleration, per (rad/s²)².
    pub roll: f64,
    /// Each corner's suspension deflection, per m².
    pub deflection: f64,
    /// Each corner's tyre deflection, per m².
    pub tyre: f64,
    /// Each actuator force, per N²; must be positive so that the problem is regular.
    pub force: f64,
}

impl LqWeights {
    /// Checks that every weight is finite and non-negative and the force weight positive.
    pub fn validate(&self) -> Result<(), LqControllerError> {
        let named = [
            ("vertical", self.vertical),
            ("pitch", self.pitch),
            ("roll", self.roll),
            ("deflection", self.deflection),
            ("tyre", self.tyre),
            ("force", self.force),
        ];
        for (name, w) in named {
            if !(w.is_finite() && w >= 0.0) {
                return Err(LqControllerError::Weight { name, weight: w });
            }
        }
        if self.force <= 0.0 {
            return Err(LqControllerError::ForceWeight(self.force));
        }
        Ok(())
    }
}

/// Why an [`LqController`] cannot run (or its weights cannot be synthesised).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LqControllerError {
    /// A cost weight is negative, infinite or NaN.
    #[error("LQ weight {name} = {weight} must be finite and non-negative")]
    Weight {
        /// The weight's field in [`LqWeights`].
        name: &'static str,
        /// Its value.
        weight: f64,
    },
    /// The force weight is zero: the Riccati problem would be singular.
    #[error("LQ weight force = {0} must be positive (the force cost keeps the problem regular)")]
    ForceWeight(f64),
    /// The controller has no gain yet; running it would silently run passive.
    #[error(
        "the LQ gain has not been synthesised for this car, road and speed \
         (fcl_lq::synthesise does it)"
    )]
    NotSynthesised,
    /// The road gain does not have one row per actuator.
    #[error("LQ road gain has {0} rows; expected 4")]
    RoadGainRows(usize),
    /// A vehicle-states-only gain with road-state columns.
    #[error("a vehicle-states-only LQ gain must not feed back road states")]
    VehicleGainReadsRoad,
    /// A gain entry is infinite or NaN.
    #[error("LQ gain is not finite")]
    GainNotFinite,
    /// A full-information gain synthesised for another road filter.
    #[error(
        "the LQ full-information gain feeds back {gain} road states but the road \
         filter has {filter}: synthesise the gain for this road and speed"
    )]
    RoadStates {
        /// The road states the gain feeds back.
        gain: usize,
        /// The road filter's states.
        filter: usize,
    },
}

/// A synthesised gain, `f = vehicle · x + road · r`.
#[derive(Debug, Clone, PartialEq)]
pub struct LqGain {
    /// Gain on the 14 vehicle states (4×14).
    pub vehicle: SMatrix<f64, 4, N_STATES>,
    /// Gain on the road-filter states (4×nr); no columns for [`Information::Vehicle`] and
    /// on deterministic roads.
    pub road: DMatrix<f64>,
}

/// An LQ controller: what it was designed for and the gain that came out.
#[derive(Debug, Clone, PartialEq)]
pub struct LqController {
    /// The cost weights the gain minimises.
    pub weights: LqWeights,
    /// Which states the gain may use.
    pub information: Information,
    /// The gain for the scenario at hand (see the module documentation); `None` until the
    /// compiler has synthesised it for the car, road and speed. Running an unsynthesised
    /// controller is an error, never a silent passive run.
    pub gain: Option<LqGain>,
}

impl LqController {
    /// Checks the weights and that the gain is finite and shaped for its information set.
    pub fn validate(&self) -> Result<(), LqControllerError> {
        self.weights.validate()?;
        let Some(gain) = &self.gain else {
            return Err(LqControllerError::NotSynthesised);
        };
        if gain.road.nrows() != 4 {
            return Err(LqControllerError::RoadGainRows(gain.road.nrows()));
        }
        if self.information == Information::Vehicle && gain.road.ncols() != 0 {
            return Err(LqControllerError::VehicleGainReadsRoad);
        }
        if gain
            .vehicle
            .iter()
            .chain(gain.road.iter())
            .any(|g| !g.is_finite())
        {
            return Err(LqControllerError::GainNotFinite);
        }
        Ok(())
    }

    /// Checks that a full-information gain matches a road filter of `road_states` states
    /// (0 for deterministic roads). Vehicle-only gains fit every road.
    pub fn check_road_states(&self, road_states: usize) -> Result<(), LqControllerError> {
        let cols = self.gain.as_ref().map_or(0, |g| g.road.ncols());
        if self.information == Information::Full && cols != road_states {
            return Err(LqControllerError::RoadStates {
                gain: cols,
                filter: road_states,
            });
        }
        Ok(())
    }
}

/// The running form of an LQ law: gains stored flat so that an update never allocates.
#[derive(Debug, Clone)]
pub(crate) struct LqLaw {
    vehicle: SMatrix<f64, 4, N_STATES>,
    /// Road gain, row-major 4×nr.
    road: Vec<f64>,
    road_states: usize,
}

impl LqLaw {
    /// Prepares `c` for a run; `c` must have passed [`LqController::validate`] (an
    /// unsynthesised gain would run as zero).
    pub(crate) fn new(c: &LqController) -> Self {
        let zero = LqGain {
            vehicle: SMatrix::zeros(),
            road: DMatrix::zeros(4, 0),
        };
        let gain = c.gain.as_ref().unwrap_or(&zero);
        let nr = gain.road.ncols();
        LqLaw {
            vehicle: gain.vehicle,
            road: (0..4)
                .flat_map(|i| (0..nr).map(move |j| (i, j)))
                .map(|(i, j)| gain.road[(i, j)])
                .collect(),
            road_states: nr,
        }
    }

    /// `G_x x + G_r r`, before saturation. `road` holds at least the designed number of
    /// road-filter states (extra entries are padding and ignored).
    pub(crate) fn force(&self, x: &nalgebra::SVector<f64, N_STATES>, road: &[f64]) -> Vector4<f64> {
        let mut f = self.vehicle * x;
        let nr = self.road_states;
        for i in 0..4 {
            f[i] += self.road[i * nr..(i + 1) * nr]
                .iter()
                .zip(road)
                .map(|(g, r)| g * r)
                .sum::<f64>();
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weights() -> LqWeights {
        LqWeights {
            vertical: 1.0,
            pitch: 0.0,
            roll: 0.0,
            deflection: 0.0,
            tyre: 0.0,
            force: 1e-8,
        }
    }

    #[test]
    fn the_law_adds_vehicle_and_road_feedback() {
        let mut vehicle = SMatrix::<f64, 4, N_STATES>::zeros();
        vehicle[(0, 7)] = -2.0;
        vehicle[(3, 0)] = 5.0;
        let road = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0]);
        let c = LqController {
            weights: weights(),
            information: Information::Full,
            gain: Some(LqGain { vehicle, road }),
        };
        assert!(c.validate().is_ok());
        assert!(c.check_road_states(2).is_ok());
        assert!(
            c.check_road_states(5)
                .unwrap_err()
                .to_string()
                .contains("synthesise")
        );
        let law = LqLaw::new(&c);
        let mut x = nalgebra::SVector::<f64, N_STATES>::zeros();
        x[7] = 0.5;
        x[0] = 0.1;
        // Padding after the designed road states is ignored.
        let f = law.force(&x, &[0.2, -1.0, 99.0]);
        assert_eq!(f, Vector4::new(-1.0 + 0.2, 0.0, -3.0, 0.5));
    }

    #[test]
    fn invalid_controllers_are_refused() {
        let zero = LqGain {
            vehicle: SMatrix::zeros(),
            road: DMatrix::zeros(4, 0),
        };
        let mut c = LqController {
            weights: weights(),
            information: Information::Vehicle,
            gain: None,
        };
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("not been synthesised")
        );
        c.gain = Some(zero.clone());
        assert!(c.validate().is_ok());
        c.weights.force = 0.0;
        assert!(c.validate().unwrap_err().to_string().contains("positive"));
        c.weights.force = 1.0;
        c.weights.tyre = f64::NAN;
        assert!(c.validate().unwrap_err().to_string().contains("tyre"));
        c.weights.tyre = 0.0;
        c.gain = Some(LqGain {
            road: DMatrix::zeros(4, 3),
            ..zero.clone()
        });
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("road states")
        );
        let mut bad = zero;
        bad.vehicle[(1, 1)] = f64::INFINITY;
        c.gain = Some(bad);
        assert!(c.validate().unwrap_err().to_string().contains("not finite"));
    }
}
