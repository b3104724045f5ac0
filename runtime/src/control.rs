//! Corner controllers: passive, skyhook, PID, fuzzy and fuzzy-PID (eq. 7).
//!
//! Every active controller measures, at each corner `i`, the body vertical velocity
//! `ż_si` (eq. 6) and drives it to the desired value 0, so the error is `e = ż_si` and its
//! rate is the corner body acceleration `ec = z̈_si`.
//!
//! # Sign convention
//!
//! A controller computes a "control effort" `u` with the textbook sign (`u = K_p e + …`)
//! and applies the actuator force `f_i = −u` in the sign of eq. 5 (positive `f_i` lifts the
//! body). So positive gains oppose the body's motion: skyhook `f = −c_sky ż_si` is a
//! damper to the sky, and the paper's `K_p = 3000 N·s/m` acts as a skyhook damper too.
//!
//! # The derivative term and the algebraic loop
//!
//! The corner accelerations depend on the forces applied at the same instant,
//! `z̈_s = C_a x + H f`, with `H = G M_b⁻¹ Gᵀ` (see
//! [`crate::vehicle::FullCarModel::corner_accel_force`]). For the PID and fuzzy-PID laws
//! the loop is solved exactly each control step: `(I + D H) f = −(P e + I ∫e + D C_a x)`
//! with `P, I, D` the diagonal gain matrices. This is the continuous-time ideal PID, so
//! the same closed loop is used by [`crate::analysis`]; it needs `I + D H` invertible,
//! which holds whenever every `K_d ≥ 0` (H is positive semidefinite). Saturation is applied
//! after solving.
//!
//! The fuzzy and fuzzy-PID laws read their input `ec` from the acceleration the sensor
//! measures just before the update, `C_a x + H f_prev` (the previous force is still
//! held), which avoids a loop through the fuzzy map.

mod law;
mod lq;

pub use law::CornerControllers;
pub use lq::{Information, LqController, LqControllerError, LqGain, LqWeights};

use crate::evaluator::Evaluator;

/// PID gains on the corner velocity error: `u = K_p e + K_i ∫e dt + K_d de/dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain (N·s/m: force per corner velocity).
    pub kp: f64,
    /// Integral gain (N/m: force per integrated velocity, i.e. per displacement).
    pub ki: f64,
    /// Derivative gain (kg: force per corner acceleration).
    pub kd: f64,
}

impl PidGains {
    /// The paper's gains: `K_p = 3000, K_i = 20, K_d = 30`.
    pub fn paper2018() -> Self {
        PidGains {
            kp: 3000.0,
            ki: 20.0,
            kd: 30.0,
        }
    }
}

/// Table 1 of Chen & Zhou (2018), the fuzzy self-tuning PID's rules:
/// `PAPER2018_RULE_TABLE[output][e][ec]` for the outputs (ΔK_p, ΔK_i, ΔK_d), with the
/// terms 0..6 = NB..PB of both inputs and of every output. models/paper-fuzzy-pid.fcl
/// states it as text; the runtime's tests and benches, which cannot read the language,
/// build the system from this one copy (tests/src/paper.rs checks that the bench's system
/// evaluates to the model's bits).
pub const PAPER2018_RULE_TABLE: [[[usize; 7]; 7]; 3] = [
    [
        [6, 6, 5, 5, 4, 3, 3],
        [6, 6, 5, 4, 4, 3, 2],
        [5, 5, 5, 4, 3, 2, 2],
        [5, 5, 4, 3, 2, 1, 1],
        [4, 4, 3, 2, 2, 1, 1],
        [4, 3, 2, 1, 1, 1, 0],
        [3, 3, 1, 1, 1, 0, 0],
    ],
    [
        [0, 0, 1, 1, 2, 3, 3],
        [0, 0, 1, 2, 2, 3, 3],
        [0, 1, 2, 2, 3, 4, 4],
        [1, 1, 2, 3, 4, 5, 5],
        [1, 2, 3, 4, 4, 5, 5],
        [3, 3, 4, 4, 5, 6, 6],
        [3, 3, 4, 5, 5, 6, 6],
    ],
    [
        [4, 2, 0, 0, 0, 1, 4],
        [4, 2, 1, 1, 1, 2, 3],
        [3, 2, 1, 1, 2, 2, 3],
        [3, 2, 2, 2, 2, 2, 3],
        [3, 3, 3, 3, 3, 3, 3],
        [5, 2, 4, 4, 4, 4, 6],
        [6, 5, 5, 5, 4, 4, 6],
    ],
];

