//! The running state of the four corner controllers.

mod inverse4;

use nalgebra::{Matrix4, SVector, Vector4};

use super::lq::LqLaw;
use super::{ControllerSpec, GainIncrementScale, InputScaling, PidGains};
use crate::evaluator::Evaluator;
use crate::vehicle::{FullCarModel, N_STATES};

/// Four corner controllers with their integrators and (for fuzzy laws) their own
/// evaluator clones. Built once per run; [`CornerControllers::update`] never allocates.
pub struct CornerControllers {
    law: Law,
    integral: [f64; 4],
    /// Columns of `[corner_velocity; corner_accel_state]`: both corner signals in one pass
    /// over the state.
    corner_rates: [[f64; 8]; N_STATES],
    corner_accel_force: Matrix4<f64>,
    force_limit: Option<f64>,
}

enum Law {
    Passive,
    Skyhook(f64),
    Pid {
        gains: PidGains,
        /// `(I + K_d H)⁻¹`, constant for fixed gains.
        loop_inverse: Matrix4<f64>,
    },
    Fuzzy {
        evaluators: [Box<dyn Evaluator>; 4],
        scaling: InputScaling,
        output_scale: f64,
    },
    FuzzyPid {
        evaluators: [Box<dyn Evaluator>; 4],
        gains: PidGains,
        alpha: GainIncrementScale,
        scaling: InputScaling,
    },
    Lq(Box<LqLaw>),
}

/// The PID loop matrix `I + D H` could not be inverted (a negative effective `K_d`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularLoop {
    /// The effective derivative gains that made it singular.
    pub kd: [f64; 4],
}

impl CornerControllers {
    /// Prepares the controllers of `spec` for `model`; forces are clamped to
    /// `±force_limit` if given. `spec` must have passed [`ControllerSpec::validate`].
    pub fn new(spec: &ControllerSpec, model: &FullCarModel, force_limit: Option<f64>) -> Self {
        let h = model.corner_accel_force;
        let law = match spec {
            ControllerSpec::Passive => Law::Passive,
            ControllerSpec::Skyhook { c_sky } => Law::Skyhook(*c_sky),
            ControllerSpec::Pid(g) => Law::Pid {
                gains: *g,
                loop_inverse: (Matrix4::identity() + h * g.kd)
                    .try_inverse()
                    .expect("I + K_d H is invertible for K_d >= 0 (validated)"),
            },
            ControllerSpec::Fuzzy(z) => Law::Fuzzy {
                evaluators: std::array::from_fn(|_| z.evaluator.boxed_clone()),
                scaling: z.scaling,
                output_scale: z.output_scale,
            },
            ControllerSpec::FuzzyPid(z) => Law::FuzzyPid {
                evaluators: std::array::from_fn(|_| z.evaluator.boxed_clone()),
                gains: z.gains,
                alpha: z.alpha,
                scaling: z.scaling,
            },
            ControllerSpec::Lq(c) => Law::Lq(Box::new(LqLaw::new(c))),
        };
        CornerControllers {
            law,
            integral: [0.0; 4],
            corner_rates: std::array::from_fn(|j| {
                std::array::from_fn(|i| {
                    if i < 4 {
                        model.corner_velocity[(i, j)]
                    } else {
                        model.corner_accel_state[(i - 4, j)]
                    }
                })
            }),
            corner_accel_force: h,
            force_limit,
        }
    }

