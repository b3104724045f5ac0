//! The 7-DOF full car of Chen & Zhou (2018), eqs. 1–6: parameters and state-space model.
//!
//! Wheels are numbered as in the paper: 1 = front left, 2 = front right, 3 = rear right,
//! 4 = rear left (index 0..3 in code). The state vector has 14 entries, in this order:
//! `z_s, θ, φ, z_1, z_2, z_3, z_4` followed by their time derivatives (see [`STATE_NAMES`]).
//! Displacements are measured from static equilibrium, so gravity does not appear.
//!
//! Sign conventions follow eq. 5: the suspension force on the body is
//! `F_i = c_i (ż_si − ż_i) + k_i (z_si − z_i) − f_i`, acting downwards on the body and
//! upwards on the wheel. A positive actuator force `f_i` therefore pushes the body corner up
//! and the wheel down.

mod model;

pub use model::{FullCarModel, ModalFrequencies};

/// Standard gravity, used only for static corner loads (m/s²).
pub const GRAVITY: f64 = 9.80665;

/// Number of states of the 7-DOF model.
pub const N_STATES: usize = 14;

/// Names of the 14 states, in state-vector order, for error messages and plots.
pub const STATE_NAMES: [&str; N_STATES] = [
    "z_s", "theta", "phi", "z_1", "z_2", "z_3", "z_4", "dz_s", "dtheta", "dphi", "dz_1", "dz_2",
    "dz_3", "dz_4",
];

/// The parameters of one suspension corner (one wheel and its spring, damper and tyre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerParams {
    /// Unsprung mass `M_i` (kg).
    pub unsprung_mass: f64,
    /// Suspension spring stiffness `k_i` (N/m).
    pub spring: f64,
    /// Suspension damping `c_i` (N·s/m).
    pub damper: f64,
    /// Tyre vertical stiffness `k_ti` (N/m).
    pub tyre: f64,
}

/// The full-car parameters. Corners are indexed 0..3 = wheels 1..4 of the paper
/// (front left, front right, rear right, rear left).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParams {
    /// Sprung (body) mass `M_s` (kg).
    pub sprung_mass: f64,
    /// Pitch moment of inertia `I_y` about the centre of mass (kg·m²).
    pub pitch_inertia: f64,
    /// Roll moment of inertia `I_x` about the centre of mass (kg·m²).
    pub roll_inertia: f64,
    /// Distance from the centre of mass to the front axle `l_a` (m).
    pub cg_to_front_axle: f64,
    /// Distance from the centre of mass to the rear axle `l_b` (m).
    pub cg_to_rear_axle: f64,
    /// Front track width `l_f` (m).
    pub front_track: f64,
    /// Rear track width `l_r` (m).
    pub rear_track: f64,
    /// The four corners, wheels 1..4 (front left, front right, rear right, rear left).
    pub corners: [CornerParams; 4],
    /// Actuator force limit (N): each active force is clamped to `[-limit, limit]`.
    /// `None` means an ideal, unlimited actuator.
    pub actuator_force_limit: Option<f64>,
}

/// Why a set of vehicle parameters cannot be simulated.
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidVehicle {
    /// Which parameter is wrong, e.g. `corners[2].tyre`.
    pub parameter: String,
    /// The offending value.
    pub value: f64,
}

impl std::fmt::Display for InvalidVehicle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "vehicle parameter {} = {} must be finite and positive",
            self.parameter, self.value
        )
    }
}

impl std::error::Error for InvalidVehicle {}

impl VehicleParams {
    /// Table 2 of Chen & Zhou (2018): the test car of the paper, no actuator limit.
    pub fn paper2018() -> Self {
        let front = CornerParams {
            unsprung_mass: 35.0,
            spring: 20_600.0,
            damper: 1570.0,
            tyre: 138_000.0,
        };
        let rear = CornerParams {
            unsprung_mass: 30.0,
            spring: 15_200.0,
            damper: 1760.0,
            tyre: 138_000.0,
        };
        VehicleParams {
            sprung_mass: 770.0,
            pitch_inertia: 830.0,
            roll_inertia: 235.0,
            cg_to_front_axle: 0.958,
            cg_to_rear_axle: 1.377,
            front_track: 1.36,
            rear_track: 1.36,
            corners: [front, front, rear, rear],
            actuator_force_limit: None,
        }
    }

    /// Wheelbase `L = l_a + l_b` (m): the rear wheels see the front wheels' road `L/v` later.
    pub fn wheelbase(&self) -> f64 {
        self.cg_to_front_axle + self.cg_to_rear_axle
    }

    /// True for the front corners (wheels 1 and 2).
    pub fn is_front(corner: usize) -> bool {
        corner < 2
    }

    /// The body-fixed corner geometry of eq. 6: `z_si = G[i] · (z_s, θ, φ)`.
    pub fn corner_geometry(&self) -> [[f64; 3]; 4] {
        let (la, lb) = (self.cg_to_front_axle, self.cg_to_rear_axle);
        let (hf, hr) = (self.front_track / 2.0, self.rear_track / 2.0);
        [
            [1.0, -la, -hf],
            [1.0, -la, hf],
            [1.0, lb, hr],
            [1.0, lb, -hr],
        ]
    }

    /// Static vertical load on each tyre (N), body weight split by the axle distances
    /// (centre of mass on the centre line) plus the unsprung weight. Used as the reference
    /// for the dynamic tyre load ratio.
    pub fn static_tyre_loads(&self) -> [f64; 4] {
        let l = self.wheelbase();
        let front_share = self.sprung_mass * GRAVITY * self.cg_to_rear_axle / l / 2.0;
        let rear_share = self.sprung_mass * GRAVITY * self.cg_to_front_axle / l / 2.0;
        std::array::from_fn(|i| {
            let body = if Self::is_front(i) {
                front_share
            } else {
                rear_share
            };
            body + self.corners[i].unsprung_mass * GRAVITY
        })
    }

    /// Checks that every parameter is finite and positive (damping may be zero), so that
    /// the model can be built; the actuator limit, if any, must be positive.
    pub fn validate(&self) -> Result<(), InvalidVehicle> {
        let check = |name: String, value: f64, allow_zero: bool| {
            let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
            if ok {
                Ok(())
            } else {
                Err(InvalidVehicle {
                    parameter: name,
                    value,
                })
            }
        };
        check("sprung_mass".into(), self.sprung_mass, false)?;
        check("pitch_inertia".into(), self.pitch_inertia, false)?;
        check("roll_inertia".into(), self.roll_inertia, false)?;
        check("cg_to_front_axle".into(), self.cg_to_front_axle, false)?;
        check("cg_to_rear_axle".into(), self.cg_to_rear_axle, false)?;
        check("front_track".into(), self.front_track, false)?;
        check("rear_track".into(), self.rear_track, false)?;
        for (i, c) in self.corners.iter().enumerate() {
            check(
                format!("corners[{i}].unsprung_mass"),
                c.unsprung_mass,
                false,
            )?;
            check(format!("corners[{i}].spring"), c.spring, false)?;
            check(format!("corners[{i}].damper"), c.damper, true)?;
            check(format!("corners[{i}].tyre"), c.tyre, false)?;
        }
        if let Some(limit) = self.actuator_force_limit {
            check("actuator_force_limit".into(), limit, false)?;
        }
        Ok(())
    }

    /// Clamps an actuator force to the actuator limit, if there is one.
    pub fn saturate(&self, force: f64) -> f64 {
        match self.actuator_force_limit {
            Some(limit) => force.clamp(-limit, limit),
            None => force,
        }
    }
}
