//! The car augmented with the road filter, and the outputs the LQ cost and the frontier's
//! constraints are made of.

use nalgebra::DMatrix;

use fcl_runtime::road::{RandomRoad, RearModel, RoadFilter};
use fcl_runtime::vehicle::{FullCarModel, N_STATES, VehicleParams};

use super::LqError;

/// `ẋ = A x + B f + G w` over `x = [vehicle (14); road filter (nr)]`, with the outputs
/// `body = C_b x + D_b f` (`z̈_s, θ̈, φ̈`), suspension deflections `C_d x` and tyre
/// deflections `C_t x = z_q − z_i` (the dynamic tyre load is `k_t` times it).
#[derive(Debug, Clone)]
pub struct LqPlant {
    /// State matrix (n×n).
    pub a: DMatrix<f64>,
    /// Force input (n×4).
    pub b: DMatrix<f64>,
    /// Noise covariance rate `G W Gᵀ` (n×n); zero without a road filter.
    pub noise: DMatrix<f64>,
    /// Body accelerations, state part (3×n).
    pub body_state: DMatrix<f64>,
    /// Body accelerations, direct force feedthrough (3×4): the source of the cost's cross
    /// term.
    pub body_force: DMatrix<f64>,
    /// Suspension deflections (4×n).
    pub deflection: DMatrix<f64>,
    /// Tyre deflections `z_qi − z_i` (4×n).
    pub tyre_deflection: DMatrix<f64>,
    /// Tyre stiffnesses (N/m): tyre load = stiffness × tyre deflection.
    pub tyre_stiffness: [f64; 4],
    /// Number of road-filter states (0 for the vehicle alone).
    pub road_states: usize,
}

impl LqPlant {
    /// The car alone: the road is an unmodelled disturbance, so the tyre deflection is
    /// `−z_i` (see `fcl_runtime::control` on the vehicle information set).
    pub fn vehicle(vehicle: &VehicleParams) -> Result<Self, LqError> {
        vehicle
            .validate()
            .map_err(|e| LqError::InvalidInput(e.to_string()))?;
        Ok(Self::build(&FullCarModel::new(vehicle), None))
    }

    /// The car on a random road at `speed` (m/s). The rear wheels must use the Padé delay
    /// (an exact delay has no finite state).
    pub fn on_road(
        vehicle: &VehicleParams,
        road: &RandomRoad,
        speed: f64,
    ) -> Result<Self, LqError> {
        vehicle
            .validate()
            .map_err(|e| LqError::InvalidInput(e.to_string()))?;
        fcl_runtime::road::RoadSpec::Random(*road)
            .validate()
            .map_err(|e| LqError::InvalidInput(e.to_string()))?;
        if !(speed.is_finite() && speed > 0.0) {
            return Err(LqError::InvalidInput(format!(
                "speed = {speed} must be finite and positive"
            )));
        }
        if road.rear == RearModel::ExactDelay {
            return Err(LqError::InvalidInput(
                "an exact rear delay has no finite state; use REAR := PADE1".into(),
            ));
        }
        let filter = RoadFilter::new(road, speed, vehicle.wheelbase(), vehicle.front_track);
        Ok(Self::build(&FullCarModel::new(vehicle), Some(&filter)))
    }

    fn build(model: &FullCarModel, filter: Option<&RoadFilter>) -> Self {
        let nr = filter.map_or(0, RoadFilter::n_states);
        let n = N_STATES + nr;
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 4);
        let mut body_state = DMatrix::zeros(3, n);
        let mut deflection = DMatrix::zeros(4, n);
        let mut tyre_deflection = DMatrix::zeros(4, n);
        for r in 0..N_STATES {
            for c in 0..N_STATES {
                a[(r, c)] = model.a[(r, c)];
            }
            for c in 0..4 {
                b[(r, c)] = model.b_force[(r, c)];
            }
        }
        for c in 0..N_STATES {
            for r in 0..3 {
                body_state[(r, c)] = model.body_accel_state[(r, c)];
            }
            for r in 0..4 {
                deflection[(r, c)] = model.deflection[(r, c)];
            }
        }
        for i in 0..4 {
            tyre_deflection[(i, 3 + i)] = -1.0;
        }
        let mut noise = DMatrix::zeros(n, n);
        if let Some(f) = filter {
            let b_road = DMatrix::from_fn(N_STATES, 4, |r, c| model.b_road[(r, c)]);
            a.view_mut((0, N_STATES), (N_STATES, nr))
                .copy_from(&(b_road * &f.c));
            a.view_mut((N_STATES, N_STATES), (nr, nr)).copy_from(&f.a);
            tyre_deflection
                .view_mut((0, N_STATES), (4, nr))
                .copy_from(&f.c);
            let g = &f.b_noise;
            noise
                .view_mut((N_STATES, N_STATES), (nr, nr))
                .copy_from(&(g * g.transpose() * f.intensity));
        }
        LqPlant {
            a,
            b,
            noise,
            body_state,
            body_force: DMatrix::from_fn(3, 4, |r, c| model.body_accel_force[(r, c)]),
            deflection,
            tyre_deflection,
            tyre_stiffness: model.tyre_stiffness,
            road_states: nr,
        }
    }

    /// Number of states `14 + nr`.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
}