/// The scaling from physical measurements to the fuzzy inputs: `(k_e e, k_ec ec)`, each
/// clamped to `input_range` (the universe of discourse, `[-3, 3]` in the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputScaling {
    /// Factor on the velocity error `e` (s/m).
    pub k_e: f64,
    /// Factor on the error rate `ec` (s²/m).
    pub k_ec: f64,
    /// `(low, high)` to which both scaled inputs are clamped.
    pub input_range: (f64, f64),
}

/// The modification coefficients of eq. 7: `K' = K + α ΔK`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainIncrementScale {
    /// `α_p`, multiplies `ΔK_p`.
    pub p: f64,
    /// `α_i`, multiplies `ΔK_i`.
    pub i: f64,
    /// `α_d`, multiplies `ΔK_d`.
    pub d: f64,
}

/// A fuzzy controller that outputs the force directly: `f = −output_scale · y(k_e e, k_ec ec)`.
pub struct FuzzyForce {
    /// A map from the two scaled inputs to one output; each corner uses its own clone, or
    /// all four share one if it is stateless ([`Evaluator::is_stateless`]).
    pub evaluator: Box<dyn Evaluator>,
    /// Input scaling and clamping.
    pub scaling: InputScaling,
    /// Force per unit of the evaluator's output (N).
    pub output_scale: f64,
}

/// The paper's fuzzy increment controller (eq. 7): a PID whose gains are corrected at every
/// control step by `(ΔK_p, ΔK_i, ΔK_d) = y(k_e e, k_ec ec)`.
pub struct FuzzyPid {
    /// A map from the two scaled inputs to `(ΔK_p, ΔK_i, ΔK_d)`; one clone per corner, or
    /// one shared by all four if it is stateless ([`Evaluator::is_stateless`]).
    pub evaluator: Box<dyn Evaluator>,
    /// Base gains `K`.
    pub gains: PidGains,
    /// Increment coefficients `α`.
    pub alpha: GainIncrementScale,
    /// Input scaling and clamping.
    pub scaling: InputScaling,
}

/// Which law every corner runs. The same law runs independently at all four corners.
pub enum ControllerSpec {
    /// No active force.
    Passive,
    /// `f = −c_sky ż_si` (N·s/m): the classic comfort reference.
    Skyhook {
        /// Skyhook damping coefficient (N·s/m).
        c_sky: f64,
    },
    /// A fixed-gain PID (eq. 8).
    Pid(PidGains),
    /// A fuzzy map straight to the force.
    Fuzzy(FuzzyForce),
    /// The fuzzy increment PID (eq. 7).
    FuzzyPid(FuzzyPid),
    /// Linear-quadratic state feedback on all four corners at once (see [`LqController`]).
    Lq(Box<LqController>),
}

impl Clone for ControllerSpec {
    fn clone(&self) -> Self {
        match self {
            ControllerSpec::Passive => ControllerSpec::Passive,
            ControllerSpec::Skyhook { c_sky } => ControllerSpec::Skyhook { c_sky: *c_sky },
            ControllerSpec::Pid(g) => ControllerSpec::Pid(*g),
            ControllerSpec::Fuzzy(f) => ControllerSpec::Fuzzy(FuzzyForce {
                evaluator: f.evaluator.boxed_clone(),
                scaling: f.scaling,
                output_scale: f.output_scale,
            }),
            ControllerSpec::FuzzyPid(f) => ControllerSpec::FuzzyPid(FuzzyPid {
                evaluator: f.evaluator.boxed_clone(),
                gains: f.gains,
                alpha: f.alpha,
                scaling: f.scaling,
            }),
            ControllerSpec::Lq(c) => ControllerSpec::Lq(c.clone()),
        }
    }
}