    /// One control step at the vehicle state `x` (the 14 states), with `road` the
    /// road-filter states (empty on deterministic roads; only LQ laws read them), `f_prev`
    /// the force held until now and `period` the control period (s). Writes the new,
    /// saturated forces.
    pub fn update(
        &mut self,
        x: &SVector<f64, N_STATES>,
        road: &[f64],
        f_prev: &[f64; 4],
        period: f64,
        forces: &mut [f64; 4],
    ) -> Result<(), SingularLoop> {
        let (e, accel_free) = corner_rates(&self.corner_rates, x);
        for (i, acc) in self.integral.iter_mut().enumerate() {
            *acc += e[i] * period;
        }
        let integral = Vector4::from(self.integral);
        let f = match &mut self.law {
            Law::Passive => Vector4::zeros(),
            Law::Skyhook(c) => -e * *c,
            Law::Lq(lq) => lq.force(x, road),
            Law::Pid {
                gains,
                loop_inverse,
            } => {
                let rhs = e * gains.kp + integral * gains.ki + accel_free * gains.kd;
                -mat4_vec(loop_inverse.as_slice(), &rhs)
            }
            Law::Fuzzy {
                evaluators,
                scaling,
                output_scale,
            } => {
                let measured = accel_free
                    + mat4_vec(self.corner_accel_force.as_slice(), &Vector4::from(*f_prev));
                let mut out = Vector4::zeros();
                for i in 0..4 {
                    let inputs = scaled_inputs(scaling, e[i], measured[i]);
                    let mut y = [0.0];
                    evaluators[i].evaluate(&inputs, &mut y);
                    out[i] = -*output_scale * y[0];
                }
                out
            }
            Law::FuzzyPid {
                evaluators,
                gains,
                alpha,
                scaling,
            } => {
                let measured = accel_free
                    + mat4_vec(self.corner_accel_force.as_slice(), &Vector4::from(*f_prev));
                let mut kp = Vector4::zeros();
                let mut ki = Vector4::zeros();
                let mut kd = Vector4::zeros();
                for i in 0..4 {
                    let inputs = scaled_inputs(scaling, e[i], measured[i]);
                    let mut dk = [0.0; 3];
                    evaluators[i].evaluate(&inputs, &mut dk);
                    kp[i] = gains.kp + alpha.p * dk[0];
                    ki[i] = gains.ki + alpha.i * dk[1];
                    kd[i] = gains.kd + alpha.d * dk[2];
                }
                // `I + diag(K_d') H`, column-major (the same values as the matrix product:
                // its other terms are exact zeros).
                let h = self.corner_accel_force.as_slice();
                let system: [f64; 16] = std::array::from_fn(|k| {
                    let (i, j) = (k % 4, k / 4);
                    let identity = if i == j { 1.0 } else { 0.0 };
                    identity + kd[i] * h[k]
                });
                let rhs = e.component_mul(&kp)
                    + integral.component_mul(&ki)
                    + accel_free.component_mul(&kd);
                // The closed-form 4×4 inverse is several times faster than an LU here.
                match inverse4::inverse4(&system).map(|inv| mat4_vec(&inv, &rhs)) {
                    Some(f) if f.iter().all(|v| v.is_finite()) => -f,
                    _ => return Err(SingularLoop { kd: kd.into() }),
                }
            }
        };
        for i in 0..4 {
            forces[i] = match self.force_limit {
                Some(limit) => f[i].clamp(-limit, limit),
                None => f[i],
            };
        }
        Ok(())
    }
}

/// `(corner_velocity x, corner_accel_state x)`, each entry summed over the state in column
/// order (as nalgebra's matrix-vector product does, so the same bits).
#[inline]
fn corner_rates(
    columns: &[[f64; 8]; N_STATES],
    x: &SVector<f64, N_STATES>,
) -> (Vector4<f64>, Vector4<f64>) {
    let y: [f64; 8] = std::array::from_fn(|i| columns[0][i] * x[0]);
    let y = columns[1..]
        .iter()
        .zip(x.iter().skip(1))
        .fold(y, |y, (col, &xj)| {
            std::array::from_fn(|i| y[i] + col[i] * xj)
        });
    (
        Vector4::new(y[0], y[1], y[2], y[3]),
        Vector4::new(y[4], y[5], y[6], y[7]),
    )
}

/// `M v` for a column-major 4×4 `m`, summed in column order like nalgebra's product.
#[inline]
fn mat4_vec(m: &[f64], v: &Vector4<f64>) -> Vector4<f64> {
    let y: [f64; 4] = std::array::from_fn(|i| m[i] * v[0]);
    let y = (1..4).fold(y, |y, j| {
        std::array::from_fn(|i| y[i] + m[4 * j + i] * v[j])
    });
    Vector4::from(y)
}

fn scaled_inputs(s: &InputScaling, e: f64, ec: f64) -> [f64; 2] {
    let (lo, hi) = s.input_range;
    [(s.k_e * e).clamp(lo, hi), (s.k_ec * ec).clamp(lo, hi)]
}