impl std::fmt::Debug for ControllerSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ControllerSpec::Passive => write!(f, "Passive"),
            ControllerSpec::Skyhook { c_sky } => write!(f, "Skyhook {{ c_sky: {c_sky} }}"),
            ControllerSpec::Pid(g) => write!(f, "Pid({g:?})"),
            ControllerSpec::Fuzzy(z) => write!(
                f,
                "Fuzzy {{ scaling: {:?}, output_scale: {} }}",
                z.scaling, z.output_scale
            ),
            ControllerSpec::FuzzyPid(z) => write!(
                f,
                "FuzzyPid {{ gains: {:?}, alpha: {:?}, scaling: {:?} }}",
                z.gains, z.alpha, z.scaling
            ),
            ControllerSpec::Lq(c) => write!(f, "Lq({:?}, {:?})", c.information, c.weights),
        }
    }
}

impl ControllerSpec {
    /// A short name for reports: `passive`, `skyhook`, `pid`, `fuzzy`, `fuzzy-pid`, `lq`.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerSpec::Passive => "passive",
            ControllerSpec::Skyhook { .. } => "skyhook",
            ControllerSpec::Pid(_) => "pid",
            ControllerSpec::Fuzzy(_) => "fuzzy",
            ControllerSpec::FuzzyPid(_) => "fuzzy-pid",
            ControllerSpec::Lq(_) => "lq",
        }
    }

    /// Checks gains, scalings and the evaluators' input and output counts.
    pub fn validate(&self) -> Result<(), ControllerError> {
        let finite = |name: &'static str, x: f64| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(ControllerError::NotFinite { name, value: x })
            }
        };
        let gains = |g: &PidGains| {
            finite("kp", g.kp)?;
            finite("ki", g.ki)?;
            finite("kd", g.kd)?;
            if g.kd < 0.0 {
                return Err(ControllerError::NegativeKd(g.kd));
            }
            Ok(())
        };
        let scaling = |s: &InputScaling| {
            finite("k_e", s.k_e)?;
            finite("k_ec", s.k_ec)?;
            let (lo, hi) = s.input_range;
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(ControllerError::InputRange { lo, hi });
            }
            Ok(())
        };
        let arity = |e: &dyn Evaluator, outputs: usize| {
            if e.n_inputs() != 2 || e.n_outputs() != outputs {
                Err(ControllerError::Arity {
                    inputs: e.n_inputs(),
                    outputs: e.n_outputs(),
                    expected: outputs,
                })
            } else {
                Ok(())
            }
        };
        match self {
            ControllerSpec::Passive => Ok(()),
            ControllerSpec::Skyhook { c_sky } => finite("c_sky", *c_sky),
            ControllerSpec::Pid(g) => gains(g),
            ControllerSpec::Fuzzy(z) => {
                scaling(&z.scaling)?;
                finite("output_scale", z.output_scale)?;
                arity(z.evaluator.as_ref(), 1)
            }
            ControllerSpec::FuzzyPid(z) => {
                gains(&z.gains)?;
                scaling(&z.scaling)?;
                finite("alpha.p", z.alpha.p)?;
                finite("alpha.i", z.alpha.i)?;
                finite("alpha.d", z.alpha.d)?;
                arity(z.evaluator.as_ref(), 3)
            }
            ControllerSpec::Lq(c) => Ok(c.validate()?),
        }
    }
}

/// Why a [`ControllerSpec`] cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// A gain, scaling or weight is infinite or NaN.
    #[error("controller {name} = {value} must be finite")]
    NotFinite {
        /// The parameter, e.g. `kp` or `alpha.d`.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A negative derivative gain: `I + D H` may then be singular (see the module
    /// documentation).
    #[error("controller kd = {0} must not be negative")]
    NegativeKd(f64),
    /// The fuzzy input range is not a finite increasing interval.
    #[error("controller input range ({lo}, {hi}) must be finite and increasing")]
    InputRange {
        /// The range's start.
        lo: f64,
        /// The range's end.
        hi: f64,
    },
    /// The evaluator does not map `(e, ec)` to the law's outputs.
    #[error(
        "controller evaluator maps {inputs} inputs to {outputs} outputs; expected 2 to {expected}"
    )]
    Arity {
        /// The evaluator's inputs.
        inputs: usize,
        /// The evaluator's outputs.
        outputs: usize,
        /// The outputs the law reads (1 fuzzy, 3 fuzzy-PID).
        expected: usize,
    },
    /// The LQ controller is invalid.
    #[error(transparent)]
    Lq(#[from] LqControllerError),
}
